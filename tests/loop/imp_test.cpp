// IMP state feedback, eq. (36)-(48): the continuous design (43)-(47), the internal model's discrete
// poles, the sampled closed-loop poles against exp(p_i T_s), zero tracking error of a 10 Hz sine
// with exact state feedback on the nominal double integrator, saturation and bad inputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <type_traits>
#include <vector>

#include "../core/alloc_guard.hpp"
#include "rkse/design/control.hpp"
#include "rkse/imp_controller.hpp"

namespace {

namespace design = rkse::design;
using cd = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;
constexpr double kKf = 50, kM = 3.31, kKy = 1e6, kTs = 2e-4, kW0 = 2 * kPi * 10;
const std::vector<cd> kPoles{{-88.8, 88.9}, {-88.8, -88.9}, {-107, 107}, {-107, -107}};

design::ImpDesign make(design::ImpDiscretisation m) {
  design::ImpSpec s;
  s.method = m;
  return design::design_imp(s);
}

// Greedy matching: the largest distance from a wanted value to its nearest unused got value.
double match_error(std::vector<cd> got, const std::vector<cd>& want, bool relative) {
  double worst = 0;
  for (const cd& w : want) {
    auto it = std::min_element(got.begin(), got.end(), [&](cd a, cd b) { return std::abs(a - w) < std::abs(b - w); });
    worst = std::max(worst, std::abs(*it - w) / (relative ? std::abs(w) : 1.0));
    got.erase(it);
  }
  return worst;
}

std::vector<cd> eig(const Eigen::MatrixXd& a) {
  Eigen::EigenSolver<Eigen::MatrixXd> es(a);
  std::vector<cd> v;
  for (Eigen::Index i = 0; i < a.rows(); ++i) v.push_back(es.eigenvalues()(i));
  return v;
}

TEST(ImpDesign, ContinuousGainPlacesTheErrorSystemAndTheRealisedLawHasTheSamePoles) {
  const auto d = make(design::ImpDiscretisation::exact_poles);
  // eq. (43) by hand.
  Eigen::Matrix4d f;
  f << 0, 1, 0, 0, -kW0 * kW0, 0, -1, 0, 0, 0, 0, kKy, 0, 0, 0, 0;
  const Eigen::Vector4d g(0, 0, 0, kKf / kM);
  EXPECT_LT((d.f - f).norm(), 1e-12 * f.norm());
  EXPECT_LT((d.g - g).norm(), 1e-15);
  EXPECT_LT(match_error(eig(f - g * d.k), kPoles, true), 1e-8);
  // Realisation (47)/(48): x' = A x + B u_c, q' = A_im q + [0;1] y, u_c = [k1 k2] q - [k3 k4] x.
  Eigen::Matrix4d acl = Eigen::Matrix4d::Zero();
  acl(0, 1) = kKy;
  acl(2, 3) = 1;
  acl(3, 2) = -kW0 * kW0;
  acl(3, 0) = 1;
  const Eigen::RowVector4d ku(-d.k(2), -d.k(3), d.k(0), d.k(1));  // u_c on [y, v, q1, q2]
  acl.row(1) += kKf / kM * ku;
  EXPECT_LT(match_error(eig(acl), kPoles, true), 1e-8);
}

// Roots of the quartic c4 s^4 + ... + c0 (companion matrix eigenvalues).
std::vector<cd> roots4(const std::array<double, 5>& c) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  for (int i = 0; i < 3; ++i) m(i + 1, i) = 1;
  for (int i = 0; i < 4; ++i) m(i, 3) = -c[i] / c[4];
  return eig(m);
}

TEST(ImpDesign, Eq50PrintsTheWrongSignOfTheK3Term) {
  // N(s) = (s^2 + (k_f k4/M) s + sigma k_f k3 k_y/M)(s^2 + w0^2) - (k_f k_y/M)(k2 s + k1): with
  // the paper's sigma = -1 (as printed in eq. (50)) and the designed K the roots are +39.4 and
  // 56.7 +- 81.9i (unstable: not the design); with sigma = +1 they are the design poles, which is
  // what the realised law (47)/(48) gives (the test above). Eq. (50)'s minus sign is a misprint.
  const auto d = make(design::ImpDiscretisation::exact_poles);
  const double g = kKf / kM, k1 = d.k(0), k2 = d.k(1), k3 = d.k(2), k4 = d.k(3);
  auto n_of = [&](double sigma) {
    const double a1 = g * k4, a0 = sigma * g * k3 * kKy, w2 = kW0 * kW0;
    // (s^2 + a1 s + a0)(s^2 + w2) - g k_y (k2 s + k1)
    return std::array<double, 5>{a0 * w2 - g * kKy * k1, a1 * w2 - g * kKy * k2, a0 + w2, a1, 1.0};
  };
  EXPECT_LT(match_error(roots4(n_of(+1)), kPoles, true), 1e-7);
  const std::vector<cd> printed = roots4(n_of(-1));
  EXPECT_LT(match_error(printed, {{39.4, 0}, {56.7, 81.9}, {56.7, -81.9}}, false), 0.1);
  int unstable = 0;
  for (const cd& r : printed) unstable += r.real() > 0;
  EXPECT_GE(unstable, 3);
}

TEST(ImpDesign, InternalModelPolesAreExactlyAtExpPlusMinusJW0Ts) {
  const auto d = make(design::ImpDiscretisation::exact_poles);
  Eigen::Matrix2d phi;
  phi << 1 + d.coeffs.e_im[0][0], d.coeffs.e_im[0][1], d.coeffs.e_im[1][0], 1 + d.coeffs.e_im[1][1];
  const cd z0 = std::exp(cd(0, kW0 * kTs));
  EXPECT_LT(match_error(eig(phi), {z0, std::conj(z0)}, false), 1e-12);
  // Gamma_im = int_0^T expm(A_im s) ds [0; 1], by Simpson on the closed-form expm.
  double g0 = 0, g1 = 0;
  const int n = 2000;
  for (int i = 0; i <= n; ++i) {
    const double s = kTs * i / n, w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
    g0 += w * std::sin(kW0 * s) / kW0;
    g1 += w * std::cos(kW0 * s);
  }
  g0 *= kTs / n / 3;
  g1 *= kTs / n / 3;
  EXPECT_NEAR(d.coeffs.gamma_im[0], g0, 1e-13 * g0);
  EXPECT_NEAR(d.coeffs.gamma_im[1], g1, 1e-13 * g1);
}

// The sampled closed loop built from the coefficients and the analytic ZOH of the double
// integrator (Phi_p = [[1, k_y T], [0, 1]], Gamma_p = b [k_y T^2/2; T]).
template <class S>
Eigen::Matrix4d closed_loop(const rkse::ImpCoeffs<S>& c) {
  const double b = kKf / kM;
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 0) = 1;
  m(0, 1) = kKy * kTs;
  m(1, 1) = 1;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) m(2 + i, 2 + j) = (i == j ? 1.0 : 0.0) + static_cast<double>(c.e_im[i][j]);
  m(2, 0) = c.gamma_im[0];
  m(3, 0) = c.gamma_im[1];
  const Eigen::Vector4d gp(b * kKy * kTs * kTs / 2, b * kTs, 0, 0);
  const Eigen::RowVector4d u(-c.kx[0], -c.kx[1], c.kq[0], c.kq[1]);
  return m + gp * u;
}

TEST(ImpDesign, SampledClosedLoopPolesMatchExpPiTs) {
  std::vector<cd> want;
  for (const cd& p : kPoles) want.push_back(std::exp(p * kTs));
  const auto ex = make(design::ImpDiscretisation::exact_poles);
  EXPECT_LT(match_error(eig(closed_loop(ex.coeffs)), want, false), 1e-9);
  EXPECT_LT(match_error(ex.achieved_poles, want, false), 1e-9);
  // float coefficients: the poles move by float rounding only.
  EXPECT_LT(match_error(eig(closed_loop(design::to_float(ex.coeffs))), want, false), 1e-4);
  // Emulation of (48) with the continuous K: the ZOH plant and the ZOH internal model add about
  // one sample of delay (0.2 ms, 1.7 deg at 150 rad/s); the equivalent s-plane poles
  // log(z)/T_s move by up to 9 % of |p| (-88.8+-88.9i -> -87.9+-98.7i, -107+-107i -> -112+-95i).
  const auto em = make(design::ImpDiscretisation::emulation);
  const double p_max = std::abs(kPoles[2]);
  const double err = match_error(eig(closed_loop(em.coeffs)), want, false);
  EXPECT_LT(err, 0.15 * p_max * kTs);
  EXPECT_GT(err, 0.01 * p_max * kTs);  // and it is a measurably different controller
}

// Exact sampled double integrator with exact state feedback: e_t(k) -> 0 for y_r = r sin(w0 t).
template <class S>
double steady_tracking_error(design::ImpDiscretisation m, double r_um) {
  const auto d = make(m);
  rkse::ImpCoeffs<S> c;
  if constexpr (std::is_same<S, float>::value) c = design::to_float(d.coeffs);
  else c = d.coeffs;
  rkse::ImpController<S> imp(c);
  const double b = kKf / kM;
  double y = 0, v = 0, worst = 0;
  const int settle = 10000, n = 2500;  // 2 s, then 2501 samples as in Section VII
  for (int k = 0; k <= settle + n; ++k) {
    const double yr = r_um * std::sin(kW0 * k * kTs);
    if (k >= settle) worst = std::max(worst, std::fabs(yr - y));
    const auto st = imp.step(static_cast<S>(y), static_cast<S>(v), static_cast<S>(yr));
    EXPECT_FALSE(rkse::has(st, rkse::Status::output_clamped));
    const double u = static_cast<double>(imp.u_c());
    y += kKy * (v * kTs + b * u * kTs * kTs / 2);
    v += b * u * kTs;
  }
  return worst;
}

TEST(ImpController, TracksA10HzSineWithZeroSteadyStateError) {
  for (auto m : {design::ImpDiscretisation::exact_poles, design::ImpDiscretisation::emulation}) {
    EXPECT_LT(steady_tracking_error<double>(m, 50), 1e-6 * 50);
    EXPECT_LT(steady_tracking_error<double>(m, 250), 1e-6 * 250);
    // Measured 2e-14 r in double. float: y, v and the internal model are float; the floor is
    // about 30 float ulps of r (measured 1.8e-6 r).
    EXPECT_LT(steady_tracking_error<float>(m, 50), 1e-5 * 50);
    EXPECT_LT(steady_tracking_error<float>(m, 250), 1e-5 * 250);
  }
}

TEST(ImpController, SaturationClampsWithoutWindupAndBadInputsNeverEmitNaN) {
  const auto d = make(design::ImpDiscretisation::exact_poles);
  rkse::ImpCoeffs<double> c = d.coeffs;
  c.u_limit_v = 1;
  rkse::ImpController<double> imp(c);
  bool clamped = false;
  double q_peak = 0;
  for (int k = 0; k < 20000; ++k) {  // 4 s of a reference far beyond what 1 V can follow
    const auto st = imp.step(0.0, 0.0, 1e5 * std::sin(kW0 * k * kTs), 0.3);
    clamped = clamped || rkse::has(st, rkse::Status::output_clamped);
    ASSERT_LE(std::fabs(imp.u_c() + 0.3), 1.0 + 1e-12);
    q_peak = std::max(q_peak, std::hypot(imp.q(0) * kW0, imp.q(1)));
  }
  EXPECT_TRUE(clamped);
  // While clamped the internal model only rotates: its energy stays bounded (no wind-up).
  EXPECT_LT(q_peak, 1e5 * kTs * 1e3);
  rkse::ImpController<float> f(design::to_float(d.coeffs));
  EXPECT_TRUE(rkse::has(f.step(NAN, 0.0f, 0.0f), rkse::Status::input_rejected));
  EXPECT_TRUE(rkse::has(f.step(0.0f, INFINITY, 0.0f), rkse::Status::input_rejected));
  EXPECT_TRUE(rkse::has(f.step(0.0f, 0.0f, 0.0f, NAN), rkse::Status::input_rejected));
  EXPECT_TRUE(std::isfinite(f.u_c()));
  f.step(3e38f, 3e38f, -3e38f);
  EXPECT_TRUE(std::isfinite(f.u_c()));
  EXPECT_TRUE(std::isfinite(f.q(0)) && std::isfinite(f.q(1)));
  EXPECT_EQ(rkse::test::allocations_during([&] {
              for (int i = 0; i < 100; ++i) f.step(1.0f, 0.0f, 0.5f);
            }),
            0);
  rkse::ImpCoeffs<double> bad = d.coeffs;
  bad.u_limit_v = 0;
  EXPECT_EQ(rkse::ImpController<double>().configure(bad), rkse::Status::invalid_config);
}

}  // namespace
