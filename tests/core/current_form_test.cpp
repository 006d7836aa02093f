// The current (predict-correct) form of the SSE and RKSE (docs/estimators.md, "Discrete-time
// forms"), each property checked against an independent result: the eigenvalues of the error
// dynamics against exp(lambda h) of the continuous design (Eigen's eigen-solver), the step object
// against the analytic discrete transfer functions, the kinematic model against exact data, the
// discrete Lyapunov equation by its residual, the resets against their definitions, the paper's
// form in the limit h -> 0, and float against double.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <random>
#include <vector>

#include "rkse/design/kinematic.hpp"
#include "rkse/kinematic_estimator.hpp"

namespace {

using rkse::Count;
using rkse::DiscreteForm;
using rkse::KinematicEstimator;
using rkse::ResetMode;
using rkse::Status;
using rkse::TransitionRule;
namespace design = rkse::design;
using cd = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;
constexpr double kKy = 1e6;

design::KinematicDesign current_design(double f_n, double h, double delta = 10, double zeta = 0.707,
                                       TransitionRule rule = TransitionRule::boundary) {
  design::KinematicSpec s;
  s.bandwidth_hz = f_n;
  s.zeta = zeta;
  s.step_s = h;
  s.resolution_um = delta;
  s.form = DiscreteForm::current;
  s.transition = rule;
  return design::design_kinematic(s);
}

// Eigenvalues of a 2x2 matrix in the balanced coordinates (y, k_y v): the similarity does not
// change them, and the entries become of comparable size.
std::vector<cd> eig_balanced(const Eigen::Matrix2d& m) {
  const Eigen::Matrix2d t = Eigen::Vector2d(1, kKy).asDiagonal();
  Eigen::EigenSolver<Eigen::Matrix2d> es(t * m * t.inverse());
  std::vector<cd> v{es.eigenvalues()(0), es.eigenvalues()(1)};
  std::sort(v.begin(), v.end(), [](cd a, cd b) { return a.imag() < b.imag() || (a.imag() == b.imag() && a.real() < b.real()); });
  return v;
}

TEST(CurrentForm, ErrorDynamicsHaveThePolesExpLambdaH) {
  for (double zeta : {0.3, 0.707, 1.5})
    for (double f_n : {5.0, 30.0, 300.0, 2000.0})
      for (double h : {1e-6, 50e-6, 250e-6, 1e-3}) {
        if (2 * kPi * f_n * h > 2.5) continue;  // keep the poles' angles below pi
        const auto d = current_design(f_n, h, 10, zeta);
        // lambda_i of the continuous design, computed here from s^2 + l1 s + k_y l2.
        const cd disc = cd(d.l(0) * d.l(0) - 4 * kKy * d.l(1), 0);
        std::vector<cd> want{std::exp((-d.l(0) - std::sqrt(disc)) / 2.0 * h), std::exp((-d.l(0) + std::sqrt(disc)) / 2.0 * h)};
        std::sort(want.begin(), want.end(), [](cd a, cd b) { return a.imag() < b.imag() || (a.imag() == b.imag() && a.real() < b.real()); });
        Eigen::Matrix2d phi;  // from the coefficients the core runs on
        phi << d.coeffs.phi[0][0], d.coeffs.phi[0][1], d.coeffs.phi[1][0], d.coeffs.phi[1][1];
        const auto got = eig_balanced(phi);
        for (int i = 0; i < 2; ++i)
          EXPECT_LT(std::abs(got[i] - want[i]), 1e-12) << "zeta " << zeta << " f_n " << f_n << " h " << h;
        // (I - K C) Phi_r with Phi_r = [[1, k_y h], [0, 1]] and the design's K, formed here.
        Eigen::Matrix2d ikc, phir;
        ikc << 1 - d.k(0), 0, -d.k(1), 1;
        phir << 1, kKy * h, 0, 1;
        EXPECT_LT((ikc * phir - phi).cwiseAbs().maxCoeff(), 1e-12 * (1 + kKy * h));
      }
}

// ---- frequency response against the analytic transfer functions --------------------------
// x(k) = Ad x(k-1) + Bd a(k-1) + K y_q(k) gives, with D(z) = z^2 - (2 - k1 - k_y h k2) z + (1 - k1):
//   y_hat/y_q = z (k1 z - k1 + k_y h k2) / D(z),   y_hat/a_m = (1 - k1) k_y h^2 / 2 (z + 1) / D(z).
cd g_y(double k1, double k2, double h, cd z) {
  const cd den = z * z - (2 - k1 - kKy * h * k2) * z + (1 - k1);
  return z * (k1 * z - k1 + kKy * h * k2) / den;
}
cd g_a(double k1, double k2, double h, cd z) {
  const cd den = z * z - (2 - k1 - kKy * h * k2) * z + (1 - k1);
  return (1 - k1) * kKy * h * h / 2 * (z + 1.0) / den;
}

// Complex gain of the step object at f (Hz): drive y_q (as counts of a tiny Delta) or a_m with
// a sinusoid, project y_hat on exp(j w k h) over whole periods after the transient.
cd measured_gain(const design::KinematicDesign& d, double f, bool drive_position) {
  KinematicEstimator<double> e(d.coeffs, ResetMode::none);
  const double h = d.spec.step_s, delta = d.spec.resolution_um, w = 2 * kPi * f;
  const double amp = drive_position ? 100.0 : 1.0;  // um or m/s^2
  auto input = [&](long k) { return amp * std::sin(w * static_cast<double>(k) * h); };
  const long settle = static_cast<long>(std::ceil(40.0 / (d.spec.zeta * 2 * kPi * d.spec.bandwidth_hz) / h));
  const long per = static_cast<long>(std::llround(1.0 / (f * h)));  // samples per period (f chosen so it is whole)
  const long n = per * std::max(4L, 2000 / per);
  e.init(0, 0.0);
  cd acc = 0;
  for (long k = 1; k <= settle + n; ++k) {
    const double in = input(k);
    const Count c = drive_position ? static_cast<Count>(std::llround(in / delta)) : 0;
    e.step(c, drive_position ? 0.0 : in);
    if (k > settle) acc += e.y_um() * std::exp(cd(0, -w * static_cast<double>(k) * h));
  }
  // y_hat(k) = |G| amp sin(w k h + arg G): the projection is amp G / (2j) per sample.
  return acc / static_cast<double>(n) * cd(0, 2) / amp;
}

TEST(CurrentForm, FrequencyResponseMatchesTheTransferFunctions) {
  for (double h : {50e-6, 250e-6}) {
    const auto d = current_design(40, h, 1e-7);
    for (double f : {2.0, 40.0, 400.0}) {
      const cd z = std::exp(cd(0, 2 * kPi * f * h));
      const cd want_y = g_y(d.k(0), d.k(1), h, z);
      const cd got_y = measured_gain(d, f, true);
      EXPECT_LT(std::abs(got_y - want_y), 1e-6 * std::abs(want_y)) << "y_q, h " << h << " f " << f;
      const cd want_a = g_a(d.k(0), d.k(1), h, z);
      const cd got_a = measured_gain(d, f, false);
      EXPECT_LT(std::abs(got_a - want_a), 1e-6 * std::abs(want_a)) << "a_m, h " << h << " f " << f;
    }
  }
}

TEST(CurrentForm, TracksExactKinematicDataWithoutError) {
  // Acceleration held over each period and a fine encoder: the model is exact, so an estimator
  // started at the true state has a zero innovation forever (y_hat/y_q + y_hat/a_m = 1 on such data).
  const double h = 100e-6, delta = 1e-6;
  const auto d = current_design(50, h, delta);
  KinematicEstimator<double> e(d.coeffs, ResetMode::none);
  double y = 1234.5, v = 0.02;
  double a = 3.0;
  e.init(rkse::quantize_count(y, delta), a, y - rkse::quantize_count(y, delta) * delta, v);
  double worst = 0;
  for (int k = 1; k <= 20000; ++k) {
    y += kKy * (v * h + a * h * h / 2);
    v += a * h;
    a = 8 * std::sin(2 * kPi * 7 * k * h) + 2 * std::cos(2 * kPi * 31 * k * h);
    e.step(rkse::quantize_count(y, delta), a);
    worst = std::max(worst, std::fabs(e.y_um() - y));
    ASSERT_NEAR(e.v_mps(), v, 1e-9);
  }
  EXPECT_LT(worst, 2 * delta);  // only the encoder's rounding (< Delta/2) and float noise
}

TEST(CurrentForm, OffNominalPeriodEqualsTheDesignAtThatPeriod) {
  for (double zeta : {0.707, 1.5}) {
    const auto nominal = current_design(60, 50e-6, 10, zeta);
    for (double h : {37e-6, 73e-6, 400e-6}) {
      const auto exact = current_design(60, h, 10, zeta);
      KinematicEstimator<double> a(nominal.coeffs, ResetMode::none), b(exact.coeffs, ResetMode::none);
      a.init(100, 2.5, 3.0, 0.01);
      b.init(100, 2.5, 3.0, 0.01);
      const Status sa = a.step(102, -1.0, h);
      b.step(102, -1.0);
      EXPECT_TRUE(rkse::has(sa, Status::rediscretized));
      EXPECT_NEAR(a.y_um(), b.y_um(), 1e-12 * 1100);
      EXPECT_NEAR(a.v_mps(), b.v_mps(), 1e-15);
    }
  }
}

// ---- the discrete Lyapunov equation and the resets ----------------------------------------
TEST(CurrentForm, ResetDirectionFromTheDiscreteLyapunovEquation) {
  for (auto dir : {design::ResetDirection::paper_lyapunov, design::ResetDirection::balanced_lyapunov}) {
    design::KinematicSpec s;
    s.form = DiscreteForm::current;
    s.direction = dir;
    s.step_s = 100e-6;
    s.bandwidth_hz = 80;
    const auto d = design::design_kinematic(s);
    // Residual of Phi^T P Phi - P + W = 0, W = I (paper units) or T^T T (balanced), here in
    // balanced coordinates where the entries are comparable.
    const Eigen::Matrix2d t = Eigen::Vector2d(1, kKy).asDiagonal();
    const Eigen::Matrix2d phib = t * d.phi * t.inverse();
    const Eigen::Matrix2d pb = t.inverse().transpose() * d.p * t.inverse();
    const Eigen::Matrix2d w = dir == design::ResetDirection::paper_lyapunov ? Eigen::Matrix2d(t.inverse().transpose() * t.inverse())
                                                                          : Eigen::Matrix2d::Identity();
    const Eigen::Matrix2d res = phib.transpose() * pb * phib - pb + w;
    EXPECT_LT(res.norm(), 1e-9 * pb.norm()) << static_cast<int>(dir);
    // H = P^-1 C^T / (C P^-1 C^T), from an explicit inverse.
    const Eigen::Matrix2d pinv = d.p.inverse();
    EXPECT_EQ(d.h(0), 1.0);
    EXPECT_NEAR(d.h(1), pinv(1, 0) / pinv(0, 0), 1e-9 * std::fabs(d.h(1)));
    // V = e^T P e: a reset along H never increases it (D^T P D - P <= 0), on random errors.
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-1, 1);
    const Eigen::RowVector2d c(1, 0);
    const Eigen::Matrix2d dm = Eigen::Matrix2d::Identity() - d.h * c;
    for (int i = 0; i < 2000; ++i) {
      const Eigen::Vector2d e(20 * u(rng), 0.02 * u(rng));
      EXPECT_LE((dm * e).dot(d.p * (dm * e)), e.dot(d.p * e) * (1 + 1e-12));
      // and the error dynamics decrease it: V(Phi e) - V(e) = -e^T W_paper-units e < 0
      EXPECT_LT((d.phi * e).dot(d.p * (d.phi * e)), e.dot(d.p * e));
    }
  }
}

// Coefficients without propagation (Phi = I, Gamma = 0, K = 0) so a step applies only the resets.
rkse::EstimatorCoeffs<double> resets_only(rkse::EstimatorCoeffs<double> c) {
  c.phi[0][0] = 1; c.phi[0][1] = 0; c.phi[1][0] = 0; c.phi[1][1] = 1;
  c.gamma_u[0] = 0; c.gamma_u[1] = 0;
  c.k1 = 0; c.k2 = 0;
  return c;
}

TEST(CurrentForm, TransitionRules) {
  const auto boundary = current_design(30, 50e-6, 10, 0.707, TransitionRule::boundary);
  const auto inside = current_design(30, 50e-6, 10, 0.707, TransitionRule::if_outside);
  for (double off : {-9.0, -6.0, -2.0, 0.0, 3.0, 4.9}) {  // offset relative to the old count 0
    // Count 0 -> 1: the new cell is [5, 15) um; the boundary crossed is 5 um.
    KinematicEstimator<double> b(resets_only(boundary.coeffs), ResetMode::reset);
    b.init(0, 0.0, off + 10.0, 0.0);  // relative to count 0: y_hat = off + 10
    const Status sb = b.step(1, 0.0);
    EXPECT_TRUE(rkse::has(sb, Status::transition_reset));
    EXPECT_EQ(b.y_um(), 5.0);  // eq. (26) lands on the boundary whatever y_hat was
    KinematicEstimator<double> i(resets_only(inside.coeffs), ResetMode::reset);
    i.init(0, 0.0, off + 10.0, 0.0);
    const double before = off + 10.0;
    const Status si = i.step(1, 0.0);
    if (before < 5.0) {
      EXPECT_TRUE(rkse::has(si, Status::transition_reset)) << off;
      EXPECT_EQ(i.y_um(), 5.0) << off;
    } else {
      EXPECT_FALSE(rkse::has(si, Status::transition_reset)) << off;
      // inside the new cell: kept (the saturation reset may still clamp it to the cell)
      EXPECT_EQ(i.y_um(), std::min(before, 15.0)) << off;
    }
  }
}

// A random trajectory with the acceleration held over each period (noise-free a_m = a).
struct Trajectory {
  std::vector<double> y, v, a;
};
Trajectory random_trajectory(std::uint64_t seed, double h, int n) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Trajectory t;
  double y = 1000 * u(rng), v = 0.05 * u(rng);
  const double f1 = 2 + 20 * (u(rng) + 1), f2 = 50 + 100 * (u(rng) + 1), a1 = 5 * u(rng), a2 = 20 * u(rng);
  for (int k = 0; k < n; ++k) {
    const double a = a1 * std::sin(2 * kPi * f1 * k * h) + a2 * std::sin(2 * kPi * f2 * k * h + 1) - 20 * v;
    t.y.push_back(y);
    t.v.push_back(v);
    t.a.push_back(a);
    y += kKy * (v * h + a * h * h / 2);
    v += a * h;
  }
  return t;
}

TEST(CurrentForm, RkseStaysInTheCellAndItsResetsMoveTowardTheTruth) {
  // The analogue of Lemma 1's reset step in discrete time: after every sample (saturation reset
  // each sample) y_hat lies in the reading's cell, so |y_hat - y| <= Delta; a saturation reset
  // that acts moves y_hat toward y (y lies in the cell, y_hat- outside it). The pre-reset estimate
  // comes from an SSE twin stepped from the RKSE's state. (|y_hat - y| <= Delta/2 does not hold:
  // y_hat may sit at one edge of the cell while y is near the other; the worst case is printed.)
  const double delta = 10;
  for (double h : {50e-6, 250e-6}) {
    for (auto rule : {TransitionRule::boundary, TransitionRule::if_outside}) {
      const auto d = current_design(40, h, delta, 0.707, rule);
      double worst = 0, worst_late = 0;
      for (std::uint64_t seed = 1; seed <= 40; ++seed) {
        const Trajectory t = random_trajectory(seed, h, 4000);
        KinematicEstimator<double> r(d.coeffs, ResetMode::reset), twin(d.coeffs, ResetMode::none);
        r.init(rkse::quantize_count(t.y[0], delta), t.a[0]);
        for (std::size_t k = 1; k < t.y.size(); ++k) {
          const Count c = rkse::quantize_count(t.y[k], delta);
          twin.init(r.count(), t.a[k - 1], r.y_offset_um(), r.v_mps());
          twin.step(c, t.a[k]);
          const Status st = r.step(c, t.a[k]);
          const double err = std::fabs(r.y_um() - t.y[k]);
          ASSERT_LE(err, delta * (1 + 1e-12)) << seed << " " << k;
          if (rkse::has(st, Status::saturation_reset) && !rkse::has(st, Status::transition_reset)) {
            ASSERT_LE(err, std::fabs(twin.y_um() - t.y[k]) * (1 + 1e-12)) << seed << " " << k;
          }
          worst = std::max(worst, err);
          if (static_cast<double>(k) * h > 0.1) worst_late = std::max(worst_late, err);
        }
      }
      std::printf("h %g rule %d: worst |y_hat - y| %.3f um, after 0.1 s %.3f um (Delta %.0f)\n", h,
                  static_cast<int>(rule), worst, worst_late, delta);
    }
  }
}

TEST(CurrentForm, AgreesWithThePaperFormAsHGoesToZero) {
  // Both forms discretise the continuous estimator (15). The current form takes y_q(k) at t_k,
  // the paper's from t_k on, so for a y_q step of Delta their responses differ by about
  // Delta (s(t + h) - s(t)) <= Delta l1 h (s the step response, slope at most l1 for zeta <= 1);
  // the a_m path differs by O(h) of the motion, k_y |v| h. Bound per sample, summed over the
  // transitions inside one settling time: 2 (l1 Delta n_tr + k_y max|v|) h. Checked at 1 us on
  // the Table III trajectory (r = 50 um at 10 Hz), and that the gap shrinks in proportion to h.
  const double delta = 10, f0 = 10, r = 50;
  auto run = [&](double h, ResetMode mode) {
    design::KinematicSpec s;
    s.bandwidth_hz = 30;
    s.step_s = h;
    s.resolution_um = delta;
    s.form = DiscreteForm::paper;
    const auto p = design::design_kinematic(s);
    s.form = DiscreteForm::current;
    const auto c = design::design_kinematic(s);
    KinematicEstimator<double> ep(p.coeffs, mode), ec(c.coeffs, mode);
    const double w = 2 * kPi * f0;
    auto y_at = [&](double t) { return 23 + r * std::sin(w * t); };
    ep.init(rkse::quantize_count(y_at(0), delta), 0.0);
    ec.init(rkse::quantize_count(y_at(0), delta), 0.0);
    double gap = 0;
    const long n = static_cast<long>(0.2 / h);
    for (long k = 1; k <= n; ++k) {
      const double t = k * h;
      // a_m(k) is the acceleration held over [t_k, t_{k+1}): its mean over the period.
      const double a = r * (std::sin(w * (t + h)) - std::sin(w * t) - w * h * std::cos(w * t)) * 2 / (h * h) / kKy;
      const Count cnt = rkse::quantize_count(y_at(t), delta);
      ep.step(cnt, a);
      ec.step(cnt, a);
      if (t > 0.05) gap = std::max(gap, std::fabs(ep.y_um() - ec.y_um()));
    }
    const double l1 = c.l(0), vmax = r * w / kKy;
    const double settle = 4 / (0.707 * 2 * kPi * 30);                      // s
    const double n_tr = std::ceil(settle * r * w / delta) + 1;              // transitions in it, at most
    return std::pair<double, double>(gap, 2 * (l1 * delta * n_tr + kKy * vmax) * h);
  };
  for (ResetMode mode : {ResetMode::none, ResetMode::reset}) {
    const auto [gap1, bound1] = run(1e-6, mode);
    const auto [gap10, bound10] = run(10e-6, mode);
    std::printf("%s: gap %.3g um at 1 us (bound %.3g), %.3g um at 10 us (bound %.3g)\n",
                mode == ResetMode::none ? "sse" : "rkse", gap1, bound1, gap10, bound10);
    EXPECT_LE(gap1, bound1);
    EXPECT_LE(gap10, bound10);
    EXPECT_GT(gap10 / gap1, 4.0);   // O(h): ten times the period, several times the gap
    EXPECT_LT(gap10 / gap1, 25.0);
  }
}

// Float against double over 1e6 steps at h = 50 us, 50 m from the origin (the count carries the
// magnitude), on a 0.1 m/s sinusoidal motion with accelerometer noise; the current form's float
// error is held to that of the paper's form on the same data (and to absolute bounds).
std::pair<double, double> float_error(DiscreteForm form) {
  const double h = 50e-6, delta = 10;
  design::KinematicSpec s;
  s.bandwidth_hz = 40;
  s.step_s = h;
  s.resolution_um = delta;
  s.form = form;
  const auto d = design::design_kinematic(s);
  KinematicEstimator<double> ed(d.coeffs, ResetMode::reset);
  KinematicEstimator<float> ef(design::to_float(d.coeffs), ResetMode::reset);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0, 0.5);  // test input only
  double y = 5e7, v = 0;
  const Count c0 = rkse::quantize_count(y, delta);
  ed.init(c0, 0.0);
  ef.init(c0, 0.0f);
  double worst_y = 0, worst_v = 0;
  for (long k = 1; k <= 1000000; ++k) {
    const double a = 3 * std::sin(2 * kPi * 5 * k * h);
    y += kKy * (v * h + a * h * h / 2);
    v += a * h;
    const double am = a + noise(rng);
    const Count c = rkse::quantize_count(y, delta);
    ed.step(c, am);
    ef.step(c, static_cast<float>(am));
    worst_y = std::max(worst_y, std::fabs(ed.y_um() - ef.y_um()));
    worst_v = std::max(worst_v, std::fabs(static_cast<double>(ed.v_mps()) - static_cast<double>(ef.v_mps())));
  }
  return {worst_y, worst_v};
}

TEST(CurrentForm, FloatTracksDoubleOverAMillionSteps) {
  const auto [cy, cv] = float_error(DiscreteForm::current);
  const auto [py, pv] = float_error(DiscreteForm::paper);
  std::printf("float - double over 1e6 steps: current %.3g um, %.3g m/s; paper %.3g um, %.3g m/s\n", cy, cv, py, pv);
  EXPECT_LT(cy, 1e-2);  // um: a rounding random walk of the ~0.1 m/s velocity over 50 s
  EXPECT_LT(cv, 1e-4);  // m/s
  EXPECT_LT(cy, 2 * py + 1e-4);
  EXPECT_LT(cv, 2 * pv + 1e-6);
}

}  // namespace
