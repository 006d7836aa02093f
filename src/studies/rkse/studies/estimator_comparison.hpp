// Estimator comparison of issue 6: on the same simulated data every estimator (sse, rkse with
// the paper's reset direction H and with the balanced one, kkf steady-state and time-varying,
// pll, diff, pf), each at its own best tuning, on the Table III setups and three scenarios the
// paper does not have. docs/baselines.md describes the estimators.
//
// The data: the Section V.C setup in the project's calibrated reading (docs/reproduction.md,
// "The reading": estimators stepped every 1 us with saturation resets every 50 us, accelerometer
// noise 7.3 (m/s^2)^2 per 1 us draw, no sensor filter, PID at 100 Hz every 50 us on the true
// position), except that every estimator starts at [y_q(0); 0] and the metrics are taken over a
// steady-state window after the start-up transient: the comparison says how good each estimator
// is in operation, not how fast it converges from a wrong initial state (which is most of what
// the paper's Table III window [0, 0.1) s measures).
//
// Tuning: every real-time estimator is swept over a log grid of its one parameter (bandwidth for
// sse / rkse / pll, low-pass corner for diff, assumed accelerometer noise density for kkf around
// the true one) and the grid point with the smallest RMS(e_y), pooled over the seeds, is kept.
// diff's position is y_q whatever its corner, so its corner is chosen by the velocity RMS. pf is
// not swept: it runs with the true noise model at a few particle counts; its row is the count
// with the smallest RMS, with the spread over seeds of every count.
//
// One simulation per (scenario, seed) drives every grid point of every real-time estimator at
// once; pf jobs (scenario, seed, particles) run their own simulation of the same seed, which is
// the same data bit for bit. Jobs run on a thread pool and are gathered in a fixed order, so the
// result does not depend on the thread count.
#pragma once
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "rkse/sim/output.hpp"
#include "rkse/sim/params.hpp"
#include "rkse/studies/estimation_study.hpp"
#include "rkse/studies/seeds.hpp"

namespace rkse::studies {

/// Every scenario of the comparison, in the report's order.
std::vector<std::string> default_scenarios();
/// The reading the comparison uses when none is handed to it: estimators and noise draws every
/// 1 us, PID 100 Hz, friction on, the sensor's range applied (the comparison's set-up before the
/// stored reading existed).
Reading default_reading();

struct ComparisonConfig {
  sim::Scenario base;                       // the paper's scenario (sim::Scenario{} = scenarios/paper.toml)
  /// table3_r50 .. table3_r250, point_to_point, res1um_r100, res20um_r100 (any subset, any order).
  /// Names: table3_r<um>, point_to_point, res1um_r100, res20um_r100 (the paper's reading: the
  /// estimators every 1 us), each also as <name>@<k>k (the estimators and the accelerometer at
  /// k kHz, the noise density unchanged), and the real-rate-only move20mm@<k>k (reciprocating
  /// 20 mm S-curves at 0.2 m/s), vib150hz_res1um@<k>k (a 150 Hz 30 um vibration on a 1 um
  /// encoder) and stroke2mm_40hz@<k>k (3 Hz 2 mm with 40 Hz 100 um on top). default_scenarios().
  std::vector<std::string> scenarios = default_scenarios();
  common::TimeWindow window{0.1, 0.2};         // RMS and max over this window (steady state); the
                                            // real-rate-only scenarios use [0.1, 0.5) (scenario_window)
  int tuning_seeds = 4;                     // seeds first_seed.. on which each estimator's tuning is chosen
  int seeds = 4;                            // other seeds (first_seed + 1000 ..) on which it is reported
  int pf_seeds = 2;                         // the first pf_seeds of the report seeds for pf
  std::uint64_t first_seed = 1;
  /// The reading of Section V.C (calibration.hpp; reproduce hands the stored one): noise period,
  /// estimator period, PID, friction; the estimators start at y_q(0) and are scored on `window`.
  Reading reading = default_reading();
  bool random_alignment = true;             // encoder offset uniform in [0, Delta) per seed
  std::vector<double> bandwidths_hz;        // sse, rkse, rkse_balanced f_n grid (empty: default)
  std::vector<double> pll_bandwidths_hz;    // pll w / (2 pi) grid (empty: default)
  std::vector<double> diff_cutoffs_hz;      // diff low-pass corner grid (empty: default)
  std::vector<double> kkf_noise_ratios;     // assumed q_a / true q_a (empty: default)
  std::vector<double> kkf_tv_noise_ratios;  // the same for kkf_tv (empty: default, coarser)
  std::vector<double> crossing_noise_ratios;  // rkse_ct's assumed q_a / true q_a (empty: default)
  std::int64_t pf_particles = 1000;         // one count (no choice on the data it is reported on)
  double pf_warm_up_s = 0.02;               // pf starts this long before the window (see the .cpp)
  bool kkf_time_varying = true;             // also the time-varying kkf (row kkf_tv)
  /// bayes, bayes_smoother (estimators::run_bayes, the Bayesian reference): this many particles on every
  /// report seed (0: no bayes rows), rerun at 4x on the first bayes_check_seeds report seeds;
  /// "converged" when that changes the RMS pooled over them by < 2 %. The smoother's lag.
  std::int64_t bayes_particles = 1024;
  int bayes_check_seeds = 1;
  double bayes_lag_s = 20e-3;
  unsigned threads = 0;                     // 0 = hardware concurrency
  bool quiet = false;
};

/// The default grids (log-spaced; see estimator_comparison.cpp for the ranges).
ComparisonConfig default_comparison_config();


struct ComparisonRow {
  std::string scenario, estimator;
  double rms_um = 0;        // RMS(e_y) over the window, pooled over the report seeds: sqrt(mean of MS)
  double rms_um_tuning = 0; // the same on the tuning seeds (where the tuning was chosen)
  double max_um = 0;        // max |e_y| over the window and the seeds
  double rms_v_mps = 0;     // RMS of the velocity error, pooled likewise
  SeedSpread rms_seeds;     // per-seed RMS(e_y) at the chosen tuning
  int seeds = 0;
  bool at_grid_edge = false;  // the best tuning is the first or last grid point
  nlohmann::json tuning;    // the chosen parameter(s) and the grid
  /// rms_um / bayes's rms_um on the same seeds of the same scenario (NaN: no bayes row).
  double ratio_to_bayes = std::numeric_limits<double>::quiet_NaN();
};

struct ScenarioSummary {
  std::string name;
  double quantizer_rms_um = 0, quantizer_max_um = 0;  // e = y - y_q over the window
  double max_speed_mps = 0;                           // max |v| over the window (all seeds)
  double max_counts_per_sample = 0;                   // max |v| h / Delta: cells moved per estimator sample
  bool runs_ok = true;                                // no travel-limit or other simulation error
  nlohmann::json description;
};

struct ComparisonResult {
  std::vector<ComparisonRow> rows;           // scenario-major, estimators in a fixed order
  std::vector<ScenarioSummary> scenarios;
  ComparisonConfig config;
};

/// The scenario `name` with noise seed `seed` (std::invalid_argument for an unknown name).
sim::Scenario comparison_scenario(const ComparisonConfig& cfg, const std::string& name, std::uint64_t seed);
/// The k-th report seed (the tuning seeds are first_seed + k).
std::uint64_t report_seed(const ComparisonConfig& cfg, int k);
/// The window over which `name` is scored.
common::TimeWindow scenario_window(const ComparisonConfig& cfg, const std::string& name);

ComparisonResult run_estimator_comparison(const ComparisonConfig& cfg);

/// {"rows": [{"scenario", "estimator", "rms_um", "max_um", "rms_v_mps", "tuning", ...}], ...}
nlohmann::json to_json(const ComparisonResult& r);

/// Cost per sample of one estimator from the benchmarks (figures and their commands in the .cpp).
struct StepCost {
  std::string estimator;
  double ns_double = 0;        // CPU ns per step, double (0: not measured)
  double instructions = 0;     // instructions per step, double (0: not measured)
};
StepCost step_cost(const std::string& estimator, std::int64_t pf_particles = 0);

/// The markdown section of the report.
void write_comparison_markdown(const ComparisonResult& r, std::ostream& md);

/// Writes DIR/estimators.json, DIR/rates.csv, DIR/estimators.csv and appends the markdown section to md.
void write_comparison_outputs(const ComparisonResult& r, const std::string& dir, std::ostream& md);

}  // namespace rkse::studies
