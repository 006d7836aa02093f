// Issue 5, item 8: bad designs are errors that name the parameter and its value; and the servo
// design wires the parts as Exp A / Exp B require.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "rkse/design/control.hpp"

namespace {

namespace design = rkse::design;
using cd = std::complex<double>;

// Runs f, expects a DesignError for `parameter` whose message contains `needle`.
template <class F>
void expect_error(F f, const std::string& parameter, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no DesignError for " << parameter;
  } catch (const design::DesignError& e) {
    EXPECT_EQ(e.parameter(), parameter) << e.what();
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(ControlDesign, AccelDobBandwidthAboveNyquistOrUnstableIsAnError) {
  design::AccelDobSpec s;
  s.bandwidth_hz = 3000;  // Nyquist at T_s = 0.2 ms is 2500 Hz
  expect_error([&] { design::design_accel_dob(s); }, "bandwidth_hz", "3000");
  expect_error([&] { design::design_accel_dob(s); }, "bandwidth_hz", "Nyquist");
  s.bandwidth_hz = 1700;  // below Nyquist, but 1 - w_b T_s = -1.14 for the ZOH integrator
  expect_error([&] { design::design_accel_dob(s); }, "bandwidth_hz", "1700");
  s.method = design::AccelDobDiscretisation::pole_matched;  // exp(-w_b T_s) is always inside
  EXPECT_NO_THROW(design::design_accel_dob(s));
  s.bandwidth_hz = -5;
  expect_error([&] { design::design_accel_dob(s); }, "bandwidth_hz", "-5");
  s.bandwidth_hz = 600;
  s.plant.mass_kg = 0;
  expect_error([&] { design::design_accel_dob(s); }, "mass_kg", "0");
}

TEST(ControlDesign, PositionDobTauTooSmallIsAnError) {
  design::PositionDobSpec s;
  s.tau_s = 1e-5;  // 15.9 kHz
  expect_error([&] { design::design_position_dob(s); }, "tau_s", "1e-05");
  s.tau_s = 0;
  expect_error([&] { design::design_position_dob(s); }, "tau_s", "0");
  s.tau_s = 0.0016;
  EXPECT_NEAR(design::design_position_dob(s).bandwidth_hz, 99.47, 0.01);
}

TEST(ControlDesign, ImpPoleSetsThatCannotBeRealisedAreErrors) {
  design::ImpSpec s;
  s.poles = {{10, 5}, {10, -5}, {-107, 107}, {-107, -107}};
  expect_error([&] { design::design_imp(s); }, "poles", "10+5i");
  s.poles = {{0, 50}, {0, -50}, {-107, 107}, {-107, -107}};
  expect_error([&] { design::design_imp(s); }, "poles", "not stable");
  s.poles = {{-100, 20000}, {-100, -20000}, {-107, 107}, {-107, -107}};  // |Im| T_s = 4 > pi
  expect_error([&] { design::design_imp(s); }, "poles", "aliasing");
  s.poles = {{-88.8, 88.9}, {-88.8, 88.9}, {-107, 107}, {-107, -107}};
  expect_error([&] { design::design_imp(s); }, "poles", "conjugate");
  s.poles = {{-88.8, 88.9}, {-88.8, -88.9}};
  expect_error([&] { design::design_imp(s); }, "poles", "4");
  s.poles = {{-88.8, 88.9}, {-88.8, -88.9}, {-107, 107}, {-107, -107}};
  s.w0_rad_s = 20000;  // w0 T_s = 4 > pi
  expect_error([&] { design::design_imp(s); }, "w0_rad_s", "20000");
  s.w0_rad_s = 2 * 3.14159265358979323846 * 10;
  // Fast poles: exact_poles still reaches them, emulation of the continuous K goes unstable.
  s.poles = {{-4000, 4000}, {-4000, -4000}, {-5000, 5000}, {-5000, -5000}};
  EXPECT_NO_THROW(design::design_imp(s));
  s.method = design::ImpDiscretisation::emulation;
  expect_error([&] { design::design_imp(s); }, "step_s", "0.0002");
}

TEST(ControlDesign, ServoWiresExpAAndExpB) {
  design::ServoSpec s;
  s.estimator_ratio = 4;
  s.estimator.bandwidth_hz = 30;
  const auto a = design::design_servo(s);
  EXPECT_EQ(a.coeffs.dob, rkse::DobKind::acceleration);
  EXPECT_EQ(a.coeffs.reset_mode, rkse::ResetMode::reset);
  EXPECT_EQ(a.coeffs.estimator_input, rkse::EstimatorInput::acceleration);
  EXPECT_EQ(a.coeffs.estimator.b, 1.0);
  EXPECT_NEAR(a.coeffs.estimator.step_s, 50e-6, 1e-18);
  EXPECT_NEAR(a.coeffs.accel_dob.kf_n_per_v / (2 * 3.14159265358979323846 * a.coeffs.accel_dob.tau), 600, 1e-9);
  s.experiment = design::Experiment::b;
  const auto b = design::design_servo(s);
  EXPECT_EQ(b.coeffs.dob, rkse::DobKind::position);
  EXPECT_EQ(b.coeffs.reset_mode, rkse::ResetMode::none);
  EXPECT_EQ(b.coeffs.estimator_input, rkse::EstimatorInput::control);
  EXPECT_NEAR(b.coeffs.estimator.b, 50 / 3.31, 1e-12);  // eq. (37)
  EXPECT_EQ(b.coeffs.position_dob.delta_um, 10.0);
  s.estimator_ratio = 0;
  expect_error([&] { design::design_servo(s); }, "estimator_ratio", "0");
}

TEST(ControlDesign, ServoErrorsNameTheServoSpecField) {
  // A part's error under the ServoSpec field the value came from (what stage files map to keys).
  auto with = [](auto change) {
    design::ServoSpec s;
    change(s);
    return [s] { design::design_servo(s); };
  };
  expect_error(with([](design::ServoSpec& s) { s.plant.mass_kg = -1; }), "plant.mass_kg", "-1");
  expect_error(with([](design::ServoSpec& s) { s.accel_dob.bandwidth_hz = 3000; }), "accel_dob.bandwidth_hz", "Nyquist");
  expect_error(with([](design::ServoSpec& s) { s.imp.poles[0] = {5, 88.9}; }), "imp.poles", "not stable");
  expect_error(with([](design::ServoSpec& s) { s.imp.w0_rad_s = 20000; }), "imp.w0_rad_s", "20000");
  expect_error(with([](design::ServoSpec& s) { s.estimator.zeta = 0; }), "estimator.zeta", "0");
  expect_error(with([](design::ServoSpec& s) { s.estimator.reset_interval_s = 7.5e-5; }), "estimator.reset_interval_s", "multiple");
  expect_error(with([](design::ServoSpec& s) { s.u_limit_v = 0; }), "u_limit_v", "0");  // copied into the IMP's
  expect_error(with([](design::ServoSpec& s) {
                 s.experiment = design::Experiment::b;
                 s.position_dob.tau_s = 1e-5;
               }),
               "position_dob.tau_s", "1e-05");
  expect_error(with([](design::ServoSpec& s) {
                 s.experiment = design::Experiment::b;
                 s.estimator.resolution_um = 0;
               }),
               "estimator.resolution_um", "0");  // the estimator's, which the position DOB takes too
}

}  // namespace
