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

}  // namespace rkse::capi_test
