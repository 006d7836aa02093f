#include "rkse/design/kinematic.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using namespace rkse::design;
constexpr double kPi = 3.14159265358979323846;

TEST(KinematicDesign, GainPlacesThePolesOfEq33) {
  for (double f_n : {10.0, 30.0, 94.0, 192.0}) {
    KinematicSpec s;
    s.bandwidth_hz = f_n;
    const KinematicDesign d = design_kinematic(s);
    EXPECT_DOUBLE_EQ(d.l(0), 4 * kPi * 0.707 * f_n);
    EXPECT_DOUBLE_EQ(d.l(1), 4 * kPi * kPi * f_n * f_n / 1e6);
    // eigenvalues at 2 pi f_n (-zeta +- j sqrt(1 - zeta^2))
    for (const auto& l : d.ae_eigenvalues) {
      EXPECT_NEAR(l.real(), -2 * kPi * f_n * 0.707, 1e-9 * f_n);
      EXPECT_NEAR(std::fabs(l.imag()), 2 * kPi * f_n * std::sqrt(1 - 0.707 * 0.707), 1e-9 * f_n);
    }
  }
}

TEST(KinematicDesign, PSolvesEq18AndHSatisfiesCH1) {
  for (double f_n : {5.0, 30.0, 300.0}) {
    KinematicSpec s;
    s.bandwidth_hz = f_n;
    s.form = rkse::DiscreteForm::paper;
    const KinematicDesign d = design_kinematic(s);
    EXPECT_LT(lyapunov_residual(d.a_e, d.p, Eigen::Matrix2d::Identity()), 1e-9);
    EXPECT_EQ(d.h(0), 1.0);  // C_r H = 1
    // eq. (17) independently: H = P^-1 C^T (C P^-1 C^T)^-1 from the explicit inverse.
    const Eigen::Matrix2d pinv = d.p.inverse();
    EXPECT_NEAR(d.h(1), pinv(1, 0) / pinv(0, 0), 1e-9 * std::fabs(d.h(1)));
    // 2x2 closed form: h2 = 1 / (2 k_y p22)
    EXPECT_NEAR(d.h(1), 1 / (2e6 * d.p(1, 1)), 1e-9 * std::fabs(d.h(1)));
    EXPECT_EQ(d.coeffs.h2, d.h(1));
  }
}

TEST(KinematicDesign, ResetDirectionsDiffer) {
  for (rkse::DiscreteForm form : {rkse::DiscreteForm::paper, rkse::DiscreteForm::current}) {
  KinematicSpec s;
  s.form = form;
  const double h2_paper = design_kinematic(s).h(1);
  s.direction = ResetDirection::balanced_lyapunov;
  const double h2_bal = design_kinematic(s).h(1);
  s.direction = ResetDirection::position_only;
  EXPECT_EQ(design_kinematic(s).h(1), 0.0);
  if (form == rkse::DiscreteForm::paper) {
    // In um and m/s the paper's weight makes h2 ~1e-11 (m/s per um); balanced is far larger.
    EXPECT_LT(std::fabs(h2_paper), 1e-9);
    EXPECT_GT(std::fabs(h2_bal), 1e3 * std::fabs(h2_paper));
  } else {
    // The discrete Lyapunov equation weighs the error per sample, not per second: at h = 50 us
    // the paper-unit weight gives h2 ~ 1e-6 and the balanced one ~ 1e-4 (m/s per um).
    EXPECT_GT(std::fabs(h2_paper), 1e-7);
    EXPECT_GT(std::fabs(h2_bal), 10 * std::fabs(h2_paper));
  }
  }
}

TEST(KinematicDesign, RejectsBadParametersNamingThem) {
  auto expect_param = [](KinematicSpec s, const std::string& name) {
    try {
      design_kinematic(s);
      ADD_FAILURE() << "no error for " << name;
    } catch (const DesignError& e) {
      EXPECT_EQ(e.parameter(), name) << e.what();
    }
  };
  KinematicSpec s;
  s.bandwidth_hz = -1;
  expect_param(s, "bandwidth_hz");
  s = {};
  s.zeta = std::nan("");
  expect_param(s, "zeta");
  s = {};
  s.resolution_um = 0;
  expect_param(s, "resolution_um");
  s = {};
  s.step_s = -1;
  expect_param(s, "step_s");
  s = {};
  s.reset_interval_s = 75e-6;  // not a whole multiple of 50 us
  expect_param(s, "reset_interval_s");
  s = {};
  s.explicit_gain = true;
  s.l = Eigen::Vector2d(100, -1);  // l2 < 0: not Hurwitz
  expect_param(s, "L");
  s.l = Eigen::Vector2d(-100, 1);  // l1 < 0: not Hurwitz
  expect_param(s, "L");
}

TEST(KinematicDesign, ExplicitGainIsUsed) {
  KinematicSpec s;
  s.explicit_gain = true;
  s.l = Eigen::Vector2d(300, 0.04);
  const KinematicDesign d = design_kinematic(s);
  EXPECT_EQ(d.coeffs.l1, 300);
  EXPECT_EQ(d.coeffs.l2, 0.04);
}

}  // namespace
