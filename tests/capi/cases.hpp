// The samples and the designs that the C API tests (tests/capi) and the target vectors
// (tests/target/gen_vectors.cpp) run through the C API and the C++ core alike. The samples: a stage moving 0.05 ..
// 1.5 cells per sample with a reversal, far from the origin (3 m), a non-finite a_m (k = 300),
// two late samples (k = 400, 401: 3.5 periods), a multi-level jump the motion does not explain
// (k = 700), a gap of 40 periods (k = 900: the pll's sub-steps), a refused period (k = 1100:
// h = -1), and the exact age of each sample's latest crossing (RKSE_NO_EDGE before the first and
// on a few samples, as a missed capture).
#pragma once
#include <cmath>
#include <limits>
#include <vector>

#include "rkse/design/baselines.hpp"
#include "rkse/design/bias.hpp"
#include "rkse/design/crossing.hpp"
#include "rkse/design/kinematic.hpp"
#include "rkse/quantizer.hpp"
#include "rkse/rkse.h"

namespace rkse::capi_test {

struct Log {
  std::vector<Count> count;
  std::vector<double> a, age, h;
};

inline Log make_log(int n, double h0, double delta) {
  constexpr double kPi = 3.14159265358979323846;
  Log L;
  const double w = 2 * kPi * 15, amp_um = 900, y0 = 3e6;
  auto y = [&](double t) { return y0 + amp_um * std::sin(w * t) + 4e4 * t; };  // um
  double t = 0, last_edge = -1;
  Count prev = quantize_count(y(0), delta);
  for (int k = 0; k < n; ++k) {
    double h = h0;
    if (k == 400 || k == 401) h = 3.5 * h0;
    if (k == 900) h = 40 * h0;
    if (k == 1100) h = -1;
    const double t1 = k == 0 || h < 0 ? t : t + h;
    Count c = quantize_count(y(t1), delta);
    if (c != prev) {
      // the last crossing in (t, t1]: bisect on the boundary next to the new level
      const double b = (static_cast<double>(c) + (c > prev ? -0.5 : 0.5)) * delta;
      double lo = t, hi = t1;
      for (int i = 0; i < 60; ++i) {
        const double mid = 0.5 * (lo + hi);
        ((y(mid) - b) * (y(hi) - b) > 0 ? hi : lo) = mid;
      }
      last_edge = hi;
    }
    prev = c;
    if (k == 700) c += 4;
    t = t1;
    L.count.push_back(c);
    L.a.push_back(-amp_um * 1e-6 * w * w * std::sin(w * t1) + 0.1 * std::sin(7.3 * k) + 0.02);
    L.age.push_back(last_edge < 0 || k % 97 == 5 ? RKSE_NO_EDGE : t1 - last_edge);
    L.h.push_back(h);
  }
  L.a[300] = std::numeric_limits<double>::quiet_NaN();
  return L;
}

template <class S>
std::vector<S> as(const std::vector<double>& x) {
  return std::vector<S>(x.begin(), x.end());
}

// The designs: every estimator at 8 kHz on a 10 um encoder.
inline constexpr double kCaseStep = 125e-6, kCaseDelta = 10;

inline design::KinematicSpec kinematic_spec(DiscreteForm form = DiscreteForm::current) {
  design::KinematicSpec k;
  k.form = form;
  k.step_s = kCaseStep;
  k.resolution_um = kCaseDelta;
  k.bandwidth_hz = 40;
  return k;
}
/// rkse_ct; with `edge` (rkse_ct_edge) the edge times' 1 us capture clock.
inline design::CrossingSpec crossing_spec(bool edge) {
  design::CrossingSpec c;
  c.step_s = kCaseStep;
  c.resolution_um = kCaseDelta;
  c.accel_noise_psd_m2ps3 = 4e-6;
  c.edge_resolution_s = edge ? 1e-6 : 0;
  return c;
}
inline design::BiasSpec bias_spec() {
  design::BiasSpec b;
  b.step_s = kCaseStep;
  b.resolution_um = kCaseDelta;
  b.bandwidth_hz = 60;
  b.bias_bandwidth_hz = 15;
  b.reset_interval_s = 4 * kCaseStep;
  return b;
}
inline design::KalmanSpec kalman_spec(KalmanGainMode mode, bool bias_state) {
  design::KalmanSpec k;
  k.step_s = kCaseStep;
  k.resolution_um = kCaseDelta;
  k.accel_noise_psd_m2ps3 = 4e-6;
  k.mode = mode;
  k.bias_state = bias_state;
  return k;
}
inline design::PllSpec pll_spec() { return {60, kCaseDelta, kCaseStep, 1e6}; }
inline design::DiffSpec diff_spec() { return {400, kCaseDelta, kCaseStep, 1e6}; }

}  // namespace rkse::capi_test
