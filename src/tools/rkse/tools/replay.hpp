// Run any estimator of the registry over a log of samples (rkse replay; docs/estimators.md
// "Replay"): the feature the command line and the Python module share (src/tools, below the
// studies). Streams: constant memory for any log size (a bounded read-ahead at the start infers
// the sample period and the initial velocity). One replay for every source and destination: a
// CSV log to CSV (the command line) or arrays to arrays (the Python module's rkse.replay).
#pragma once
#include <cstdint>
#include <istream>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "rkse/design/guard.hpp"
#include "rkse/estimators/registry.hpp"
#include "rkse/io/sample_csv.hpp"
#include "rkse/sensor_guard.hpp"

namespace rkse::tools {

inline constexpr const char* kEstimateHeader = "t_s,y_hat_um,v_hat_mps";

// The read-ahead at the start of a log (docs/estimators.md "Replay").
inline constexpr int kPeriodIntervals = 64;           // the period is the median of the first 64 intervals
inline constexpr double kPeriodTolerance = 0.01;      // --step-s and the log's period agree within 1 %
inline constexpr double kMinPeriodS = 1e-6, kMaxPeriodS = 1e-2;  // a plausible servo log
inline constexpr double kInitWindowS = 5e-3;          // initial velocity: transitions in the first 5 ms
inline constexpr int kInitMinIntervals = 16;          //   (at least 16 intervals)
inline constexpr std::size_t kReadAheadRows = 10000;  // bound of the read-ahead
// The guard's accelerometer noise and ADC step are estimated from the first rows (at most
// kReadAheadRows): at least kNoiseRows of them when the log has them.
inline constexpr std::size_t kNoiseRows = 2000;
// Convergence check: the last quarter of the log, at most 0.1 s, at least 16 samples.
inline constexpr double kConvergenceWindowS = 0.1;
inline constexpr std::uint64_t kConvergenceMinRows = 16;

struct ReplayOptions {
  std::string estimator = "rkse";   // a registry row on the replay surface (estimators::name_list(kReplay))
  /// The estimator's settings by name, as given (a flag's text or a keyword's value): checked and
  /// applied over the row's defaults by the registry (estimators::apply_settings); one the
  /// estimator does not take is an error.
  std::vector<std::pair<std::string, estimators::Value>> settings;
  double resolution_um = 10;        // Delta (positions in counts need it given: resolution_given)
  double ky = 1e6;                  // um per m
  std::optional<double> step_s;     // nominal period, s; default: the log's (checked against it)
  std::optional<double> initial_y_um, initial_v_mps;  // default: y_q(0), the log's first transitions
  std::optional<io::TimeUnit> time_unit;              // default: the header's time column
  std::optional<io::PositionUnit> position_unit;      // default: the header's position column
  bool resolution_given = true;     // false: resolution_um is a default (refused with counts)
  bool skip_bad_rows = false;
  bool flush_rows = false;          // flush `out` after every row (live data through a pipe)
  // Set: the estimator runs behind rkse::SensorGuard, designed by rkse::design::design_guard for
  // the estimator from this spec (docs/estimators.md "Sensor faults"). The accelerometer's noise
  // and ADC step are estimated from the log unless given; the initial errors come from the
  // initial-velocity fit.
  struct Guard {
    design::GuardSpec spec;
    std::optional<double> accel_noise_mps2, adc_step_mps2;
    std::optional<double> tracker_hz;  // default: 250 Hz, at most 0.25 / h
  };
  std::optional<Guard> guard;
  // Messages name the options as flags (--step-s) or, for the Python module, as keywords (step_s).
  bool keyword_names = false;
  // The settings came from rkse tune on this log (`rkse replay --tune`): its --json summary
  // (without the grid) for the replay's summary.
  std::optional<nlohmann::json> tuned;
};

/// The default encoder-only tracker of `rkse replay --guard`: 250 Hz, at most a quarter of the rate.
double default_tracker_hz(double step_s);

/// The longest dropout run --guard-dropout-samples (guard_dropout_samples) takes.
inline constexpr int kMaxDropoutSamples = 1000000;

/// rkse::design::design_guard with its errors under the names of the --guard-* flags
/// ("guard_tracker_hz" for tracker_hz, "guard_glitch_um" for edge_allowance_um,
/// "guard_dropout_samples" for accel_stuck_samples), or of the flags with another prefix
/// (rkse.SensorGuard's keywords: "" gives "glitch_um").
design::GuardDesign design_guard_flags(const design::GuardSpec& spec, double delta_um, double step_s, double ky,
                                       const std::string& prefix = "guard_");
template <class Coeffs>
design::GuardDesign design_guard_flags(const design::GuardSpec& spec, const Coeffs& c, const std::string& prefix = "guard_") {
  return design_guard_flags(spec, static_cast<double>(c.delta_um), static_cast<double>(c.step_s), static_cast<double>(c.ky),
                            prefix);
}

/// The accelerometer's white-noise std from the second differences of a_m (robust: 1.4826
/// median |d2| / sqrt 6; with upper_bound, times 1 + 4.7 / sqrt(n), an upper confidence bound)
/// and its quantisation step (the smallest gap between distinct values), from the rows given.
struct AccelNoise {
  double sigma_mps2 = 0, adc_step_mps2 = 0;
  std::size_t samples = 0;
};
AccelNoise estimate_accel_noise(const std::vector<io::Sample>& rows, bool upper_bound = true);

struct ReplaySummary {
  std::uint64_t rows = 0, bad_rows = 0, transition_resets = 0, saturation_resets = 0, rediscretized = 0,
                refused_steps = 0, rejected_inputs = 0, state_fallbacks = 0;
  // Samples on which the guard acted (0 without --guard).
  std::uint64_t encoder_glitches = 0, encoder_reanchors = 0, encoder_stuck = 0, accel_saturated = 0, accel_stuck = 0;
  std::string first_bad;
  io::TimeUnit time_unit = io::TimeUnit::s;
  io::PositionUnit position_unit = io::PositionUnit::um;
  double step_s = 0;                    // the nominal period used
  std::string step_source;              // "log" (inferred), "--step-s", or "default" (fewer than 2 rows)
  std::optional<double> log_step_s;     // the log's period (median of its first intervals)
  // Initial state and where it came from ("log": fitted to the first transitions; "option").
  double initial_y_um = 0, initial_v_mps = 0, log_v_mps = 0, log_v_std_mps = 0;
  std::string initial_v_source;
  std::uint64_t initial_transitions = 0;  // count transitions the log's velocity was fitted to
  double pf_initial_v_std_mps = 0;        // pf: the particles' initial velocity spread
  // Convergence (docs/estimators.md "Replay"): cell exits in the last part of the log.
  std::uint64_t convergence_window_rows = 0, convergence_cell_exits = 0;
  bool convergence_checked = false, converged = true;
  // Against the truth column(s), over every row.
  bool has_truth = false, has_v_truth = false;
  double truth_rms_um = 0, truth_max_um = 0, truth_max_at_s = 0, truth_rms_v_mps = 0, quantizer_rms_um = 0;
  std::vector<std::string> warnings;
  std::vector<std::string> notes;     // what the reader decided (a unit flag overriding the header's)
  // Where the settings rkse tune would choose came from: "given" (every one of them), "tuned" (from
  // this log: `rkse replay --tune`), or "default" -- then setting_warning says that the defaults
  // may not fit the log's sensors and names rkse tune (empty for estimators with nothing to tune).
  std::string setting_source, setting_warning;
  std::optional<design::GuardDesign> guard_design;  // with --guard
  std::string guard_noise_source, guard_adc_source;  // "log" or "option"
};

/// Reads samples from `in` (named `in_name` in messages), writes one estimate row per sample to
/// `out`; `trace`, when given, gets t_s,y_q_um,y_hat_um,v_hat_mps[,y_true_um][,v_true_mps] per
/// row (the data of a plot). Throws io::InputError (bad data, flags or estimator name) or
/// design::DesignError (bad parameters, named as the replay's settings).
ReplaySummary replay(const ReplayOptions& options, std::istream& in, const std::string& in_name, std::ostream& out,
                     std::ostream* trace = nullptr);

/// Where the estimates go: one row per sample, in order, after start().
class EstimateSink {
 public:
  virtual ~EstimateSink() = default;
  /// Once, before the first row: the summary so far (has_truth, has_v_truth, units).
  virtual void start(const ReplaySummary&) {}
  virtual void row(const io::Sample& sample, double y_hat_um, double v_hat_mps, Status status) = 0;
};

/// The replay over any source of samples. `source` must check its samples against
/// options.resolution_um (the CSV overload makes its reader so).
ReplaySummary replay(const ReplayOptions& options, io::SampleSource& source, EstimateSink& sink);

/// A log read whole into memory (rkse tune): its rows, and in `start` what the replay finds at its
/// start (period, units, truth columns, initial state; rows, bad_rows); scales has the period.
/// The same reading and checks as replay(); throws as replay() does.
struct LoadedLog {
  std::vector<io::Sample> rows;
  ReplaySummary start;
  estimators::Scales scales;
};
LoadedLog load_log(const ReplayOptions& options, std::istream& in, const std::string& in_name);
/// The same from any source (the Python module's arrays); it must check its samples against
/// options.resolution_um.
LoadedLog load_log(const ReplayOptions& options, io::SampleSource& source);
/// The same from rows already read (a surrogate log of rkse tune): the period, the initial state
/// as the replay finds them.
LoadedLog load_rows(const ReplayOptions& options, std::vector<io::Sample> rows, bool has_truth, bool has_v_truth);

/// The registry row options.estimator names (io::InputError naming --estimator otherwise, or
/// one not on the replay surface).
const estimators::Kind& replay_kind(const ReplayOptions& options);
/// The row's settings: its defaults with options.settings applied (io::InputError naming the
/// setting as a flag or keyword).
estimators::Settings replay_settings(const ReplayOptions& options);
/// The replay's estimator for settings `s`, the log's scales and start (the particle filter's
/// initial velocity spread covers the start's velocity fit). Design errors name the setting.
estimators::AnyEstimator<double> make_replay_estimator(const ReplayOptions& options, const estimators::Settings& s,
                                                       const estimators::Scales& scales, const ReplaySummary& start);

/// A value given by name (the Python module's keyword arguments, the command line's flag text).
using OptionValue = estimators::Value;

/// Sets options by name: every setting of the registry's table (estimators::setting_table(),
/// checked against options.estimator, set first), and the replay's own: step_s, resolution_um,
/// ky, initial_y_um, initial_v_mps, guard (a bool) and the guard's settings guard_glitch_um,
/// guard_accel_noise_mps2, guard_adc_step_mps2, guard_accel_bias_mps2, guard_accel_range_mps2,
/// guard_dropout_samples, guard_tracker_hz, guard_bias_tau_s (the --guard-* flags' names with
/// '_', the same meanings), checked as the flags are. A setting the estimator does not take, or a
/// guard_* setting without guard = true, is refused as by the command line. Throws
/// io::InputError "name: ..." naming the keyword (or the flag, without keyword_names).
void set_replay_options(ReplayOptions& options, const std::vector<std::pair<std::string, OptionValue>>& values);
/// The names set_replay_options accepts.
std::vector<std::string> replay_option_names();
/// An option as the messages name it: the flag (--step-s) or, with keyword_names, the keyword.
std::string option_label(const ReplayOptions& options, const std::string& name);

/// The summary file of `rkse replay --summary` (docs/estimators.md "Replay": the schema).
nlohmann::json summary_json(const ReplaySummary& summary, const ReplayOptions& options);

}  // namespace rkse::tools
