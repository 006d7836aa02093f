// rkse tune: an estimator's settings from a log (docs/estimators.md "Tuning").
#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>

#include "cli_common.hpp"
#include "design_cmd.hpp"
#include "log_flags.hpp"
#include "rkse/io/errors.hpp"
#include "rkse/tools/tune.hpp"

namespace rkse::cli {

namespace {

std::string g4(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

}  // namespace

void add_tune_command(CLI::App& app) {
  auto log = std::make_shared<LogFlags>();
  auto json = std::make_shared<bool>(false);
  auto opt = std::make_shared<tools::TuneOptions>();
  auto no_truth = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand(
      "tune", "Choose an estimator's settings from a log: on surrogates of the log with its identified accelerometer, or on "
              "its truth column (docs/estimators.md, tuning)");
  add_log_flags(cmd, *log, tools::tuned_estimators());
  cmd->add_flag("--json", *json,
                "Print {\"estimator\", \"setting\": {name: value}, \"criterion\", \"score\", \"decided\", \"reason\", "
                "\"accelerometer\", \"grid\"} as JSON");
  cmd->add_option("--points", opt->points, "Grid points of the first setting (log-spaced, then refined)")
      ->check(CLI::Range(2, 1000))->capture_default_str();
  cmd->add_option("--surrogates", opt->surrogates, "Surrogate logs the criterion averages over")
      ->check(CLI::Range(1, 100))->capture_default_str();
  cmd->add_option("--tune-seed", opt->seed, "Seed of the surrogates (their encoder offsets and accelerometer noise)")
      ->capture_default_str();
  cmd->add_flag("--no-truth", *no_truth,
                "Ignore a truth column (y_true_um): the criterion of a log without one (default: tune on the truth when there is one)");
  cmd->callback([=] {
    tools::TuneOptions t = *opt;
    t.replay = options_from(*log);
    t.use_truth = !*no_truth;
    std::ifstream file;
    std::istream& in = open_input(log->input, file);
    const tools::LoadedLog lg = tools::load_log(t.replay, in, log->input == "-" ? "<stdin>" : log->input);
    const tools::TuneResult r = tools::tune(t, lg);
    if (*json) {
      std::cout << tools::tune_json(r).dump(2) << '\n';
    } else {
      std::string flags;
      for (const auto& [name, v] : r.setting) {
        std::string f = name;
        for (char& c : f)
          if (c == '_') c = '-';
        flags += " --" + f + " " + std::visit([](const auto& x) -> std::string {
                   using X = std::decay_t<decltype(x)>;
                   if constexpr (std::is_same<X, double>::value) return g4(x);
                   else if constexpr (std::is_same<X, std::string>::value) return x;
                   else if constexpr (std::is_same<X, bool>::value) return x ? "true" : "false";
                   else return std::to_string(x);
                 }, v);
      }
      std::cout << "rkse tune: --estimator " << r.estimator << flags << " (" << r.criterion << " " << g4(r.score) << " over "
                << r.scored_rows << " of " << r.rows << " rows, " << r.grid.size() << " settings tried";
      if (r.accel)
        std::cout << "; the log's accelerometer: white " << g4(r.accel->white_std_mps2) << " m/s^2 per sample, lag "
                  << g4(r.accel->lag_s * 1e3) << " ms, scale error " << g4(r.accel->scale_error * 100) << " %, bias "
                  << g4(r.accel->bias_mps2) << " m/s^2, seen below " << g4(r.accel->band_hz) << " Hz";
      std::cout << ")\n";
    }
    if (!r.decided) std::cerr << "rkse tune: warning: the log does not decide the setting: " << r.reason << '\n';
  });
}

}  // namespace rkse::cli
