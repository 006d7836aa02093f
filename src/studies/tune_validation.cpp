#include "rkse/studies/tune_validation.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "rkse/io/atomic_file.hpp"
#include "rkse/io/format.hpp"
#include "rkse/studies/progress.hpp"

namespace rkse::studies {

using nlohmann::json;
using tools::TuneOptions;
using tools::TuneResult;
using tools::TunePoint;
using tools::LoadedLog;

std::vector<CleanLog> tune_validation_logs() {
  std::vector<CleanLog> v;
  for (const CleanLog& l : guard_clean_logs()) {
    if (l.motion == "standstill" || l.motion.find("_adc") != std::string::npos) continue;
    v.push_back(l);
    if (l.motion == "stroke2mm_40hz")
      for (double res : {1.0, 20.0}) {
        CleanLog r = l;
        r.resolution_um = res;
        r.name = l.name + "_res" + io::format_double(res) + "um";
        v.push_back(r);
      }
  }
  return v;
}

std::vector<TuneValidationRow> run_tune_validation(const TuneValidationConfig& cfg_in) {
  TuneValidationConfig cfg = cfg_in;
  if (cfg.logs.empty()) cfg.logs = tune_validation_logs();
  // One job per log (its simulation and every estimator's tune), on the runner's threads; the rows
  // are gathered in the logs' order.
  const auto per_log = run_jobs(cfg.logs.size(), cfg.run, "tune validation", [&](std::size_t i) {
    const CleanLog& l = cfg.logs[i];
    const sim::Scenario s = clean_log_scenario(cfg.base, l, cfg.seed, cfg.duration_s);
    const std::string csv = samples_csv(simulate_clean_log(s));
    std::vector<TuneValidationRow> rows;
    for (const std::string& e : cfg.estimators) {
      TuneOptions o;
      o.points = cfg.points;
      o.replay.estimator = e;
      o.replay.resolution_um = s.encoder.resolution_um;
      std::istringstream in(csv);
      const LoadedLog log = tools::load_log(o.replay, in, l.name);
      o.use_truth = false;  // the criterion as on a log without a truth column
      const TuneResult t = tools::tune(o, log);
      TuneValidationRow row;
      row.log = l.name;
      row.estimator = e;
      row.setting = t.setting;
      row.tuned_value = t.value;
      row.oracle_rms_um = std::numeric_limits<double>::infinity();
      for (const TunePoint& p : t.grid) {
        if (!p.valid) continue;
        if (p.value == t.value) row.tuned_rms_um = p.truth_rms_um;
        if (p.truth_rms_um < row.oracle_rms_um) {
          row.oracle_rms_um = p.truth_rms_um;
          row.oracle_value = p.value;
        }
      }
      rows.push_back(row);
    }
    return rows;
  });
  std::vector<TuneValidationRow> rows;
  for (const auto& r : per_log) rows.insert(rows.end(), r.begin(), r.end());
  return rows;
}

void write_tune_outputs(const std::vector<TuneValidationRow>& rows, const TuneValidationConfig& cfg, const std::string& dir,
                        std::ostream& md) {
  json j;
  j["settings"] = {{"duration_s", cfg.duration_s}, {"seed", cfg.seed}, {"points", cfg.points}};
  j["rows"] = json::array();
  for (const TuneValidationRow& r : rows)
    j["rows"].push_back({{"log", r.log},
                         {"estimator", r.estimator},
                         {"setting", r.setting},
                         {"tuned_value", r.tuned_value},
                         {"oracle_value", r.oracle_value},
                         {"tuned_rms_um", r.tuned_rms_um},
                         {"oracle_rms_um", r.oracle_rms_um},
                         {"ratio", r.ratio()}});
  io::AtomicFile f(dir + "/tune.json");
  f.write(j.dump(2) + "\n");
  f.commit();
  auto g3 = [](double x) {
    std::ostringstream s;
    s << std::setprecision(3) << x;
    return s.str();
  };
  std::vector<std::string> names;
  for (const TuneValidationRow& r : rows)
    if (std::find(names.begin(), names.end(), r.estimator) == names.end()) names.push_back(r.estimator);
  md << "\n## Tuning without a truth column (rkse tune)\n\n`rkse tune` on " << rows.size() / std::max<std::size_t>(1, names.size())
     << " simulated logs of " << cfg.duration_s << " s with the truth hidden (the moving motions of the guard's clean set at "
     << "4, 8, 20 kHz with 1x and 4x the paper's accelerometer noise, the 2 mm stroke also on 1 um and 20 um encoders), "
     << "each estimator over a grid of " << cfg.points << " settings: the RMS against the truth at the setting the criterion "
     << "chose, over the best RMS of the grid (the oracle). Data: tune.json.\n\n"
     << "| estimator | logs | within 10 % | median ratio | worst ratio | worst log |\n|---|---|---|---|---|---|\n";
  for (const std::string& n : names) {
    std::vector<double> ratios;
    double worst = 0;
    std::string worst_log;
    std::size_t within = 0;
    for (const TuneValidationRow& r : rows) {
      if (r.estimator != n) continue;
      ratios.push_back(r.ratio());
      within += r.ratio() <= 1.10;
      if (r.ratio() > worst) {
        worst = r.ratio();
        worst_log = r.log;
      }
    }
    std::sort(ratios.begin(), ratios.end());
    md << "| " << n << " | " << ratios.size() << " | " << within << " | " << g3(ratios[ratios.size() / 2]) << " | " << g3(worst)
       << " | " << worst_log << " |\n";
  }
  md << "\n| log | estimator | setting | tuned | oracle | RMS tuned (um) | RMS oracle (um) | ratio |\n|---|---|---|---|---|---|---|---|\n";
  for (const TuneValidationRow& r : rows)
    md << "| " << r.log << " | " << r.estimator << " | " << r.setting << " | " << g3(r.tuned_value) << " | " << g3(r.oracle_value)
       << " | " << g3(r.tuned_rms_um) << " | " << g3(r.oracle_rms_um) << " | " << g3(r.ratio()) << " |\n";
}

}  // namespace rkse::studies
