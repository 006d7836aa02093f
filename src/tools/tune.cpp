#include "rkse/tools/tune.hpp"
#include "rkse/constants.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "rkse/design/errors.hpp"
#include "rkse/design/names.hpp"
#include "rkse/io/errors.hpp"
#include "rkse/io/format.hpp"

namespace rkse::tools {

namespace {

using nlohmann::json;
using estimators::Value;
constexpr int kRefinePoints = 4;           // between the best coarse point and each neighbour
constexpr double kFlatFraction = 0.01;     // a criterion that moves less than this over the grid is flat
constexpr std::uint64_t kMinTransitions = 10;  // fewer count changes: the log shows no motion to tune on

std::vector<double> log_points(double lo, double hi, int n) {
  std::vector<double> v;
  for (int i = 0; i < n; ++i) v.push_back(lo * std::pow(hi / lo, n > 1 ? static_cast<double>(i) / (n - 1) : 0.0));
  return v;
}

// What a tuned setting's grid is made from: the period, the log's white accelerometer noise, and
// the values the other settings have at this point (bias_bandwidth_hz is a fraction of f_n).
struct GridContext {
  double step_s = 0, white_psd = 0;
  const estimators::Settings* current = nullptr;
  int points = 16;
};

// The grid of each setting rkse tune sets (the registry's rows name them in Kind::tuned). A
// continuous one is log-spaced and refined around its best point; the others are listed.
struct GridRule {
  const char* setting;
  bool continuous;
  std::vector<Value> (*values)(const GridContext&);
};
std::vector<Value> as_values(const std::vector<double>& v) { return {v.begin(), v.end()}; }
const GridRule kGrids[] = {
    // Bandwidths from 1 Hz to a tenth of the sample rate (the pll: its design limit k_p h < 1; the
    // diff's corner: below Nyquist).
    {"bandwidth_hz", true, [](const GridContext& c) { return as_values(log_points(1, 0.1 / c.step_s, c.points)); }},
    {"pll_bandwidth_hz", true, [](const GridContext& c) { return as_values(log_points(1, 0.99 / (4 * kPi * c.step_s), c.points)); }},
    {"diff_cutoff_hz", true, [](const GridContext& c) { return as_values(log_points(1, 0.45 / c.step_s, c.points)); }},
    // The density 1e-3 .. 1e6 times that of the white part (a coloured error wants more).
    {"accel_noise_psd", true,
     [](const GridContext& c) {
       const double q0 = std::max(c.white_psd, 1e-14);
       return as_values(log_points(1e-3 * q0, 1e6 * q0, c.points + c.points / 2));
     }},
    // The bias pole as a fraction of f_n; the bias walk over eight decades.
    {"bias_bandwidth_hz", false,
     [](const GridContext& c) {
       std::vector<Value> v;
       for (double r : {0.02, 0.05, 0.1, 0.2, 0.5}) v.emplace_back(r * c.current->bandwidth_hz);
       return v;
     }},
    {"bias_walk_psd", false, [](const GridContext&) { return as_values(log_points(1e-8, 1e0, 5)); }},
    {"input_hold", false,
     [](const GridContext&) {
       std::vector<Value> v;
       for (const std::string& n : design::choice_names(design::kInputHoldNames)) v.emplace_back(n);
       return v;
     }},
};
const GridRule* grid_rule(const std::string& setting) {
  for (const GridRule& g : kGrids)
    if (setting == g.setting) return &g;
  return nullptr;
}

// Scores one setting on a log with its truth: the RMS of the position (or, for diff, whose
// position is the reading, of the velocity) after the warm-up.
double truth_rms(const estimators::AnyEstimator<double>& proto, const LoadedLog& log, std::size_t k0, bool velocity) {
  estimators::AnyEstimator<double> est = proto;
  const std::size_t n = log.rows.size();
  const io::Sample& s0 = log.rows[0];
  est.init(s0.count, s0.a_m_mps2, log.start.initial_y_um - s0.y_q_um, log.start.initial_v_mps);
  double se = 0;
  for (std::size_t k = 1; k < n; ++k) {
    const io::Sample& s = log.rows[k];
    est.step(s.count, s.a_m_mps2, s.t_s - log.rows[k - 1].t_s, s.t_s - s.t_edge_s);
    if (k < k0) continue;
    const double e = velocity ? est.v_mps() - s.v_true_mps : est.y_um() - s.y_true_um;
    se += e * e;
  }
  return std::sqrt(se / static_cast<double>(n - k0));
}

// The value of setting `name` in the row's settings, as JSON.
json to_json(const Value& v) {
  return std::visit([](const auto& x) { return json(x); }, v);
}

// Distance of a point from the row's defaults (the tie break): log ratio of the continuous
// settings, 1 for another choice.
double distance_from_default(const TunePoint& p, const estimators::Settings& d) {
  double dist = 0;
  for (const auto& [name, v] : p.setting) {
    const Value dv = estimators::setting_value(d, name);
    if (const double* x = std::get_if<double>(&v)) dist += std::fabs(std::log(*x / std::get<double>(dv)));
    else dist += v == dv ? 0.0 : 1.0;
  }
  return dist;
}

}  // namespace

double score_on_truth(const estimators::AnyEstimator<double>& est, const LoadedLog& log, const TuneOptions& o) {
  const std::size_t n = log.rows.size();
  const std::size_t k0 = std::max<std::size_t>(1, static_cast<std::size_t>(o.warm_up_fraction * static_cast<double>(n)));
  return truth_rms(est, log, k0, est.kind().family == estimators::Family::diff);
}

std::vector<std::string> tuned_estimators() {
  std::vector<std::string> v;
  for (const estimators::Kind& k : estimators::kinds())
    if (k.on(estimators::kReplay) && !k.tuned.empty()) v.emplace_back(k.name);
  return v;
}

TuneResult tune(const TuneOptions& o, const LoadedLog& log) {
  const estimators::Kind& kind = replay_kind(o.replay);
  if (kind.tuned.empty())
    throw io::InputError(option_label(o.replay, "estimator") + ": '" + o.replay.estimator +
                         "' is not one rkse tune sets (" + [] {
                           std::string s;
                           for (const std::string& n : tuned_estimators()) s += (s.empty() ? "" : ", ") + n;
                           return s;
                         }() + ")");
  // The tuned settings the user did not give (a setting given is held fixed).
  std::vector<std::string> tuned;
  for (const std::string& s : kind.tuned) {
    bool given = false;
    for (const auto& g : o.replay.settings) {
      const estimators::SettingInfo* info = estimators::find_setting(g.first);
      given = given || g.first == s || (info && info->alias_of && s == info->alias_of);
    }
    if (!given) tuned.push_back(s);
  }
  if (tuned.empty())
    throw io::InputError(option_label(o.replay, tuned_estimators().empty() ? "estimator" : kind.tuned.front()) +
                         ": every setting rkse tune chooses for " + o.replay.estimator + " is given; nothing to tune");
  const std::size_t n = log.rows.size();
  const std::size_t k0 = std::max<std::size_t>(1, static_cast<std::size_t>(o.warm_up_fraction * static_cast<double>(n)));
  if (n < 64 || k0 + 16 > n) throw io::InputError("--input: " + std::to_string(n) + " rows: too few to tune on (at least 64)");
  const bool velocity = kind.family == estimators::Family::diff;  // its position is the reading
  TuneResult r;
  r.estimator = o.replay.estimator;
  r.tuned = tuned;
  r.has_truth = log.start.has_truth && o.use_truth && (!velocity || log.start.has_v_truth);
  r.criterion = std::string(r.has_truth ? "truth_rms_" : "surrogate_rms_") + (velocity ? "v_mps" : "um");
  r.rows = n;
  r.scored_rows = n - k0;
  // Without the truth: the surrogates of the log's twin, each read as the replay reads a log.
  std::vector<LoadedLog> surrogates;
  double white_psd = 0;
  if (!r.has_truth) {
    const LogTwin twin = identify_twin(log);
    r.accel = twin.accel;
    white_psd = twin.accel.white_std_mps2 * twin.accel.white_std_mps2 * twin.step_s;
    const double edge_res = kind.edge ? replay_settings(o.replay).edge_resolution_s : -1.0;
    for (int i = 0; i < std::max(1, o.surrogates); ++i)
      surrogates.push_back(load_rows(o.replay, surrogate_log(twin, o.seed, static_cast<std::uint64_t>(i), edge_res), true, true));
  } else {
    const AccelNoise noise = estimate_accel_noise(log.rows, false);
    white_psd = noise.sigma_mps2 * noise.sigma_mps2 * log.scales.step_s;
  }
  const bool truth_column = log.start.has_truth && (!velocity || log.start.has_v_truth);
  // One point: its settings over the fixed ones, scored.
  auto evaluate = [&](const std::vector<std::pair<std::string, Value>>& values) {
    TunePoint p;
    p.setting = values;
    ReplayOptions opt = o.replay;
    for (const auto& v : values) opt.settings.push_back(v);
    try {
      const estimators::AnyEstimator<double> est = make_replay_estimator(opt, replay_settings(opt), log.scales, log.start);
      if (truth_column) p.truth_rms = truth_rms(est, log, k0, velocity);
      if (r.has_truth) {
        p.score = p.truth_rms;
      } else {
        double s1 = 0, s2 = 0;
        for (const LoadedLog& s : surrogates) {
          const double x = truth_rms(make_replay_estimator(opt, replay_settings(opt), s.scales, s.start), s, k0, velocity);
          s1 += x;
          s2 += x * x;
        }
        const double m = static_cast<double>(surrogates.size());
        p.score = s1 / m;
        p.spread = std::sqrt(std::max(0.0, s2 / m - p.score * p.score));
      }
      p.valid = std::isfinite(p.score);
    } catch (const design::DesignError&) {
      p.valid = false;  // beyond this estimator's design at this rate
    } catch (const io::InputError&) {
      p.valid = false;
    }
    return p;
  };
  // The grid: the first tuned setting's values, each with every value of the second.
  const estimators::Settings defaults = replay_settings(o.replay);
  GridContext ctx;
  ctx.step_s = log.scales.step_s;
  ctx.white_psd = white_psd;
  ctx.points = std::max(2, o.points);
  const GridRule* first = grid_rule(tuned[0]);
  const GridRule* second = tuned.size() > 1 ? grid_rule(tuned[1]) : nullptr;
  if (!first || (tuned.size() > 1 && !second) || tuned.size() > 2)
    throw io::InputError("--estimator: rkse tune has no grid for the settings of " + o.replay.estimator);
  ctx.current = &defaults;
  const std::vector<Value> primary = first->values(ctx);
  auto sweep_second = [&](const Value& v1) {
    std::vector<TunePoint> pts;
    estimators::Settings cur = defaults;
    estimators::find_setting(tuned[0])->set(cur, v1);
    GridContext c2 = ctx;
    c2.current = &cur;
    if (!second) {
      pts.push_back(evaluate({{tuned[0], v1}}));
    } else {
      for (const Value& v2 : second->values(c2)) pts.push_back(evaluate({{tuned[0], v1}, {tuned[1], v2}}));
    }
    return pts;
  };
  for (const Value& v1 : primary)
    for (TunePoint& p : sweep_second(v1)) r.grid.push_back(std::move(p));
  auto best_of = [&](const std::vector<TunePoint>& pts) -> const TunePoint* {
    const TunePoint* b = nullptr;
    for (const TunePoint& p : pts) {
      if (!p.valid) continue;
      if (!b || p.score < b->score || (p.score == b->score && distance_from_default(p, defaults) < distance_from_default(*b, defaults)))
        b = &p;
    }
    return b;
  };
  const TunePoint* coarse = best_of(r.grid);
  if (!coarse) throw io::InputError("--estimator: no setting of the grid could be designed for this log");
  // Refinement of a continuous first setting between the best coarse value and its neighbours.
  const double v_best = first->continuous ? std::get<double>(coarse->setting[0].second) : 0.0;
  const auto pos = std::find_if(primary.begin(), primary.end(), [&](const Value& v) { return v == coarse->setting[0].second; });
  const bool at_edge = first->continuous && (pos == primary.begin() || pos + 1 == primary.end());
  if (first->continuous && primary.size() > 1) {
    const double step = std::pow(std::get<double>(primary.back()) / std::get<double>(primary.front()),
                                 1.0 / static_cast<double>(primary.size() - 1));
    std::vector<std::pair<std::string, Value>> fixed_second;
    if (second) fixed_second.push_back(coarse->setting[1]);
    for (int side : {-1, 1})
      for (int i = 1; i <= kRefinePoints; ++i) {
        const double v = v_best * std::pow(step, side * static_cast<double>(i) / (kRefinePoints + 1));
        if (v < std::get<double>(primary.front()) || v > std::get<double>(primary.back())) continue;
        std::vector<std::pair<std::string, Value>> values{{tuned[0], Value(v)}};
        values.insert(values.end(), fixed_second.begin(), fixed_second.end());
        r.grid.push_back(evaluate(values));
      }
  }
  const TunePoint* best = best_of(r.grid);
  r.setting = best->setting;
  r.score = best->score;
  // Whether the log decided it (docs/estimators.md "Tuning"): the stage moved, the criterion is not
  // flat, the choice is not the grid's edge.
  double lo = std::numeric_limits<double>::infinity(), hi = 0;
  for (const TunePoint& p : r.grid)
    if (p.valid) {
      lo = std::min(lo, p.score);
      hi = std::max(hi, p.score);
    }
  std::uint64_t transitions = 0;
  for (std::size_t k = 1; k < n; ++k) transitions += log.rows[k].count != log.rows[k - 1].count;
  auto label = [&](const std::string& s) { return option_label(o.replay, s); };
  if (transitions < kMinTransitions) {
    r.decided = false;
    r.reason = "the encoder changed count " + std::to_string(transitions) +
               " times: the log does not show enough motion to tune on (a stage at rest?)";
  } else if (hi - lo <= kFlatFraction * lo) {
    r.decided = false;
    r.reason = "the criterion is flat: every setting of the grid scores within " + std::to_string(static_cast<int>(kFlatFraction * 100)) +
               " % of the best";
  } else if (at_edge) {
    r.decided = false;
    r.reason = label(tuned[0]) + " is at the edge of its grid (" + io::format_double(std::get<double>(primary.front())) + " - " +
               io::format_double(std::get<double>(primary.back())) + ")";
  }
  return r;
}

json tune_json(const TuneResult& r) {
  json j;
  j["estimator"] = r.estimator;
  json s = json::object();
  for (const auto& [name, v] : r.setting) s[name] = to_json(v);
  j["setting"] = s;
  j["criterion"] = r.criterion;
  j["score"] = r.score;
  j["decided"] = r.decided;
  j["reason"] = r.decided ? json(nullptr) : json(r.reason);
  j["rows"] = r.rows;
  j["scored_rows"] = r.scored_rows;
  if (r.accel) {
    const AccelErrorModel& m = *r.accel;
    j["accelerometer"] = {{"white_std_mps2", m.white_std_mps2}, {"adc_step_mps2", m.adc_step_mps2},
                          {"lag_s", m.lag_s},                   {"scale_error", m.scale_error},
                          {"bias_mps2", m.bias_mps2},           {"seen_band_hz", m.band_hz},
                          {"noise_std_mps2", m.noise_std_mps2()}};
  }
  json g = json::array();
  for (const TunePoint& p : r.grid) {
    json ps = json::object();
    for (const auto& [name, v] : p.setting) ps[name] = to_json(v);
    g.push_back({{"setting", ps}, {"score", p.valid ? json(p.score) : json(nullptr)}, {"spread", p.spread}});
  }
  j["grid"] = g;
  return j;
}

void apply_tuned(const TuneResult& r, ReplayOptions& o) {
  for (const auto& v : r.setting) o.settings.push_back(v);
}

}  // namespace rkse::tools
