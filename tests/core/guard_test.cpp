// The sensor guard against faults injected into a known trajectory: each check compares the
// guarded estimate with the fault-free one (or with the true position).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "alloc_guard.hpp"
#include "rkse/design/kinematic.hpp"
#include "rkse/kinematic_estimator.hpp"
#include "rkse/sensor_guard.hpp"

namespace {

using rkse::Count;
using rkse::Status;
constexpr double kPi = 3.14159265358979323846;
using Est = rkse::KinematicEstimator<double>;
using Guard = rkse::SensorGuard<Est, double>;

struct Trajectory {
  std::vector<double> y, a;
  std::vector<Count> c;
};

// y = 100 sin(2 pi 10 t) um sampled every 50 us, exact acceleration.
Trajectory sinusoid(int n) {
  Trajectory t;
  const double w = 2 * kPi * 10, h = 50e-6;
  for (int k = 0; k < n; ++k) {
    t.y.push_back(100 * std::sin(w * k * h) + 3);
    t.a.push_back(-100e-6 * w * w * std::sin(w * k * h));
    t.c.push_back(rkse::quantize_count(t.y.back(), 10.0));
  }
  return t;
}

Est rkse_est() {
  rkse::design::KinematicSpec s;
  s.bandwidth_hz = 10;
  return Est(rkse::design::design_kinematic(s).coeffs, rkse::ResetMode::reset);
}

rkse::GuardConfig<double> config() {
  rkse::GuardConfig<double> g;
  g.glitch_threshold_um = 10;  // one cell beyond the predicted position
  g.reanchor_samples = 3;
  g.accel_stuck_samples = 20;
  g.stuck_travel_um = 30;
  return g;
}

// Runs a guarded and a plain estimator over (counts, a); returns the max |y_hat - y| after 0.2 s.
struct Outcome {
  double max_err_guarded = 0, max_err_plain = 0, max_verr_guarded = 0, max_verr_plain = 0;
  int glitches = 0, reanchors = 0, accel_stuck = 0, encoder_stuck = 0, saturated = 0;
};
Outcome run_faulted(const Trajectory& truth, const std::vector<Count>& c, const std::vector<double>& a, double y_shift = 0,
                    size_t shift_from = 0) {
  Guard g(rkse_est(), config());
  Est plain = rkse_est();
  const double w = 2 * kPi * 10;
  g.init(c[0], a[0], truth.y[0] - c[0] * 10.0, 100e-6 * w);
  plain.init(c[0], a[0], truth.y[0] - c[0] * 10.0, 100e-6 * w);
  Outcome r;
  for (size_t k = 1; k < c.size(); ++k) {
    const Status st = g.step(c[k], a[k]);
    plain.step(c[k], a[k]);
    r.glitches += rkse::has(st, Status::encoder_glitch);
    r.reanchors += rkse::has(st, Status::encoder_reanchored);
    r.accel_stuck += rkse::has(st, Status::accel_stuck);
    r.encoder_stuck += rkse::has(st, Status::encoder_stuck);
    r.saturated += rkse::has(st, Status::accel_saturated);
    EXPECT_TRUE(std::isfinite(g.y_um()) && std::isfinite(g.v_mps()));
    if (k > 4000) {
      const double shift = k >= shift_from ? y_shift : 0.0;
      r.max_err_guarded = std::max(r.max_err_guarded, std::fabs(g.y_um() - truth.y[k] - shift));
      r.max_err_plain = std::max(r.max_err_plain, std::fabs(plain.y_um() - truth.y[k] - shift));
      const double v = 100e-6 * w * std::cos(w * static_cast<double>(k) * 50e-6);
      r.max_verr_guarded = std::max(r.max_verr_guarded, std::fabs(g.v_mps() - v));
      r.max_verr_plain = std::max(r.max_verr_plain, std::fabs(plain.v_mps() - v));
    }
  }
  return r;
}

TEST(SensorGuard, FaultFreeDataPassesUntouched) {
  const Trajectory t = sinusoid(20000);
  const Outcome r = run_faulted(t, t.c, t.a);
  EXPECT_EQ(r.glitches + r.reanchors + r.accel_stuck + r.encoder_stuck + r.saturated, 0);
  EXPECT_EQ(r.max_err_guarded, r.max_err_plain);  // bit for bit the same estimator
  EXPECT_LT(r.max_err_guarded, 5.0);
}

TEST(SensorGuard, OneSampleGlitchIsHeldBack) {
  const Trajectory t = sinusoid(20000);
  std::vector<Count> c = t.c;
  for (int k : {6000, 9000, 13000}) c[k] += 6;  // spurious jump of 6 counts for one sample
  const Outcome r = run_faulted(t, c, t.a);
  EXPECT_EQ(r.glitches, 3);
  EXPECT_EQ(r.reanchors, 0);
  EXPECT_LT(r.max_err_guarded, 5.0);   // within the fault-free bound
  EXPECT_GT(r.max_err_plain, 20.0);    // the plain RKSE resets onto the wrong boundary
}

TEST(SensorGuard, PersistentMiscountIsReanchored) {
  const Trajectory t = sinusoid(20000);
  std::vector<Count> c = t.c;
  for (size_t k = 8000; k < c.size(); ++k) c[k] -= 4;  // 4 counts lost for good at k = 8000
  const Outcome r = run_faulted(t, c, t.a, -40.0, 8002);  // the reading is 40 um low from the re-anchor on
  EXPECT_EQ(r.reanchors, 1);
  EXPECT_EQ(r.glitches, 2);  // held back twice before the third inconsistent sample re-anchors
  // After re-anchoring the estimate follows the (shifted) encoder again.
  EXPECT_LT(r.max_err_guarded, 8.0);
}

TEST(SensorGuard, AccelerometerDropoutAndSaturationAreFlagged) {
  const Trajectory t = sinusoid(20000);
  std::vector<double> a = t.a;
  for (size_t k = 10125; k < 12125; ++k) a[k] = a[10125];  // stuck at its peak value for 0.1 s
  a[15000] = 39.2;                                          // one saturated sample
  const Outcome r = run_faulted(t, t.c, a);
  EXPECT_GT(r.accel_stuck, 1900);  // flagged from the 20th identical sample on
  EXPECT_LT(r.accel_stuck, 2000);
  EXPECT_EQ(r.saturated, 1);
  // Encoder-only through the dropout: the position stays within two cells (the saturation reset
  // bounds it either way), and the velocity is better than integrating the stuck value.
  EXPECT_LT(r.max_err_guarded, 20.0);
  EXPECT_LT(r.max_verr_guarded, r.max_verr_plain);  // measured 0.011 vs 0.015 m/s: a small gain only
}

TEST(SensorGuard, StuckEncoderIsFlagged) {
  const Trajectory t = sinusoid(20000);
  std::vector<Count> c = t.c;
  for (size_t k = 10000; k < 11000; ++k) c[k] = c[10000];  // counter frozen while the stage moves
  const Outcome r = run_faulted(t, c, t.a);
  EXPECT_GT(r.encoder_stuck, 100);
}

TEST(SensorGuard, NeverAllocates) {
  const Trajectory t = sinusoid(5000);
  Guard g(rkse_est(), config());
  g.init(t.c[0], t.a[0]);
  const long n = rkse::test::allocations_during([&] {
    for (size_t k = 1; k < t.c.size(); ++k) g.step(t.c[k] + (k % 500 == 0 ? 9 : 0), t.a[k]);
  });
  EXPECT_EQ(n, 0);
}

}  // namespace
