// rkse tune (docs/estimators.md "Tuning"): chooses an estimator's settings -- the ones its
// registry row says rkse tune sets, jointly where there are two (rkse_bias: bandwidth_hz and
// bias_bandwidth_hz; rkse_ct: accel_noise_psd and input_hold; kkf_bias: accel_noise_psd and
// bias_walk_psd) -- from a log. Without a truth column the criterion is the RMS error against the
// truth on surrogate logs of the log's twin (log_twin.hpp: its smoothed trajectory seen through an
// encoder of the log's resolution at random grid offsets and through the accelerometer model
// identified from the log), the mean over the surrogates; diff, whose position is the reading, is
// scored by its velocity. With a truth column (y_true_um) it is the RMS against that truth. A
// setting given is held fixed. The log is read once, through the replay's reader.
#pragma once
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "rkse/tools/log_twin.hpp"
#include "rkse/tools/replay.hpp"

namespace rkse::tools {

struct TuneOptions {
  ReplayOptions replay;           // the estimator, the settings held fixed, the reading
  int points = 16;                // coarse grid points of the first tuned setting (then refined)
  bool use_truth = true;          // false: a truth column is ignored (the criterion without one)
  double warm_up_fraction = 0.2;  // the first part of the log is not scored
  int surrogates = 4;             // surrogate logs the criterion averages over
  std::uint64_t seed = 1;         // of the surrogates' encoder offsets and accelerometer noise
};

struct TunePoint {
  std::vector<std::pair<std::string, estimators::Value>> setting;  // the tuned settings' values
  bool valid = false;       // the design accepted them
  double score = 0;         // the criterion (um; m/s for diff)
  double spread = 0;        // its standard deviation over the surrogates (0 on the truth)
  double truth_rms = 0;     // with a truth column: the RMS against it, whichever the criterion
};

struct TuneResult {
  std::string estimator;
  std::vector<std::string> tuned;                                   // the settings chosen
  std::vector<std::pair<std::string, estimators::Value>> setting;   // their values
  std::string criterion;  // surrogate_rms_um | surrogate_rms_v_mps | truth_rms_um | truth_rms_v_mps
  double score = 0;
  bool decided = true;
  std::string reason;     // why not decided ("" when decided)
  std::vector<TunePoint> grid;
  std::uint64_t rows = 0, scored_rows = 0;
  bool has_truth = false;
  std::optional<AccelErrorModel> accel;  // identified (the criterion without truth)
};

/// The estimators rkse tune sets (those whose registry row names settings to tune).
std::vector<std::string> tuned_estimators();

/// The grid and the choice (the smallest score; ties: the value nearest the row's default).
/// Throws io::InputError for an estimator it does not tune, every tuned setting given, or a log
/// too short to score.
TuneResult tune(const TuneOptions& options, const LoadedLog& log);

/// {"estimator", "setting": {name: value, ...}, "criterion", "score", "decided", "reason",
///  "rows", "scored_rows", "accelerometer": {...}, "grid": [{"setting", "score", "spread"}, ...]}.
nlohmann::json tune_json(const TuneResult& r);

/// The RMS against the log's truth of `est` after the warm-up (the velocity's for diff, whose
/// position is the reading): the criterion with a truth column.
double score_on_truth(const estimators::AnyEstimator<double>& est, const LoadedLog& log, const TuneOptions& options);

/// The settings of r as replay options (what `rkse replay` takes to run at them).
void apply_tuned(const TuneResult& r, ReplayOptions& o);

}  // namespace rkse::tools
