// The estimation study of Section V.C (Fig. 8, Fig. 9, Table III): a PID on the true position
// makes the simulated stage follow y_r = r sin(2 pi 10 t) from rest at y(0) = 23 um; y_q and a_m
// feed RKSE and SSE at every estimator sample (T = 50 us); f_n is swept and the smallest
// RMS(e_y) kept.
//
// One simulation per (r, seed) drives every estimator of the sweep at once (all bandwidths, both
// estimators, both initial states), so the bandwidth sweep costs no extra plant simulation.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "rkse/sim/params.hpp"
#include "rkse/sim/output.hpp"

namespace rkse::studies {

/// One reading of what the paper left open.
struct Reading {
  std::string name;
  double noise_period_s = 1e-6;       // "variance 7.3" applies to draws of this period
  double estimator_period_s = 50e-6;  // estimator step: 50 us samples, or 1 us (the simulation's
                                      // continuous-time estimator); saturation resets every 50 us
  int accel_filter_order = 0;         // the sensor's DC-100 Hz bandwidth: 0 = not modelled
  double pid_bandwidth_hz = 50;       // the simple PID on the true position
  double pid_period_s = 50e-6;        // its period
  bool init_zero = true;              // estimators start at [0; 0]; else [y_q(0); 0]
  sim::TimeWindow rms_window{0.0, 0.1};     // samples counted by RMS(e_y), eq. (32)
  sim::TimeWindow max_window{0.1, 0.2};     // "max|e_y| in steady state"
};

struct SweepConfig {
  sim::Scenario base;                 // the paper's scenario (scenarios/paper.toml)
  std::vector<double> r_um{50, 100, 150, 200, 250};
  std::vector<double> bandwidths_hz;  // the f_n grid, shared by both estimators
  int seeds = 8;
  std::uint64_t first_seed = 1;
  unsigned threads = 0;               // 0 = hardware concurrency
  bool quiet = false;
  /// Also run both estimators in the other discrete form (docs/estimators.md) on the same data:
  /// RowResult::rkse_other / sse_other. At the paper's 1 us the two forms must agree.
  bool other_form = false;
};

/// Metrics of one estimator over the bandwidth grid, pooled over the seeds.
struct Curve {
  std::vector<double> rms_um;         // sqrt(mean over seeds of MS) at each bandwidth
  std::vector<double> max_um;         // largest max|e_y| over the seeds, steady-state window
  std::size_t best = 0;               // index of the smallest rms
  std::vector<double> best_bw_per_seed;   // each seed's own best bandwidth (stability check)
  std::vector<double> best_rms_per_seed;  // each seed's RMS at the pooled best bandwidth
  double best_bandwidth_hz(const std::vector<double>& grid) const { return grid.at(best); }
};

struct RowResult {
  double r_um = 0;
  Curve rkse, sse;
  Curve rkse_other, sse_other;        // SweepConfig::other_form: the other discrete form (else empty)
  double quantizer_rms_um = 0, quantizer_max_um = 0;
  bool runs_ok = true;                // no travel-limit or other simulation error
};

/// Runs the sweep for one reading: jobs (r, seed) in parallel, results in a fixed order so the
/// output is identical for any thread count.
std::vector<RowResult> run_estimation_sweep(const SweepConfig& cfg, const Reading& reading);

/// The scenario one job simulates.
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
