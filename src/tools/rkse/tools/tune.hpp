// rkse tune (issue 13 item 10; docs/estimators.md "Tuning"): chooses an estimator's setting -- the
// sse/rkse bandwidth f_n, the kkf's accelerometer-noise density, the pll's bandwidth -- from a log,
// over a log grid. Without a truth column the criterion is a leave-one-out cross-validation: each
// estimate y_hat(k) (which has used the reading c(k)) is scored against the interval of positions
// that every other reading allows for y(k) -- the sensor guard's interval of consistent
// positions run forward up to k-1 and backward from k+1, each moved one period -- as the RMS
// sqrt(mean((y_hat - m)^2 + w^2 / 3)) (midpoint m, half-width w; the truth taken uniform in it).
// With a truth column (y_true_um) it is the RMS of the estimate against the truth. The log is read
// once, into memory, through the replay's reader (the same columns, units, period inference and
// initial state).
#pragma once
#include <cstdint>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "rkse/tools/replay.hpp"

namespace rkse::tools {

/// The setting `rkse tune` chooses for an estimator ("bandwidth_hz" for sse and rkse,
/// "accel_noise_psd" for kkf, "pll_bandwidth_hz" for pll: the replay's setting names), or
/// nullptr for one it does not tune.
const char* tuned_setting(const std::string& estimator);
/// "sse|rkse|kkf|pll", for messages and flag help.
std::string tuned_estimators();

struct TuneOptions {
  ReplayOptions replay;           // the estimator, its other settings, the reading
  int points = 40;                // grid points (log-spaced)
  bool use_truth = true;          // false: a truth column is ignored (the criterion without one)
  double warm_up_fraction = 0.1;  // the first part of the log is not scored
};

struct TunePoint {
  double value = 0;
  bool valid = false;    // the design accepted the value
  double score = 0;      // the criterion (um)
  double truth_rms_um = 0;  // with a truth column, whichever the criterion
};

struct TuneResult {
  std::string estimator, setting;   // setting: the replay's name ("bandwidth_hz", ...)
  double value = 0;                 // the chosen setting's value
  std::string criterion;            // "leave_one_out_rms_um" or "truth_rms_um"
  double score = 0;                 // the criterion at the chosen value, um
  std::vector<TunePoint> grid;
  std::uint64_t rows = 0, scored_rows = 0;
  bool has_truth = false;
};

/// The grid and the choice (the smallest score; ties: the value nearest the replay's default).
/// Throws io::InputError for an estimator it does not tune or a log too short to score.
TuneResult tune(const TuneOptions& options, const LoadedLog& log);

/// The interval [mid - half, mid + half] (um) of positions every reading but the row's own allows
/// for it (the first and last rows: 0, 0); exact on clean data with probability 1 - 2p per row.
struct ConsistentInterval {
  double mid_um = 0, half_um = 0;
};
std::vector<ConsistentInterval> leave_one_out_intervals(const LoadedLog& log);

/// {"estimator", "setting": {name: value}, "criterion", "score", "grid": [{"value", "score"}, ...]}.
nlohmann::json tune_json(const TuneResult& r);

}  // namespace rkse::tools
