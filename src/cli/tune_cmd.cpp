// rkse tune: an estimator's setting from a log (docs/estimators.md "Tuning").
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

void add_tune_command(CLI::App& app) {
  auto log = std::make_shared<LogFlags>();
  auto json = std::make_shared<bool>(false);
  auto points = std::make_shared<int>(tools::TuneOptions{}.points);
  auto no_truth = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand(
      "tune", "Choose an estimator's setting from a log: sse/rkse --bandwidth-hz, kkf --accel-noise-psd, pll "
              "--pll-bandwidth-hz (docs/estimators.md, tuning)");
  std::vector<std::string> estimators;
  {
    std::string s = tools::tuned_estimators();
    for (std::size_t a = 0;;) {
      const std::size_t b = s.find('|', a);
      estimators.push_back(s.substr(a, b == std::string::npos ? std::string::npos : b - a));
      if (b == std::string::npos) break;
      a = b + 1;
    }
  }
  add_log_flags(cmd, *log, estimators);
  cmd->add_flag("--json", *json, "Print {\"estimator\", \"setting\": {name: value}, \"criterion\", \"score\", \"grid\"} as JSON");
  cmd->add_option("--points", *points, "Settings tried (a log grid)")->check(CLI::Range(2, 1000))->capture_default_str();
  cmd->add_flag("--no-truth", *no_truth,
                "Ignore a truth column (y_true_um): the criterion of a log without one (default: tune on the truth when there is one)");
  cmd->callback([=] {
    const tools::ReplayOptions o = options_from(*log);
    // The setting rkse tune chooses cannot be given.
    std::string flag = std::string("--") + tools::tuned_setting(o.estimator);
    for (char& c : flag)
      if (c == '_') c = '-';
    if (cmd->get_option(flag)->count() > 0)
      throw io::InputError(flag + ": rkse tune chooses it (the setting it tunes for --estimator " + o.estimator + ")");
    std::ifstream file;
    std::istream& in = open_input(log->input, file);
    const tools::LoadedLog lg = tools::load_log(o, in, log->input == "-" ? "<stdin>" : log->input);
    tools::TuneOptions t;
    t.replay = o;
    t.points = *points;
    t.use_truth = !*no_truth;
    const tools::TuneResult r = tools::tune(t, lg);
    if (*json) {
      std::cout << tools::tune_json(r).dump(2) << '\n';
      return;
    }
    char value[32], score[32];
    std::snprintf(value, sizeof value, "%.4g", r.value);
    std::snprintf(score, sizeof score, "%.4g", r.score);
    std::cout << "rkse tune: --estimator " << r.estimator << " " << flag << " " << value << " (" << r.criterion << " " << score
              << " um over " << r.scored_rows << " of " << r.rows << " rows; " << r.grid.size() << " settings from "
              << r.grid.front().value << " to " << r.grid.back().value << ")\n";
  });
}

}  // namespace rkse::cli
