// Scenario files (TOML, toml++): every parameter of params.hpp under its section, units in the
// key names. Unknown sections or keys, wrong types, non-finite or out-of-range values and
// inconsistent combinations are rejected with a one-line message
//   "<file>:<line>: key '<section.key>' = <value>: <reason>"
// The key table of docs/simulator.md lists every key.
#pragma once
#include <stdexcept>
#include <string>
#include <string_view>

#include "rkse/sim/params.hpp"

namespace rkse::sim {

class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(const std::string& message, std::string file, int line, std::string key)
      : std::runtime_error(message), file_(std::move(file)), line_(line), key_(std::move(key)) {}
  const std::string& file() const noexcept { return file_; }
  int line() const noexcept { return line_; }          // 0 when no line applies
  const std::string& key() const noexcept { return key_; }  // dotted key, empty for parse errors

 private:
  std::string file_;
  int line_;
  std::string key_;
};

/// Starts from the defaults (the paper's setup) and overrides what the file sets.
Scenario load_scenario_file(const std::string& path);
/// Same, from text; `source_name` stands for the file name in messages.
Scenario load_scenario_string(std::string_view toml_text, const std::string& source_name = "<string>");
/// Every parameter as TOML that load_scenario_string reads back to the same Scenario.
std::string scenario_to_toml(const Scenario& s);

}  // namespace rkse::sim
