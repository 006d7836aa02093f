// Uses an installed rkse (find_package) for what a C++ user links: rkse::core's estimators and
// sensor guard, rkse::design's kinematic and baseline designs, rkse/version.h. Exits non-zero
// when a result differs from its analytic value or the header's version from the package's.
#include <rkse/design/baselines.hpp>
#include <rkse/design/errors.hpp>
#include <rkse/design/kinematic.hpp>
#include <rkse/kinematic_estimator.hpp>
#include <rkse/pll_estimator.hpp>
#include <rkse/sensor_guard.hpp>
#include <rkse/version.h>

#include <cmath>
#include <cstdio>
#include <cstring>

int main() {
  // The transition reset lands on the boundary crossed (eq. 21): 0.5 (0 + Delta) = 5 um.
  const auto d = rkse::design::design_kinematic({});
  rkse::KinematicEstimator<double> e(d.coeffs, rkse::ResetMode::reset);
  e.init(0, 0.0);
  if (!rkse::has(e.step(1, 0.0), rkse::Status::transition_reset) || e.y_um() != 5.0) return 1;
  // The same behind the sensor guard (its checks off).
  rkse::GuardConfig<double> g;
  g.accel_range_mps2 = 0;
  rkse::SensorGuard<rkse::KinematicEstimator<double>, double> guarded(rkse::KinematicEstimator<double>(d.coeffs, rkse::ResetMode::reset), g);
  guarded.init(0, 0.0);
  guarded.step(1, 0.0);
  if (guarded.y_um() != 5.0) return 2;
  // PLL gains k_p = 2 w, k_i = w^2 with w = 2 pi f (baselines.hpp).
  const auto pll = rkse::design::design_pll({});
  const double w = 2 * 3.14159265358979323846 * 30;
  if (std::fabs(pll.kp_per_s - 2 * w) > 1e-9 * w || std::fabs(pll.ki_per_s2 - w * w) > 1e-9 * w * w) return 3;
  // A bad parameter throws DesignError naming it.
  rkse::design::KinematicSpec bad;
  bad.bandwidth_hz = -1;
  try {
    rkse::design::design_kinematic(bad);
    return 4;
  } catch (const rkse::design::DesignError& err) {
    if (err.parameter() != "bandwidth_hz") return 5;
  }
#ifdef RKSE_PACKAGE_VERSION  // the version the build system found (find_package / pkg-config)
  if (std::strcmp(RKSE_VERSION_STRING, RKSE_PACKAGE_VERSION) != 0) return 6;
#endif
  std::printf("rkse %s: C++ consumer ok\n", RKSE_VERSION_STRING);
  return 0;
}
