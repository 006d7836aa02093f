#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "cli_common.hpp"
#include "design_cmd.hpp"
#include "rkse/design/errors.hpp"
#include "rkse/io/errors.hpp"
#include "rkse/sim/params.hpp"
#include "rkse/sim/scenario.hpp"
#include "rkse/version.h"

#include <cmath>
#include <cstdlib>
#include <system_error>

namespace rkse::cli {

std::string flag_for(const std::string& parameter) {
  std::string f = "--" + parameter.substr(0, parameter.find_first_of(" ,[("));
  for (char& c : f)
    if (c == '_') c = '-';
  return f;
}

namespace {
CLI::Validator number_check(bool (*ok)(double), const std::string& what) {
  return CLI::Validator(
      [ok, what](std::string& s) -> std::string {
        try {
          size_t pos = 0;
          const double v = std::stod(s, &pos);
          if (pos != s.size() || !ok(v)) return "value " + s + " must be " + what;
        } catch (const std::exception&) {
          return "value " + s + " is not a number";
        }
        return {};
      },
      what);
}
}  // namespace

const CLI::Validator PositiveFinite = number_check([](double v) { return std::isfinite(v) && v > 0; }, "a finite number > 0");
const CLI::Validator NonNegativeFinite = number_check([](double v) { return std::isfinite(v) && v >= 0; }, "a finite number >= 0");
const CLI::Validator Finite = number_check([](double v) { return std::isfinite(v) != 0; }, "a finite number");

std::filesystem::path data_dir() {
  if (const char* d = std::getenv("RKSE_DATA_DIR"); d && *d) return d;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  return exe.parent_path().parent_path() / "share" / "rkse";
}

}  // namespace rkse::cli

int main(int argc, char** argv) {
  CLI::App app{"rkse: reset kinematic state estimation with an accelerometer and a coarse encoder (Zheng & Fu 2009)"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Help for every subcommand");
  app.set_version_flag("--version", "rkse " RKSE_VERSION_STRING, "Print the version and exit");
  rkse::cli::add_design_command(app);
  rkse::cli::add_replay_command(app);
  rkse::cli::add_reproduce_command(app);
  rkse::cli::add_tune_command(app);
  bool known = false;
  std::string names;
  for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
    names += (names.empty() ? "" : ", ") + sub->get_name();
    known = known || (argc > 1 && sub->get_name() == argv[1]);
  }
  if (argc > 1 && argv[1][0] != '-' && !known) {
    std::cerr << "rkse: error: unknown subcommand '" << argv[1] << "' (expected one of " << names << ")\n";
    return rkse::cli::kBadInput;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "rkse: error: " << e.what() << '\n';
    return rkse::cli::kBadInput;
  } catch (const rkse::design::DesignError& e) {
    std::cerr << "rkse: error: " << rkse::cli::flag_for(e.parameter()) << ": " << e.what() << '\n';
    return rkse::cli::kBadInput;
  } catch (const rkse::io::InputError& e) {
    std::cerr << "rkse: error: " << e.what() << '\n';
    return rkse::cli::kBadInput;
  } catch (const rkse::sim::ScenarioError& e) {
    std::cerr << "rkse: error: " << e.what() << '\n';
    return rkse::cli::kBadInput;
  } catch (const rkse::sim::ConfigError& e) {
    std::cerr << "rkse: error: scenario " << e.what() << '\n';
    return rkse::cli::kBadInput;
  } catch (const rkse::cli::ToolError& e) {
    std::cerr << "rkse: error: " << e.what() << '\n';
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "rkse: internal error: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
