// Position DOB, eq. (51): the state-space realisation of F_d and F_d P_n^{-1} against the
// analytic transfer functions, and the discrete object's step responses against the analytic
// inverse Laplace transforms at the sample instants (exact ZOH). Float and double.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <limits>
#include <type_traits>

#include "../core/alloc_guard.hpp"
#include "rkse/design/control.hpp"
#include "rkse/disturbance_observer.hpp"

namespace {

namespace design = rkse::design;
using cd = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;
constexpr double kKf = 50, kM = 3.31, kKy = 1e6, kTau = 0.0016, kTs = 2e-4;

design::PositionDobDesign make(double delta_um = 10) {
  design::PositionDobSpec s;
  s.tau_s = kTau;
  s.step_s = kTs;
  s.resolution_um = delta_um;
  return design::design_position_dob(s);
}

// eq. (51) and eq. (11), written out here.
cd fd(cd s) {
  const cd ts = kTau * s;
  return (3.0 * ts + 1.0) / std::pow(ts + 1.0, 3);
}
cd pn_inv(cd s) { return kM / (kKf * kKy) * s * s; }

template <class M, class V>
cd tf(const M& a, const V& b, const Eigen::RowVector3d& c, double d, cd s) {
  const Eigen::Matrix3cd si = s * Eigen::Matrix3cd::Identity() - a.template cast<cd>();
  const Eigen::Vector3cd x = si.partialPivLu().solve(b.template cast<cd>());
  return (c.cast<cd>() * x)(0) + d;
}

TEST(PositionDob, RealisationMatchesFdAndFdPnInverse) {
  const auto d = make();
  for (double f : {0.1, 1.0, 10.0, 100.0, 300.0, 1000.0, 1e4, 1e5}) {
    const cd s(0, 2 * kPi * f);
    const cd want_u = fd(s), want_y = -fd(s) * pn_inv(s);  // d_hat = F_d u - F_d P_n^{-1} y_q
    EXPECT_LT(std::abs(tf(d.a, d.b_u, d.c, 0.0, s) - want_u), 1e-10 * std::abs(want_u)) << f;
    EXPECT_LT(std::abs(tf(d.a, d.b_y, d.c, d.d_y, s) - want_y), 1e-10 * std::abs(want_y)) << f;
  }
  // Proper, not strictly: the high-frequency gain of F_d P_n^{-1} is 3 M/(k_f k_y tau^2).
  EXPECT_NEAR(d.d_y, -3 * kM / (kKf * kKy * kTau * kTau), 1e-15);
  // Double zero at s = 0: the steady state of the y_q channel is zero, so C s_y = D_y.
  EXPECT_NEAR((d.c * d.s_y)(0), d.d_y, 1e-14);
  EXPECT_NEAR(d.bandwidth_hz, 1 / (2 * kPi * kTau), 1e-9);
}

// Unit step responses, from partial fractions (docs/control.md), t~ = t/tau:
//   F_d:            1 - e^{-t~} (1 + t~ - t~^2)
//   F_d P_n^{-1}:   (M/(k_f k_y tau^2)) e^{-t~} (3 - 5 t~ + t~^2)
double step_fd(double t) {
  const double x = t / kTau;
  return 1 - std::exp(-x) * (1 + x - x * x);
}
double step_fd_pninv(double t) {
  const double x = t / kTau;
  return kM / (kKf * kKy * kTau * kTau) * std::exp(-x) * (3 - 5 * x + x * x);
}

template <class S>
void check_steps(double tol) {
  const auto d = make();
  rkse::PositionDobCoeffs<S> c;
  if constexpr (std::is_same<S, float>::value) c = design::to_float(d.coeffs);
  else c = d.coeffs;
  const double scale_y = 10 * step_fd_pninv(0);  // one count = 10 um
  {  // y_q steps by one count at sample 3; u = 0.
    rkse::PositionDob<S> dob(c);
    const rkse::Count c0 = 123456789;  // far from the origin: only the increment matters
    EXPECT_TRUE(rkse::has(dob.step(c0, 0), rkse::Status::not_initialized));
    for (int k = 1; k < 80; ++k) {
      dob.step(k >= 3 ? c0 + 1 : c0, 0);
      const double want = k >= 3 ? -10 * step_fd_pninv((k - 3) * kTs) : 0.0;
      ASSERT_NEAR(static_cast<double>(dob.d_hat()), want, tol * scale_y) << k;
    }
  }
  {  // u = 1 V applied from sample 2 on (passed as u(k-1) at sample 3 onwards).
    rkse::PositionDob<S> dob(c);
    dob.init(0);
    for (int k = 1; k < 80; ++k) {
      dob.step(0, k >= 3 ? S(1) : S(0));
      const double want = k >= 2 ? step_fd((k - 2) * kTs) : 0.0;
      ASSERT_NEAR(static_cast<double>(dob.d_hat()), want, tol) << k;
    }
  }
}

TEST(PositionDob, StepResponsesAreExactAtTheSamples) {
  check_steps<double>(1e-11);
  check_steps<float>(2e-6);
}

TEST(PositionDob, EstimatesAConstantForceOfTheNominalPlant) {
  // Exact sampled double integrator with a constant force w = 5 N and a fine encoder: d_hat
  // converges to w/k_f (the DOB of eq. (51) sees u - P_n^{-1} y = w/k_f).
  const auto d = make(1e-4);
  rkse::PositionDob<double> dob(d.coeffs);
  double y = 0, v = 0, u = 0;
  const double w = 5;
  for (int k = 0; k < 400; ++k) {
    dob.step(rkse::quantize_count(y, 1e-4), u);
    u = dob.d_hat();  // u_c = 0
    const double a = (kKf * u - w) / kM;
    y += kKy * (v * kTs + a * kTs * kTs / 2);
    v += a * kTs;
  }
  EXPECT_NEAR(dob.d_hat(), w / kKf, 2e-3 * w / kKf);
}

TEST(PositionDob, NonFiniteAndHugeInputsNeverEmitNaNAndNeverAllocate) {
  const auto d = make();
  rkse::PositionDob<float> dob(design::to_float(d.coeffs));
  dob.init(0);
  EXPECT_TRUE(rkse::has(dob.step(1, NAN), rkse::Status::input_rejected));
  EXPECT_TRUE(std::isfinite(dob.d_hat()));
  dob.step(std::numeric_limits<rkse::Count>::max(), 0.0f);  // absurd jump: 9e19 um
  EXPECT_TRUE(std::isfinite(dob.d_hat()));
  rkse::PositionDobCoeffs<float> huge = design::to_float(d.coeffs);
  huge.delta_um = 1e30f;  // now the increment overflows float
  rkse::PositionDob<float> dh(huge);
  dh.init(0);
  EXPECT_TRUE(rkse::has(dh.step(std::numeric_limits<rkse::Count>::max(), 0.0f), rkse::Status::input_rejected));
  EXPECT_EQ(dh.d_hat(), 0.0f);
  EXPECT_EQ(rkse::test::allocations_during([&] {
              for (int i = 0; i < 100; ++i) dob.step(i, 0.01f);
            }),
            0);
  rkse::PositionDobCoeffs<double> bad = d.coeffs;
  bad.phi[1][2] = NAN;
  EXPECT_EQ(rkse::PositionDob<double>().configure(bad), rkse::Status::invalid_config);
}

}  // namespace
