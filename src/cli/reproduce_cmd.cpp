#include <CLI/CLI.hpp>
#include <memory>

#include "cli_common.hpp"
#include "design_cmd.hpp"
#include "rkse/studies/reproduce.hpp"

namespace rkse::cli {

void add_reproduce_command(CLI::App& app) {
  auto o = std::make_shared<studies::ReproduceOptions>();
  auto no_plots = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand("reproduce", "Reproduce the paper's studies (Table III, Figs. 8-9) into a folder");
  cmd->add_option("--out", o->out_dir, "Output folder")->required();
  cmd->add_option("--only", o->only, "Which study: all, table3, closed_loop, estimators, faults, guard, tune")->check(CLI::IsMember({"all", "table3", "closed_loop", "estimators", "faults", "guard", "tune"}))->capture_default_str();
  cmd->add_flag("--quick", o->quick, "Short run: fewer seeds, coarser grids");
  cmd->add_option("--seeds", o->seeds, "Noise seeds per amplitude (default 24, quick 3)")->check(CLI::Range(1, 10000));
  cmd->add_option("--threads", o->threads, "Worker threads (default: all cores)")->check(CLI::Range(1, 1024));
  cmd->add_option("--scenario", o->scenario_path, "Scenario TOML (default: the built-in paper setup)")->check(CLI::ExistingFile);
  cmd->add_flag("--quiet", o->quiet, "No progress bar or summary on stderr");
  cmd->add_flag("--no-plots", *no_plots, "Skip the PNG figures (matplotlib)");
  cmd->add_option("--reading", o->reading_path,
                  "The stored reading of Section V.C (default: paper.reading.json in the data folder, "
                  "<prefix>/share/rkse; in a clone: scenarios/paper.reading.json)");
  cmd->add_flag("--calibrate", o->calibrate,
                "Search the reading first (every candidate against all five rows of Table III; minutes), write "
                "calibration.json and rewrite the --reading file (give it: --reading scenarios/paper.reading.json)");
  cmd->callback([o, no_plots, cmd] {
    studies::ReproduceOptions opt = *o;
    opt.plots = !*no_plots;
    opt.data_dir = data_dir().string();
    if (opt.calibrate && cmd->count("--reading") == 0)
      throw CLI::ValidationError("--calibrate", "needs --reading FILE: the reading file it rewrites");
    if (opt.reading_path.empty()) opt.reading_path = (data_dir() / "paper.reading.json").string();
    studies::reproduce(opt);
  });
}

}  // namespace rkse::cli
