// The closed-loop experiments of Section VII (Figs. 10-12) in simulation: Exp A (acceleration DOB
// 600 Hz + RKSE driven by a_m + IMP) against Exp B (position DOB of eq. (51), tau = 1.6 ms +
// model-based SSE driven by u_c + IMP), tracking y_r = r sin(2 pi 10 t) at T_s = 0.2 ms, indices
// over 2501 controller samples after the loop has settled. The estimator bandwidth is tuned per
// (r, payload, experiment) to minimise RMS(e_t): a log grid, then golden-section refinement.
//
// One simulation per job through the studies' one runner (sweep.hpp), gathered in a fixed order, so
// results do not depend on the thread count; every index pooled over seeds (seeds.hpp), each seed
// with its own encoder alignment. Compute here, report in closed_loop_report.cpp.
#pragma once
#include <cstdint>
#include <filesystem>
#include <optional>
#include <iosfwd>
#include <string>
#include <vector>

#include "rkse/design/control.hpp"
#include "rkse/sim/params.hpp"
#include "rkse/studies/seeds.hpp"
#include "rkse/studies/sweep.hpp"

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

/// Indices of Section VII over the measurement window, pooled over the seeds: RMS as the root of
/// the mean of the seeds' mean squares (with the spread of the per-seed RMS), max as the mean of
/// the per-seed maxima (with their spread). Each seed has its own encoder alignment.
struct Indices {
  Pooled et;                            // e_t = y_r - y (true position, the reference's frame)
  Pooled u;                             // u = u_c + u_d, the applied drive
  Pooled du;                            // u(k) - u(k-1) inside the window
  std::int64_t u_limited_samples = 0;   // window samples where |u| hit u_limit_v (all seeds)
  bool ok = true;                       // every run completed (no travel-limit / non-finite u)
  int seeds = 0;
  double rms_et_um() const { return et.rms; }
  double max_et_um() const { return et.max_seeds.mean; }
  double rms_u_v() const { return u.rms; }
  double max_u_v() const { return u.max_seeds.mean; }
  double rms_du_v() const { return du.rms; }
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

/// How Exp B's position DOB time constant follows the encoder in a resolution-equivalence scan.
enum class TauRule : std::uint8_t {
  fixed,           // tau = 1.6 ms at every Delta (Exp B as specified)
  chatter_capped,  // tau re-tuned (with f_n) among tau_choices, subject to RMS(du) <= Exp B's at Delta0
  sqrt_rule,       // tau = 1.6 ms sqrt(Delta / Delta0): the same jump of u per count
};

struct ClosedLoopConfig {
  sim::Scenario base;                        // plant (Table II friction), encoder 10 um, accelerometer
  std::vector<double> r_um{50, 100, 150, 200, 250};
  std::vector<double> payloads_kg{0, 1};     // 1 kg: Delta_m = 1/(3.31 + 1)
  double step_s = 2e-4;                      // T_s
  double plant_step_s = 20e-6;               // the plant's integration step (the scenario's is 1 us;
                                             // tests/studies show the indices equal within the seed spread)
  double settle_s = 0.15;                    // simulated before the window opens (13 time constants
                                             // of the slowest closed-loop pole, 1/88.8 s)
  int samples = 2501;                        // controller samples in the window
  LoopVariant variant{};                     // the main table's loop
  double accel_dob_bandwidth_hz = 600;       // Section VII
  /// Accelerometer noise: the reading's (7.3 (m/s^2)^2 per draw of Reading::noise_period_s) as a
  /// one-sided density 2 x 7.3 x T_n, drawn once per estimator period (AccelNoiseModel::density).
  double noise_period_s = 1e-6;
  double bw_min_hz_a = 5, bw_min_hz_b = 100; // search range of f_n (Exp B's optimum is always high)
  double bw_max_hz_a = 1000;
  double bw_max_hz_b = 0;                    // 0: Nyquist of the estimator period, 1 / (2 T)
  int grid_per_decade = 4;                   // coarse log grid
  int refine_iterations = 5;                 // golden-section evaluations on log f_n around the grid's best
  int seeds = 10;                            // each with its own encoder alignment
  std::uint64_t first_seed = 1;
  bool random_alignment = true;              // encoder offset uniform in [0, Delta) per seed
  // The cost claim: Exp B at resolution_r_um over resolution_scan_um, in three ways of setting tau
  // (TauRule), each averaged over the alignment; the crossing with Exp A's RMS(e_t) at Delta0.
  bool resolution_equivalence = true;
  double resolution_r_um = 50;
  std::vector<double> resolution_scan_um{15, 10, 7, 5, 3.5, 2.5, 1.7, 1.2, 0.8};
  std::vector<double> tau_choices_s{0.0016, 0.001, 0.0006, 0.0004};  // chatter_capped
  // Sensitivity of Exp A / B at the first r to the loop choices (estimator rate, noise, sensor filter).
  bool sensitivity = true;
  // Exp A with the estimator in each discrete form (docs/estimators.md) at these amplitudes (no
  // payload); the last, 2 mm at 10 Hz (0.13 m/s, 2.5 cells per 0.2 ms sample), is where the form matters.
  std::vector<double> form_r_um{50, 250, 2000};
  RunOptions run;
};

/// Exp B at one encoder resolution in one scan: the tau used and the tuned loop.
struct Level {
  double resolution_um = 0;
  double tau_s = 0;
  Tuned best;
  bool within_cap = true;                    // chatter_capped: RMS(du) <= the cap
  std::vector<Tuned> all;                    // chatter_capped: one per tau choice
};

struct ResolutionEquivalence {
  TauRule rule = TauRule::fixed;
  std::string key, name;
  double r_um = 50;
  double exp_a_resolution_um = 10;
  double target_rms_et_um = 0;               // Exp A's RMS(e_t) at Delta0
  double du_cap_v = 0;                       // chatter_capped: Exp B's RMS(du) at Delta0 with tau 1.6 ms
  bool reached = false;                      // Exp B reaches the target within the scan
  double exp_b_resolution_um = 0;            // the largest Delta meeting it (interpolated); NaN unless reached
  double ratio = 0;                          // Delta0 / exp_b_resolution_um (NaN unless reached)
  double bound_um = 0;                       // not reached: the finest Delta tried; reached at the coarsest: it
  std::vector<Level> levels;                 // coarse to fine
};

struct ClosedLoopResult {
  ClosedLoopConfig cfg;
  std::vector<Tuned> rows;                   // r-major, then payload, then A, B
  std::vector<TracePoint> trace_a, trace_b;  // Fig. 10: r = first r, no payload, first seed
  std::vector<ResolutionEquivalence> equivalence;  // fixed, chatter_capped, sqrt_rule
  std::vector<Tuned> sensitivity;
  std::vector<Tuned> forms;                  // Exp A at form_r_um: paper then current, per r
  double wall_s = 0;
};

/// The encoder offset of a seed: uniform in [0, Delta) from the seed (0 without random_alignment).
double encoder_offset_um(const ClosedLoopConfig& cfg, double resolution_um, std::uint64_t seed);

/// Indices of one loop at one estimator bandwidth and seed; optionally its trace over the window.
Indices simulate_closed_loop(const ClosedLoopConfig& cfg, const Problem& p, double bandwidth_hz, std::uint64_t seed,
                             std::vector<TracePoint>* trace = nullptr);

/// The scenario one simulation runs, and the servo design it uses.
sim::Scenario closed_loop_scenario(const ClosedLoopConfig& cfg, const Problem& p, std::uint64_t seed);
design::ServoSpec closed_loop_servo_spec(const ClosedLoopConfig& cfg, const Problem& p, double bandwidth_hz,
                                         std::uint64_t seed);

/// Bandwidth search for each problem: a log grid (every (problem, point, seed) a job), then
/// golden-section refinement around each problem's best grid point.
std::vector<Tuned> tune(const ClosedLoopConfig& cfg, const std::vector<Problem>& problems);

ClosedLoopResult run_closed_loop_study(const ClosedLoopConfig& cfg);

/// Writes DIR/closed_loop.json, fig10.csv, fig11.csv, fig12.csv and appends the report section
/// to `md`. Returns the number of the paper's claims that do not hold.
int write_closed_loop_outputs(const ClosedLoopResult& r, const std::filesystem::path& dir, std::ostream& md);

}  // namespace rkse::studies
