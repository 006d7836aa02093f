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

}  // namespace rkse::capi_test
