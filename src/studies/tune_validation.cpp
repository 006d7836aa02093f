#include "rkse/studies/tune_validation.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>

#include "rkse/io/atomic_file.hpp"
#include "rkse/io/format.hpp"
#include "rkse/studies/progress.hpp"
#include "rkse/studies/report_kit.hpp"
#include "rkse/studies/validation_logs.hpp"

namespace rkse::studies {

namespace {

using nlohmann::json;
constexpr int kOracleRefine = 6;  // points between the truth's best and each neighbour

// The RMS against the truth of the estimator `opt` sets up, on the log.
double truth_score(const tools::TuneOptions& o, const tools::LoadedLog& log, const tools::ReplayOptions& opt) {
  return tools::score_on_truth(tools::make_replay_estimator(opt, tools::replay_settings(opt), log.scales, log.start), log, o);
}

}  // namespace

std::vector<TuneValidationRow> run_tune_validation(const TuneValidationConfig& cfg) {
  struct Job {
    const sim::Scenario* s;
    std::uint64_t seed;
  };
  std::vector<Job> jobs;
  for (const sim::Scenario& s : cfg.logs)
    for (std::uint64_t seed : cfg.seeds) jobs.push_back({&s, seed});
  // One job per log instance (its simulation and every estimator's tune), on the runner's threads;
  // the rows are gathered in the jobs' order.
  const auto per_log = run_jobs(jobs.size(), cfg.run, "tune validation", [&](std::size_t i) {
    const sim::Scenario s = validation_instance(*jobs[i].s, jobs[i].seed);
    const std::vector<io::Sample> samples = simulate_log(s);
    const std::string csv = log_csv(samples);
    double enc = 0;
    const std::size_t k0 = static_cast<std::size_t>(cfg.tune.warm_up_fraction * static_cast<double>(samples.size()));
    for (std::size_t k = k0; k < samples.size(); ++k) enc += std::pow(samples[k].y_q_um - samples[k].y_true_um, 2);
    enc = std::sqrt(enc / static_cast<double>(samples.size() - k0));
    std::vector<TuneValidationRow> rows;
    for (const std::string& e : cfg.estimators) {
      tools::TuneOptions o = cfg.tune;
      o.replay.estimator = e;
      o.replay.resolution_um = s.encoder.resolution_um;
      std::istringstream in(csv);
      const tools::LoadedLog log = tools::load_log(o.replay, in, s.name);
      o.use_truth = false;  // the criterion as on a log without a truth column
      const tools::TuneResult t = tools::tune(o, log);
      TuneValidationRow row;
      row.log = s.name;
      row.seed = jobs[i].seed;
      row.estimator = e;
      row.setting = tools::tune_json(t)["setting"].dump();
      row.decided = t.decided;
      row.reason = t.reason;
      row.encoder_rms_um = enc;
      // The oracle: the truth's best of the grid, refined between its neighbours in the first
      // setting (the others at the truth's best).
      const tools::TunePoint* best = nullptr;
      for (const tools::TunePoint& p : t.grid) {
        if (!p.valid) continue;
        if (p.setting == t.setting) row.tuned_rms = p.truth_rms;
        if (!best || p.truth_rms < best->truth_rms) best = &p;
      }
      row.oracle_rms = best ? best->truth_rms : std::numeric_limits<double>::infinity();
      if (best && std::holds_alternative<double>(best->setting[0].second)) {
        // neighbours of the best first value among the grid's first values
        std::vector<double> firsts;
        for (const tools::TunePoint& p : t.grid)
          if (p.valid && std::holds_alternative<double>(p.setting[0].second)) firsts.push_back(std::get<double>(p.setting[0].second));
        std::sort(firsts.begin(), firsts.end());
        firsts.erase(std::unique(firsts.begin(), firsts.end()), firsts.end());
        const double b = std::get<double>(best->setting[0].second);
        const auto it = std::lower_bound(firsts.begin(), firsts.end(), b);
        const double lo = it == firsts.begin() ? b : *(it - 1), hi = it + 1 == firsts.end() ? b : *(it + 1);
        for (int side : {-1, 1})
          for (int j = 1; j <= kOracleRefine; ++j) {
            const double edge = side < 0 ? lo : hi;
            if (edge == b) continue;
            const double v = b * std::pow(edge / b, static_cast<double>(j) / (kOracleRefine + 1));
            tools::ReplayOptions opt = o.replay;
            opt.settings.emplace_back(best->setting[0].first, estimators::Value(v));
            for (std::size_t q = 1; q < best->setting.size(); ++q) opt.settings.push_back(best->setting[q]);
            try {
              row.oracle_rms = std::min(row.oracle_rms, truth_score(o, log, opt));
            } catch (const std::exception&) {
            }
          }
      }
      row.oracle_rms = std::min(row.oracle_rms, row.tuned_rms);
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
  json logs = json::array();
  for (const sim::Scenario& s : cfg.logs) logs.push_back(s.name);
  j["settings"] = {{"logs", logs},
                   {"seeds", cfg.seeds},
                   {"points", cfg.tune.points},
                   {"surrogates", cfg.tune.surrogates},
                   {"warm_up_fraction", cfg.tune.warm_up_fraction},
                   {"oracle", "the truth's best of the tune's grid, refined " + std::to_string(kOracleRefine) +
                                  " points towards each neighbour"}};
  j["rows"] = json::array();
  for (const TuneValidationRow& r : rows)
    j["rows"].push_back({{"log", r.log},
                         {"seed", r.seed},
                         {"estimator", r.estimator},
                         {"setting", json::parse(r.setting)},
                         {"tuned_rms", r.tuned_rms},
                         {"oracle_rms", r.oracle_rms},
                         {"encoder_rms_um", r.encoder_rms_um},
                         {"ratio", r.ratio()},
                         {"decided", r.decided},
                         {"reason", r.decided ? json(nullptr) : json(r.reason)}});
  io::AtomicFile f(dir + "/tune.json");
  f.write(j.dump(2) + "\n");
  f.commit();
  using report::fmt;
  md << "\n## Tuning without a truth column (rkse tune)\n\n`rkse tune` on the " << cfg.logs.size()
     << " validation logs of scenarios/validation/ (accelerometers filtered, coloured, biased, scaled, quantised, on "
     << "a compliant bracket, read at their own rate; 0.05-8 cells per sample; 1-20 kHz) at " << cfg.seeds.size()
     << " seeds each (each with its own noise and encoder grid offset), the truth hidden: the RMS against the truth "
     << "at the setting rkse tune chose, over the best RMS of a fine grid (the oracle; m/s for diff, whose position is the "
     << "reading). " << cfg.tune.surrogates << " surrogates, " << cfg.tune.points << " grid points. Data: tune.json.\n\n"
     << "| estimator | logs | within 10 % | median ratio | worst ratio | worst log | undecided |\n|---|---|---|---|---|---|---|\n";
  for (const std::string& n : cfg.estimators) {
    std::vector<double> ratios;
    double worst = 0;
    std::string worst_log;
    std::size_t within = 0, undecided = 0;
    for (const TuneValidationRow& r : rows) {
      if (r.estimator != n) continue;
      ratios.push_back(r.ratio());
      within += r.ratio() <= 1.10;
      undecided += !r.decided;
      if (r.ratio() > worst) {
        worst = r.ratio();
        worst_log = r.log;
      }
    }
    if (ratios.empty()) continue;
    std::sort(ratios.begin(), ratios.end());
    md << "| " << n << " | " << ratios.size() << " | " << within << " | " << fmt(ratios[ratios.size() / 2], 3) << " | "
       << fmt(worst, 3) << " | " << worst_log << " | " << undecided << " |\n";
  }
  // Per log and estimator over the seeds: the mean RMS tuned over the mean RMS of the oracle.
  md << "\nPer log, the mean over the seeds of the tuned RMS over the mean of the oracle's (the encoder's grid offset "
     << "decides much of one log's oracle on a stage that dwells; the mean over offsets is what a setting can be "
     << "judged by):\n\n| log |";
  for (const std::string& n : cfg.estimators) md << " " << n << " |";
  md << "\n|---|";
  for (std::size_t i = 0; i < cfg.estimators.size(); ++i) md << "---:|";
  md << "\n";
  for (const sim::Scenario& s : cfg.logs) {
    md << "| " << s.name << " |";
    for (const std::string& n : cfg.estimators) {
      double tu = 0, orc = 0;
      for (const TuneValidationRow& r : rows)
        if (r.estimator == n && r.log.compare(0, s.name.size() + 1, s.name + "#") == 0) {
          tu += r.tuned_rms;
          orc += r.oracle_rms;
        }
      md << " " << fmt(orc > 0 ? tu / orc : 1.0, 3) << " |";
    }
    md << "\n";
  }
}

}  // namespace rkse::studies
