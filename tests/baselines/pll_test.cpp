// Encoder tracking loop (pll): the frequency response measured by running sinusoids through the
// step object against the design (continuous (2 w s + w^2) / (s + w)^2 and the exact discrete
// transfer function of the sampled loop), the -3 dB point at 2.48 w, and zero steady-state error
// for a ramp (a type-2 loop).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "rkse/design/baselines.hpp"
#include "rkse/pll_estimator.hpp"

namespace {

namespace design = rkse::design;
using cd = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;

// Response of y_hat to y = A sin(omega t), sampled at t_k, measured by a least-squares fit of
// sin and cos over whole periods after the transient.
template <class S>
cd measure(const rkse::PllCoeffs<S>& c, double omega, double delta_um, double amp_um) {
  rkse::PllEstimator<S> e(c);
  const double h = c.step_s;
  const double period = 2 * kPi / omega;
  const int settle = static_cast<int>(std::ceil(40 / (c.kp_per_s * h)));  // ~20 loop time constants
  const int per = static_cast<int>(std::round(period / h));
  const double om = 2 * kPi / (per * h);  // exactly `per` samples per period
  (void)omega;
  const int cycles = std::max(2, 20000 / per);
  e.init(0, S(0));
  double ss = 0, sc = 0;
  for (int k = 1; k <= settle + cycles * per; ++k) {
    const double t = k * h;
    e.step(rkse::quantize_count(amp_um * std::sin(om * t), delta_um), S(0));
    if (k > settle) {
      ss += e.y_um() * std::sin(om * t);
      sc += e.y_um() * std::cos(om * t);
    }
  }
  const double n = cycles * per;
  return cd(2 * ss / n, 2 * sc / n) / amp_um;  // y_hat = Re(H) sin + Im(H) cos
}

cd continuous(double w, double omega) {
  const cd s(0, omega);
  return (2 * w * s + w * w) / ((s + w) * (s + w));
}

// x_k = M x_{k-1} + N y_k (x = [y_hat, h*w_hat]), H(z) = [1 0] (I - M / z)^-1 N.
cd discrete(double kp, double ki, double h, double omega) {
  const double a = kp * h, b = ki * h * h;
  const cd zi = std::exp(cd(0, -omega * h));
  // M = [[1 - a, 1 - a], [-b, 1 - b]] in (y, h w); N = [a; b].
  const cd m00 = 1.0 - (1 - a) * zi, m01 = -(1 - a) * zi, m10 = b * zi, m11 = 1.0 - (1 - b) * zi;
  const cd det = m00 * m11 - m01 * m10;
  return (m11 * a - m01 * b) / det;
}

TEST(Pll, FrequencyResponseMatchesTheDesign) {
  const auto d = design::design_pll({30, 1e-4, 50e-6, 1e6});
  const double w = d.w_rad_s;
  for (double ratio : {0.2, 0.5, 1.0, 2.0, 2.48, 4.0}) {
    const double per = std::round(2 * kPi / (ratio * w) / d.spec.step_s);
    const double om = 2 * kPi / (per * d.spec.step_s);
    const cd hm = measure(d.coeffs, ratio * w, 1e-4, 1000.0);
    const cd hf = measure(design::to_float(d.coeffs), ratio * w, 1e-4, 1000.0);
    const cd hd = discrete(d.kp_per_s, d.ki_per_s2, d.spec.step_s, om);
    const cd hc = continuous(w, om);
    EXPECT_NEAR(std::abs(hm - hd), 0, 1e-5) << ratio;  // the loop is the discrete design
    EXPECT_NEAR(std::abs(hf - hd), 0, 1e-3) << ratio;  // float
    // Against the continuous design: the sampled loop lags by about half a sample (the
    // correction after each propagation acts at the sample instant); magnitude within 1%.
    EXPECT_NEAR(std::abs(hm) / std::abs(hc), 1.0, 1e-2) << ratio;
    const double dphase = std::arg(hm / hc);
    EXPECT_LT(std::abs(dphase), om * d.spec.step_s) << ratio;
  }
}

TEST(Pll, Minus3dBBandwidthIsAbout2Point5TimesW) {
  EXPECT_NEAR(design::pll_minus3db_ratio(), 2.4824, 1e-4);
  for (double f : {10.0, 30.0, 100.0}) {
    const auto d = design::design_pll({f, 1e-4, 50e-6, 1e6});
    EXPECT_NEAR(d.minus3db_hz / f, 2.4824, 1e-4);
    // Bisection on the measured magnitude of the discrete loop.
    double lo = 1.0 * d.w_rad_s, hi = 5.0 * d.w_rad_s;
    for (int it = 0; it < 12; ++it) {
      const double mid = 0.5 * (lo + hi);
      const double g = std::abs(discrete(d.kp_per_s, d.ki_per_s2, d.spec.step_s, mid));
      (g > 1 / std::sqrt(2.0) ? lo : hi) = mid;
    }
    const double w3 = 0.5 * (lo + hi);
    EXPECT_NEAR(w3 / d.w_rad_s, 2.48, 0.03 + 4 * d.w_rad_s * d.spec.step_s) << f;
    const double g = std::abs(measure(d.coeffs, w3, 1e-4, 1000.0));
    EXPECT_NEAR(g, 1 / std::sqrt(2.0), 2e-3) << f;
  }
}

TEST(Pll, TracksARampWithZeroSteadyStateError) {
  const auto d = design::design_pll({50, 1e-3, 50e-6, 1e6});
  rkse::PllEstimator<double> e(d.coeffs);
  const double v = 0.05, h = d.spec.step_s;  // m/s
  e.init(0, 0.0);
  for (int k = 1; k <= 20000; ++k) e.step(rkse::quantize_count(1e6 * v * k * h, 1e-3), 0.0);
  EXPECT_NEAR(e.v_mps(), v, 1e-5);
  EXPECT_NEAR(e.y_um(), 1e6 * v * 20000 * h, 2e-3);
}

TEST(PllDesign, ValidationNamesTheParameter) {
  try {
    design::design_pll({5000, 10, 50e-6, 1e6});  // k_p h = 4 pi 5000 50e-6 = 3.1
    ADD_FAILURE();
  } catch (const design::DesignError& e) {
    EXPECT_EQ(e.parameter(), "bandwidth_hz");
  }
  try {
    design::design_pll({30, 0, 50e-6, 1e6});
    ADD_FAILURE();
  } catch (const design::DesignError& e) {
    EXPECT_EQ(e.parameter(), "resolution_um");
  }
  const auto d = design::design_pll({30, 10, 50e-6, 1e6});
  EXPECT_DOUBLE_EQ(d.ki_per_s2, d.kp_per_s * d.kp_per_s / 4);
  EXPECT_DOUBLE_EQ(d.kp_per_s, 4 * kPi * 30);
  for (const auto& z : d.eigenvalues) EXPECT_LT(std::abs(z), 1.0);
}

// A gap longer than the firmware's rule allows (k_p h >= 1; e.g. 5 ms at 300 Hz, k_p h = 18.8) is
// propagated in 2^m sub-steps with the reading held (by squaring the loop's matrix): the same as
// 2^m ordinary steps of h / 2^m with that reading, stable for any gap, never refused.
TEST(Pll, LongGapIsPropagatedInStableSubSteps) {
  design::PllSpec spec;
  spec.bandwidth_hz = 300;
  const auto c = design::design_pll(spec).coeffs;
  for (const double gap : {5e-3, 1.0}) {
    rkse::PllEstimator<double> a(c), b(c);
    a.init(0, 0.0, 2.0, 0.05);
    b.init(0, 0.0, 2.0, 0.05);
    for (int k = 1; k <= 50; ++k) {  // some history: a ramp of 50 mm/s through 10 um counts
      const rkse::Count q = rkse::quantize_count(50e3 * k * c.step_s, 10.0);
      a.step(q, 0.0);
      b.step(q, 0.0);
    }
    const rkse::Count q = a.count() + 37;  // the reading after the gap
    const rkse::Status st = a.step(q, 0.0, gap);
    EXPECT_EQ(st, rkse::Status::rediscretized) << gap;
    int m = 0;
    while (!(c.kp_per_s * gap / std::ldexp(1.0, m) < 1)) ++m;
    for (int i = 0; i < (1 << m); ++i) b.step(q, 0.0, gap / std::ldexp(1.0, m));
    EXPECT_NEAR(a.y_um(), b.y_um(), 1e-9 * std::fabs(b.y_um())) << gap;
    EXPECT_NEAR(a.v_mps(), b.v_mps(), 1e-9 + 1e-9 * std::fabs(b.v_mps())) << gap;
  }
  // Far longer than the loop's time constant 1/w: the estimate sits on the reading, at rest.
  for (const double gap : {10.0, 1e6, 1e300}) {
    rkse::PllEstimator<double> a(c);
    a.init(0, 0.0, 3.0, 0.2);
    EXPECT_EQ(a.step(12, 0.0, gap), rkse::Status::rediscretized) << gap;
    EXPECT_NEAR(a.y_um(), 120.0, 1e-9) << gap;
    EXPECT_NEAR(a.v_mps(), 0.0, 1e-12) << gap;
  }
  rkse::PllEstimator<float> f(design::to_float(c));
  f.init(0, 0.0f, 3.0f, 0.2f);
  EXPECT_EQ(f.step(12, 0.0f, 1e30f), rkse::Status::rediscretized);
  EXPECT_NEAR(f.y_um(), 120.0, 1e-3);
  EXPECT_NEAR(f.v_mps(), 0.0f, 1e-6f);
}

}  // namespace
