// Behaviour of the SSE (15)-(16) and RKSE (17)-(28) step objects, each checked against an
// independent result: the reset equations, a fine RK4 integration, the analytic transfer
// functions, the Lyapunov function of the proof of Lemma 1, and float against double.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <random>

#include "../common/rk4.hpp"
#include "alloc_guard.hpp"
#include "rkse/design/kinematic.hpp"
#include "rkse/kinematic_estimator.hpp"

namespace {

using rkse::Count;
using rkse::KinematicEstimator;
using rkse::ResetMode;
using rkse::Status;
namespace design = rkse::design;
constexpr double kPi = 3.14159265358979323846;

design::KinematicDesign paper_design(double f_n = 30, double step_s = 50e-6, double delta = 10) {
  design::KinematicSpec s;
  s.bandwidth_hz = f_n;
  s.step_s = step_s;
  s.resolution_um = delta;
  s.form = rkse::DiscreteForm::paper;  // this file tests the paper's form; current_form_test.cpp the other
  return design::design_kinematic(s);
}

// Coefficients that do not propagate at all (Phi = I, Gamma = 0): a step applies only the resets,
// so the reset maps can be checked in isolation.
rkse::EstimatorCoeffs<double> reset_only(const design::KinematicDesign& d) {
  rkse::EstimatorCoeffs<double> c = d.coeffs;
  c.phi[0][0] = 1; c.phi[0][1] = 0; c.phi[1][0] = 0; c.phi[1][1] = 1;
  c.gamma_u[0] = 0; c.gamma_u[1] = 0;
  return c;
}

TEST(Rkse, TransitionResetLandsExactlyOnTheCrossedBoundary) {
  const auto d = paper_design();
  KinematicEstimator<double> e(reset_only(d), ResetMode::reset);
  std::mt19937_64 rng(1);  // test inputs only; results do not depend on the library's streams
  std::uniform_real_distribution<double> off(-40, 40), vel(-0.1, 0.1);
  for (int i = 0; i < 2000; ++i) {
    const Count c0 = static_cast<Count>(i % 97) - 48;
    e.init(c0, 0.0, off(rng), vel(rng));
    const double yhat_before = e.y_um();
    const Count c1 = (i % 2) ? c0 + 1 : c0 - 1;
    const Status st = e.step(c1, 0.0);
    ASSERT_TRUE(rkse::has(st, Status::transition_reset));
    // eq. (21): y_hat = (y_q(t) + y_q(t-)) / 2, bit for bit.
    EXPECT_EQ(e.y_um(), 0.5 * (c0 * 10.0 + c1 * 10.0));
    EXPECT_EQ(e.y_offset_um(), c1 > c0 ? -5.0 : 5.0);
    // eq. (26): the velocity moves along H by the same residual.
    (void)yhat_before;
  }
}

TEST(Rkse, TransitionResetVelocityFollowsH) {
  const auto d = paper_design();
  KinematicEstimator<double> e(reset_only(d), ResetMode::reset);
  e.init(3, 0.0, 2.0, 0.05);
  e.step(4, 0.0);
  // pre-reset y_hat = 32 um, boundary 35 um: residual -3 um; v = 0.05 - h2 * (-3)
  EXPECT_NEAR(e.v_mps(), 0.05 + d.h(1) * 3.0, 1e-18);
}

TEST(Rkse, MultiLevelJumpResetsToTheBoundaryNextToTheNewLevel) {
  const auto d = paper_design();
  KinematicEstimator<double> e(reset_only(d), ResetMode::reset);
  e.init(0, 0.0, 0.0, 0.0);
  const Status up = e.step(3, 0.0);
  EXPECT_TRUE(rkse::has(up, Status::multi_level_jump));
  EXPECT_EQ(e.y_um(), 25.0);  // last boundary crossed going up: (3 - 0.5) * 10
  const Status down = e.step(-2, 0.0);
  EXPECT_TRUE(rkse::has(down, Status::multi_level_jump));
  EXPECT_EQ(e.y_um(), -15.0);  // going down: (-2 + 0.5) * 10
}

TEST(Rkse, SaturationResetFollowsEq24) {
  const auto d = paper_design();
  KinematicEstimator<double> e(reset_only(d), ResetMode::reset);
  for (double off : {-12.0, -5.0000001, -5.0, -4.9, 0.0, 3.0, 5.0, 5.2, 17.0}) {
    e.init(7, 0.0, off, 0.01);
    const Status st = e.step(7, 0.0);
    const bool over = std::fabs(off) > 5.0;
    EXPECT_EQ(rkse::has(st, Status::saturation_reset), over) << off;
    // eq. (24): y_q + Sat(y_hat - y_q) if |y_hat - y_q| > Delta/2, else unchanged.
    const double expect = over ? 70.0 + (off > 0 ? 5.0 : -5.0) : 70.0 + off;
    EXPECT_EQ(e.y_um(), expect) << off;
    const double expect_v = over ? 0.01 - d.h(1) * (off - (off > 0 ? 5.0 : -5.0)) : 0.01;
    EXPECT_DOUBLE_EQ(e.v_mps(), expect_v);
  }
}

TEST(Rkse, SaturationResetOnlyEveryResetInterval) {
  design::KinematicSpec s;
  s.step_s = 50e-6;
  s.reset_interval_s = 200e-6;  // every 4th sample
  s.form = rkse::DiscreteForm::paper;
  const auto d = design::design_kinematic(s);
  KinematicEstimator<double> e(reset_only(d), ResetMode::reset);
  e.init(0, 0.0, 9.0, 0.0);
  int first = -1;
  for (int k = 1; k <= 12; ++k) {
    const Status st = e.step(0, 0.0);
    if (rkse::has(st, Status::saturation_reset) && first < 0) first = k;
    if (k % 4) {
      EXPECT_FALSE(rkse::has(st, Status::saturation_reset)) << k;
    }
  }
  EXPECT_EQ(first, 4);
  EXPECT_EQ(e.y_um(), 5.0);
}

TEST(Rkse, LyapunovFunctionDoesNotIncreaseAtResets) {
  // Proof of Lemma 1: V = e^T P e with e = x - x_hat is non-increasing at t_{k,1} and t_{k,2}.
  for (double f_n : {10.0, 30.0, 100.0, 300.0}) {
    const auto d = paper_design(f_n);
    KinematicEstimator<double> e(reset_only(d), ResetMode::reset);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    auto V = [&](double ey, double ev) { return d.p(0, 0) * ey * ey + 2 * d.p(0, 1) * ey * ev + d.p(1, 1) * ev * ev; };
    for (int i = 0; i < 5000; ++i) {
      const double v_true = 0.05 * u(rng);
      const double yhat0 = 30 * u(rng), vhat0 = v_true + 0.01 * u(rng);
      // transition: the true position sits on the boundary between counts 0 and 1 (y = 5 um)
      e.init(0, 0.0, yhat0, vhat0);
      const double v_before = V(5.0 - e.y_um(), v_true - e.v_mps());
      e.step(1, 0.0);
      const double v_after = V(5.0 - e.y_um(), v_true - e.v_mps());
      EXPECT_LE(v_after, v_before * (1 + 1e-12) + 1e-300);
      // saturation: the true position anywhere in cell 0, the estimate anywhere
      const double y_true = 5.0 * u(rng);
      e.init(0, 0.0, yhat0, vhat0);
      const double s_before = V(y_true - e.y_um(), v_true - e.v_mps());
      e.step(0, 0.0);
      const double s_after = V(y_true - e.y_um(), v_true - e.v_mps());
      EXPECT_LE(s_after, s_before * (1 + 1e-12) + 1e-300);
    }
  }
}

TEST(Sse, ZohStepMatchesFineRk4) {
  for (double f_n : {5.0, 30.0, 200.0, 1000.0}) {
    for (double h : {50e-6, 200e-6, 1e-3}) {
      const auto d = paper_design(f_n, h);
      KinematicEstimator<double> e(d.coeffs, ResetMode::none);
      const rkse::test::SseContinuous ref{1e6, d.l(0), d.l(1), 1.0};
      std::array<double, 2> x{3.0, 0.002};
      e.init(0, 0.0, x[0], x[1]);
      Count q = 0;
      double a = 0.0;
      for (int k = 1; k <= 40; ++k) {
        x = ref.rk4(x, a, q * 10.0, h, 400);
        q = (k * 7) % 5 - 2;
        a = std::sin(0.3 * k) * 2.0;
        e.step(q, a);
        // Relative to the state's size in balanced units (v compared with w_n y / k_y).
        const double y_scale = std::fabs(x[0]) + 10.0;
        const double v_scale = std::fabs(x[1]) + 2 * kPi * f_n * y_scale / 1e6;
        EXPECT_NEAR(e.y_um(), x[0], 1e-9 * y_scale) << f_n << " " << h << " " << k;
        EXPECT_NEAR(e.v_mps(), x[1], 1e-9 * v_scale) << f_n << " " << h << " " << k;
      }
    }
  }
}

TEST(Sse, OffNominalPeriodIsExactToo) {
  const auto d = paper_design(50);
  KinematicEstimator<double> e(d.coeffs, ResetMode::none);
  const rkse::test::SseContinuous ref{1e6, d.l(0), d.l(1), 1.0};
  std::array<double, 2> x{-2.0, 0.01};
  e.init(0, 1.5, x[0], x[1]);
  const double hs[] = {37e-6, 50e-6, 113e-6, 1e-3, 5e-3, 20e-6};
  double a = 1.5;
  for (int k = 0; k < 60; ++k) {
    const double h = hs[k % 6];
    x = ref.rk4(x, a, 0.0, h, 2000);
    a = std::cos(0.2 * k);
    const Status st = e.step(0, a, h);
    EXPECT_EQ(rkse::has(st, Status::rediscretized), h != 50e-6);
    EXPECT_NEAR(e.y_um(), x[0], 1e-9 * (std::fabs(x[0]) + 10.0));
    EXPECT_NEAR(e.v_mps(), x[1], 1e-9 * (std::fabs(x[1]) + 1e-3));
  }
}

TEST(Sse, CoreZohMatchesDesignZoh) {
  // The core's own expm (Taylor, balanced, fixed size) against Eigen's Pade expm.
  for (double f_n : {1.0, 30.0, 500.0, 3000.0})
    for (double h : {1e-6, 50e-6, 1e-3, 0.1}) {
      const auto d = paper_design(f_n, h);
      double phi[2][2], gamma[2];
      rkse::detail::zoh_kinematic(d.l(0), d.l(1), 1e6, 1.0, h, phi, gamma);
      for (int i = 0; i < 2; ++i) {
        for (int j = 0; j < 2; ++j)
          EXPECT_NEAR(phi[i][j], d.phi(i, j), 1e-11 * (std::fabs(d.phi(i, j)) + (i == 0 && j == 1 ? 1e6 * h : i == 1 && j == 0 ? 1e-6 : 1)));
        EXPECT_NEAR(gamma[i], d.gamma(i, 0), 1e-11 * (std::fabs(d.gamma(i, 0)) + 1e-12));
      }
    }
}

// Steady-state complex gain of the estimate's y to a sinusoid in one input, sampled every h.
std::complex<double> measured_gain(const design::KinematicDesign& d, double f_hz, bool from_yq) {
  // y_q as counts of a tiny resolution, so quantisation is far below the tolerance.
  auto c = d.coeffs;
  c.delta_um = 1e-6;
  KinematicEstimator<double> e(c, ResetMode::none);
  const double h = c.step_s, w = 2 * kPi * f_hz, amp = 1000.0;
  const int per_period = static_cast<int>(std::lround(1.0 / (f_hz * h)));
  const int settle = per_period * static_cast<int>(std::max(1.0, std::ceil(0.25 * f_hz)));  // >= 0.25 s
  std::complex<double> acc = 0;
  int n = 0;
  e.init(0, 0.0);
  const int total = settle + 10 * per_period;
  for (int k = 1; k <= total; ++k) {
    const double s = std::sin(w * k * h);
    const Count q = from_yq ? static_cast<Count>(std::llround(amp * s / 1e-6)) : 0;
    e.step(q, from_yq ? 0.0 : amp * s);
    if (k > settle) {
      acc += e.y_um() * std::exp(std::complex<double>(0, -w * k * h));
      ++n;
    }
  }
  return acc * 2.0 / (static_cast<double>(n) * amp) * std::complex<double>(0, 1);
}

TEST(Sse, FrequencyResponseMatchesTransferFunctions) {
  // From (15)-(16): y_hat(s) = [(l1 s + k l2) y_q(s) + k a_m(s)] / (s^2 + l1 s + k l2).
  // Inputs are sampled and held: the ZOH adds exp(-j w h / 2) sinc(w h / 2), the rest is the
  // continuous transfer function.
  const auto d = paper_design(40, 50e-6);
  const double k = 1e6, l1 = d.l(0), l2 = d.l(1), h = 50e-6;
  for (double f : {2.0, 10.0, 40.0, 100.0, 400.0}) {
    const std::complex<double> s(0, 2 * kPi * f);
    const double wh2 = kPi * f * h;
    const std::complex<double> zoh = std::exp(std::complex<double>(0, -wh2)) * (std::sin(wh2) / wh2);
    const std::complex<double> den = s * s + l1 * s + k * l2;
    const std::complex<double> g_yq = (l1 * s + k * l2) / den * zoh;
    const std::complex<double> g_a = k / den * zoh;
    const std::complex<double> m_yq = measured_gain(d, f, true);
    const std::complex<double> m_a = measured_gain(d, f, false);
    EXPECT_LT(std::abs(m_yq - g_yq) / std::abs(g_yq), 2e-3) << f << " Hz from y_q";
    EXPECT_LT(std::abs(m_a - g_a) / std::abs(g_a), 2e-3) << f << " Hz from a_m";
  }
}

TEST(Rkse, FloatAgreesWithDoubleOverAMillionSteps) {
  const auto d = paper_design(30);
  KinematicEstimator<double> ed(d.coeffs, ResetMode::reset);
  KinematicEstimator<float> ef(design::to_float(d.coeffs), ResetMode::reset);
  ed.init(0, 0.0);
  ef.init(0, 0.0f);
  // A sinusoidal stage y = 50 sin(2 pi 10 t) um, exact acceleration plus a deterministic ripple.
  const double h = 50e-6, w = 2 * kPi * 10;
  double max_dy = 0, max_dv = 0;
  for (int k = 1; k <= 1000000; ++k) {
    const double t = k * h;
    const double y = 50 * std::sin(w * t) + 0.37;
    const double a = -50e-6 * w * w * std::sin(w * t) + 0.3 * std::sin(1234.5 * t);
    const Count q = rkse::quantize_count(y, 10.0);
    ed.step(q, a);
    ef.step(q, static_cast<float>(a));
    max_dy = std::max(max_dy, std::fabs(ed.y_um() - ef.y_um()));
    max_dv = std::max(max_dv, std::fabs(ed.v_mps() - static_cast<double>(ef.v_mps())));
  }
  // float carries ~7 digits of a +-5 um offset and of a ~3 mm/s velocity.
  EXPECT_LT(max_dy, 1e-4);
  EXPECT_LT(max_dv, 1e-6);
  RecordProperty("max_dy_um", std::to_string(max_dy));
  RecordProperty("max_dv_mps", std::to_string(max_dv));
}

TEST(Estimator, NonFiniteInputIsRejectedAndStateKept) {
  const auto d = paper_design();
  for (ResetMode m : {ResetMode::none, ResetMode::reset}) {
    KinematicEstimator<double> a(d.coeffs, m), b(d.coeffs, m);
    a.init(0, 0.5);
    b.init(0, 0.5);
    const double bad[] = {std::nan(""), HUGE_VAL, -HUGE_VAL};
    for (double x : bad) {
      const Status st = a.step(1, x);
      b.step(1, 0.5);  // the last valid value is held
      EXPECT_TRUE(rkse::has(st, Status::input_rejected));
      EXPECT_TRUE(std::isfinite(a.y_um()) && std::isfinite(a.v_mps()));
      EXPECT_EQ(a.y_um(), b.y_um());
      EXPECT_EQ(a.v_mps(), b.v_mps());
    }
    const double y = a.y_um();
    EXPECT_EQ(a.step(1, 0.0, std::nan("")), Status::step_rejected);
    EXPECT_EQ(a.step(1, 0.0, -1e-3), Status::step_rejected);
    EXPECT_EQ(a.step(1, 0.0, 0.0), Status::step_rejected);
    EXPECT_EQ(a.y_um(), y);
  }
}

TEST(Estimator, InvalidCoefficientsRefuseToRun) {
  auto c = paper_design().coeffs;
  c.phi[0][1] = std::nan("");
  KinematicEstimator<double> e;
  EXPECT_EQ(e.configure(c, ResetMode::reset), Status::invalid_config);
  EXPECT_EQ(e.step(0, 0.0), Status::invalid_config);
  EXPECT_EQ(e.y_um(), 0.0);
}

TEST(Estimator, FirstStepWithoutInitInitialises) {
  const auto d = paper_design();
  KinematicEstimator<double> e(d.coeffs, ResetMode::reset);
  const Status st = e.step(42, 0.0);
  EXPECT_TRUE(rkse::has(st, Status::not_initialized));
  EXPECT_EQ(e.y_um(), 420.0);
}

TEST(Estimator, StepNeverAllocates) {
  const auto d = paper_design();
  KinematicEstimator<double> e(d.coeffs, ResetMode::reset);
  KinematicEstimator<float> f(design::to_float(d.coeffs), ResetMode::reset);
  e.init(0, 0.0);
  f.init(0, 0.0f);
  const long n = rkse::test::allocations_during([&] {
    for (int k = 0; k < 10000; ++k) {
      e.step(k / 7, 0.1);
      f.step(k / 7, 0.1f);
      e.step(k / 7, 0.1, 73e-6);
    }
  });
  EXPECT_EQ(n, 0);
}

}  // namespace

namespace {
TEST(Rkse, SaturateNowAppliesEq27AtOnce) {
  // k = 0 in eq. (22): the saturation reset at t_0, right after init.
  const auto d = paper_design();
  KinematicEstimator<double> e(d.coeffs, ResetMode::reset);
  e.init(2, 0.0, -9.0, 0.01);  // y_hat = 11 um, the cell of count 2 is [15, 25)
  EXPECT_EQ(e.saturate_now(), Status::saturation_reset);
  EXPECT_EQ(e.y_um(), 15.0);  // y_q - Delta/2
  EXPECT_DOUBLE_EQ(e.v_mps(), 0.01 - d.h(1) * (-9.0 + 5.0));
  EXPECT_EQ(e.saturate_now(), Status::ok);  // inside the cell now: nothing to do
  KinematicEstimator<double> s(d.coeffs, ResetMode::none);
  s.init(2, 0.0, -9.0, 0.01);
  EXPECT_EQ(s.saturate_now(), Status::ok);  // the SSE has no resets
  EXPECT_EQ(s.y_um(), 11.0);
}
}  // namespace
