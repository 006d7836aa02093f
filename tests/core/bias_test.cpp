// The RKSE with an accelerometer-bias state (rkse_bias), each property against an independent
// result: the continuous poles against the requested ones and the discrete error dynamics against
// exp(lambda h) (Eigen's eigen-solver), the Lyapunov equation by its residual, a constant bias
// against the analytic fixed point, recovery from a bias step and a bias drift against the 2-state
// RKSE on the same samples, and float against double.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <vector>

#include "rkse/bias_estimator.hpp"
#include "rkse/design/bias.hpp"
#include "rkse/design/kinematic.hpp"
#include "rkse/design/linalg.hpp"
#include "rkse/kinematic_estimator.hpp"
#include "rkse/quantizer.hpp"

namespace {

using rkse::BiasEstimator;
using rkse::Count;
using rkse::Status;
namespace design = rkse::design;
using cd = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;

design::BiasSpec spec(double f_n = 40, double f_b = 10, double h = 50e-6, double delta = 10) {
  design::BiasSpec s;
  s.bandwidth_hz = f_n;
  s.bias_bandwidth_hz = f_b;
  s.step_s = h;
  s.resolution_um = delta;
  return s;
}

// The requested poles 2 pi f_n (-zeta +- j sqrt(1 - zeta^2)) and -2 pi f_b, sorted by imaginary part.
std::vector<cd> requested(double f_n, double zeta, double f_b) {
  const double wn = 2 * kPi * f_n;
  std::vector<cd> p = {cd(-zeta * wn, -wn * std::sqrt(1 - zeta * zeta)), cd(-2 * kPi * f_b, 0),
                       cd(-zeta * wn, wn * std::sqrt(1 - zeta * zeta))};
  return p;
}

std::vector<cd> sorted(std::vector<cd> v) {
  std::sort(v.begin(), v.end(), [](cd a, cd b) { return a.imag() < b.imag(); });
  return v;
}

TEST(BiasDesign, ContinuousPolesAreTheRequestedOnes) {
  for (double f_b : {2.0, 10.0, 40.0}) {
    const design::BiasDesign d = design::design_bias(spec(40, f_b));
    // Eigen's eigen-solver on A_e, independent of the polynomial algebra that gave L.
    Eigen::EigenSolver<Eigen::Matrix3d> es(d.a_e);
    std::vector<cd> got(es.eigenvalues().data(), es.eigenvalues().data() + 3);
    const std::vector<cd> want = requested(40, 0.707, f_b), g = sorted(got);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(std::abs(g[i] - want[i]), 0, 1e-6 * std::abs(want[i])) << f_b << " " << i;
  }
}

TEST(BiasDesign, DiscreteErrorDynamicsHaveThePolesExpLambdaH) {
  for (double h : {1e-6, 50e-6, 1e-3}) {
    const design::BiasDesign d = design::design_bias(spec(40, 10, h));
    // (I - K C) Phi_r formed here from the coefficients the core reads, against exp(lambda h).
    Eigen::Matrix3d phi_r;
    phi_r << 1, 1e6 * h, -1e6 * h * h / 2, 0, 1, -h, 0, 0, 1;
    const Eigen::Vector3d k(d.coeffs.k[0], d.coeffs.k[1], d.coeffs.k[2]);
    const Eigen::Matrix3d phi = (Eigen::Matrix3d::Identity() - k * Eigen::RowVector3d(1, 0, 0)) * phi_r;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) EXPECT_NEAR(phi(i, j), d.coeffs.phi[3 * i + j], 1e-12 * (1 + std::fabs(phi(i, j))));
    Eigen::EigenSolver<Eigen::Matrix3d> es(phi);
    std::vector<cd> got(es.eigenvalues().data(), es.eigenvalues().data() + 3), want = requested(40, 0.707, 10);
    for (cd& w : want) w = std::exp(w * h);
    got = sorted(got);
    want = sorted(want);
    // The eigenvalues of a matrix with a triple-ish cluster near 1 are sensitive: compare 1 - z.
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(std::abs(got[i] - want[i]), 0, 2e-5 * std::abs(1.0 - want[i])) << h << " " << i;
  }
}

TEST(BiasDesign, LyapunovWeightAndResetDirection) {
  const design::BiasDesign d = design::design_bias(spec());
  EXPECT_LT(design::dlyapunov_residual(d.phi, d.p, Eigen::Matrix3d::Identity()), 1e-9);
  // H = P^-1 C^T / (C P^-1 C^T): P H is parallel to C^T, i.e. its last two components vanish.
  const Eigen::Vector3d ph = d.p * d.h;
  EXPECT_EQ(d.h(0), 1.0);
  EXPECT_NEAR(ph(1) / ph(0), 0, 1e-9);
  EXPECT_NEAR(ph(2) / ph(0), 0, 1e-9);
  // A reset along H does not increase V = e^T P e for an error e with C e = r.
  const Eigen::Vector3d e(3, 1e-4, 0.05);
  const Eigen::Vector3d e2 = e - d.h * e(0);
  EXPECT_LE(e2.dot(d.p * e2), e.dot(d.p * e));
}

TEST(BiasDesign, BadSpecNamesTheParameter) {
  design::BiasSpec s = spec();
  s.bias_bandwidth_hz = 0;
  try {
    design::design_bias(s);
    FAIL();
  } catch (const design::DesignError& e) {
    EXPECT_NE(std::string(e.what()).find("bias_bandwidth_hz"), std::string::npos);
  }
  s = spec();
  s.reset_interval_s = 75e-6;
  EXPECT_THROW(design::design_bias(s), design::DesignError);
}

// A stage at rest inside a cell, a_m = b0: the fixed point of the linear iteration is
// [y, v, b_a] = [0, 0, b0] exactly (Phi_r [0; 0; b0] + Gamma_r b0 = [0; 0; b0]; no innovation).
TEST(BiasEstimator, ConstantBiasWithoutSteadyStateError) {
  const auto c = design::design_bias(spec()).coeffs;
  BiasEstimator<double> e(c);
  const double b0 = 0.37;
  ASSERT_EQ(e.init(7, b0, 0, 0, 0), Status::ok);
  for (int i = 0; i < 40000; ++i) e.step(7, b0);  // 2 s = 20 bias time constants
  EXPECT_NEAR(e.bias_mps2(), b0, 1e-9);
  EXPECT_NEAR(e.v_mps(), 0, 1e-9);
  EXPECT_NEAR(e.y_offset_um(), 0, 1e-6);
}

// Constant acceleration, a_m = a + b0 (the model is exact for a held a_m): the error dynamics
// are the designed linear ones plus resets that do not increase V = e^T P e, so the bias estimate
// converges to b0, within the quantization noise's spread and without an offset in the mean.
// (With a cell much finer than the motion per sample the resets act every sample and slow the
// convergence: after 2 s at Delta = 1e-3 um the error is still 0.02 m/s^2, V still decreasing.)
TEST(BiasEstimator, ConstantBiasUnderConstantAcceleration) {
  const double h = 50e-6, b0 = -0.25;
  for (double delta : {0.1, 10.0})
    for (double a : {0.02, 0.8}) {
      BiasEstimator<double> e(design::design_bias(spec(40, 10, h, delta)).coeffs);
      e.init(0, a + b0);
      double max_late = 0, mean_late = 0;
      int n = 0;
      for (int k = 1; k <= 80000; ++k) {
        const double t = k * h, y = 1e6 * a * t * t / 2;
        e.step(rkse::quantize_count(y, delta), a + b0);
        if (t > 3) {
          max_late = std::max(max_late, std::fabs(e.bias_mps2() - b0));
          mean_late += e.bias_mps2() - b0;
          ++n;
        }
      }
      mean_late /= n;
      EXPECT_LT(std::fabs(mean_late), delta < 1 ? 1e-4 : 2e-3) << delta << " " << a;
      EXPECT_LT(max_late, delta < 1 ? 1e-3 : 0.05) << delta << " " << a;
    }
}

struct SineRun {
  std::vector<double> err_bias, err_rkse, bias_hat;
  std::vector<double> e_bias;  // signed, y - y_hat
};

// A 10 Hz sinusoid of 50 um seen by a 10 um encoder every 50 us; a_m = a + bias(t).
template <class F>
SineRun run_sine(F bias_of_t, double duration_s) {
  const double h = 50e-6, delta = 10, r = 50, w = 2 * kPi * 10;
  BiasEstimator<double> eb(design::design_bias(spec(40, 10, h, delta)).coeffs);
  design::KinematicSpec ks;
  ks.bandwidth_hz = 40;
  ks.step_s = h;
  ks.resolution_um = delta;
  rkse::KinematicEstimator<double> er(design::design_kinematic(ks).coeffs, rkse::ResetMode::reset);
  SineRun out;
  const auto n = static_cast<int>(duration_s / h);
  for (int k = 0; k <= n; ++k) {
    const double t = k * h, y = r * std::sin(w * t), a = -r * 1e-6 * w * w * std::sin(w * t);
    const Count q = rkse::quantize_count(y, delta);
    const double am = a + bias_of_t(t);
    if (k == 0) {
      eb.init(q, am, 0, r * 1e-6 * w);
      er.init(q, am, 0, r * 1e-6 * w);
      continue;
    }
    eb.step(q, am);
    er.step(q, am);
    out.err_bias.push_back(std::fabs(eb.y_um() - y));
    out.e_bias.push_back(y - eb.y_um());
    out.err_rkse.push_back(std::fabs(er.y_um() - y));
    out.bias_hat.push_back(eb.bias_mps2());
  }
  return out;
}

double rms(const std::vector<double>& v, std::size_t from, std::size_t to) {
  double s = 0;
  for (std::size_t i = from; i < to; ++i) s += v[i] * v[i];
  return std::sqrt(s / static_cast<double>(to - from));
}

TEST(BiasEstimator, RecoversFromABiasStep) {
  // +0.5 m/s^2 from t = 0.5 s for good (the fault study's step); compared with the same run
  // without it, sample by sample.
  const double t0 = 0.5, h = 50e-6;
  const SineRun clean = run_sine([](double) { return 0.0; }, 1.5);
  const SineRun step = run_sine([t0](double t) { return t >= t0 ? 0.5 : 0.0; }, 1.5);
  const auto i0 = static_cast<std::size_t>(t0 / h);
  std::size_t last_out = i0;
  for (std::size_t i = i0; i < step.err_bias.size(); ++i)
    if (step.err_bias[i] > clean.err_bias[i] + 0.1) last_out = i;
  const double recovery_s = (static_cast<double>(last_out - i0)) * h;
  EXPECT_LT(recovery_s, 0.5);  // finite: recovered well before the end
  const std::size_t n = step.err_bias.size();
  EXPECT_NEAR(step.bias_hat[n - 1], 0.5, 0.05);
  // The 2-state RKSE carries the bias as a position error for good.
  EXPECT_GT(rms(step.err_rkse, n - 4000, n), rms(clean.err_rkse, n - 4000, n) + 0.5);
  EXPECT_LT(rms(step.err_bias, n - 4000, n), rms(clean.err_bias, n - 4000, n) * 1.1 + 0.02);
}

TEST(BiasEstimator, BoundedErrorUnderASlowDrift) {
  // The bias drifts at 1 m/s^2 per s from t = 0.2 s: RKSE's error grows with it, rkse_bias's does not.
  const double h = 50e-6;
  const SineRun d = run_sine([](double t) { return t > 0.2 ? (t - 0.2) : 0.0; }, 2.2);
  const auto w = static_cast<std::size_t>(0.2 / h);
  const std::size_t n = d.err_bias.size();
  const double early_r = rms(d.err_rkse, 0, w), late_r = rms(d.err_rkse, n - w, n);
  const double early_b = rms(d.err_bias, 0, w), late_b = rms(d.err_bias, n - w, n);
  EXPECT_GT(late_r, 2 * early_r);
  EXPECT_LT(late_b, 1.3 * early_b + 0.05);
  // A ramp rate beta of the bias: the linear error dynamics settle at e_y = beta / l3 (-0.25 um),
  // e_b = -l2 e_y (0.02 m/s^2), a constant lag, not a growing one.
  EXPECT_NEAR(d.bias_hat[n - 1], 2.0, 0.1);
  // The lag itself, against the clean run on the same motion: the linear error dynamics put the
  // mean of e_y at beta / l3 (l3 from the design, -0.252 um here); the resets, which pull the
  // estimate into the cell, only reduce it (measured -0.145 um): same sign, no larger.
  const SineRun clean = run_sine([](double) { return 0.0; }, 2.2);
  const double l3 = design::design_bias(spec(40, 10, h, 10)).l(2);
  const auto half = static_cast<std::size_t>(0.5 / h);
  double shift = 0;
  for (std::size_t i = n - half; i < n; ++i) shift += d.e_bias[i] - clean.e_bias[i];
  shift /= static_cast<double>(half);
  EXPECT_LT(shift, 0.3 / l3) << "l3 = " << l3;
  EXPECT_GT(shift, 1.0 / l3 - 0.02) << "l3 = " << l3;
}

TEST(BiasEstimator, FloatFollowsDouble) {
  const auto cd_ = design::design_bias(spec()).coeffs;
  BiasEstimator<double> ed(cd_);
  BiasEstimator<float> ef(design::to_float(cd_));
  const double h = 50e-6, r = 50, w = 2 * kPi * 10;
  double worst = 0;
  for (int k = 0; k <= 20000; ++k) {
    const double t = k * h, y = 1e5 + r * std::sin(w * t), am = -r * 1e-6 * w * w * std::sin(w * t) + 0.3;
    const Count q = rkse::quantize_count(y, 10.0);
    if (k == 0) {
      ed.init(q, am);
      ef.init(q, static_cast<float>(am));
      continue;
    }
    ed.step(q, am);
    ef.step(q, static_cast<float>(am));
    worst = std::max(worst, std::fabs(ed.y_um() - ef.y_um()));
  }
  EXPECT_LT(worst, 0.05);
  EXPECT_NEAR(ef.bias_mps2(), ed.bias_mps2(), 1e-3);
}

TEST(BiasEstimator, RejectsBadInputAndNeverEmitsNonFinite) {
  auto c = design::design_bias(spec()).coeffs;
  BiasEstimator<double> bad;
  c.h[0] = 0.5;
  EXPECT_EQ(bad.configure(c), Status::invalid_config);
  EXPECT_EQ(bad.step(0, 0.0), Status::invalid_config);
  c = design::design_bias(spec()).coeffs;
  BiasEstimator<double> e(c);
  e.init(0, 0.0);
  EXPECT_TRUE(rkse::has(e.step(0, std::numeric_limits<double>::quiet_NaN()), Status::input_rejected));
  EXPECT_EQ(e.step(0, 0.0, -1.0), Status::step_rejected);
  e.step(0, 1e300);
  e.step(0, 1e300);
  EXPECT_TRUE(std::isfinite(e.y_um()) && std::isfinite(e.v_mps()) && std::isfinite(e.bias_mps2()));
  // A state at the edge of double: the prediction overflows in y; the saturation reset brings y
  // back into the cell (its clamp of an infinite y is finite), or, were the state still not finite,
  // the fallback to the reading at rest. Either way finite, and no input was bad.
  e.init(0, 0.0, std::numeric_limits<double>::max(), std::numeric_limits<double>::max() / c.ky);
  const Status fb = e.step(0, 0.0);
  EXPECT_FALSE(rkse::has(fb, Status::input_rejected));
  EXPECT_TRUE(std::isfinite(e.y_um()) && std::isfinite(e.v_mps()) && std::isfinite(e.bias_mps2()));
  EXPECT_TRUE(rkse::has(fb, Status::state_fallback) || std::fabs(e.y_offset_um()) <= c.delta_um / 2);
  // A period other than the nominal: predicted over it (exact for a held a_m at rest).
  BiasEstimator<double> f(c);
  f.init(0, 0.2, 0, 0, 0.2);
  EXPECT_TRUE(rkse::has(f.step(0, 0.2, 1e-3), Status::rediscretized));
  EXPECT_NEAR(f.bias_mps2(), 0.2, 1e-12);
  EXPECT_NEAR(f.y_offset_um(), 0, 1e-9);
}

}  // namespace
