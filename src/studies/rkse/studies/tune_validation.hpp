// The validation of `rkse tune` against the truth (rkse reproduce --only tune; docs/estimators.md
// "Tuning": the table and its command): the validation logs (validation_logs.hpp) at several
// seeds, the truth hidden, each estimator tuned as a user would, scored against the best setting
// of a fine grid around the truth's optimum (the oracle).
#pragma once
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "rkse/sim/scenario.hpp"
#include "rkse/studies/sweep.hpp"
#include "rkse/tools/tune.hpp"

namespace rkse::studies {

struct TuneValidationConfig {
  std::vector<sim::Scenario> logs;  // the validation scenarios (load_validation_scenarios)
  std::vector<std::string> estimators{"sse",  "sse_paper", "rkse",    "rkse_paper", "kkf",          "kkf_tv",   "kkf_bias",
                                      "pll",  "diff",      "rkse_ct", "rkse_edge",  "rkse_ct_edge", "rkse_bias"};
  std::vector<std::uint64_t> seeds{1, 2, 3, 4};
  tools::TuneOptions tune;  // points, surrogates, the warm-up (the estimator and reading are set per log)
  RunOptions run;           // threads (0: every core; the rows do not depend on it) and the progress display
};

struct TuneValidationRow {
  std::string log, estimator, setting;        // log: "<scenario>#<seed>"; setting: the tuned settings as JSON text
  std::uint64_t seed = 0;
  double tuned_rms = 0, oracle_rms = 0;       // um (m/s for diff): at the choice; the best against the truth
  double encoder_rms_um = 0;                  // the raw encoder's, for scale
  bool decided = true;
  std::string reason;
  double ratio() const { return oracle_rms > 0 ? tuned_rms / oracle_rms : 1.0; }
};

std::vector<TuneValidationRow> run_tune_validation(const TuneValidationConfig& cfg);

/// DIR/tune.json and a markdown section (per estimator: within 10 %, median, worst and its log;
/// per log: the ratio of the seeds' mean RMS, tuned against oracle).
void write_tune_outputs(const std::vector<TuneValidationRow>& rows, const TuneValidationConfig& cfg, const std::string& dir,
                        std::ostream& md);

}  // namespace rkse::studies
