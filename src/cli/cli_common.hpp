// Shared pieces of the rkse subcommands: error reporting and flag validation.
#pragma once
#include <CLI/CLI.hpp>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace rkse::cli {

/// Exit code for bad input (flag, scenario key, CSV field).
inline constexpr int kBadInput = 2;

/// An external tool the command needs failed (not bad input): exit code 1, one line.
class ToolError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The flag name a design-layer parameter comes from: "bandwidth_hz" -> "--bandwidth-hz".
std::string flag_for(const std::string& parameter);

/// CLI11 validator: a finite number > 0.
extern const CLI::Validator PositiveFinite;
/// CLI11 validator: a finite number >= 0.
extern const CLI::Validator NonNegativeFinite;
/// CLI11 validator: any finite number.
extern const CLI::Validator Finite;

/// Where rkse finds its data files (the plotting scripts, the stored reading): $RKSE_DATA_DIR,
/// else <prefix>/share/rkse beside the executable's <prefix>/bin (the build tree and an
/// installation have the same layout). Empty when the executable's path is unknown.
std::filesystem::path data_dir();

}  // namespace rkse::cli
