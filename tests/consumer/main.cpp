// Designs the paper's estimator with rkse::design and steps it with rkse::core; exits non-zero if
// the transition reset does not land on the boundary (eq. 21).
#include <rkse/design/kinematic.hpp>
#include <rkse/kinematic_estimator.hpp>

int main() {
  const auto d = rkse::design::design_kinematic({});
  rkse::KinematicEstimator<double> e(d.coeffs, rkse::ResetMode::reset);
  e.init(0, 0.0);
  e.step(1, 0.0);
  return e.y_um() == 5.0 ? 0 : 1;
}
