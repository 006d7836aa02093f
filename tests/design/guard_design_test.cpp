// The guard's derivation (rkse::design::design_guard, docs/estimators.md "Sensor faults") against
// Monte-Carlo runs of its reference predictor on clean data: each part of the velocity-error bound
// against the error it bounds, measured independently (the velocity of a simulated trajectory).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "rkse/design/guard.hpp"
#include "rkse/kalman_estimator.hpp"
#include "rkse/sensor_guard.hpp"
#include "rkse/common/random.hpp"

namespace {

namespace d = rkse::design;
using rkse::Count;
constexpr double kPi = 3.14159265358979323846;

// A smooth trajectory with a changing acceleration (two sines, |a| up to ~20 m/s^2) plus a
// constant-acceleration part y0 + v0 t + c t^2 / 2.
struct Motion {
  double a1 = 2000, f1 = 3, a2 = 50, f2 = 90;  // um, Hz
  double y0 = 3, v0 = 0, c = 0;                 // um, m/s, m/s^2
  double y(double t) const {
    return y0 + 1e6 * (v0 * t + 0.5 * c * t * t) + a1 * std::sin(2 * kPi * f1 * t) + a2 * std::sin(2 * kPi * f2 * t);
  }
  double v(double t) const {
    return v0 + c * t + 1e-6 * (a1 * 2 * kPi * f1 * std::cos(2 * kPi * f1 * t) + a2 * 2 * kPi * f2 * std::cos(2 * kPi * f2 * t));
  }
  double a(double t) const {
    return c - 1e-6 * (a1 * std::pow(2 * kPi * f1, 2) * std::sin(2 * kPi * f1 * t) +
                       a2 * std::pow(2 * kPi * f2, 2) * std::sin(2 * kPi * f2 * t));
  }
};

struct Outcome {
  double max_ratio = 0;           // max |e_v| / (the guard's bound at that sample)
  std::vector<double> ev;         // the reference's velocity error per sample
  std::uint64_t flags = 0;
};

// The guard (with every check) over n samples of `m`, the reference predictor's velocity error
// against the truth at each sample.
Outcome run(const d::GuardSpec& spec, double h, double delta, double sigma, const Motion& m, int n, std::uint64_t seed,
        bool quantise = true) {
  const d::GuardDesign gd = d::design_guard(spec, delta, h, 1e6);
  d::KalmanSpec ks;  // any estimator: the guard's thresholds are its reference's
  ks.step_s = h;
  ks.resolution_um = delta;
  rkse::SensorGuard<rkse::Kkf<double>, double> g(rkse::Kkf<double>(d::design_kalman(ks).coeffs), gd.config);
  rkse::common::NormalGenerator noise(seed);
  auto count = [&](double y) { return quantise ? rkse::quantize_count(y, delta) : static_cast<Count>(std::llround(y / delta)); };
  Outcome r;
  g.init(count(m.y(0)), m.a(0) + sigma * noise.next(), m.y(0) - static_cast<double>(count(m.y(0))) * delta, m.v(0));
  for (int k = 1; k < n; ++k) {
    const double t = k * h;
    const double bound = g.velocity_error_bound_mps();
    const double e = g.reference_v_mps() - m.v(t - h);
    r.max_ratio = std::max(r.max_ratio, std::fabs(e) / bound);
    r.ev.push_back(e);
    r.flags += (rkse::bits(g.step(count(m.y(t)), m.a(t) + sigma * noise.next())) & 0x3e00u) != 0;
  }
  return r;
}

double rms(const std::vector<double>& x) {
  double s = 0;
  for (double v : x) s += v * v;
  return std::sqrt(s / static_cast<double>(x.size()));
}

TEST(GuardDesign, NormalQuantileAndRepeatProbability) {
  EXPECT_NEAR(d::normal_two_sided_quantile(1e-9), 6.1094, 1e-4);
  EXPECT_NEAR(std::erfc(d::normal_two_sided_quantile(0.01) / std::sqrt(2.0)), 0.01, 1e-12);
  // Quantised Gaussian noise: the fraction of identical consecutive samples against the formula.
  for (double q_over_sigma : {0.3, 1.0, 2.5}) {
    rkse::common::NormalGenerator g(7);
    const double sigma = 1, q = q_over_sigma * sigma;
    int pairs = 0, triples = 0;
    const int n = 400000;
    double prev2 = 0.5, prev = 0.25;
    for (int k = 0; k < n; ++k) {
      const double x = q * std::round(g.next() * sigma / q);  // signal 0: a level at the centre
      pairs += x == prev;
      triples += x == prev && prev == prev2;
      prev2 = prev;
      prev = x;
    }
    const double p2 = d::repeat_probability(sigma, q, 2), p3 = d::repeat_probability(sigma, q, 3);
    EXPECT_NEAR(static_cast<double>(pairs) / n, p2, 4 * std::sqrt(p2 / n) + 1e-3) << q_over_sigma;
    EXPECT_LE(static_cast<double>(triples) / n, p3 + 4 * std::sqrt(p3 / n) + 1e-3) << q_over_sigma;
  }
  EXPECT_EQ(d::repeat_probability(0.5, 0, 2), 0.0);  // continuous values never repeat
  EXPECT_EQ(d::repeat_probability(0, 0.01, 2), 1.0);  // without noise a repeat may be normal
}

// Each envelope covers what it bounds: |K[i]| <= c0 [i = 0] + c rho^i for the motion kernel.
TEST(GuardDesign, TheMotionEnvelopeCoversTheKernel) {
  for (double h : {250e-6, 50e-6}) {
    d::GuardSpec s;
    s.accel_noise_mps2 = 0.3;
    const d::GuardDesign gd = d::design_guard(s, 10, h, 1e6);
    const auto& c = gd.config;
    ASSERT_GT(gd.motion_kernel.size(), 4u);
    double excess = 0;
    for (std::size_t i = 0; i < gd.motion_kernel.size(); ++i) {
      const double b = (i == 0 ? c.motion_spike_s : 0.0) + c.motion_gain_s * std::pow(c.motion_pole, static_cast<double>(i));
      excess = std::max(excess, std::fabs(gd.motion_kernel[i]) - b);
    }
    EXPECT_LE(excess, 1e-15) << h;
    EXPECT_LT(c.motion_pole, 1.0);
  }
}

// The noise's part: with no quantisation (fine counts) and no motion, the reference's velocity
// error is Gaussian with the std the design says (sigma x L2 of the a_m response), and its tails
// are Gaussian, so z = 6.1 of them bound it with probability 1 - 1e-9.
TEST(GuardDesign, NoiseBoundIsTheVelocityErrorsGaussianStd) {
  const double h = 125e-6, sigma = 0.4;
  d::GuardSpec s;
  s.accel_noise_mps2 = sigma;
  const d::GuardDesign gd = d::design_guard(s, 10, h, 1e6);
  const double std_pred = gd.v_noise_std_mps;
  // The reference predictor for Delta = 10 um, stepped with exact positions (no quantisation).
  const d::KalmanDesign ref = d::guard_reference(s, 10, h, 1e6);
  rkse::KalmanCoeffs<double> c = ref.coeffs;
  c.delta_um = 1e-4;
  rkse::Kkf<double> f(c);
  f.init(0, 0.0);
  rkse::common::NormalGenerator noise(3);
  std::vector<double> e;
  for (int k = 1; k < 400000; ++k) {
    f.step(0, sigma * noise.next());
    if (k > 5000) e.push_back(f.v_mps());
  }
  const double sd = rms(e);
  EXPECT_NEAR(sd, std_pred, 0.03 * std_pred);
  std::printf("noise only: std of e_v %.4g m/s, designed %.4g m/s\n", sd, std_pred);
  for (double t : {2.0, 3.0, 3.5}) {
    const double frac = static_cast<double>(std::count_if(e.begin(), e.end(), [&](double x) { return std::fabs(x) > t * sd; })) /
                        static_cast<double>(e.size());
    const double gauss = std::erfc(t / std::sqrt(2.0));
    EXPECT_NEAR(frac, gauss, 0.25 * gauss + 2e-4) << "t = " << t;  // correlated samples: a wide MC error
  }
}

// The quantisation's part is a hard bound (|q| <= Delta/2 through the L1 norm): noise-free
// constant accelerations (the motion's part of the error is then exactly zero), quantised counts,
// speeds from creeping to several cells per sample: never exceeded, and not vacuous (a good part
// of it is reached).
TEST(GuardDesign, QuantisationBoundHoldsAndIsReached) {
  const double h = 250e-6, delta = 10;
  d::GuardSpec s;
  const d::GuardDesign gd = d::design_guard(s, delta, h, 1e6);
  double worst = 0;
  for (int seed = 1; seed <= 6; ++seed) {
    Motion m;
    m.a1 = m.a2 = 0;
    m.v0 = 1e-4 * std::pow(4.0, seed);  // 0.4 mm/s .. 0.4 m/s: 0.01 .. 10 cells per sample
    m.c = seed % 2 ? 0.0 : -0.3;
    m.y0 = 1.7 * seed;
    const Outcome r = run(s, h, delta, 0, m, 4000, static_cast<std::uint64_t>(seed));
    EXPECT_EQ(r.flags, 0u) << seed;
    double emax = 0;
    for (std::size_t k = 400; k < r.ev.size(); ++k) emax = std::max(emax, std::fabs(r.ev[k]));
    EXPECT_LE(emax, gd.v_quantisation_mps) << seed;
    worst = std::max(worst, emax / gd.v_quantisation_mps);
    std::printf("quantisation only, %.2g m/s: max |e_v| %.3g m/s = %.2f of the quantisation bound\n", m.v0, emax,
                emax / gd.v_quantisation_mps);
  }
  EXPECT_GT(worst, 0.25);
}

// Everything together, at three rates, the paper's noise and four times it: the reference's
// velocity error never reaches the guard's bound, and no sample is flagged (2.4 million samples).
TEST(GuardDesign, TheBoundHoldsOnCleanNoisyMotion) {
  for (double rate : {4e3, 8e3, 20e3})
    for (double factor : {1.0, 4.0}) {
      const double h = 1 / rate, sigma = factor * std::sqrt(7.3e-6 / h);
      d::GuardSpec s;
      s.accel_noise_mps2 = sigma;
      s.initial_v_error_mps = 1e-3;
      Motion m;
      const Outcome r = run(s, h, 10, sigma, m, 400000, 11);
      EXPECT_LT(r.max_ratio, 1.0) << rate << " " << factor;
      EXPECT_EQ(r.flags, 0u) << rate << " " << factor;
      std::printf("%.0f kHz, noise x%.0f: max |e_v| / bound %.3f, RMS e_v %.3g m/s\n", rate / 1e3, factor, r.max_ratio, rms(r.ev));
    }
}

}  // namespace
