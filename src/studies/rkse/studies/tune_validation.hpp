// The validation of `rkse tune` against the truth (rkse reproduce --only tune; docs/estimators.md
// "Tuning": the table and its command): simulated logs with the truth hidden, each estimator tuned
// as a user would, scored against the best setting of the grid.
#pragma once
#include <ostream>
#include <string>
#include <vector>

#include "rkse/studies/guard_clean.hpp"
#include "rkse/studies/sweep.hpp"
#include "rkse/tools/tune.hpp"

namespace rkse::studies {

// ---- validation against the truth (docs/estimators.md "Tuning": the table and its command) ----

struct TuneValidationConfig {
  sim::Scenario base;
  std::vector<CleanLog> logs;            // default: tune_validation_logs()
  std::vector<std::string> estimators{"sse", "sse_paper", "rkse", "rkse_paper", "kkf", "pll"};
  double duration_s = 1.0;
  std::uint64_t seed = 1;
  int points = 40;
  RunOptions run;  // threads (0: every core; the rows do not depend on it) and the progress display
};

/// Moving motions of the clean set (stand-still and the ADC variants out: nothing to tune on), at
/// 4, 8, 20 kHz, 1x and 4x noise, and the 2 mm stroke also on 1 um and 20 um encoders.
std::vector<CleanLog> tune_validation_logs();

struct TuneValidationRow {
  std::string log, estimator, setting;
  double tuned_value = 0, oracle_value = 0;  // the criterion's choice, the grid's best against the truth
  double tuned_rms_um = 0, oracle_rms_um = 0;
  double ratio() const { return oracle_rms_um > 0 ? tuned_rms_um / oracle_rms_um : 1.0; }
};

std::vector<TuneValidationRow> run_tune_validation(const TuneValidationConfig& cfg);

/// DIR/tune.json and a markdown section (the table).
void write_tune_outputs(const std::vector<TuneValidationRow>& rows, const TuneValidationConfig& cfg, const std::string& dir,
                        std::ostream& md);

}  // namespace rkse::studies
