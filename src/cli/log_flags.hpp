// The log and estimator flags of `rkse replay` and `rkse tune`: the input and how to read it, the
// estimator and its settings. The settings' flags are made from the registry's setting table
// (estimators::setting_table(): --bandwidth-hz, --accel-noise-psd, ...), each checked by the
// registry for the chosen estimator.
#pragma once
#include <CLI/CLI.hpp>
#include <fstream>
#include <istream>
#include <map>
#include <string>
#include <vector>

#include "rkse/tools/replay.hpp"

namespace rkse::cli {

struct LogFlags {
  CLI::App* cmd = nullptr;
  tools::ReplayOptions options;
  std::map<std::string, std::string> settings;  // setting name -> the flag's text, when given
  std::string input, time_unit, position_unit;
  double step_s = 0, init_y = 0, init_v = 0, resolution_um = 10, ky = 1e6;
};
/// Adds the flags; `estimators` are the --estimator choices.
void add_log_flags(CLI::App* cmd, LogFlags& f, const std::vector<std::string>& estimators);
/// The replay's options from the flags given; a setting the chosen estimator does not take is an
/// error (io::InputError), as is a bad value.
tools::ReplayOptions options_from(const LogFlags& f);
/// The input stream of --input (standard input for "-"); exit-2 errors for a folder or no file.
std::istream& open_input(const std::string& input, std::ifstream& file);

}  // namespace rkse::cli
