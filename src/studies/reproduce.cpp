#include "rkse/studies/reproduce.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "rkse/io/atomic_file.hpp"
#include "rkse/io/errors.hpp"
#include "rkse/sim/scenario.hpp"
#include "rkse/studies/closed_loop.hpp"
#include "rkse/studies/estimation_study.hpp"
#include "rkse/design/kinematic.hpp"
#include "rkse/studies/estimator_comparison.hpp"
#include "rkse/studies/fault_study.hpp"
#include "rkse/studies/guard_clean.hpp"
#include "rkse/studies/tune.hpp"
#include "rkse/studies/progress.hpp"

namespace rkse::studies {

namespace {

using nlohmann::json;

// Table III of the paper.
struct PaperRow {
  double r, rkse_rms, rkse_bw, sse_rms, sse_bw, q_rms, rkse_max, sse_max, q_max;
};
constexpr PaperRow kPaper[] = {
    {50, 0.893, 30, 2.474, 94, 2.70, 2.90, 4.5, 5},   {100, 0.792, 37, 1.995, 122, 2.748, 2.44, 4.4, 5},
    {150, 0.707, 39, 1.880, 146, 2.775, 1.82, 4.4, 5}, {200, 0.702, 41, 1.762, 171, 2.763, 1.48, 4.3, 5},
    {250, 0.708, 44, 1.641, 192, 2.773, 1.40, 4.4, 5},
};

json paper_json() {
  json rows = json::array();
  for (const PaperRow& p : kPaper)
    rows.push_back({{"r_um", p.r},
                    {"rkse", {{"rms_um", p.rkse_rms}, {"bandwidth_hz", p.rkse_bw}, {"max_um", p.rkse_max}}},
                    {"sse", {{"rms_um", p.sse_rms}, {"bandwidth_hz", p.sse_bw}, {"max_um", p.sse_max}}},
                    {"quantizer", {{"rms_um", p.q_rms}, {"max_um", p.q_max}}}});
  return {{"rows", rows}};
}

json reading_json(const Reading& r) {
  return {{"name", r.name},
          {"noise_variance_mps2sq", 7.3},
          {"noise_period_s", r.noise_period_s},
          {"accel_filter_order", r.accel_filter_order},
          {"accel_bandwidth_hz", r.accel_filter_order ? 100.0 : 0.0},
          {"pid_bandwidth_hz", r.pid_bandwidth_hz},
          {"pid_period_s", r.pid_period_s},
          {"estimator_initial_state", r.init_zero ? "zero" : "y_q(0), v = 0"},
          {"rms_window_s", {r.rms_window.begin_s, r.rms_window.end_s}},
          {"max_window_s", {r.max_window.begin_s, r.max_window.end_s}},
          {"reset_interval_s", 50e-6},
          {"estimator_period_s", r.estimator_period_s},
          {"zeta", 0.707}};
}

double sq(double x) { return x * x; }

struct CalRow {
  double score;
  RowResult row;
  std::vector<double> grid;
  int stage;  // 1: all readings, few seeds; 2: the best few again, more seeds, finer grid
};

// How far a reading's r = 50 row is from the paper: mean squared log-ratio over the five
// numbers the paper gives for it (three RMS values, two best bandwidths).
double score(const RowResult& row, const std::vector<double>& grid) {
  const PaperRow& p = kPaper[0];
  return (sq(std::log(row.rkse.rms_um[row.rkse.best] / p.rkse_rms)) + sq(std::log(row.sse.rms_um[row.sse.best] / p.sse_rms)) +
          sq(std::log(row.quantizer_rms_um / p.q_rms)) + sq(std::log(grid[row.rkse.best] / p.rkse_bw)) +
          sq(std::log(grid[row.sse.best] / p.sse_bw))) /
         5.0;
}

std::string fmt(double v, int prec = 3) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(prec) << v;
  return s.str();
}
std::string pct(double mine, double paper) { return (mine >= paper ? "+" : "") + fmt(100.0 * (mine - paper) / paper, 1) + "%"; }

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / static_cast<double>(v.size());
}
double stdev(const std::vector<double>& v) {
  const double m = mean(v);
  double s = 0;
  for (double x : v) s += sq(x - m);
  return v.size() > 1 ? std::sqrt(s / static_cast<double>(v.size() - 1)) : 0;
}

void write_file(const std::filesystem::path& p, const std::string& text) {
  io::AtomicFile f(p.string());
  f.stream() << text;
  f.commit();
}

std::vector<Reading> candidate_readings() {
  std::vector<Reading> out;
  for (double est : {50e-6, 1e-6})
    for (double np : {1e-6, 50e-6})
      for (int filt : {0, 1})
        for (bool zero : {true, false})
          for (int win = 0; win < 2; ++win)
            for (double pid : {50.0, 100.0, 150.0, 200.0}) {
              Reading r;
              r.estimator_period_s = est;
              r.noise_period_s = np;
              r.accel_filter_order = filt;
              r.init_zero = zero;
              r.pid_bandwidth_hz = pid;
              r.rms_window = win == 0 ? sim::TimeWindow{0.0, 0.1} : sim::TimeWindow{0.1, 0.2};
              r.max_window = sim::TimeWindow{0.1, 0.2};
              r.name = std::string("est ") + (est < 1e-5 ? "1us" : "50us") + ", noise/" + (np < 1e-5 ? "1us" : "50us") +
                       (filt ? ", lp100" : "") + (zero ? ", init 0" : ", init y_q") +
                       (win == 0 ? ", rms [0,0.1)" : ", rms [0.1,0.2)") + ", pid " + fmt(pid, 0);
              out.push_back(r);
            }
  return out;
}

}  // namespace

int reproduce(const ReproduceOptions& o) {
  if (o.only != "all" && o.only != "table3" && o.only != "closed_loop" && o.only != "estimators" && o.only != "faults" &&
      o.only != "guard" && o.only != "tune")
    throw std::invalid_argument("--only: '" + o.only +
                                "' is not one of all, table3, closed_loop, estimators, faults, guard, tune");
  const std::filesystem::path dir(o.out_dir);
  std::error_code ec;
  if (std::filesystem::exists(dir, ec) && !std::filesystem::is_directory(dir, ec))
    throw io::InputError("--out: '" + o.out_dir + "' exists and is not a folder");
  // Default: the built-in paper setup (rkse::sim::Scenario{}, the same values as scenarios/paper.toml).
  const std::string scen_path = o.scenario_path.empty() ? std::string("built-in paper scenario") : o.scenario_path;

  SweepConfig cfg;
  cfg.base = o.scenario_path.empty() ? sim::Scenario{} : sim::load_scenario_file(o.scenario_path);
  sim::validate(cfg.base);
  std::filesystem::create_directories(dir, ec);  // only once the input is known to be good
  if (ec) throw io::InputError("--out: cannot create the folder '" + o.out_dir + "': " + ec.message());
  cfg.threads = o.threads;
  cfg.quiet = o.quiet;
  const int seeds = o.seeds > 0 ? o.seeds : (o.quick ? 3 : 24);

  // Closed loop (issue 5): Exp A vs Exp B, Figs. 10-12; appends its section to the report.
  auto closed_loop = [&](std::ostream& md) {
    ClosedLoopConfig c;
    c.base = cfg.base;
    c.threads = o.threads;
    c.quiet = o.quiet;
    if (o.quick) {
      c.seeds = 1;
      c.refine_iterations = 5;
    }
    return write_closed_loop_outputs(run_closed_loop_study(c), dir, md);
  };
  // Estimators on the same data (issue 6): writes estimators.json and appends its section.
  auto estimators = [&](std::ostream& md) {
    ComparisonConfig c = default_comparison_config();
    c.base = cfg.base;
    c.threads = o.threads;
    c.quiet = o.quiet;
    if (o.quick) {
      c.seeds = 2;
      c.pf_seeds = 1;
    }
    write_comparison_outputs(run_estimator_comparison(c), dir.string(), md);
  };
  // Sensor faults (issue 8): writes faults.json and appends its section.
  auto faults = [&](std::ostream& md) {
    FaultStudyConfig fc;
    fc.base = cfg.base;
    fc.seed = cfg.base.seed;
    write_fault_outputs(run_fault_study(fc), fc, dir.string(), md);
  };
  // The sensor guard on clean logs (issue 13 item 5): writes guard_clean.json and its section.
  auto guard = [&](std::ostream& md) {
    GuardCleanConfig gc;
    gc.base = cfg.base;
    gc.quiet = o.quiet;
    if (o.quick) gc.duration_s = 0.3;
    write_guard_clean_outputs(run_guard_clean(gc), gc, dir.string(), md);
  };
  // rkse tune against the truth (issue 13 item 10): writes tune.json and its section.
  auto tune_study = [&](std::ostream& md) {
    TuneValidationConfig tc;
    tc.base = cfg.base;
    tc.quiet = o.quiet;
    if (o.quick) tc.duration_s = 0.3;
    write_tune_outputs(run_tune_validation(tc), tc, dir.string(), md);
  };
  // One study alone: its section in report.md, its data file beside it.
  auto only = [&](const char* name, const char* data, const std::function<void(std::ostream&)>& study) {
    std::ostringstream md;
    md << "# Reproduction of Zheng & Fu (2009)\n\nGenerated by `rkse reproduce --out " << o.out_dir << " --only " << name
       << (o.quick ? " --quick" : "") << "`.\n";
    study(md);
    write_file(dir / "report.md", md.str());
    if (!o.quiet) std::cerr << "rkse reproduce: " << name << "; wrote " << (dir / data).string() << "\n";
    return 0;
  };
  if (o.only == "tune") return only("tune", "tune.json", tune_study);
  if (o.only == "guard") return only("guard", "guard_clean.json", guard);
  if (o.only == "faults") return only("faults", "faults.json", faults);
  if (o.only == "estimators") {
    std::ostringstream md;
    md << "# Reproduction of Zheng & Fu (2009)\n\nGenerated by `rkse reproduce --out " << o.out_dir << " --only estimators"
       << (o.quick ? " --quick" : "") << "` from `" << scen_path << "`.\n";
    estimators(md);
    write_file(dir / "report.md", md.str());
    if (!o.quiet) std::cerr << "rkse reproduce: estimators; wrote " << (dir / "estimators.json").string() << "\n";
    return 0;
  }
  if (o.only == "closed_loop") {
    std::ostringstream md;
    md << "# Reproduction of Zheng & Fu (2009)\n\nGenerated by `rkse reproduce --out " << o.out_dir << " --only closed_loop"
       << (o.quick ? " --quick" : "") << "` from `" << scen_path << "`.\n";
    const int failed = closed_loop(md);
    write_file(dir / "report.md", md.str());
    if (o.plots) {
      const std::string cmd = "/usr/bin/python3 '" + std::string(RKSE_SOURCE_DIR) + "/scripts/plot_reproduction.py' '" + dir.string() + "'";
      if (std::system(cmd.c_str()) != 0) throw std::runtime_error("plotting failed: " + cmd);
    }
    if (!o.quiet) std::cerr << "rkse reproduce: closed loop; " << failed << " claim(s) do not hold; wrote " << (dir / "report.md").string() << "\n";
    return failed;
  }

  // 1. Calibrate the reading on r = 50 only.
  // Stage 1: every reading, few seeds, a coarse grid. Stage 2: the best few again with more
  // seeds and a finer grid; the best of stage 2 is chosen.
  SweepConfig cal = cfg;
  cal.r_um = {50};
  cal.seeds = 2;
  cal.bandwidths_hz = log_grid(5, 800, 10);
  SweepConfig cal2 = cal;
  cal2.seeds = o.quick ? 3 : 6;
  cal2.bandwidths_hz = log_grid(5, 800, 16);
  const std::size_t stage2_count = o.quick ? 3 : 8;
  std::vector<Reading> readings = candidate_readings();
  std::vector<CalRow> cal_rows;
  {
    Progress bar("calibration", static_cast<std::int64_t>(readings.size() + stage2_count), o.quiet);
    SweepConfig quiet_cal = cal;
    quiet_cal.quiet = true;
    for (const Reading& r : readings) {
      const auto rows = run_estimation_sweep(quiet_cal, r);
      cal_rows.push_back({score(rows[0], cal.bandwidths_hz), rows[0], cal.bandwidths_hz, 1});
      bar.tick();
    }
    std::vector<std::size_t> rank(readings.size());
    for (std::size_t i = 0; i < rank.size(); ++i) rank[i] = i;
    std::stable_sort(rank.begin(), rank.end(), [&](std::size_t a, std::size_t b) { return cal_rows[a].score < cal_rows[b].score; });
    SweepConfig quiet_cal2 = cal2;
    quiet_cal2.quiet = true;
    for (std::size_t k = 0; k < stage2_count && k < rank.size(); ++k) {
      const std::size_t i = rank[k];
      const auto rows = run_estimation_sweep(quiet_cal2, readings[i]);
      cal_rows[i] = {score(rows[0], cal2.bandwidths_hz), rows[0], cal2.bandwidths_hz, 2};
      bar.tick();
    }
  }
  std::size_t chosen = readings.size();
  for (std::size_t i = 0; i < readings.size(); ++i)
    if (cal_rows[i].stage == 2 && (chosen == readings.size() || cal_rows[i].score < cal_rows[chosen].score)) chosen = i;
  const Reading reading = readings[chosen];

  // 2. Predict every r with that reading, nothing retuned; more seeds, a finer grid.
  SweepConfig full = cfg;
  full.seeds = seeds;
  full.bandwidths_hz = log_grid(5, 800, o.quick ? 16 : 40);
  full.other_form = true;  // the other discrete form on the same data (at 1 us the two agree)
  const std::vector<RowResult> rows = run_estimation_sweep(full, reading);
  const std::vector<double>& g = full.bandwidths_hz;

  // 3. Fig. 9 trace at r = 50 with the best bandwidths, first seed.
  const auto trace = run_trace(full, reading, 50, g[rows[0].rkse.best], g[rows[0].sse.best], full.first_seed);

  // ---- table3.json ----
  json jrows = json::array();
  for (const RowResult& r : rows) {
    auto est = [&](const Curve& c) {
      return json{{"rms_um", c.rms_um[c.best]},
                  {"bandwidth_hz", g[c.best]},
                  {"max_um", c.max_um[c.best]},
                  {"seeds", seeds},
                  {"best_bandwidth_per_seed_hz", {{"mean", mean(c.best_bw_per_seed)}, {"std", stdev(c.best_bw_per_seed)},
                                                  {"min", *std::min_element(c.best_bw_per_seed.begin(), c.best_bw_per_seed.end())},
                                                  {"max", *std::max_element(c.best_bw_per_seed.begin(), c.best_bw_per_seed.end())}}},
                  {"rms_um_std_over_seeds", stdev(c.best_rms_per_seed)}};
    };
    jrows.push_back({{"r_um", r.r_um},
                     {"rkse", est(r.rkse)},
                     {"sse", est(r.sse)},
                     {"quantizer", {{"rms_um", r.quantizer_rms_um}, {"max_um", r.quantizer_max_um}}},
                     {"simulation_ok", r.runs_ok},
                     {"other_form",
                      {{"discrete_form", design::form_name(full.base.estimator.form == DiscreteForm::paper ? DiscreteForm::current
                                                                                                           : DiscreteForm::paper)},
                       {"rkse", est(r.rkse_other)},
                       {"sse", est(r.sse_other)}}}});
  }
  json table3 = {{"rows", jrows}, {"paper", paper_json()}, {"reading", reading_json(reading)},
                 {"bandwidth_grid_hz", {{"min", g.front()}, {"max", g.back()}, {"points", g.size()}}},
                 {"scenario", scen_path}, {"first_seed", full.first_seed}, {"quick", o.quick}};

  // ---- readings.json: every candidate with its r = 50 numbers ----
  json jread = json::array();
  for (std::size_t i = 0; i < readings.size(); ++i) {
    const RowResult& r = cal_rows[i].row;
    const std::vector<double>& cg = cal_rows[i].grid;
    jread.push_back({{"reading", reading_json(readings[i])},
                     {"score", cal_rows[i].score},
                     {"stage", cal_rows[i].stage},
                     {"seeds", cal_rows[i].stage == 2 ? cal2.seeds : cal.seeds},
                     {"chosen", i == chosen},
                     {"rkse", {{"rms_um", r.rkse.rms_um[r.rkse.best]}, {"bandwidth_hz", cg[r.rkse.best]}}},
                     {"sse", {{"rms_um", r.sse.rms_um[r.sse.best]}, {"bandwidth_hz", cg[r.sse.best]}}},
                     {"quantizer", {{"rms_um", r.quantizer_rms_um}}}});
  }

  // ---- fig8.csv, fig9.csv ----
  std::ostringstream f8;
  f8 << "bandwidth_hz,rkse_rms_um,sse_rms_um,quantizer_rms_um\n";
  for (std::size_t i = 0; i < g.size(); ++i)
    f8 << g[i] << ',' << rows[0].rkse.rms_um[i] << ',' << rows[0].sse.rms_um[i] << ',' << rows[0].quantizer_rms_um << '\n';
  std::ostringstream f9;
  f9 << std::setprecision(10) << "t_s,y_um,y_q_um,rkse_y_hat_um,sse_y_hat_um,transition_reset,saturation_reset\n";
  for (const TraceRow& t : trace)
    f9 << t.t_s << ',' << t.y_um << ',' << t.y_q_um << ',' << t.rkse_um << ',' << t.sse_um << ',' << t.transition_reset << ','
       << t.saturation_reset << '\n';

  // ---- claims ----
  struct Claim {
    std::string text;
    bool holds;
    std::string detail;
  };
  std::vector<Claim> claims;
  bool ordered = true, bw_below = true, max_ok = true, q5 = true, rk25 = true, ss25 = true;
  std::string d_order, d_bw, d_max, d_q, d_rk, d_ss;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const RowResult& r = rows[i];
    const PaperRow& p = kPaper[i];
    const double rk = r.rkse.rms_um[r.rkse.best], ss = r.sse.rms_um[r.sse.best];
    const std::string at = "r = " + fmt(r.r_um, 0);
    if (!(rk < ss && ss < r.quantizer_rms_um)) { ordered = false; d_order += at + "; "; }
    if (!(g[r.rkse.best] < g[r.sse.best])) { bw_below = false; d_bw += at + "; "; }
    if (!(r.rkse.max_um[r.rkse.best] < r.sse.max_um[r.sse.best] && r.rkse.max_um[r.rkse.best] < 0.5 * full.base.encoder.resolution_um)) {
      max_ok = false;
      d_max += at + " (" + fmt(r.rkse.max_um[r.rkse.best], 2) + " vs " + fmt(r.sse.max_um[r.sse.best], 2) + "); ";
    }
    if (std::fabs(r.quantizer_rms_um / p.q_rms - 1) > 0.05) { q5 = false; d_q += at + " " + pct(r.quantizer_rms_um, p.q_rms) + "; "; }
    if (std::fabs(rk / p.rkse_rms - 1) > 0.25) { rk25 = false; d_rk += at + " " + pct(rk, p.rkse_rms) + "; "; }
    if (std::fabs(ss / p.sse_rms - 1) > 0.25) { ss25 = false; d_ss += at + " " + pct(ss, p.sse_rms) + "; "; }
  }
  bool rising = true;
  for (std::size_t i = 1; i < rows.size(); ++i) rising = rising && g[rows[i].sse.best] >= g[rows[i - 1].sse.best];
  claims.push_back({"RKSE RMS < SSE RMS < quantizer RMS at every r", ordered, d_order});
  claims.push_back({"RKSE's best bandwidth below SSE's at every r", bw_below, d_bw});
  claims.push_back({"RKSE max|e_y| below SSE's and below Delta/2 at every r", max_ok, d_max});
  claims.push_back({"SSE's best bandwidth rises with r", rising, ""});
  claims.push_back({"quantizer RMS within 5% of the paper at every r", q5, d_q});
  claims.push_back({"RKSE best RMS within 25% of the paper at every r", rk25, d_rk});
  claims.push_back({"SSE best RMS within 25% of the paper at every r", ss25, d_ss});
  int failed = 0;
  json jclaims = json::array();
  for (const Claim& c : claims) {
    failed += !c.holds;
    jclaims.push_back({{"claim", c.text}, {"holds", c.holds}, {"where_not", c.detail}});
  }
  table3["claims"] = jclaims;

  // ---- report.md ----
  std::ostringstream md;
  md << "# Reproduction of Zheng & Fu (2009), Section V.C: Fig. 8, Fig. 9 and Table III\n\n"
     << "Generated by `rkse reproduce --out " << o.out_dir << (o.quick ? " --quick" : "") << "` from `" 
     << scen_path << "`; " << seeds << " noise seeds per amplitude (seeds "
     << full.first_seed << ".." << full.first_seed + static_cast<std::uint64_t>(seeds) - 1 << "), bandwidth grid "
     << fmt(g.front(), 0) << "-" << fmt(g.back(), 0) << " Hz, " << g.size() << " log-spaced points. "
     << "The reading was calibrated on r = 50 um only; r = 100..250 are predictions with nothing retuned.\n\n";
  md << "## Table III, paper vs rkse\n\n"
     << "RMS(e_y) in um at the best bandwidth (Hz); max|e_y| in um over the steady-state window. "
     << "Relative difference to the paper in brackets.\n\n"
     << "| r (um) | RKSE RMS@bw | SSE RMS@bw | quantizer RMS | RKSE max | SSE max | quantizer max |\n|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const RowResult& r = rows[i];
    const PaperRow& p = kPaper[i];
    const double rk = r.rkse.rms_um[r.rkse.best], ss = r.sse.rms_um[r.sse.best];
    md << "| " << fmt(r.r_um, 0) << " | " << fmt(rk) << "@" << fmt(g[r.rkse.best], 0) << " (" << pct(rk, p.rkse_rms) << ", "
       << pct(g[r.rkse.best], p.rkse_bw) << ") | " << fmt(ss) << "@" << fmt(g[r.sse.best], 0) << " (" << pct(ss, p.sse_rms)
       << ", " << pct(g[r.sse.best], p.sse_bw) << ") | " << fmt(r.quantizer_rms_um) << " (" << pct(r.quantizer_rms_um, p.q_rms)
       << ") | " << fmt(r.rkse.max_um[r.rkse.best], 2) << " (" << pct(r.rkse.max_um[r.rkse.best], p.rkse_max) << ") | "
       << fmt(r.sse.max_um[r.sse.best], 2) << " (" << pct(r.sse.max_um[r.sse.best], p.sse_max) << ") | "
       << fmt(r.quantizer_max_um, 2) << " (" << pct(r.quantizer_max_um, p.q_max) << ") |\n";
    md << "| paper | " << p.rkse_rms << "@" << p.rkse_bw << " | " << p.sse_rms << "@" << p.sse_bw << " | " << p.q_rms << " | "
       << p.rkse_max << " | " << p.sse_max << " | " << p.q_max << " |\n";
  }
  md << "\n### Stability over noise seeds\n\n| r (um) | RKSE best bw per seed: mean ± std (min-max) Hz | SSE best bw per seed | RKSE RMS std over seeds | SSE RMS std |\n|---|---|---|---|---|\n";
  for (const RowResult& r : rows) {
    auto bw = [](const Curve& c) {
      return fmt(mean(c.best_bw_per_seed), 1) + " ± " + fmt(stdev(c.best_bw_per_seed), 1) + " (" +
             fmt(*std::min_element(c.best_bw_per_seed.begin(), c.best_bw_per_seed.end()), 0) + "-" +
             fmt(*std::max_element(c.best_bw_per_seed.begin(), c.best_bw_per_seed.end()), 0) + ")";
    };
    md << "| " << fmt(r.r_um, 0) << " | " << bw(r.rkse) << " | " << bw(r.sse) << " | " << fmt(stdev(r.rkse.best_rms_per_seed))
       << " | " << fmt(stdev(r.sse.best_rms_per_seed)) << " |\n";
  }
  {
    const DiscreteForm form = full.base.estimator.form;
    const char* other = design::form_name(form == DiscreteForm::paper ? DiscreteForm::current : DiscreteForm::paper);
    md << "\n### The other discrete form on the same data\n\nTable III uses the **" << design::form_name(form)
       << "** form (docs/estimators.md, \"Discrete-time forms\"). The **" << other << "** form run on the same "
       << "simulations (estimators every " << fmt(reading.estimator_period_s * 1e6, 0) << " us); at the paper's 1 us the "
       << "two forms differ by O(h) and must agree within the seed spread (std of the per-seed RMS / sqrt(seeds)):\n\n"
       << "| r (um) | RKSE " << design::form_name(form) << " | RKSE " << other << " | SSE " << design::form_name(form) << " | SSE "
       << other << " | seed spread RKSE / SSE |\n|---|---|---|---|---|---|\n";
    for (const RowResult& r : rows) {
      const double n = std::sqrt(static_cast<double>(seeds));
      md << "| " << fmt(r.r_um, 0) << " | " << fmt(r.rkse.rms_um[r.rkse.best]) << "@" << fmt(g[r.rkse.best], 0) << " | "
         << fmt(r.rkse_other.rms_um[r.rkse_other.best]) << "@" << fmt(g[r.rkse_other.best], 0) << " | "
         << fmt(r.sse.rms_um[r.sse.best]) << "@" << fmt(g[r.sse.best], 0) << " | " << fmt(r.sse_other.rms_um[r.sse_other.best])
         << "@" << fmt(g[r.sse_other.best], 0) << " | " << fmt(stdev(r.rkse.best_rms_per_seed) / n) << " / "
         << fmt(stdev(r.sse.best_rms_per_seed) / n) << " |\n";
    }
  }
  md << "\n## The paper's claims\n\n| claim | holds | where not |\n|---|---|---|\n";
  for (const Claim& c : claims) md << "| " << c.text << " | " << (c.holds ? "yes" : "**no**") << " | " << c.detail << " |\n";
  md << "\n## Figures\n\n![Fig. 8](fig8.png)\n\n*Fig. 8: RMS(e_y) against estimator bandwidth, r = 50 um (data: fig8.csv).*\n\n"
     << "![Fig. 9](fig9.png)\n\n*Fig. 9: position estimates at the best bandwidths, r = 50 um, seed " << full.first_seed
     << " (data: fig9.csv).*\n\n";
  md << "## The reading\n\nThe paper leaves open what the noise variance applies to, whether the accelerometer's "
     << "100 Hz bandwidth is modelled, the PID gains, the estimators' initial state and which samples the RMS counts. "
     << "Every combination below was run at r = 50 um (stage 1: " << cal.seeds << " seeds, " << cal.bandwidths_hz.size()
     << "-point grid; the best " << stage2_count << " again in stage 2: " << cal2.seeds << " seeds, " << cal2.bandwidths_hz.size()
     << "-point grid) and scored by the mean squared log-ratio to the paper's five numbers for that row (RKSE, SSE and "
     << "quantizer RMS; RKSE and SSE best bandwidth). The lowest score was chosen:\n\n**" << reading.name << "**: "
     << "estimators stepped every " << fmt(reading.estimator_period_s * 1e6, 0) << " us with saturation resets every 50 us; "
     << "white noise of variance 7.3 (m/s^2)^2 drawn every " << fmt(reading.noise_period_s * 1e6, 0) << " us"
     << (reading.accel_filter_order ? ", through a first-order 100 Hz sensor filter" : ", sensor bandwidth not modelled")
     << "; PID (triple pole at " << fmt(reading.pid_bandwidth_hz, 0) << " Hz, period " << fmt(reading.pid_period_s * 1e6, 0)
     << " us) on the true position; estimators started at " << (reading.init_zero ? "zero" : "[y_q(0); 0]")
     << "; RMS over t in [" << reading.rms_window.begin_s << ", " << reading.rms_window.end_s << ") s; max over ["
     << reading.max_window.begin_s << ", " << reading.max_window.end_s << ") s.\n\n"
     << "| reading | stage | score | RKSE RMS@bw | SSE RMS@bw | quantizer RMS |\n|---|---|---|---|---|---|\n";
  std::vector<std::size_t> order(readings.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return cal_rows[a].stage != cal_rows[b].stage ? cal_rows[a].stage > cal_rows[b].stage : cal_rows[a].score < cal_rows[b].score;
  });
  for (std::size_t i : order) {
    const RowResult& r = cal_rows[i].row;
    const std::vector<double>& cg = cal_rows[i].grid;
    md << "| " << readings[i].name << (i == chosen ? " (chosen)" : "") << " | " << cal_rows[i].stage << " | "
       << (std::isfinite(cal_rows[i].score) ? fmt(cal_rows[i].score, 4) : std::string("- (stage did not move)")) << " | "
       << fmt(r.rkse.rms_um[r.rkse.best]) << "@" << fmt(cg[r.rkse.best], 0) << " | " << fmt(r.sse.rms_um[r.sse.best])
       << "@" << fmt(cg[r.sse.best], 0) << " | " << fmt(r.quantizer_rms_um) << " |\n";
  }
  md << "| paper | | | " << kPaper[0].rkse_rms << "@" << kPaper[0].rkse_bw << " | " << kPaper[0].sse_rms << "@" << kPaper[0].sse_bw
     << " | " << kPaper[0].q_rms << " |\n";

  // Where the advantage comes from: the chosen reading with the RMS over the steady-state window.
  for (std::size_t i = 0; i < readings.size(); ++i) {
    const Reading& r = readings[i];
    if (i == chosen || r.estimator_period_s != reading.estimator_period_s || r.noise_period_s != reading.noise_period_s ||
        r.accel_filter_order != reading.accel_filter_order || r.init_zero != reading.init_zero ||
        r.pid_bandwidth_hz != reading.pid_bandwidth_hz || r.rms_window.begin_s == reading.rms_window.begin_s)
      continue;
    const RowResult& a = cal_rows[chosen].row;
    const RowResult& b = cal_rows[i].row;
    const std::vector<double>& gb = cal_rows[i].grid;
    md << "\n### Transient and steady state\n\nThe same reading with the RMS taken over t in [" << r.rms_window.begin_s << ", "
       << r.rms_window.end_s << ") s instead, at r = 50 um: RKSE " << fmt(b.rkse.rms_um[b.rkse.best]) << " um @ "
       << fmt(gb[b.rkse.best], 0) << " Hz, SSE " << fmt(b.sse.rms_um[b.sse.best]) << " um @ "
       << fmt(gb[b.sse.best], 0) << " Hz, quantizer " << fmt(b.quantizer_rms_um) << " um (with the chosen window: RKSE "
       << fmt(a.rkse.rms_um[a.rkse.best]) << ", SSE " << fmt(a.sse.rms_um[a.sse.best]) << "). "
       << "The ratio SSE/RKSE is " << fmt(a.sse.rms_um[a.sse.best] / a.rkse.rms_um[a.rkse.best], 2) << " with the chosen window and "
       << fmt(b.sse.rms_um[b.sse.best] / b.rkse.rms_um[b.rkse.best], 2)
       << " in steady state: how much of RKSE's advantage in Table III comes from its faster convergence from the initial "
       << "error (Fig. 9) rather than from a smaller steady-state error.\n";
  }

  const int closed_loop_failed = o.only == "all" ? closed_loop(md) : 0;
  if (o.only == "all") estimators(md);
  if (o.only == "all") faults(md);
  if (o.only == "all") guard(md);
  if (o.only == "all") tune_study(md);

  write_file(dir / "table3.json", table3.dump(2) + "\n");
  write_file(dir / "readings.json", jread.dump(2) + "\n");
  write_file(dir / "fig8.csv", f8.str());
  write_file(dir / "fig9.csv", f9.str());
  write_file(dir / "report.md", md.str());
  if (o.plots) {
    const std::string cmd = "/usr/bin/python3 '" + std::string(RKSE_SOURCE_DIR) + "/scripts/plot_reproduction.py' '" + dir.string() + "'";
    if (std::system(cmd.c_str()) != 0) throw std::runtime_error("plotting failed: " + cmd);
  }
  if (!o.quiet) {
    std::cerr << "rkse reproduce: reading '" << reading.name << "'; " << claims.size() - static_cast<std::size_t>(failed) << " of "
              << claims.size() << " claims hold; wrote " << (dir / "report.md").string() << "\n";
  }
  return failed + closed_loop_failed;
}

}  // namespace rkse::studies
