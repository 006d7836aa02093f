// The sensor guard on clean data (issue 13 item 5; docs/estimators.md "Sensor faults"): a set of
// clean simulated logs -- stand-still, sines of 1-200 Hz and 20 um - 5 mm, the stroke,
// jerk-limited S-curves, fast moves near the accelerometer's range, a fine encoder -- at 4, 8 and
// 20 kHz, with the paper's accelerometer noise and with 4 times its standard deviation, replayed
// by `rkse replay` (the same CSV path) with and without --guard for every estimator. A guard
// that is right flags nothing on them, and changes no estimate.
#pragma once
#include "rkse/studies/sweep.hpp"
#include <cstdint>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "rkse/io/sample_csv.hpp"
#include "rkse/sim/params.hpp"
#include "rkse/tools/replay.hpp"

namespace rkse::studies {

struct CleanLog {
  std::string name;     // "<motion>@<k>k_noise<f>x"
  std::string motion;   // standstill, sine_<f>hz_<a>, stroke2mm_40hz, scurve20mm, fastmove10mm, vib150hz_res1um;
                        // <motion>_adc8bit: the accelerometer quantised by an 8-bit ADC over its range
  double rate_hz = 0;
  double noise_factor = 1;  // the accelerometer's noise std, times the paper's
  double resolution_um = 0; // > 0: the encoder's resolution instead of the motion's own
};

/// Every motion at 4, 8, 20 kHz, noise 1x and 4x.
std::vector<CleanLog> guard_clean_logs();

/// The log's scenario (the estimator comparison's reading of `base` at the log's rate; the stage
/// starts on its trajectory), `duration_s` long, noise seed `seed`. std::invalid_argument for a
/// bad name.
sim::Scenario clean_log_scenario(const sim::Scenario& base, const CleanLog& log, std::uint64_t seed, double duration_s);

/// Its samples at the estimator's ticks, with the truth (y_true_um, v_true_mps). Throws
/// std::runtime_error when the simulation fails or the accelerometer reaches its range (not clean).
std::vector<io::Sample> simulate_clean_log(const sim::Scenario& s);

/// A log as the CSV `rkse replay` reads (t_s, y_q_um, a_m_mps2, y_true_um, v_true_mps).
std::string samples_csv(const std::vector<io::Sample>& rows);

/// The estimators of the set: sse, rkse (the current form), rkse_paper (the paper's form), kkf,
/// pll, diff, pf (`pf_particles` particles), each at the replay's default setting.
std::vector<std::pair<std::string, tools::ReplayOptions>> guard_clean_estimators(std::int64_t pf_particles);

struct GuardCleanConfig {
  sim::Scenario base;  // the paper's setup (sim::Scenario{} = scenarios/paper.toml)
  std::vector<CleanLog> logs = guard_clean_logs();
  double duration_s = 1.0;
  std::uint64_t seed = 1;
  std::int64_t pf_particles = 300;
  RunOptions run;  // threads (0: every core; the rows do not depend on it) and the progress display
};

struct GuardCleanRow {
  std::string log, estimator;
  tools::ReplaySummary plain, guarded;
  double max_abs_a_m = 0;           // over the log, m/s^2
  double max_cells_per_sample = 0;  // max |c(k) - c(k-1)|
  std::uint64_t flagged() const {   // samples the guard acted on
    return guarded.encoder_glitches + guarded.encoder_reanchors + guarded.encoder_stuck + guarded.accel_stuck +
           guarded.accel_saturated;
  }
};

std::vector<GuardCleanRow> run_guard_clean(const GuardCleanConfig& cfg);

/// DIR/guard_clean.json and a markdown section.
void write_guard_clean_outputs(const std::vector<GuardCleanRow>& rows, const GuardCleanConfig& cfg, const std::string& dir,
                               std::ostream& md);

}  // namespace rkse::studies
