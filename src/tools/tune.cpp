#include "rkse/tools/tune.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "rkse/design/errors.hpp"
#include "rkse/design/guard.hpp"
#include "rkse/io/errors.hpp"
#include "rkse/io/format.hpp"
#include "rkse/kalman_estimator.hpp"
#include "rkse/sensor_guard.hpp"

namespace rkse::tools {

namespace {

using nlohmann::json;
constexpr double kPi = 3.14159265358979323846;

// The rows rkse tune sets: those with one tuned setting that has a grid here.
bool has_grid(const std::string& setting) {
  return setting == "bandwidth_hz" || setting == "pll_bandwidth_hz" || setting == "accel_noise_psd";
}

// The row's default of a setting, for the tie break.
double default_value(const estimators::Kind& k, const std::string& setting) {
  return std::get<double>(estimators::setting_value(estimators::defaults(k), setting));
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
  const estimators::Kind* k = estimators::find(estimator);
  if (!k || !k->on(estimators::kReplay) || k->edge || k->tuned.size() != 1 || !has_grid(k->tuned[0])) return nullptr;
  return k->tuned[0].c_str();
}

std::string tuned_estimators() {
  std::string s;
  for (const std::string& n : estimators::name_list(estimators::kReplay))
    if (tuned_setting(n)) s += (s.empty() ? "" : "|") + n;
  return s;
}

std::vector<ConsistentInterval> leave_one_out_intervals(const LoadedLog& log) {
  const std::size_t n = log.rows.size();
  const double delta = log.scales.resolution_um, ky = log.scales.ky, h = log.scales.step_s;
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
  const estimators::Kind& kind = replay_kind(o.replay);
  for (double value : grid_for(setting, log.scales.step_s, sigma, std::max(2, o.points))) {
    TunePoint p;
    p.value = value;
    ReplayOptions opt = o.replay;
    opt.settings.emplace_back(setting, estimators::Value(value));
    try {
      estimators::AnyEstimator<double> est = make_replay_estimator(opt, replay_settings(opt), log.scales, log.start);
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
  const double def = default_value(kind, setting);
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

}  // namespace rkse::tools
