// Encoder differentiator (diff): exact velocity on a ramp once the low-pass has settled, and the
// low-pass corner against the design (continuous 1/(1 + s/w_c) and the exact discrete response
// of finite difference times one-pole filter).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "rkse/design/baselines.hpp"
#include "rkse/diff_estimator.hpp"

namespace {

namespace design = rkse::design;
using cd = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;

template <class S>
void ramp(const rkse::DiffCoeffs<S>& c, rkse::Count counts_per_sample, double tol) {
  rkse::DiffEstimator<S> e(c);
  const rkse::Count c0 = 1234567890123;  // far from the origin
  e.init(c0, S(0));
  const int n = 4000;  // 4000 h = 0.2 s = 628 time constants of a 500 Hz filter
  for (int k = 1; k <= n; ++k) ASSERT_EQ(e.step(c0 + counts_per_sample * k, S(0)), rkse::Status::ok);
  const double v = static_cast<double>(counts_per_sample) * c.delta_um / (c.step_s * c.ky);
  EXPECT_NEAR(e.v_mps(), v, tol * std::abs(v));
  EXPECT_EQ(e.y_um(), static_cast<double>(c0 + counts_per_sample * n) * static_cast<double>(c.delta_um));
}

TEST(Diff, RampGivesExactVelocityAfterSettling) {
  const auto d = design::design_diff({500, 10, 50e-6, 1e6});
  for (rkse::Count per : {1, 2, -3, 40}) {
    ramp(d.coeffs, per, 1e-12);
    ramp(design::to_float(d.coeffs), per, 2e-6);
  }
}

// v_hat / v for y = A sin(omega t): finite difference (1 - z^-1) / h over j omega, times the
// one-pole (1 - alpha) / (1 - alpha z^-1).
cd discrete(double alpha, double h, double omega) {
  const cd zi = std::exp(cd(0, -omega * h));
  return (1.0 - zi) / (h * cd(0, omega)) * (1 - alpha) / (1.0 - alpha * zi);
}

TEST(Diff, LowPassCornerMatchesTheDesign) {
  for (double fc : {50.0, 200.0, 1000.0}) {
    const auto d = design::design_diff({fc, 1e-4, 50e-6, 1e6});
    const double h = d.spec.step_s;
    const int per = static_cast<int>(std::round(1 / (fc * h)));
    const double om = 2 * kPi / (per * h);
    rkse::DiffEstimator<double> e(d.coeffs);
    const double amp_um = 1000;
    e.init(0, 0.0, 0.0, amp_um * 1e-6 * om);
    const int settle = static_cast<int>(30 / (d.cutoff_rad_s * h));
    const int n = per * std::max(4, 20000 / per);
    double ss = 0, sc = 0;
    for (int k = 1; k <= settle + n; ++k) {
      const double t = k * h;
      e.step(rkse::quantize_count(amp_um * std::sin(om * t), 1e-4), 0.0);
      if (k > settle) {
        ss += e.v_mps() * std::sin(om * t);
        sc += e.v_mps() * std::cos(om * t);
      }
    }
    const double vamp = amp_um * 1e-6 * om;                       // v = vamp cos(omega t)
    const cd hm = cd(2 * sc / n, -2 * ss / n) / vamp;              // v_hat = Re cos - Im sin
    const cd hd = discrete(d.alpha, h, om);
    EXPECT_NEAR(std::abs(hm - hd), 0, 2e-4) << fc;
    // Continuous design: |1 / (1 + j)| = 1/sqrt(2) at the corner; the sampled filter and the
    // half-sample delay of the finite difference differ by O(omega h).
    EXPECT_NEAR(std::abs(hm), 1 / std::sqrt(2.0), 0.5 * om * h + 1e-3) << fc;
  }
}

TEST(DiffDesign, ValidationNamesTheParameter) {
  try {
    design::design_diff({20000, 10, 50e-6, 1e6});  // above Nyquist (10 kHz)
    ADD_FAILURE();
  } catch (const design::DesignError& e) {
    EXPECT_EQ(e.parameter(), "cutoff_hz");
  }
  try {
    design::design_diff({100, 10, -1, 1e6});
    ADD_FAILURE();
  } catch (const design::DesignError& e) {
    EXPECT_EQ(e.parameter(), "step_s");
  }
  EXPECT_DOUBLE_EQ(design::design_diff({100, 10, 50e-6, 1e6}).alpha, std::exp(-2 * kPi * 100 * 50e-6));
}

}  // namespace
