#include "rkse/studies/calibration.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "rkse/io/errors.hpp"
#include "rkse/studies/report_kit.hpp"

namespace rkse::studies {

const std::vector<PaperRow>& paper_table3() {
  static const std::vector<PaperRow> rows = {
      {50, 0.893, 30, 2.474, 94, 2.70, 2.90, 4.5, 5},   {100, 0.792, 37, 1.995, 122, 2.748, 2.44, 4.4, 5},
      {150, 0.707, 39, 1.880, 146, 2.775, 1.82, 4.4, 5}, {200, 0.702, 41, 1.762, 171, 2.763, 1.48, 4.3, 5},
      {250, 0.708, 44, 1.641, 192, 2.773, 1.40, 4.4, 5},
  };
  return rows;
}

namespace {
double sq(double x) { return x * x; }
}  // namespace

double row_score(const RowResult& row, const std::vector<double>& grid, const PaperRow& p) {
  if (!row.runs_ok) return std::numeric_limits<double>::infinity();
  return (sq(std::log(row.rkse.rms_um() / p.rkse_rms)) + sq(std::log(row.sse.rms_um() / p.sse_rms)) +
          sq(std::log(row.quantizer.rms / p.q_rms)) + sq(std::log(row.rkse.best_bandwidth_hz(grid) / p.rkse_bw)) +
          sq(std::log(row.sse.best_bandwidth_hz(grid) / p.sse_bw))) /
         5.0;
}

double score(const std::vector<RowResult>& rows, const std::vector<double>& grid, const std::vector<std::size_t>& which) {
  const auto& paper = paper_table3();
  double s = 0;
  for (std::size_t i : which) {
    for (std::size_t k = 0; k < paper.size(); ++k)
      if (paper[k].r == rows.at(i).r_um) s += row_score(rows[i], grid, paper[k]);
  }
  return which.empty() ? 0.0 : s / static_cast<double>(which.size());
}

std::vector<Reading> candidate_readings() {
  std::vector<Reading> out;
  for (double est : {50e-6, 1e-6})
    for (double np : {1e-6, 50e-6})
      for (int filt : {0, 1})
        for (double pid : {100.0, 150.0, 200.0, 300.0})
          for (bool friction : {true, false})
            for (bool ff : {true, false})
              for (bool reset0 : {false, true}) {
                Reading r;
                r.estimator_period_s = est;
                r.noise_period_s = np;
                r.accel_filter_order = filt;
                r.pid_bandwidth_hz = pid;
                r.friction = friction;
                r.feedforward = ff;
                r.first_reset_at_zero = reset0;
                out.push_back(r);
              }
  return out;
}

CalibrationResult calibrate(const CalibrationConfig& cfg) {
  CalibrationResult res;
  const std::vector<Reading> cands = cfg.candidates.empty() ? candidate_readings() : cfg.candidates;
  const std::vector<double> g1 = cfg.stage1_grid.empty() ? log_grid(5, 800, 8) : cfg.stage1_grid;
  const std::vector<double> g2 = cfg.stage2_grid.empty() ? log_grid(5, 800, 16) : cfg.stage2_grid;
  std::vector<std::size_t> all_rows(cfg.sweep.r_um.size());
  for (std::size_t i = 0; i < all_rows.size(); ++i) all_rows[i] = i;
  auto evaluate = [&](Candidate& c, int seeds, const std::vector<double>& grid, int stage) {
    SweepConfig s = cfg.sweep;
    s.seeds = seeds;
    s.bandwidths_hz = grid;
    s.other_form = false;
    s.steady_window.reset();
    s.run.quiet = true;
    c.rows = run_estimation_sweep(s, c.reading);
    c.grid = grid;
    c.stage = stage;
    c.row_scores.clear();
    for (std::size_t i = 0; i < c.rows.size(); ++i) c.row_scores.push_back(score(c.rows, grid, {i}));
    c.score = score(c.rows, grid, all_rows);
  };
  // Stage 1: every candidate (one sweep each; the sweep runs its (r, seed) jobs on all cores).
  res.candidates.resize(cands.size());
  {
    Progress bar("calibration", static_cast<std::int64_t>(cands.size() + cfg.stage2_count), cfg.sweep.run.quiet);
    for (std::size_t i = 0; i < cands.size(); ++i) {
      res.candidates[i].reading = cands[i];
      evaluate(res.candidates[i], cfg.stage1_seeds, g1, 1);
      bar.tick();
    }
    std::vector<std::size_t> rank(cands.size());
    for (std::size_t i = 0; i < rank.size(); ++i) rank[i] = i;
    std::stable_sort(rank.begin(), rank.end(),
                     [&](std::size_t a, std::size_t b) { return res.candidates[a].score < res.candidates[b].score; });
    // Stage 2: the best again, more seeds, a finer grid.
    for (std::size_t k = 0; k < cfg.stage2_count && k < rank.size(); ++k) {
      evaluate(res.candidates[rank[k]], cfg.stage2_seeds, g2, 2);
      bar.tick();
    }
  }
  res.stage1_seeds = cfg.stage1_seeds;
  res.stage2_seeds = cfg.stage2_seeds;
  res.stage1_points = g1.size();
  res.stage2_points = g2.size();
  std::vector<std::size_t> s2;
  for (std::size_t i = 0; i < res.candidates.size(); ++i)
    if (res.candidates[i].stage == 2) s2.push_back(i);
  if (s2.empty()) throw std::invalid_argument("calibration: no candidate reached stage 2");
  res.chosen = s2.front();
  for (std::size_t i : s2)
    if (res.candidates[i].score < res.candidates[res.chosen].score) res.chosen = i;
  // Leave-one-out: for each row, the candidate with the best score on the other four rows (every
  // candidate, each with the numbers of its last stage), and its numbers on the row left out. The
  // left-out row plays no part in that choice (it did in which candidates reached stage 2, which
  // only gave them more seeds).
  for (std::size_t out = 0; out < all_rows.size(); ++out) {
    std::vector<std::size_t> rest;
    for (std::size_t i : all_rows)
      if (i != out) rest.push_back(i);
    LeaveOneOut l;
    l.r_um = cfg.sweep.r_um[out];
    l.score_without = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < res.candidates.size(); ++i) {
      const Candidate& c = res.candidates[i];
      const double sc = score(c.rows, c.grid, rest);
      if (sc < l.score_without) {
        l.score_without = sc;
        l.chosen = i;
      }
    }
    const Candidate& c = res.candidates[l.chosen];
    const RowResult& row = c.rows[out];
    l.row_score = score(c.rows, c.grid, {out});
    l.rkse_rms_um = row.rkse.rms_um();
    l.sse_rms_um = row.sse.rms_um();
    l.quantizer_rms_um = row.quantizer.rms;
    l.rkse_bw_hz = row.rkse.best_bandwidth_hz(c.grid);
    l.sse_bw_hz = row.sse.best_bandwidth_hz(c.grid);
    res.leave_one_out.push_back(l);
  }
  return res;
}

namespace {
nlohmann::json reading_json(const Reading& x) {
  return {{"name", x.name()},
          {"estimator_period_s", x.estimator_period_s},
          {"noise_period_s", x.noise_period_s},
          {"accel_filter_order", x.accel_filter_order},
          {"pid_bandwidth_hz", x.pid_bandwidth_hz},
          {"friction", x.friction},
          {"feedforward", x.feedforward},
          {"first_reset_at_zero", x.first_reset_at_zero}};
}
nlohmann::json row_json(const RowResult& row, const std::vector<double>& grid) {
  return {{"r_um", row.r_um},
          {"rkse_rms_um", row.rkse.rms_um()},
          {"rkse_bandwidth_hz", row.rkse.best_bandwidth_hz(grid)},
          {"sse_rms_um", row.sse.rms_um()},
          {"sse_bandwidth_hz", row.sse.best_bandwidth_hz(grid)},
          {"quantizer_rms_um", row.quantizer.rms}};
}
}  // namespace

nlohmann::json leave_one_out_json(const CalibrationResult& r) {
  nlohmann::json a = nlohmann::json::array();
  for (const LeaveOneOut& l : r.leave_one_out)
    a.push_back({{"r_um", l.r_um},
                 {"reading", r.candidates[l.chosen].reading.name()},
                 {"score_on_the_other_rows", l.score_without},
                 {"score_on_this_row", l.row_score},
                 {"rkse_rms_um", l.rkse_rms_um},
                 {"sse_rms_um", l.sse_rms_um},
                 {"quantizer_rms_um", l.quantizer_rms_um},
                 {"rkse_bandwidth_hz", l.rkse_bw_hz},
                 {"sse_bandwidth_hz", l.sse_bw_hz}});
  return a;
}

nlohmann::json calibration_json(const CalibrationResult& r) {
  nlohmann::json cands = nlohmann::json::array();
  for (std::size_t i = 0; i < r.candidates.size(); ++i) {
    const Candidate& c = r.candidates[i];
    nlohmann::json rows = nlohmann::json::array();
    for (const RowResult& row : c.rows) rows.push_back(row_json(row, c.grid));
    cands.push_back({{"reading", reading_json(c.reading)},
                     {"stage", c.stage},
                     {"score", report::num(c.score)},
                     {"row_scores", c.row_scores},
                     {"chosen", i == r.chosen},
                     {"rows", rows}});
  }
  return {{"candidates", cands},
          {"chosen", r.candidates.at(r.chosen).reading.name()},
          {"stage1", {{"seeds", r.stage1_seeds}, {"grid_points", r.stage1_points}}},
          {"stage2", {{"seeds", r.stage2_seeds}, {"grid_points", r.stage2_points}}},
          {"leave_one_out", leave_one_out_json(r)},
          {"score", "mean over the five rows of Table III of the mean squared log-ratio of (RKSE, SSE, quantizer RMS, "
                    "RKSE and SSE best bandwidth) to the paper's"}};
}

// ---- the reading file -------------------------------------------------------------------------

namespace {

using nlohmann::json;

[[noreturn]] void bad(const std::string& path, const std::string& key, const std::string& what) {
  throw io::InputError(path + ": key '" + key + "': " + what);
}

double number(const json& t, const std::string& path, const std::string& sec, const char* key, double lo, double hi) {
  const std::string dotted = sec + "." + key;
  if (!t.contains(key)) bad(path, dotted, "missing");
  const json& v = t.at(key);
  if (!v.is_number()) bad(path, dotted, "must be a number");
  const double x = v.get<double>();
  if (!(std::isfinite(x) && x >= lo && x <= hi))
    bad(path, dotted, "= " + v.dump() + ": must be in [" + report::fmt_g(lo) + ", " + report::fmt_g(hi) + "]");
  return x;
}
bool boolean(const json& t, const std::string& path, const std::string& sec, const char* key) {
  const std::string dotted = sec + "." + key;
  if (!t.contains(key)) bad(path, dotted, "missing");
  if (!t.at(key).is_boolean()) bad(path, dotted, "must be true or false");
  return t.at(key).get<bool>();
}

}  // namespace

StoredReading load_reading_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw io::InputError(path + ": cannot open the reading file");
  std::stringstream buf;
  buf << f.rdbuf();
  json j;
  try {
    j = json::parse(buf.str());
  } catch (const json::parse_error& e) {
    // e.byte is the 1-based offset of the error: give its line.
    const std::string text = buf.str();
    const std::size_t at = std::min<std::size_t>(e.byte > 0 ? e.byte - 1 : 0, text.size());
    const long line = 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n');
    throw io::InputError(path + ":" + std::to_string(line) + ": not valid JSON");
  }
  if (!j.is_object() || !j.contains("reading") || !j.at("reading").is_object())
    bad(path, "reading", "missing (an object with the reading's keys)");
  const json& r = j.at("reading");
  static const char* known[] = {"estimator_period_s", "noise_period_s", "accel_filter_order", "pid_bandwidth_hz",
                                "pid_period_s",       "friction",       "feedforward",        "first_reset_at_zero",
                                "accel_clip",         "init_zero",      "rms_window_s",       "max_window_s"};
  for (const auto& [k, v] : r.items())
    if (std::find_if(std::begin(known), std::end(known), [&](const char* n) { return k == n; }) == std::end(known))
      bad(path, "reading." + k, "unknown key");
  StoredReading s;
  Reading& x = s.reading;
  x.estimator_period_s = number(r, path, "reading", "estimator_period_s", 1e-6, 1e-2);
  x.noise_period_s = number(r, path, "reading", "noise_period_s", 1e-6, 1e-2);
  x.accel_filter_order = static_cast<int>(number(r, path, "reading", "accel_filter_order", 0, 2));
  if (x.accel_filter_order != r.at("accel_filter_order").get<double>()) bad(path, "reading.accel_filter_order", "must be 0, 1 or 2");
  x.pid_bandwidth_hz = number(r, path, "reading", "pid_bandwidth_hz", 1, 1e4);
  x.pid_period_s = number(r, path, "reading", "pid_period_s", 1e-6, 1e-2);
  x.friction = boolean(r, path, "reading", "friction");
  x.feedforward = boolean(r, path, "reading", "feedforward");
  x.first_reset_at_zero = boolean(r, path, "reading", "first_reset_at_zero");
  x.accel_clip = boolean(r, path, "reading", "accel_clip");
  x.init_zero = boolean(r, path, "reading", "init_zero");
  for (auto [key, win] : {std::pair<const char*, common::TimeWindow*>{"rms_window_s", &x.rms_window}, {"max_window_s", &x.max_window}}) {
    const std::string dotted = std::string("reading.") + key;
    if (!r.contains(key)) bad(path, dotted, "missing");
    const json& w = r.at(key);
    if (!(w.is_array() && w.size() == 2 && w[0].is_number() && w[1].is_number()))
      bad(path, dotted, "must be [begin, end] in seconds");
    win->begin_s = w[0].get<double>();
    win->end_s = w[1].get<double>();
    if (!(win->begin_s >= 0 && win->end_s > win->begin_s && win->end_s <= 10)) bad(path, dotted, "= " + w.dump() + ": needs 0 <= begin < end <= 10");
  }
  if (j.contains("calibration")) {
    const json& c = j.at("calibration");
    if (c.contains("score") && c.at("score").is_number()) s.score = c.at("score").get<double>();
    if (c.contains("seeds") && c.at("seeds").is_number_integer()) s.seeds = c.at("seeds").get<int>();
    if (c.contains("candidates") && c.at("candidates").is_number_integer()) s.candidates = c.at("candidates").get<std::size_t>();
    if (c.contains("note") && c.at("note").is_string()) s.note = c.at("note").get<std::string>();
    if (c.contains("leave_one_out") && c.at("leave_one_out").is_array()) s.leave_one_out = c.at("leave_one_out");
  }
  return s;
}

void save_reading_file(const std::string& path, const StoredReading& s) {
  const Reading& x = s.reading;
  json j = {{"reading",
             {{"estimator_period_s", x.estimator_period_s},
              {"noise_period_s", x.noise_period_s},
              {"accel_filter_order", x.accel_filter_order},
              {"pid_bandwidth_hz", x.pid_bandwidth_hz},
              {"pid_period_s", x.pid_period_s},
              {"friction", x.friction},
              {"feedforward", x.feedforward},
              {"first_reset_at_zero", x.first_reset_at_zero},
              {"accel_clip", x.accel_clip},
              {"init_zero", x.init_zero},
              {"rms_window_s", {x.rms_window.begin_s, x.rms_window.end_s}},
              {"max_window_s", {x.max_window.begin_s, x.max_window.end_s}}}},
            {"calibration",
             {{"name", x.name()},
              {"score", s.score},
              {"seeds", s.seeds},
              {"candidates", s.candidates},
              {"note", s.note},
              {"leave_one_out", s.leave_one_out},
              {"what", "the Section V.C reading with the lowest mean squared log-ratio to Table III over its five rows "
                       "(RKSE, SSE, quantizer RMS, RKSE and SSE best bandwidth); docs/reproduction.md, \"The reading\""}}}};
  report::write_file(path, j.dump(2) + "\n");
}

}  // namespace rkse::studies
