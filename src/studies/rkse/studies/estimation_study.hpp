// The estimation study of Section V.C (Fig. 8, Fig. 9, Table III): a PID on the true position
// makes the simulated stage follow y_r = r sin(2 pi 10 t) from rest at y(0) = 23 um; y_q and a_m
// feed RKSE and SSE; f_n is swept and the smallest RMS(e_y) kept.
//
// One simulation per (r, seed) drives every estimator of the sweep at once (all bandwidths, both
// estimators, optionally both discrete forms), so the bandwidth sweep costs no extra plant
// simulation. Jobs run through the studies' one runner (sweep.hpp); every metric is pooled over
// the seeds by seeds.hpp (pooled RMS, and the mean and spread of the per-seed values).
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "rkse/sim/output.hpp"
#include "rkse/sim/params.hpp"
#include "rkse/studies/seeds.hpp"
#include "rkse/studies/sweep.hpp"

namespace rkse::studies {

/// Section V.C: "The reset interval for RKSE is 50 us" (the saturation reset interval T of eq. (22)).
inline constexpr double kPaperResetIntervalS = 50e-6;

/// One reading of what Section V.C leaves open (docs/reproduction.md, "The reading"). The stored
/// reading is scenarios/paper.reading.toml (calibration.hpp); every study uses the one reading.
struct Reading {
  double noise_period_s = 1e-6;       // the "variance 7.3" applies to draws of this period
  double estimator_period_s = 50e-6;  // estimator step: 50 us samples, or 1 us (the simulation's
                                      // continuous-time estimator); saturation resets every 50 us
  int accel_filter_order = 0;         // the sensor's DC-100 Hz bandwidth: 0 = not modelled
  double pid_bandwidth_hz = 100;      // the simple PID on the true position: triple pole
  double pid_period_s = 50e-6;        // its period
  bool friction = true;               // Table II friction in the Section V.C plant
  bool feedforward = true;            // the PID's acceleration feed-forward M a_r / k_f
  bool first_reset_at_zero = false;   // saturation reset also at t = 0 (k = 0 of eq. (22)), not first at T
  bool accel_clip = false;            // the sensor's +-39.2 m/s^2 range (Sec. II.B hardware) applied;
                                      // Section V.C models "acceleration plus white noise" only
  bool init_zero = true;              // estimators start at [0; 0]; else [y_q(0); 0]
  common::TimeWindow rms_window{0.0, 0.1};   // samples counted by RMS(e_y), eq. (32): the paper's run
  common::TimeWindow max_window{0.05, 0.1};  // "max|e_y| in steady state": the paper's run after the transient

  /// A short description built from the fields ("est 1us, noise/1us, pid 200, ...").
  std::string name() const;
  bool operator==(const Reading& o) const;
};

struct SweepConfig {
  sim::Scenario base;                 // the paper's scenario (scenarios/paper.toml)
  std::vector<double> r_um{50, 100, 150, 200, 250};
  std::vector<double> bandwidths_hz;  // the f_n grid, shared by both estimators
  int seeds = 8;
  std::uint64_t first_seed = 1;
  RunOptions run;
  /// Also run both estimators in the other discrete form (docs/estimators.md) on the same data:
  /// RowResult::rkse_other / sse_other. At the paper's 1 us the two forms must agree.
  bool other_form = false;
  /// Also score every estimator over this window (the simulation is extended to cover it):
  /// Curve::steady. Table III's run is [0, 0.1) s; the steady state is [0.1, 0.2).
  std::optional<common::TimeWindow> steady_window;
};

/// One estimator over the bandwidth grid, pooled over the seeds.
struct Curve {
  std::vector<Pooled> rms;        // RMS(e_y) over the reading's rms_window, per bandwidth
  std::vector<Pooled> max;        // over the max_window (max_seeds: per-seed max |e_y|)
  std::vector<Pooled> steady;     // over SweepConfig::steady_window (empty unless asked)
  std::size_t best = 0;           // index of the smallest pooled RMS
  std::size_t best_steady = 0;    // the same over the steady window
  std::vector<double> best_bw_per_seed;  // each seed's own best bandwidth (stability check)
  double rms_um() const { return rms.at(best).rms; }
  double best_bandwidth_hz(const std::vector<double>& grid) const { return grid.at(best); }
  bool empty() const { return rms.empty(); }
};

struct RowResult {
  double r_um = 0;
  Curve rkse, sse;
  Curve rkse_other, sse_other;        // SweepConfig::other_form: the other discrete form (else empty)
  Pooled quantizer, quantizer_max, quantizer_steady;  // e = y - y_q over the three windows
  std::vector<std::int64_t> clipped_samples;  // per seed: accelerometer samples at its range
  bool runs_ok = true;                // no travel-limit or other simulation error
};

/// Runs the sweep for one reading: jobs (r, seed) in parallel, results in a fixed order so the
/// output is identical for any thread count.
std::vector<RowResult> run_estimation_sweep(const SweepConfig& cfg, const Reading& reading);

/// The scenario one job simulates (the reading applied to cfg.base).
sim::Scenario job_scenario(const SweepConfig& cfg, const Reading& reading, double r_um, std::uint64_t seed);

/// A trace of one run (Fig. 9): t, y, y_q, RKSE and SSE y_hat at given bandwidths, reset events.
struct TraceRow {
  double t_s, y_um, y_q_um, rkse_um, sse_um;
  bool transition_reset, saturation_reset;
};
std::vector<TraceRow> run_trace(const SweepConfig& cfg, const Reading& reading, double r_um, double rkse_bw_hz,
                                double sse_bw_hz, std::uint64_t seed);

/// Log-spaced grid from lo to hi with `per_decade` points per decade (inclusive ends).
std::vector<double> log_grid(double lo_hz, double hi_hz, int per_decade);

}  // namespace rkse::studies
