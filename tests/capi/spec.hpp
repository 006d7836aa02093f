// The servo designs behind the headers that gen_headers writes and capi_test recomputes.
#pragma once
#include "rkse/design/control.hpp"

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
