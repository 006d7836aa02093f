// Host side of the target test (tests/target): designs the servos, runs the closed loop in double
// on the host (exact ZOH plant with Coulomb friction, quantised encoder, noisy accelerometer),
// records the inputs the servo saw and its double outputs, and writes them as C headers for the
// firmware, with the float coefficients emitted by rkse::io::emit_c_header. The firmware replays
// the inputs through the float C API and compares (tests/target/firmware/vector_test.c).
//
// It also replays the inputs through the C++ core in float on the host and fails (exit 1) if the
// host's own float-vs-double difference is not well inside the bounds that the target must meet,
// so that the bounds are known to be float precision and not a property of the emulator.
//
// Every other real-time estimator of the C API alone (sse, rkse_paper, rkse_edge, rkse_ct,
// rkse_ct_edge, rkse_bias, kkf in both gain modes with and without its bias state, pll, diff):
// the inputs and designs of tests/capi/cases.hpp (8 kHz, 3 m from the origin, a NaN a_m, late samples, a
// multi-level jump, a 40-period gap, a refused period, edge times), the host's double outputs and
// its float statuses, and each estimator's float coefficients written by
// rkse::io::emit_c_estimator_header (what `rkse design --emit-c --estimator` writes).
//
// gen_vectors DIR  ->  DIR/rkse_tv.h, DIR/rkse_tv_a.h, DIR/rkse_tv_b.h, DIR/rkse_tv_rkse.h,
//                      DIR/rkse_tv_est.h, DIR/rkse_tv_est_<estimator>.h, DIR/rkse_tv_servo_<estimator>.h
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "cases.hpp"
#include "rkse/io/emit_c.hpp"
#include "rkse/servo.hpp"

namespace {

namespace design = rkse::design;
using rkse::Count;
constexpr double kPi = 3.14159265358979323846;
constexpr int kServoN = 4000;  // 0.8 s at T_s = 0.2 ms
constexpr int kRkseN = 4000;   // 0.2 s at h = 50 us

// Bounds of |target float - host double| (see docs/target.md): float's relative precision
// 2^-24 = 6e-8 times the signal scales, amplified by the loop's gains, with a margin of ~10.
constexpr double kBoundUc = 4e-5;       // V   (u_c ~ 0.2 V: 2e-4 relative)
constexpr double kBoundUdRound = 2e-5;  // V   rounding of the DOB recursion on top of G sum |du_c|
constexpr double kBoundYServo = 2e-3;   // um  (y ~ 500 um; 4e-6 relative, 2e-4 Delta)
constexpr double kBoundVServo = 2e-5;   // m/s (v ~ 0.03 m/s)
constexpr double kBoundYRkse = 4e-3;    // um  (4e-4 Delta; the offset is a float, the count exact)
constexpr double kBoundVRkse = 4e-5;    // m/s (v ~ 0.03 m/s)

std::uint64_t g_seed = 20091;  // SplitMix64
double noise() {               // uniform [-0.5, 0.5)
  std::uint64_t z = (g_seed += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53 - 0.5;
}

struct ServoIn {
  Count count;
  float a, r;
};
struct Out {
  double uc, ud, y, v;
};

std::string lit_f(float x) {
  if (std::isnan(x)) return "NAN";  // <math.h>: a constant expression in C99
  char b[40];
  std::snprintf(b, sizeof b, "%.9g", static_cast<double>(x));
  std::string s(b);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s + "f";
}
std::string lit_d(double x) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", x);
  std::string s(b);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

// Closed loop of the double servo on the exact sampled plant (T_s, ZOH u), friction F_c sign(v).
std::vector<ServoIn> run_closed_loop(const design::ServoDesign& d, std::vector<Out>& out) {
  const double ts = d.spec.step_s, delta = d.spec.estimator.resolution_um, kf = 50, m = 3.31, fc = 1.5;
  rkse::Servo<double> servo(d.coeffs);
  double y_um = 3.0, v = 0, a = 0;
  std::vector<ServoIn> in;
  for (int k = 0; k < kServoN; ++k) {
    const double t = k * ts;
    ServoIn s;
    s.count = rkse::quantize_count(y_um, delta);
    s.a = static_cast<float>(a + 0.01 + 0.02 * noise());  // accelerometer: bias + noise
    s.r = static_cast<float>(500 * std::sin(2 * kPi * 10 * t) + 40 * std::sin(2 * kPi * 23 * t));
    servo.step(s.count, static_cast<double>(s.a), static_cast<double>(s.r));
    in.push_back(s);
    out.push_back({servo.u_c(), servo.u_d(), servo.y_hat_um(), servo.v_hat_mps()});
    // Plant over [t_k, t_k+1): M dv/dt = k_f u - F_c sign(v) (sign frozen over the sample).
    a = (kf * servo.u() - fc * (v > 0 ? 1 : v < 0 ? -1 : 0)) / m;
    y_um += 1e6 * (v * ts + a * ts * ts / 2);
    v += a * ts;
  }
  return in;
}

// Gain of the DOB loop from a difference of u_c to the difference of u_d that it causes in a
// replay (no plant in the loop): Delta u_d(k) = sum_j h_{k-1-j} Delta u_c(j), h_m = C M^m Gamma_u.
// Exp A: u_d(k) = u_d(k-1) + gamma (k_f u_c(k-1) - M a_m(k)), so h_m = gamma k_f (an integrator).
// Exp B: e(k) = (Phi + Gamma_u C) e(k-1) + Gamma_u u_c(k-1) + ..., d_hat = C e (eq. (51)).
// Returns max_m |h_m| for m < n: |Delta u_d(k)| <= G sum_{j<k} |Delta u_c(j)| + rounding.
double dob_gain(const design::ServoDesign& d, int n) {
  if (d.coeffs.dob == rkse::DobKind::acceleration) return d.coeffs.accel_dob.gamma * d.coeffs.accel_dob.kf_n_per_v;
  const auto& p = d.coeffs.position_dob;
  double m[3][3], x[3] = {p.gamma_u[0], p.gamma_u[1], p.gamma_u[2]}, g = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m[i][j] = p.phi[i][j] + p.gamma_u[i] * p.c[j];
  for (int k = 0; k < n; ++k) {
    g = std::fmax(g, std::fabs(p.c[0] * x[0] + p.c[1] * x[1] + p.c[2] * x[2]));
    double y[3];
    for (int i = 0; i < 3; ++i) y[i] = m[i][0] * x[0] + m[i][1] * x[1] + m[i][2] * x[2];
    for (int i = 0; i < 3; ++i) x[i] = y[i];
  }
  return g;
}

struct Diff {
  double uc = 0, ud_excess = 0, y = 0, v = 0;  // ud_excess: max of |du_d| - G sum |du_c|
};

// The host's own float run against the double reference, with the target's metrics.
Diff max_diff(const design::ServoDesign& d, double gain, const std::vector<ServoIn>& in, const std::vector<Out>& ref) {
  rkse::Servo<float> servo(design::to_float(d.coeffs));
  Diff r;
  double sum_duc = 0;
  r.ud_excess = -1e300;
  for (std::size_t k = 0; k < in.size(); ++k) {
    servo.step(in[k].count, in[k].a, in[k].r);
    const double duc = std::fabs(static_cast<double>(servo.u_c()) - ref[k].uc);
    r.ud_excess = std::fmax(r.ud_excess, std::fabs(static_cast<double>(servo.u_d()) - ref[k].ud) - gain * sum_duc);
    sum_duc += duc;
    r.uc = std::fmax(r.uc, duc);
    r.y = std::fmax(r.y, std::fabs(servo.y_hat_um() - ref[k].y));
    r.v = std::fmax(r.v, std::fabs(static_cast<double>(servo.v_hat_mps()) - ref[k].v));
  }
  return r;
}

void write_servo(std::ofstream& f, const char* name, const std::vector<ServoIn>& in, const std::vector<Out>& out) {
  f << "static const rkse_tv_servo_in " << name << "_in[RKSE_TV_SERVO_N] = {\n";
  for (const ServoIn& s : in) f << "  {" << s.count << "LL, " << lit_f(s.a) << ", " << lit_f(s.r) << "},\n";
  f << "};\nstatic const rkse_tv_out " << name << "_out[RKSE_TV_SERVO_N] = {\n";
  for (const Out& o : out) f << "  {" << lit_d(o.uc) << ", " << lit_d(o.ud) << ", " << lit_d(o.y) << ", " << lit_d(o.v) << "},\n";
  f << "};\n";
}

void emit(const std::string& path, const design::ServoDesign& d, const char* name) {
  std::ofstream f(path);
  rkse::io::emit_c_header(d, true, f, name, "tests/target/gen_vectors");
  if (!f) throw std::runtime_error("cannot write " + path);
}

// ---- every other real-time estimator alone -------------------------------------------------
constexpr int kEstN = 2000;

// One estimator of the vectors: its header (name, coefficients, edge steps) and the bounds of
// |target float - host double| (float's 2^-24 on offsets of a cell, ~10 um, and velocities of
// ~0.1 m/s, through each filter's gains, with a margin of ~10: the host's own float run must stay
// within a quarter of them).
struct EstCase {
  rkse::io::EstimatorHeader h;
  double bound_y_um, bound_v_mps;
};

std::vector<EstCase> estimator_cases() {
  namespace cases = rkse::capi_test;
  using rkse::io::EstimatorHeader;
  using M = rkse::KalmanGainMode;
  const auto kin = [](rkse::DiscreteForm form, rkse::ResetMode m) {
    return rkse::io::KinematicCoeffsAndMode{design::design_kinematic(cases::kinematic_spec(form)).coeffs, m};
  };
  const auto kalman = [](M mode, bool bias) {
    return rkse::io::KalmanCoeffsAndStates{design::design_kalman(cases::kalman_spec(mode, bias)).coeffs, bias};
  };
  const auto current = rkse::DiscreteForm::current, paper = rkse::DiscreteForm::paper;
  const auto reset = rkse::ResetMode::reset;
  const std::vector<EstimatorHeader> h = {
      {"sse", "SSE (15), the current form", false, kin(current, rkse::ResetMode::none)},
      {"rkse", "RKSE, the current form", false, kin(current, reset)},
      {"rkse_paper", "RKSE (25)-(28), the paper's form", false, kin(paper, reset)},
      {"rkse_edge", "RKSE with the edge times", true, kin(current, reset)},
      {"rkse_ct", "crossing-time RKSE", false, design::design_crossing(cases::crossing_spec(false)).coeffs},
      {"rkse_ct_edge", "crossing-time RKSE with the edge times", true, design::design_crossing(cases::crossing_spec(true)).coeffs},
      {"rkse_bias", "RKSE with an accelerometer-bias state", false, design::design_bias(cases::bias_spec()).coeffs},
      {"kkf", "kinematic Kalman filter, steady-state gain", false, kalman(M::steady_state, false)},
      {"kkf_tv", "kinematic Kalman filter, time-varying gain", false, kalman(M::time_varying, false)},
      {"kkf_bias", "kinematic Kalman filter with its bias state", false, kalman(M::steady_state, true)},
      {"kkf_bias_tv", "kinematic Kalman filter with its bias state, time-varying gain", false, kalman(M::time_varying, true)},
      {"pll", "encoder tracking loop", false, design::design_pll(cases::pll_spec()).coeffs},
      {"diff", "encoder differentiator", false, design::design_diff(cases::diff_spec()).coeffs},
  };
  std::vector<EstCase> c;
  for (const EstimatorHeader& e : h) c.push_back({e, 4e-3, 4e-5});  // as the RKSE's bounds above
  return c;
}

struct EstOut {
  double y, v;
  std::uint32_t status;
};

// Runs the core object e (scalar S) over the log as the firmware does: *_step at the nominal
// period, *_step_h otherwise; *_step_edge(_h) with the edge ages when `edge`.
template <class S, class E>
std::vector<EstOut> run_estimator(E e, const rkse::capi_test::Log& L, bool edge) {
  std::vector<EstOut> out;
  const S h0 = e.coeffs().step_s;
  for (std::size_t k = 0; k < L.count.size(); ++k) {
    const S a = static_cast<S>(L.a[k]), h = static_cast<S>(L.h[k]), age = static_cast<S>(L.age[k]);
    rkse::Status st;
    if constexpr (std::is_same<E, rkse::KinematicEstimator<S>>::value || std::is_same<E, rkse::CrossingEstimator<S>>::value) {
      if (edge) st = h == h0 ? e.step_edge(L.count[k], a, age) : e.step_edge(L.count[k], a, age, h);
      else st = h == h0 ? e.step(L.count[k], a) : e.step(L.count[k], a, h);
    } else {
      st = h == h0 ? e.step(L.count[k], a) : e.step(L.count[k], a, h);
    }
    out.push_back({e.y_um(), static_cast<double>(e.v_mps()), rkse::bits(st)});
  }
  return out;
}

// The case's estimator in scalar S (its coefficients rounded once for float) over the log.
template <class S>
std::vector<EstOut> run_case(const rkse::io::EstimatorHeader& h, const rkse::capi_test::Log& L) {
  auto conv = [](const auto& c) {
    if constexpr (std::is_same<S, float>::value) return design::to_float(c);
    else return c;
  };
  return std::visit(
      [&](const auto& v) -> std::vector<EstOut> {
        using V = std::decay_t<decltype(v)>;
        if constexpr (std::is_same<V, rkse::io::KinematicCoeffsAndMode>::value)
          return run_estimator<S>(rkse::KinematicEstimator<S>(conv(v.coeffs), v.mode), L, h.edge);
        else if constexpr (std::is_same<V, rkse::io::KalmanCoeffsAndStates>::value)
          return v.bias_state ? run_estimator<S>(rkse::KkfBias<S>(conv(v.coeffs)), L, h.edge)
                              : run_estimator<S>(rkse::Kkf<S>(conv(v.coeffs)), L, h.edge);
        else if constexpr (std::is_same<V, rkse::CrossingCoeffs<double>>::value)
          return run_estimator<S>(rkse::CrossingEstimator<S>(conv(v)), L, h.edge);
        else if constexpr (std::is_same<V, rkse::BiasCoeffs<double>>::value)
          return run_estimator<S>(rkse::BiasEstimator<S>(conv(v)), L, h.edge);
        else if constexpr (std::is_same<V, rkse::PllCoeffs<double>>::value)
          return run_estimator<S>(rkse::PllEstimator<S>(conv(v)), L, h.edge);
        else
          return run_estimator<S>(rkse::DiffEstimator<S>(conv(v)), L, h.edge);
      },
      h.coeffs);
}

// rkse_tv_est.h: the inputs, every case's host double outputs and host float statuses, its
// bounds, and the host's float-vs-double differences; rkse_tv_est_<name>.h: its float coefficients.
// Returns false when a host float run is not within a quarter of its bounds.
bool write_estimators(const std::string& dir) {
  const rkse::capi_test::Log L = rkse::capi_test::make_log(kEstN, rkse::capi_test::kCaseStep, rkse::capi_test::kCaseDelta);
  std::ofstream f(dir + "/rkse_tv_est.h");
  f << "/* Generated by tests/target/gen_vectors: the estimators alone on the log of tests/capi/cases.hpp;\n"
    << " * per estimator the host's double outputs, the host's float statuses and the bounds. */\n"
    << "#ifndef RKSE_TV_EST_H\n#define RKSE_TV_EST_H\n#include <math.h>\n#include <stdint.h>\n\n"
    << "#define RKSE_TV_EST_N " << kEstN << "\n"
    << "typedef struct { int64_t count; float a_m_mps2; float edge_age_s; float h_s; } rkse_tv_est_in;\n"
    << "typedef struct { double y_hat_um; double v_hat_mps; uint32_t status_float; } rkse_tv_est_out;\n\n"
    << "static const rkse_tv_est_in rkse_tv_est_in_[RKSE_TV_EST_N] = {\n";
  for (std::size_t k = 0; k < L.count.size(); ++k)
    f << "  {" << L.count[k] << "LL, " << lit_f(static_cast<float>(L.a[k])) << ", " << lit_f(static_cast<float>(L.age[k]))
      << ", " << lit_f(static_cast<float>(L.h[k])) << "},\n";
  f << "};\n";
  bool inside = true;
  for (const EstCase& c : estimator_cases()) {
    const std::string& n = c.h.estimator;
    const std::vector<EstOut> d = run_case<double>(c.h, L), fl = run_case<float>(c.h, L);
    double dy = 0, dv = 0;
    for (std::size_t k = 0; k < d.size(); ++k) {
      dy = std::fmax(dy, std::fabs(fl[k].y - d[k].y));
      dv = std::fmax(dv, std::fabs(fl[k].v - d[k].v));
    }
    std::printf("host float vs double, %s: dy %.3g um, dv %.3g m/s\n", n.c_str(), dy, dv);
    if (!(dy < c.bound_y_um / 4 && dv < c.bound_v_mps / 4)) {
      std::fprintf(stderr, "gen_vectors: %s: the host's float-vs-double difference is not inside a quarter of the bounds\n",
                   n.c_str());
      inside = false;
    }
    f << "\n/* " << n << ": host float vs double dy " << dy << " um, dv " << dv << " m/s */\n"
      << "static const double rkse_tv_est_" << n << "_bound[2] = {" << lit_d(c.bound_y_um) << ", " << lit_d(c.bound_v_mps)
      << "};\nstatic const rkse_tv_est_out rkse_tv_est_" << n << "_out[RKSE_TV_EST_N] = {\n";
    for (std::size_t k = 0; k < d.size(); ++k)
      f << "  {" << lit_d(d[k].y) << ", " << lit_d(d[k].v) << ", " << fl[k].status << "u},\n";
    f << "};\n";
    std::ofstream hf(dir + "/rkse_tv_est_" + n + ".h");
    rkse::io::emit_c_estimator_header(c.h, true, hf, "rkse_tv_est_" + n, "tests/target/gen_vectors");
    if (!hf) throw std::runtime_error("cannot write rkse_tv_est_" + n + ".h");
  }
  f << "\n#endif\n";
  if (!f) throw std::runtime_error("cannot write " + dir + "/rkse_tv_est.h");
  return inside;
}

// The servo of Exp A (rkse_tv_a.h: N = 1, T_s = 0.2 ms) with each other estimator, for the bench:
// rkse_tv_servo_<name>.h holds that estimator designed for T_s (the bench composes the servo's
// coefficients from rkse_tv_a_servo's parts and this estimator).
void write_servo_estimators(const std::string& dir) {
  namespace cases = rkse::capi_test;
  auto at = [](auto spec) {
    spec.step_s = 2e-4;
    if constexpr (std::is_same<decltype(spec), design::BiasSpec>::value) spec.reset_interval_s = 4 * spec.step_s;
    return spec;
  };
  using rkse::io::EstimatorHeader;
  using M = rkse::KalmanGainMode;
  const std::vector<EstimatorHeader> h = {
      {"rkse_ct", "crossing-time RKSE", false, design::design_crossing(at(cases::crossing_spec(false))).coeffs},
      {"rkse_bias", "RKSE with an accelerometer-bias state", false, design::design_bias(at(cases::bias_spec())).coeffs},
      {"kkf", "kinematic Kalman filter, steady-state gain", false,
       rkse::io::KalmanCoeffsAndStates{design::design_kalman(at(cases::kalman_spec(M::steady_state, false))).coeffs, false}},
      {"kkf_bias", "kinematic Kalman filter with its bias state", false,
       rkse::io::KalmanCoeffsAndStates{design::design_kalman(at(cases::kalman_spec(M::steady_state, true))).coeffs, true}},
      {"pll", "encoder tracking loop (200 Hz: Exp A's IMP needs more than 40)", false,
       design::design_pll({200, cases::kCaseDelta, 2e-4, 1e6}).coeffs},
      {"diff", "encoder differentiator", false, design::design_diff(at(cases::diff_spec())).coeffs},
  };
  for (const EstimatorHeader& e : h) {
    std::ofstream f(dir + "/rkse_tv_servo_" + e.estimator + ".h");
    rkse::io::emit_c_estimator_header(e, true, f, "rkse_tv_servo_" + e.estimator, "tests/target/gen_vectors");
    if (!f) throw std::runtime_error("cannot write rkse_tv_servo_" + e.estimator + ".h");
  }
}

}  // namespace

int main(int argc, char** argv) try {
  if (argc != 2) {
    std::fprintf(stderr, "usage: gen_vectors DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  design::ServoSpec sa;  // Exp A at the paper's 0.2 ms, everything at T_s (N = 1)
  sa.experiment = design::Experiment::a;
  sa.estimator.bandwidth_hz = 40;
  sa.estimator.resolution_um = 10;
  const design::ServoDesign da = design::design_servo(sa);
  design::ServoSpec sb = sa;  // Exp B: position DOB + model-based SSE, 1 um encoder
  sb.experiment = design::Experiment::b;
  sb.estimator.resolution_um = 1;
  const design::ServoDesign db = design::design_servo(sb);
  design::ServoSpec sr = sa;  // RKSE alone at h = 50 us (the estimator of Exp A at N = 4)
  sr.estimator_ratio = 4;
  const design::ServoDesign dr = design::design_servo(sr);

  std::vector<Out> out_a, out_b, out_r;
  const std::vector<ServoIn> in_a = run_closed_loop(da, out_a);
  const std::vector<ServoIn> in_b = run_closed_loop(db, out_b);

  // RKSE alone, far from the origin (1.2 m: float keeps the offset, the count is exact).
  struct RkseIn {
    Count count;
    float a;
  };
  std::vector<RkseIn> in_r;
  {
    const double h = dr.coeffs.estimator.step_s, w = 2 * kPi * 5, amp = 1000;
    rkse::KinematicEstimator<double> e(dr.coeffs.estimator, rkse::ResetMode::reset);
    for (int k = 0; k < kRkseN; ++k) {
      const double t = k * h;
      const double y = 1.2e6 + amp * std::sin(w * t) + 3e3 * t;
      RkseIn s{rkse::quantize_count(y, 10.0), static_cast<float>(-amp * 1e-6 * w * w * std::sin(w * t) + 0.03 * noise())};
      e.step(s.count, static_cast<double>(s.a));
      in_r.push_back(s);
      out_r.push_back({0, 0, e.y_um(), e.v_mps()});
    }
  }

  // Host float vs host double: must be well inside the bounds (a factor 4).
  const double gain_a = dob_gain(da, kServoN), gain_b = dob_gain(db, kServoN);
  const Diff ha = max_diff(da, gain_a, in_a, out_a), hb = max_diff(db, gain_b, in_b, out_b);
  double hy_r = 0, hv_r = 0;
  {
    rkse::KinematicEstimator<float> e(design::to_float(dr.coeffs.estimator), rkse::ResetMode::reset);
    for (int k = 0; k < kRkseN; ++k) {
      e.step(in_r[k].count, in_r[k].a);
      hy_r = std::fmax(hy_r, std::fabs(e.y_um() - out_r[k].y));
      hv_r = std::fmax(hv_r, std::fabs(static_cast<double>(e.v_mps()) - out_r[k].v));
    }
  }
  char summary[512];
  std::snprintf(summary, sizeof summary,
                "host float vs double: A du_c %.3g V, du_d excess %.3g V (G %.3g), dy %.3g um, dv %.3g m/s; "
                "B du_c %.3g, du_d excess %.3g (G %.3g), dy %.3g, dv %.3g; RKSE dy %.3g um, dv %.3g m/s",
                ha.uc, ha.ud_excess, gain_a, ha.y, ha.v, hb.uc, hb.ud_excess, gain_b, hb.y, hb.v, hy_r, hv_r);
  std::printf("%s\n", summary);
  const bool inside = ha.uc < kBoundUc / 4 && hb.uc < kBoundUc / 4 && ha.ud_excess < kBoundUdRound / 4 &&
                      hb.ud_excess < kBoundUdRound / 4 && ha.y < kBoundYServo / 4 && hb.y < kBoundYServo / 4 &&
                      ha.v < kBoundVServo / 4 && hb.v < kBoundVServo / 4 && hy_r < kBoundYRkse / 4 && hv_r < kBoundVRkse / 4;

  emit(dir + "/rkse_tv_a.h", da, "rkse_tv_a");
  emit(dir + "/rkse_tv_b.h", db, "rkse_tv_b");
  emit(dir + "/rkse_tv_rkse.h", dr, "rkse_tv_rkse");
  std::ofstream f(dir + "/rkse_tv.h");
  f << "/* Generated by tests/target/gen_vectors: inputs and host double outputs of the servo (Exp A,\n"
    << " * Exp B, closed loop on the host) and of the RKSE alone.\n * " << summary << " */\n"
    << "#ifndef RKSE_TV_H\n#define RKSE_TV_H\n#include <stdint.h>\n\n"
    << "#define RKSE_TV_SERVO_N " << kServoN << "\n#define RKSE_TV_RKSE_N " << kRkseN << "\n"
    << "#define RKSE_TV_BOUND_UC_V " << lit_d(kBoundUc) << "\n#define RKSE_TV_BOUND_UD_ROUND_V " << lit_d(kBoundUdRound)
    << "\n#define RKSE_TV_A_DOB_GAIN " << lit_d(gain_a) << "\n#define RKSE_TV_B_DOB_GAIN " << lit_d(gain_b)
    << "\n#define RKSE_TV_BOUND_Y_SERVO_UM " << lit_d(kBoundYServo)
    << "\n#define RKSE_TV_BOUND_V_SERVO_MPS " << lit_d(kBoundVServo) << "\n#define RKSE_TV_BOUND_Y_RKSE_UM " << lit_d(kBoundYRkse)
    << "\n#define RKSE_TV_BOUND_V_RKSE_MPS " << lit_d(kBoundVRkse) << "\n\n"
    << "typedef struct { int64_t count; float a_m_mps2; float y_r_um; } rkse_tv_servo_in;\n"
    << "typedef struct { int64_t count; float a_m_mps2; } rkse_tv_rkse_in;\n"
    << "typedef struct { double u_c_v; double u_d_v; double y_hat_um; double v_hat_mps; } rkse_tv_out;\n\n";
  write_servo(f, "rkse_tv_a", in_a, out_a);
  write_servo(f, "rkse_tv_b", in_b, out_b);
  f << "static const rkse_tv_rkse_in rkse_tv_rkse_in_[RKSE_TV_RKSE_N] = {\n";
  for (const RkseIn& s : in_r) f << "  {" << s.count << "LL, " << lit_f(s.a) << "},\n";
  f << "};\nstatic const rkse_tv_out rkse_tv_rkse_out[RKSE_TV_RKSE_N] = {\n";
  for (const Out& o : out_r) f << "  {0.0, 0.0, " << lit_d(o.y) << ", " << lit_d(o.v) << "},\n";
  f << "};\n\n#endif\n";
  f.close();
  if (!f) throw std::runtime_error("cannot write " + dir + "/rkse_tv.h");
  if (!inside) {
    std::fprintf(stderr, "gen_vectors: the host's float-vs-double difference is not inside a quarter of the bounds\n");
    return 1;
  }
  write_servo_estimators(dir);
  return write_estimators(dir) ? 0 : 1;
} catch (const std::exception& e) {
  std::fprintf(stderr, "gen_vectors: %s\n", e.what());
  return 1;
}
