// The servo designs behind the headers that gen_headers writes and capi_test recomputes.
#pragma once
#include "rkse/design/control.hpp"
#include "rkse/design/guard.hpp"

namespace rkse::capi_test {

inline design::ServoDesign design_a() {
  design::ServoSpec s;
  s.experiment = design::Experiment::a;
  s.estimator.bandwidth_hz = 40;
  s.estimator.resolution_um = 10;
  s.estimator.reset_interval_s = 0;
  s.estimator_ratio = 4;  // estimator at T_s/4 = 50 us
  return design::design_servo(s);
}

inline design::ServoDesign design_b() {
  design::ServoSpec s;
  s.experiment = design::Experiment::b;
  s.estimator.bandwidth_hz = 40;
  s.estimator.resolution_um = 1;
  return design::design_servo(s);
}

/// The guard emitted with design a (rkse_ctest_a_*_guard): the sensor guard of its estimator.
inline design::GuardDesign guard_a() {
  design::GuardSpec spec;
  spec.accel_noise_mps2 = 0.05;
  spec.tracker_hz = 100;
  spec.bias_tau_s = 0.2;
  spec.initial_v_error_mps = 0.05;  // the inputs start at 0.04 m/s, the guard at rest
  return design::design_guard(spec, design_a().coeffs.estimator);
}

// The ServoSpecs of tests/capi/stage_a.toml and stage_b.toml, written out independently.
inline design::ServoSpec stage_a_spec() {
  design::ServoSpec s;
  s.experiment = design::Experiment::a;
  s.step_s = 1.25e-4;
  s.estimator_ratio = 3;
  s.u_limit_v = 7.5;
  s.plant.mass_kg = 0.85;
  s.plant.kf_n_per_v = 12.5;
  s.estimator.resolution_um = 0.5;
  s.encoder_offset_um = -2.25;
  s.estimator.bandwidth_hz = 45;
  s.estimator.zeta = 0.9;
  s.estimator.form = DiscreteForm::paper;
  s.estimator.transition = TransitionRule::if_outside;
  s.estimator.reset_interval_s = 1.25e-4;
  s.estimator.direction = design::ResetDirection::balanced_lyapunov;
  s.imp.poles = {{-120, 95}, {-120, -95}, {-240, 0}, {-180, 0}};
  s.imp.w0_rad_s = 2 * 3.14159265358979323846 * 17.5;
  s.imp.method = design::ImpDiscretisation::emulation;
  s.accel_dob.bandwidth_hz = 450;
  s.accel_dob.method = design::AccelDobDiscretisation::pole_matched;
  return s;
}

// What tests/capi/CMakeLists.txt tells `rkse design --emit-c --stage stage_a.toml --guard` of the
// sensors, and the tracker it defaults to (250 Hz: stage a's estimator runs at 24 kHz).
inline design::GuardSpec stage_a_guard_spec() {
  design::GuardSpec g;
  g.accel_noise_mps2 = 0.2;
  g.accel_bias_mps2 = 0.01;
  g.adc_step_mps2 = 0.005;
  g.tracker_hz = 250;
  return g;
}

inline design::ServoSpec stage_b_spec() {
  design::ServoSpec s;
  s.experiment = design::Experiment::b;
  s.step_s = 2.5e-4;
  s.estimator_ratio = 1;
  s.u_limit_v = 12;
  s.plant.mass_kg = 5.5;
  s.plant.kf_n_per_v = 80;
  s.estimator.resolution_um = 2;
  s.encoder_offset_um = 1000;
  s.estimator.bandwidth_hz = 25;
  s.estimator.zeta = 0.6;
  s.estimator.form = DiscreteForm::current;
  s.imp.poles = {{-70, 70}, {-70, -70}, {-90, 90}, {-90, -90}};
  s.imp.w0_rad_s = 2 * 3.14159265358979323846 * 4;
  s.position_dob.tau_s = 0.0025;
  return s;
}

}  // namespace rkse::capi_test
