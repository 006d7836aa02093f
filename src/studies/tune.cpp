#include "rkse/studies/tune.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "rkse/design/errors.hpp"
#include "rkse/design/guard.hpp"
#include "rkse/io/atomic_file.hpp"
#include "rkse/io/errors.hpp"
#include "rkse/io/format.hpp"
#include "rkse/kalman_estimator.hpp"
#include "rkse/sensor_guard.hpp"
#include "rkse/studies/progress.hpp"

namespace rkse::studies {

namespace {

using nlohmann::json;
constexpr double kPi = 3.14159265358979323846;

// The tunable estimators and their setting (the replay's names), in one place.
struct Tunable {
  const char* estimator;
  const char* setting;
};
constexpr Tunable kTunable[] = {
    {"sse", "bandwidth_hz"}, {"rkse", "bandwidth_hz"}, {"kkf", "accel_noise_psd"}, {"pll", "pll_bandwidth_hz"}};

// The replay's default of a setting, for the tie break.
double default_value(const std::string& setting) {
  const ReplayOptions d;
  if (setting == "bandwidth_hz") return d.spec.bandwidth_hz;
  if (setting == "pll_bandwidth_hz") return d.pll.bandwidth_hz;
  return d.kalman.accel_noise_psd_m2ps3;
}

void set_value(ReplayOptions& o, const std::string& setting, double v) {
  if (setting == "bandwidth_hz") o.spec.bandwidth_hz = v;
  else if (setting == "pll_bandwidth_hz") o.pll.bandwidth_hz = v;
  else o.kalman.accel_noise_psd_m2ps3 = v;
}

std::vector<double> log_points(double lo, double hi, int n) {
  std::vector<double> v;
  for (int i = 0; i < n; ++i) v.push_back(lo * std::pow(hi / lo, n > 1 ? static_cast<double>(i) / (n - 1) : 0.0));
  return v;
}

// The grid of a setting for a log: bandwidths from 1 Hz to a tenth of the sample rate (the pll:
// to its design limit k_p h < 1); the kkf's density 1e-6 .. 1e4 times that of the log's noise.
std::vector<double> grid_for(const std::string& setting, double h, double sigma_mps2, int n) {
  if (setting == "bandwidth_hz") return log_points(1, 0.1 / h, n);
  if (setting == "pll_bandwidth_hz") return log_points(1, 0.99 / (4 * kPi * h), n);
  const double q0 = std::max(sigma_mps2 * sigma_mps2 * h, 1e-14);
  return log_points(1e-6 * q0, 1e4 * q0, n);
}

// The first rows' accelerometer noise (the replay's estimate).
double log_noise(const std::vector<io::Sample>& rows) {
  return estimate_accel_noise(std::vector<io::Sample>(rows.begin(), rows.begin() + static_cast<std::ptrdiff_t>(
                                                                       std::min(rows.size(), kNoiseRows))))
      .sigma_mps2;
}

}  // namespace

const char* tuned_setting(const std::string& estimator) {
  for (const Tunable& t : kTunable)
    if (estimator == t.estimator) return t.setting;
  return nullptr;
}

std::string tuned_estimators() {
  std::string s;
  for (const Tunable& t : kTunable) s += (s.empty() ? "" : "|") + std::string(t.estimator);
  return s;
}

std::vector<ConsistentInterval> leave_one_out_intervals(const LoadedLog& log) {
  const std::size_t n = log.rows.size();
  const double delta = log.spec.resolution_um, ky = log.spec.ky, h = log.spec.step_s;
  std::vector<ConsistentInterval> out(n);
  if (n < 3) return out;
  // The guard's interval (docs/estimators.md "Sensor faults"), forward and backward in time: its
  // reference predictor and bounds for the log's noise; the range and dropout checks off (the
  // interval is all that is wanted here).
  design::GuardSpec gs;
  gs.accel_noise_mps2 = log_noise(log.rows);
  gs.accel_range_mps2 = 0;
  gs.dropout_check = false;
  gs.edge_allowance_um = 0;  // the cells themselves: the tightest box (a reference, not a fault test)
  std::vector<double> lf(n), uf(n), lb(n), ub(n), ev(n), v(n);
  for (int pass = 0; pass < 2; ++pass) {
    design::GuardSpec g = gs;
    if (pass == 0) {  // the start as the replay's; the end's velocity is not known: the backward check waits to settle
      const double z = design::normal_two_sided_quantile(g.false_alarm_probability);
      g.initial_v_error_mps = std::fabs(log.start.initial_v_mps - log.start.log_v_mps) + z * log.start.log_v_std_mps;
    }
    const design::GuardDesign gd = design::design_guard(g, delta, h, ky);
    SensorGuard<Kkf<double>, double> guard(Kkf<double>(design::guard_reference(g, delta, h, ky).coeffs), gd.config);
    auto at = [&](std::size_t i) { return pass == 0 ? i : n - 1 - i; };
    const io::Sample& s0 = log.rows[at(0)];
    guard.init(s0.count, s0.a_m_mps2, pass == 0 ? log.start.initial_y_um - s0.y_q_um : 0.0, pass == 0 ? log.start.initial_v_mps : 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t k = at(i);
      if (i > 0) guard.step(log.rows[k].count, log.rows[k].a_m_mps2, std::fabs(log.rows[k].t_s - log.rows[at(i - 1)].t_s));
      (pass == 0 ? lf : lb)[k] = guard.lower_bound_um();
      (pass == 0 ? uf : ub)[k] = guard.upper_bound_um();
      if (pass == 0) {
        ev[k] = guard.velocity_error_bound_mps();
        v[k] = guard.reference_v_mps();
      }
    }
  }
  // For y(k): the forward interval at k-1 and the backward one at k+1, each moved one period with
  // the reference's velocity (widened by its bound), intersected: every reading but c(k).
  for (std::size_t k = 1; k + 1 < n; ++k) {
    const double h1 = log.rows[k].t_s - log.rows[k - 1].t_s, h2 = log.rows[k + 1].t_s - log.rows[k].t_s;
    const double d1 = ky * (v[k - 1] * h1 + 0.5 * log.rows[k - 1].a_m_mps2 * h1 * h1);
    const double d2 = ky * (v[k] * h2 + 0.5 * log.rows[k].a_m_mps2 * h2 * h2);
    const double e1 = ky * h1 * ev[k - 1], e2 = ky * h2 * ev[k];
    const double f_lo = lf[k - 1] + d1 - e1, f_hi = uf[k - 1] + d1 + e1, b_lo = lb[k + 1] - d2 - e2, b_hi = ub[k + 1] - d2 + e2;
    double lo = std::max(f_lo, b_lo), hi = std::min(f_hi, b_hi);
    if (!(lo <= hi)) {  // the two disagree (a fault, or a bound exceeded): their hull
      lo = std::min(f_lo, b_lo);
      hi = std::max(f_hi, b_hi);
    }
    out[k] = {0.5 * (lo + hi), 0.5 * (hi - lo)};
  }
  return out;
}

TuneResult tune(const TuneOptions& o, const LoadedLog& log) {
  const char* setting = tuned_setting(o.replay.estimator);
  if (setting == nullptr)
    throw io::InputError("--estimator: '" + o.replay.estimator + "' is not one rkse tune sets (" + tuned_estimators() + ")");
  const std::size_t n = log.rows.size();
  const std::size_t k0 = std::max<std::size_t>(1, static_cast<std::size_t>(o.warm_up_fraction * static_cast<double>(n)));
  if (n < 3 || k0 + 2 > n) throw io::InputError("--input: " + std::to_string(n) + " rows: too few to tune on");
  TuneResult r;
  r.estimator = o.replay.estimator;
  r.setting = setting;
  r.has_truth = log.start.has_truth && o.use_truth;
  r.criterion = r.has_truth ? "truth_rms_um" : "leave_one_out_rms_um";
  r.rows = n;
  const std::size_t k1 = n - 1;  // the last row has no reading after it
  r.scored_rows = k1 - k0;
  const std::vector<ConsistentInterval> box = r.has_truth ? std::vector<ConsistentInterval>() : leave_one_out_intervals(log);
  const double sigma = log_noise(log.rows);
  for (double value : grid_for(setting, log.spec.step_s, sigma, std::max(2, o.points))) {
    TunePoint p;
    p.value = value;
    ReplayOptions opt = o.replay;
    set_value(opt, setting, value);
    design::KinematicSpec spec = log.spec;  // the log's reading, the kinematic estimators' setting
    spec.bandwidth_hz = opt.spec.bandwidth_hz;
    try {
      estimators::AnyEstimator<double> est = make_replay_estimator(opt, spec, log.start);
      const io::Sample& s0 = log.rows[0];
      est.init(s0.count, s0.a_m_mps2, log.start.initial_y_um - s0.y_q_um, log.start.initial_v_mps);
      double se_truth = 0, se_box = 0;
      for (std::size_t k = 1; k < k1; ++k) {
        const io::Sample& s = log.rows[k];
        est.step(s.count, s.a_m_mps2, s.t_s - log.rows[k - 1].t_s);
        if (k < k0) continue;
        const double y = est.y_um();
        if (log.start.has_truth) se_truth += (y - s.y_true_um) * (y - s.y_true_um);
        if (!box.empty()) se_box += (y - box[k].mid_um) * (y - box[k].mid_um) + box[k].half_um * box[k].half_um / 3;
      }
      const double m = static_cast<double>(r.scored_rows);
      p.truth_rms_um = std::sqrt(se_truth / m);
      p.score = r.has_truth ? p.truth_rms_um : std::sqrt(se_box / m);
      p.valid = std::isfinite(p.score);
    } catch (const design::DesignError&) {
      p.valid = false;  // beyond this estimator's design at this rate
    }
    r.grid.push_back(p);
  }
  // The smallest score; an exact tie (no information) goes to the value nearest the replay's default.
  double best = std::numeric_limits<double>::infinity();
  for (const TunePoint& p : r.grid)
    if (p.valid) best = std::min(best, p.score);
  if (!std::isfinite(best)) throw io::InputError("--estimator: no setting of the grid could be designed for this log");
  const double def = default_value(setting);
  double pick_dist = std::numeric_limits<double>::infinity();
  for (const TunePoint& p : r.grid) {
    if (!p.valid || p.score > best) continue;
    const double d = std::fabs(std::log(p.value / def));
    if (d < pick_dist) {
      pick_dist = d;
      r.value = p.value;
      r.score = p.score;
    }
  }
  return r;
}

json tune_json(const TuneResult& r) {
  json j;
  j["estimator"] = r.estimator;
  j["setting"] = {{r.setting, r.value}};
  j["criterion"] = r.criterion;
  j["score"] = r.score;
  json g = json::array();
  for (const TunePoint& p : r.grid) g.push_back({{"value", p.value}, {"score", p.valid ? json(p.score) : json(nullptr)}});
  j["grid"] = g;
  return j;
}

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
      const bool paper = e.size() > 6 && e.compare(e.size() - 6, 6, "_paper") == 0;
      o.replay.estimator = paper ? e.substr(0, e.size() - 6) : e;
      if (paper) o.replay.spec.form = DiscreteForm::paper;
      o.replay.spec.resolution_um = s.encoder.resolution_um;
      std::istringstream in(csv);
      const LoadedLog log = load_log(o.replay, in, l.name);
      o.use_truth = false;  // the criterion as on a log without a truth column
      const TuneResult t = tune(o, log);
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
