#include "rkse/design/guard.hpp"
#include "rkse/constants.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "rkse/design/errors.hpp"
#include "float_fields.hpp"

namespace rkse::design {

namespace {

constexpr std::size_t kMaxResponse = std::size_t{1} << 22;  // samples
constexpr std::size_t kQuietRun = 64;                       // a response has decayed after this many tiny values
constexpr double kSettle = 1e-3;                            // suspend_samples: the start's bound down to 1e-3
constexpr int kMaxDropoutRun = 100000;
constexpr double kMinReferenceHz = 10;                      // the reference predictor's lowest bandwidth


// The values sample(0), sample(1), ... until the last kQuietRun of them are below 1e-12 of
// max(peak, scale) (scale: the response's natural size, so that an identically zero or rounding-
// level response stops at once).
// The values sample(0), sample(1), ... until the last kQuietRun of them stay within 1e-12 of
// max(peak, scale) of the last one (scale: the response's natural size, so that an identically
// zero or rounding-level response stops at once). `tail` is that last value: 0 for a response that
// decays, the steady value of one that settles elsewhere (the paper form's velocity error for a
// constant velocity); it is subtracted from the values returned.
template <class F>
std::vector<double> response(F&& sample, double scale, double* tail = nullptr) {
  std::vector<double> r;
  double peak = 0;
  std::size_t still = 0;
  for (std::size_t i = 0; i < kMaxResponse; ++i) {
    const double x = sample(i);
    if (!std::isfinite(x)) throw DesignError("estimator", "its impulse response is not finite (unstable)");
    peak = std::max(peak, std::fabs(x));
    const double tol = 1e-12 * std::max(peak, scale);
    still = !r.empty() && std::fabs(x - r.back()) <= tol ? still + 1 : 0;
    r.push_back(x);
    const bool settled = still >= kQuietRun && i >= 2 * kQuietRun;
    if (settled && (tail != nullptr || std::fabs(x) <= 1e3 * tol)) {
      const double t = tail != nullptr && std::fabs(x) > 1e3 * tol ? x : 0.0;
      if (tail != nullptr) *tail = t;
      r.resize(r.size() - still);
      for (double& v : r) v -= t;
      return r;
    }
  }
  throw DesignError("estimator", "its impulse response has not decayed after " + std::to_string(kMaxResponse) + " samples");
}

double l1(const std::vector<double>& r) {
  double s = 0;
  for (double x : r) s += std::fabs(x);
  return s;
}
double l2(const std::vector<double>& r) {
  double s = 0;
  for (double x : r) s += x * x;
  return std::sqrt(s);
}

// The velocity's responses of a linear estimator (m/s), stepped from rest with the core object:
//   count:  to one count for one sample (index: samples after it)            per count
//   accel:  to a_m = 1 m/s^2 for one sample                                  per m/s^2
//   motion: the velocity *error* after a true acceleration of 1 m/s^2 over one period [t_0, t_1),
//           seen through the encoder exactly (a resolution of k_y h^2 / 2 makes the positions
//           k_y h^2 (k - 1/2) whole counts) and the accelerometer                per m/s^2
//   kick_v, kick_y: after an initial velocity error of 1 m/s, position error of 1 um
struct Responses {
  std::vector<double> count, accel, motion, kick_v, kick_y;
  double motion_tail = 0;  // the motion response's steady value: an error proportional to the velocity h
};

template <class Make>
Responses responses(Make make, double delta, double h, double ky) {
  Responses r;
  {
    auto e = make(delta);
    e.init(0, 0.0);
    r.count = response([&](std::size_t i) { e.step(i == 0 ? 1 : 0, 0.0); return static_cast<double>(e.v_mps()); },
                       delta / (ky * h));
  }
  {
    auto e = make(delta);
    e.init(0, 0.0);
    r.accel = response([&](std::size_t i) { e.step(0, i == 0 ? 1.0 : 0.0); return static_cast<double>(e.v_mps()); }, h);
  }
  {
    auto e = make(0.5 * ky * h * h);
    e.init(0, 1.0);  // the pulse: a_m(t_0) = 1, held over the first period
    r.motion = response(
        [&](std::size_t i) {
          if (i == 0) return 0.0;  // at t_0 the pulse has not acted yet
          e.step(static_cast<Count>(2 * i - 1), 0.0);
          return static_cast<double>(e.v_mps()) - h;
        },
        h, &r.motion_tail);
  }
  // From an initial error (y0 um, v0 m/s), no input: the velocity's decay.
  const auto kick = [&](double y0_um, double v0_mps, double scale) {
    auto e = make(delta);
    e.init(0, 0.0, y0_um, v0_mps);
    return response(
        [&](std::size_t i) {
          if (i > 0) e.step(0, 0.0);
          return static_cast<double>(e.v_mps());
        },
        scale);
  };
  r.kick_v = kick(0.0, 1.0, 1.0);
  r.kick_y = kick(1.0, 0.0, 1.0 / (ky * h));
  return r;
}

// Envelopes C rho^i >= |r[i]|. For a given rho, log C = max_i (log|r[i]| - x_i log rho) over the
// points (x_i, log|r[i]|), and only their upper convex hull can attain it: computed once, it
// makes each evaluation short. log C is convex in log rho, and so is -log(1 - rho).
using Hull = std::vector<std::pair<double, double>>;
Hull upper_hull(const std::vector<double>& r, std::size_t first, double shift) {
  Hull hull;
  for (std::size_t i = first; i < r.size(); ++i) {
    if (r[i] == 0) continue;
    const std::pair<double, double> p{static_cast<double>(i) + shift, std::log(std::fabs(r[i]))};
    while (hull.size() >= 2) {
      const auto& a = hull[hull.size() - 2];
      const auto& b = hull.back();
      // b is not above the segment a-p: drop it
      if ((b.second - a.second) * (p.first - a.first) <= (p.second - a.second) * (b.first - a.first)) hull.pop_back();
      else break;
    }
    hull.push_back(p);
  }
  return hull;
}
double log_c(const Hull& hull, double log_rho) {  // -inf for an all-zero response
  double m = -std::numeric_limits<double>::infinity();
  for (const auto& p : hull) m = std::max(m, p.second - p.first * log_rho);
  return m;
}
double c_of(double lc) { return std::isfinite(lc) ? std::exp(lc) * (1 + 1e-12) : 0.0; }  // rounding: stay above

// The minimum of cost(u) over u = log(-log rho), rho from 1 - 7e-13 down to 1e-13: a grid,
// refined by golden section around its best point.
template <class F>
double minimise_over_poles(F&& cost) {
  double bu = 0, bc = std::numeric_limits<double>::infinity();
  for (double u = -28; u <= 3.4; u += 0.1) {
    const double c = cost(u);
    if (c < bc) {
      bc = c;
      bu = u;
    }
  }
  double a = bu - 0.1, b = bu + 0.1;
  const double g = 0.5 * (std::sqrt(5.0) - 1);
  for (int it = 0; it < 80; ++it) {
    const double x1 = b - g * (b - a), x2 = a + g * (b - a);
    if (cost(x1) <= cost(x2)) b = x2;
    else a = x1;
  }
  return cost(a) <= bc ? a : bu;
}
double log_rho_of(double u) { return -std::exp(u); }
double one_minus_rho(double u) { return -std::expm1(-std::exp(u)); }  // without cancellation

// One rho for several responses, C_k rho^(i + shift_k) >= |r_k[i]|, minimising sum_k C_k / (1 - rho)
// (the bound of the responses' sums over a constant input).
struct Envelope {
  double rho = 0;
  std::vector<double> c;
};
Envelope envelope(const std::vector<const std::vector<double>*>& rs, const std::vector<int>& shift) {
  Envelope best;
  best.c.assign(rs.size(), 0.0);
  std::vector<Hull> hulls;
  bool any = false;
  for (std::size_t k = 0; k < rs.size(); ++k) {
    hulls.push_back(upper_hull(*rs[k], 0, shift[k]));
    any = any || !hulls.back().empty();
  }
  if (!any) return best;
  auto cost = [&](double u) {  // log(sum_k C_k / (1 - rho)) in logs: C is astronomic for a small rho
    double top = -std::numeric_limits<double>::infinity();
    std::vector<double> lc(rs.size());
    for (std::size_t k = 0; k < rs.size(); ++k) top = std::max(top, lc[k] = log_c(hulls[k], log_rho_of(u)));
    double sum = 0;
    for (double l : lc) sum += std::exp(l - top);
    return top + std::log(sum) - std::log(one_minus_rho(u));
  };
  const double u = minimise_over_poles(cost);
  best.rho = std::exp(log_rho_of(u));
  for (std::size_t k = 0; k < rs.size(); ++k) best.c[k] = c_of(log_c(hulls[k], log_rho_of(u)));
  return best;
}

// |K[0]| <= c0 + c, |K[i]| <= c rho^i (i >= 1): a spike at the newest sample and a geometric
// tail, the (rho, c, c0) that minimise c0 + c / (1 - rho) (the bound for a constant |a|).
struct SpikeEnvelope {
  double rho = 0, c = 0, c0 = 0;
};
SpikeEnvelope spike_envelope(const std::vector<double>& k) {
  SpikeEnvelope best;
  if (k.empty()) return best;
  const double k0 = std::fabs(k[0]);
  const Hull hull = upper_hull(k, 1, 0);
  if (hull.empty()) {
    best.c0 = k0;
    return best;
  }
  auto at = [&](double u) {
    SpikeEnvelope e;
    e.rho = std::exp(log_rho_of(u));
    e.c = c_of(log_c(hull, log_rho_of(u)));
    e.c0 = std::max(0.0, k0 - e.c);
    return e;
  };
  return at(minimise_over_poles([&](double u) {
    const SpikeEnvelope e = at(u);
    return e.c0 + e.c / one_minus_rho(u);
  }));
}

void validate(const GuardSpec& s) {
  require_nonnegative("accel_noise_mps2", s.accel_noise_mps2);
  require_nonnegative("accel_bias_mps2", s.accel_bias_mps2);
  require_nonnegative("adc_step_mps2", s.adc_step_mps2);
  require_nonnegative("accel_range_mps2", s.accel_range_mps2);
  require_finite("false_alarm_probability", s.false_alarm_probability);
  if (!(s.false_alarm_probability > 0 && s.false_alarm_probability < 0.5))
    throw DesignError("false_alarm_probability", "= " + format_value(s.false_alarm_probability) + ": must be in (0, 0.5)");
  if (s.edge_allowance_um) require_nonnegative("edge_allowance_um", *s.edge_allowance_um);
  if (s.reanchor_samples < 1) throw DesignError("reanchor_samples", "= " + std::to_string(s.reanchor_samples) + ": must be >= 1");
  if (s.accel_stuck_samples && (*s.accel_stuck_samples < 0 || *s.accel_stuck_samples == 1))
    throw DesignError("accel_stuck_samples", "= " + std::to_string(*s.accel_stuck_samples) + ": must be 0 (off) or >= 2");
  require_nonnegative("tracker_hz", s.tracker_hz);
  require_nonnegative("bias_tau_s", s.bias_tau_s);
  if (s.initial_v_error_mps) require_nonnegative("initial_v_error_mps", *s.initial_v_error_mps);
  if (s.initial_y_error_um) require_nonnegative("initial_y_error_um", *s.initial_y_error_um);
  if (s.bias_tau_s > 0 && !(s.tracker_hz > 0)) throw DesignError("bias_tau_s", "the bias estimate needs the tracker (tracker_hz > 0)");
}

// sigma of the tracker's acceleration for white quantisation error of variance Delta^2 / 12:
// sqrt(sum_k a_k^2) Delta / sqrt(12) over its impulse response.
double tracker_accel_noise(const AbgGains& g, double T, double delta, double ky) {
  const double k1 = g.alpha, k2 = g.beta / T, k3 = g.gamma / (T * T);
  double p = k1, v = k2, a = k3, sum = a * a;  // response to a unit measurement at k = 0
  for (std::size_t k = 0; k < kMaxResponse; ++k) {
    const double pp = p + T * v + 0.5 * T * T * a, vp = v + T * a;
    const double r = -pp;  // later measurements are 0
    p = pp + k1 * r;
    v = vp + k2 * r;
    a = a + k3 * r;
    sum += a * a;
    if (a * a < 1e-18 * sum && k > 64) break;
  }
  return std::sqrt(sum) * delta / std::sqrt(12.0) / ky;
}

std::vector<double> motion_kernel(const Responses& r) {
  const std::size_t n = std::max(r.motion.size(), r.accel.size()) + 1;
  auto at = [](const std::vector<double>& v, std::size_t i) { return i < v.size() ? v[i] : 0.0; };
  std::vector<double> k(n);
  for (std::size_t i = 0; i < n; ++i)
    k[i] = 0.5 * (at(r.motion, i) + at(r.motion, i + 1)) + 0.5 * (at(r.accel, i) - at(r.accel, i + 1));
  return k;
}

}  // namespace

KalmanDesign guard_reference(const GuardSpec& spec, double delta_um, double step_s, double ky) {
  // The steady-state kinematic Kalman filter for the accelerometer's noise held per sample and
  // the quantisation R = Delta^2 / 12. Its bandwidth is (q_w / (R h))^(1/4) with q_w = k_y^2 q_a;
  // the noise is floored so that the bandwidth is at least kMinReferenceHz (an accelerometer
  // without noise would give a filter that never forgets its start).
  const double w_min = 2 * kPi * kMinReferenceHz, r = delta_um * delta_um / 12;
  const double q_floor = std::pow(w_min, 4) * r * step_s / (ky * ky);
  KalmanSpec ks;
  ks.noise_model = AccelNoiseModel::held_per_sample;
  ks.resolution_um = delta_um;
  ks.step_s = step_s;
  ks.ky = ky;
  ks.accel_noise_psd_m2ps3 = std::max(spec.accel_noise_mps2 * spec.accel_noise_mps2 * step_s, q_floor);
  return design_kalman(ks);
}

GuardDesign design_guard(const GuardSpec& spec, double delta_um, double step_s, double ky) {
  validate(spec);
  require_positive("resolution_um", delta_um);
  require_positive("step_s", step_s);
  require_positive("ky", ky);
  const double delta = delta_um, h = step_s;
  const KalmanDesign ref = guard_reference(spec, delta, h, ky);
  auto make = [&](double dl) {
    KalmanCoeffs<double> c = ref.coeffs;
    c.delta_um = dl;
    return Kkf<double>(c);
  };
  const Responses r = responses(make, delta, h, ky);
  GuardDesign d;
  d.spec = spec;
  d.resolution_um = delta;
  d.step_s = h;
  d.ky = ky;
  d.reference_noise_psd_m2ps3 = ref.spec.accel_noise_psd_m2ps3;
  d.reference_bandwidth_hz = std::pow(ky * ky * ref.spec.accel_noise_psd_m2ps3 / (ref.r_um2 * h), 0.25) / (2 * kPi);
  d.z = normal_two_sided_quantile(spec.false_alarm_probability);
  d.response_samples = static_cast<int>(std::max({r.count.size(), r.accel.size(), r.motion.size(), r.kick_v.size()}));
  GuardConfig<double>& c = d.config;
  c.encoder_check = spec.encoder_check ? 1 : 0;
  c.edge_allowance_um = spec.edge_allowance_um.value_or(0.25 * delta);
  c.reanchor_samples = spec.reanchor_samples;
  c.ref_gain_y = ref.k(0);
  c.ref_gain_v_per_um = ref.k(1) / ky;  // balanced (um/s per um) to m/s per um
  // The velocity error's parts (docs/estimators.md "Sensor faults"):
  d.v_quantisation_mps = 0.5 * l1(r.count);               // |quantisation error| <= Delta / 2
  d.v_noise_std_mps = spec.accel_noise_mps2 * l2(r.accel);  // Gaussian: z of these
  // The bias and the ADC's rounding (at most half a step) are bounded errors of every sample.
  const double bounded = spec.accel_bias_mps2 + 0.5 * spec.adc_step_mps2;
  d.v_bias_mps = bounded * l1(r.accel);
  // The motion kernel: the velocity error at sample k from a true acceleration that is linear
  // between the samples a_j = a(t_j), e(k) = sum_i K[i] a_(k-i), K[i] = (g[i] + g[i+1]) / 2 +
  // (n[i] - n[i+1]) / 2 with g the response to a pulse over one period (zero for this exact
  // kinematic filter) and n the response to one a_m sample. |K[i]| <= c0 [i = 0] + c rho^i.
  d.motion_kernel = motion_kernel(r);
  d.accel_l1_s = l1(d.motion_kernel);
  const SpikeEnvelope m = spike_envelope(d.motion_kernel);
  c.motion_pole = m.rho;
  c.motion_spike_s = m.c0;
  c.motion_gain_s = m.c;
  // The filter's input is |a_m|, not the true |a|: sum |K_i| |a_i| <= sum |K_i| |a_m,i| + sum |K_i|
  // |n_i|, and the last sum (a ||K||_2-Lipschitz function of the noise) stays below
  // sigma (sqrt(2/pi) ||K||_1 + sqrt(2 ln(1/p)) ||K||_2) with probability 1 - p; plus the bias.
  d.v_motion_noise_mps = spec.accel_noise_mps2 * (std::sqrt(2 / kPi) * d.accel_l1_s +
                                                  std::sqrt(2 * std::log(1 / spec.false_alarm_probability)) * l2(d.motion_kernel)) +
                         bounded * d.accel_l1_s;
  c.v_error_mps = d.v_quantisation_mps + d.z * d.v_noise_std_mps + d.v_bias_mps + d.v_motion_noise_mps;
  // The start: the velocity error after an initial error (e_v0, e_y0).
  const double ev0 = spec.initial_v_error_mps.value_or(0.0), ey0 = spec.initial_y_error_um.value_or(0.5 * delta);
  std::vector<double> start(std::max(r.kick_v.size(), r.kick_y.size()), 0.0);
  for (std::size_t i = 0; i < start.size(); ++i)
    start[i] = (i < r.kick_v.size() ? std::fabs(r.kick_v[i]) * ev0 : 0.0) + (i < r.kick_y.size() ? std::fabs(r.kick_y[i]) * ey0 : 0.0);
  // One sample's accelerometer error e moves the velocity by n[i] e i samples later: with the
  // start's pole, |n[i]| <= c rho^i (a common envelope of the two).
  const Envelope s = envelope({&start, &r.accel}, {0, 0});
  c.initial_v_error_mps = s.c[0];
  c.initial_pole = s.rho;
  c.accel_fault_gain_s = s.c[1];
  // Settling after an accelerometer fault: the velocity's own decay (kick_v) to kSettle.
  const Envelope k = envelope({&r.kick_v}, {0});
  c.suspend_samples = k.rho > 0 ? static_cast<int>(std::min(1e9, std::ceil(std::log(kSettle) / std::log(k.rho)))) : 1;
  c.initial_suspend_samples = spec.initial_v_error_mps ? 0 : c.suspend_samples;
  c.accel_noise_mps2 = d.z * spec.accel_noise_mps2;
  c.accel_bias_mps2 = bounded;
  c.accel_error_gain_s = l1(r.accel) + d.accel_l1_s;
  c.accel_range_mps2 = spec.accel_range_mps2;
  // Dropout: the shortest run a clean accelerometer makes with probability <= p.
  c.accel_stuck_samples = 0;
  if (spec.accel_stuck_samples) {
    c.accel_stuck_samples = *spec.accel_stuck_samples;
  } else if (spec.dropout_check) {
    for (int n = 2; n <= kMaxDropoutRun; n = n < 64 ? n + 1 : n * 2) {
      const double p = repeat_probability(spec.accel_noise_mps2, spec.adc_step_mps2, n);
      if (p <= spec.false_alarm_probability) {
        c.accel_stuck_samples = n;
        d.repeat_probability = p;
        break;
      }
    }
  }
  if (spec.tracker_hz > 0) {
    if (!(spec.tracker_hz * h < 0.5))
      throw DesignError("tracker_hz", "= " + format_value(spec.tracker_hz) + ": must be below the Nyquist rate 1/(2 h) = " +
                                          format_value(0.5 / h) + " Hz");
    const AbgGains g = abg_gains(std::exp(-2 * kPi * spec.tracker_hz * h));
    c.tracker_alpha = g.alpha;
    c.tracker_beta_per_s = g.beta / h;
    c.tracker_gamma_per_s2 = g.gamma / (h * h);
    c.tracker_accel_noise_mps2 = tracker_accel_noise(g, h, delta, ky);
    c.bias_rate_per_s = spec.bias_tau_s > 0 ? 1 / spec.bias_tau_s : 0.0;
  }
  if (!guard_config_valid(c)) throw DesignError("guard", "the derived configuration is not valid (non-finite numbers)");
  return d;
}

AbgGains abg_gains(double lambda) {
  const double l3 = lambda * lambda * lambda, m = 1 - lambda;
  const double gamma = m * m * m;
  return {1 - l3, 2 - 3 * lambda + l3 - gamma / 2, gamma};
}

double normal_two_sided_quantile(double p) {
  if (!(p > 0 && p < 1)) throw DesignError("false_alarm_probability", "= " + format_value(p) + ": must be in (0, 1)");
  double lo = 0, hi = 40;  // erfc(z / sqrt 2) decreases in z
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (std::erfc(mid / std::sqrt(2.0)) > p) lo = mid;
    else hi = mid;
  }
  return hi;
}

double repeat_probability(double sigma, double q, int n) {
  if (n < 2) return 1;
  if (!(sigma > 0)) return 1;  // without noise the signal alone decides: a repeat may be normal
  if (!(q > 0)) return 0;      // continuous values: a repeat has probability 0
  const double r = sigma / q;
  if (r > 1e4) {  // many levels: sum_j P_j^n ~ q^(n-1) / (sigma sqrt(2 pi))^(n-1) / sqrt(n)
    return std::exp((n - 1) * std::log(q / (sigma * std::sqrt(2 * kPi)))) / std::sqrt(static_cast<double>(n));
  }
  const int levels = static_cast<int>(std::ceil(12 * r)) + 2;
  auto cdf = [&](double x) { return 0.5 * std::erfc(-x / (sigma * std::sqrt(2.0))); };
  double worst = 0;
  for (double mu : {0.0, 0.25 * q, 0.5 * q}) {
    double s = 0;
    for (int j = -levels; j <= levels; ++j) {
      const double pj = cdf((j + 0.5) * q - mu) - cdf((j - 0.5) * q - mu);
      s += std::pow(pj, n);
    }
    worst = std::max(worst, s);
  }
  return std::min(1.0, worst);
}

GuardConfig<float> to_float(const GuardConfig<double>& c) { return detail::float_fields(c); }

}  // namespace rkse::design
