// The closed-loop experiments of Section VII (Figs. 10-12) in simulation: Exp A (acceleration DOB
// 600 Hz + RKSE driven by a_m + IMP) against Exp B (position DOB of eq. (51), tau = 1.6 ms +
// model-based SSE driven by u_c + IMP), tracking y_r = r sin(2 pi 10 t) at T_s = 0.2 ms, indices
// over 2501 controller samples after the loop has settled. The estimator bandwidth is tuned per
// (r, payload, experiment) to minimise RMS(e_t): a log grid, then golden-section refinement.
//
// One simulation per job; jobs run on a std::thread pool and are gathered in a fixed order, so
// results do not depend on the thread count. The settings and their reasons are written into the
// report section (write_closed_loop_outputs).
#pragma once
#include <cstdint>
#include <filesystem>
#include <optional>
#include <iosfwd>
#include <string>
#include <vector>

#include "rkse/design/control.hpp"
#include "rkse/sim/params.hpp"

namespace rkse::studies {

/// How the accelerometer noise of the calibrated reading (7.3 (m/s^2)^2 per 1 us draw, i.e. the
/// one-sided density S = 2 * 7.3 * 1 us = 1.46e-5 (m/s^2)^2/Hz) reaches a loop sampled at T.
enum class AccelNoiseModel : std::uint8_t {
  /// Same density S, drawn independently every estimator period T (variance S / (2 T)): what an
  /// anti-aliased (integrating) ADC sees. The density the estimation study was calibrated on.
  density,
  /// The 1 us draws sampled as they are (variance 7.3 per sample, density 2 * 7.3 * T at the
  /// sample rate, T / 1 us times S): the sensor's whole 500 kHz band aliased into the loop. A
  /// sensitivity case only.
  raw_draws,
};

/// What a problem's loop looks like besides (experiment, r, payload, Delta).
struct LoopVariant {
  std::string name = "baseline";
  int estimator_ratio = 1;                  // N = T_s / T (1: the paper's DSP, all at 0.2 ms)
  AccelNoiseModel noise = AccelNoiseModel::density;
  int accel_filter_order = 0;               // the sensor's DC-100 Hz bandwidth: 0 = not modelled
  double accel_bandwidth_hz = 100;
  double noise_scale = 1;                   // accelerometer noise density x this
  double position_dob_tau_s = 0.0016;       // Exp B: tau of eq. (51)
  bool friction = true;                     // Table II friction in the plant
  std::optional<DiscreteForm> form;         // the estimator's discrete form; empty: the scenario's
};

/// One tuning problem: the estimator bandwidth is searched for it.
struct Problem {
  design::Experiment exp = design::Experiment::a;
  double r_um = 50;
  double payload_kg = 0;
  double resolution_um = 10;
  LoopVariant variant{};
};

/// Indices of Section VII over the measurement window, pooled over the seeds (RMS: root of the
/// mean of the seeds' mean squares; max: over all seeds).
struct Indices {
  double rms_et_um = 0, max_et_um = 0;  // e_t = y_r - y (true position)
  double rms_u_v = 0, max_u_v = 0;      // u = u_c + u_d, the applied drive
  double rms_du_v = 0;                  // u(k) - u(k-1) inside the window
  std::int64_t u_limited_samples = 0;   // window samples where |u| hit u_limit_v (all seeds)
  bool ok = true;                       // every run completed (no travel-limit / non-finite u)
};

struct Tuned {
  Problem problem;
  double bandwidth_hz = 0;                      // f_n of eq. (33) minimising RMS(e_t)
  Indices best;
  std::vector<std::pair<double, double>> evaluated;  // (bandwidth_hz, rms_et_um), in order of evaluation
};

struct TracePoint {
  double t_s, y_r_um, y_um, e_t_um, u_v, u_d_v;
};

struct ClosedLoopConfig {
  sim::Scenario base;                        // plant (Table II friction), encoder 10 um, accelerometer range
  std::vector<double> r_um{50, 100, 150, 200, 250};
  std::vector<double> payloads_kg{0, 1};     // 1 kg: Delta_m = 1/(3.31 + 1)
  double step_s = 2e-4;                      // T_s
  double settle_s = 0.3;                     // simulated before the window opens
  int samples = 2501;                        // controller samples in the window
  LoopVariant variant{};                     // the main table's loop
  double accel_dob_bandwidth_hz = 600;       // Section VII
  double noise_density_mps2sq_per_hz = 2 * 7.3 * 1e-6;  // the calibrated reading
  double bw_min_hz_a = 5, bw_min_hz_b = 100; // search range of f_n (Exp B's optimum is always high)
  double bw_max_hz = 1000;
  int grid_per_decade = 4;                   // coarse log grid
  int refine_iterations = 5;                 // golden-section evaluations on log f_n around the grid's best
  int seeds = 3;
  std::uint64_t first_seed = 1;
  // The cost claim: Exp B at r = resolution_r_um with a finer (or coarser) encoder, scanned, then
  // bisected in log Delta on the first bracket where Exp B crosses Exp A's RMS(e_t) at Delta0.
  bool resolution_equivalence = true;
  double resolution_r_um = 50;
  std::vector<double> resolution_down_um{8, 5, 3, 2, 1, 0.5};
  std::vector<double> resolution_up_um{12.5, 15, 20, 30};
  int resolution_bisections = 2;
  std::size_t resolution_chunk = 2;          // Delta values tuned per batch while scanning
  // The same with the position DOB's tau re-tuned at each Delta (a finer encoder permits a faster DOB).
  std::vector<double> retuned_tau_s{0.0016, 0.0011, 0.0008, 0.0006};
  // Sensitivity of Exp A / B at the first r to the loop choices (estimator rate, noise, sensor filter).
  bool sensitivity = true;
  // Exp A with the estimator in each discrete form (docs/estimators.md) at these amplitudes (no
  // payload); the last, 2 mm at 10 Hz (0.13 m/s, 2.5 cells per 0.2 ms sample), is where the form matters.
  std::vector<double> form_r_um{50, 250, 2000};
  unsigned threads = 0;                      // 0: hardware concurrency
  bool quiet = false;
};

/// Exp B at one encoder resolution, the best over the DOB taus tried.
struct Level {
  double resolution_um = 0;
  Tuned best;
  std::vector<Tuned> all;  // one per tau
};

struct ResolutionEquivalence {
  std::string name;
  double r_um = 50;
  double exp_a_resolution_um = 10;
  double target_rms_et_um = 0;               // Exp A's RMS(e_t) at Delta0
  std::vector<double> taus_s;                // position DOB taus tried at each Delta
  bool reached = false;                      // Exp B crosses the target within the scan
  double exp_b_resolution_um = 0;            // NaN unless reached
  double ratio = 0;                          // Delta0 / exp_b_resolution_um (NaN unless reached)
  double bound_um = 0;                       // not reached: the last Delta tried
  std::vector<Level> levels;                 // in order of evaluation
};

struct ClosedLoopResult {
  ClosedLoopConfig cfg;
  std::vector<Tuned> rows;                   // r-major, then payload, then A, B
  std::vector<TracePoint> trace_a, trace_b;  // Fig. 10: r = first r, no payload, first seed
  ResolutionEquivalence resolution;          // Exp B as specified (tau = 1.6 ms), f_n re-tuned
  ResolutionEquivalence resolution_retuned;  // f_n and the DOB's tau re-tuned
  std::vector<Tuned> sensitivity;
  std::vector<Tuned> forms;                  // Exp A at form_r_um: paper then current, per r
  double wall_s = 0;
};

/// Indices of one loop at one estimator bandwidth and seed; optionally its trace over the window.
Indices simulate_closed_loop(const ClosedLoopConfig& cfg, const Problem& p, double bandwidth_hz, std::uint64_t seed,
                             std::vector<TracePoint>* trace = nullptr);

/// The scenario one simulation runs, and the servo design it uses.
sim::Scenario closed_loop_scenario(const ClosedLoopConfig& cfg, const Problem& p, std::uint64_t seed);
design::ServoSpec closed_loop_servo_spec(const ClosedLoopConfig& cfg, const Problem& p, double bandwidth_hz);

/// Bandwidth search for each problem (grid in parallel, then one refinement job per problem).
std::vector<Tuned> tune(const ClosedLoopConfig& cfg, const std::vector<Problem>& problems);

ClosedLoopResult run_closed_loop_study(const ClosedLoopConfig& cfg);

/// Writes DIR/closed_loop.json, fig10.csv, fig11.csv, fig12.csv and appends the report section
/// to `md`. Returns the number of the paper's claims that do not hold.
int write_closed_loop_outputs(const ClosedLoopResult& r, const std::filesystem::path& dir, std::ostream& md);

}  // namespace rkse::studies
