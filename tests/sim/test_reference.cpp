// References: eq. (35) and the jerk-limited point-to-point move (limits, target, closed-form duration).
#include <gtest/gtest.h>

#include <cmath>

#include "rkse/sim/reference.hpp"

using namespace rkse::sim;

TEST(Reference, SinusoidIsEquation35WithDerivatives) {
  ReferenceParams p;  // r = 50 um, f0 = 10 Hz
  const Reference r(p);
  for (double t : {0.0, 0.0125, 0.025, 0.07}) {
    const auto s = r.at(t);
    const double w = kTwoPi * 10;
    EXPECT_NEAR(s.y_um, 50 * std::sin(w * t), 1e-12);
    EXPECT_NEAR(s.v_mps, 50e-6 * w * std::cos(w * t), 1e-15);
    EXPECT_NEAR(s.a_mps2, -50e-6 * w * w * std::sin(w * t), 1e-12);
  }
}

TEST(Reference, StepAtStartTime) {
  ReferenceParams p;
  p.kind = ReferenceKind::step;
  p.offset_um = 5;
  p.step_um = 100;
  p.start_time_s = 0.01;
  const Reference r(p);
  EXPECT_EQ(r.at(0.0099).y_um, 5.0);
  EXPECT_EQ(r.at(0.01).y_um, 105.0);
}

namespace {

// Samples the move every 1 us and checks limits, continuity, monotonicity and the end state.
void check_move(double distance_m, double vmax, double amax, double jmax) {
  const SCurve m(distance_m, vmax, amax, jmax);
  const double h = 1e-6, T = m.duration_s();
  ASSERT_GT(T, 0);
  SCurve::State prev = m.at(0);
  double vpeak = 0, apeak = 0;
  for (double t = h; t < T + 10 * h; t += h) {
    const SCurve::State s = m.at(t);
    ASSERT_LE(std::fabs(s.v_mps), vmax * (1 + 1e-12)) << t;
    ASSERT_LE(std::fabs(s.a_mps2), amax * (1 + 1e-12)) << t;
    ASSERT_LE(std::fabs(s.j_mps3), jmax * (1 + 1e-12)) << t;
    ASSERT_LE(std::fabs(s.a_mps2 - prev.a_mps2), jmax * h * (1 + 1e-9)) << t;        // jerk bound
    ASSERT_NEAR((s.p_m - prev.p_m) / h, 0.5 * (s.v_mps + prev.v_mps), amax * h + 1e-12) << t;  // v = dp/dt
    ASSERT_GE((s.p_m - prev.p_m) * (distance_m > 0 ? 1 : -1), -1e-15) << t;         // monotone
    vpeak = std::fmax(vpeak, std::fabs(s.v_mps));
    apeak = std::fmax(apeak, std::fabs(s.a_mps2));
    prev = s;
  }
  const SCurve::State end = m.at(T);
  EXPECT_EQ(end.p_m, distance_m);
  EXPECT_EQ(end.v_mps, 0.0);
  EXPECT_EQ(end.a_mps2, 0.0);
  // Continuity at the end: the last sample before T is already near the target.
  const SCurve::State before = m.at(T - h);
  EXPECT_NEAR(before.p_m, distance_m, vmax * h);
  EXPECT_NEAR(before.v_mps, 0.0, amax * h * 2);
  EXPECT_NEAR(vpeak, m.peak_velocity_mps(), amax * h + 1e-9);
}

}  // namespace

TEST(Reference, PointToPointAllLimitsReached) {
  // Both v_max and a_max reached (v_max j >= a_max^2 and D long enough): the 7-segment duration
  // has the closed form T = D / v + v / a + a / j.
  const double D = 0.02, v = 0.1, a = 2, j = 200;
  check_move(D, v, a, j);
  EXPECT_NEAR(SCurve(D, v, a, j).duration_s(), D / v + v / a + a / j, 1e-12);
  check_move(-D, v, a, j);
}

TEST(Reference, PointToPointAccelerationLimitNotReached) {
  // v j < a^2: peak acceleration sqrt(v j) < a; T = D / v + 2 sqrt(v / j).
  const double D = 0.02, v = 0.1, a = 10, j = 200;
  check_move(D, v, a, j);
  EXPECT_NEAR(SCurve(D, v, a, j).duration_s(), D / v + 2 * std::sqrt(v / j), 1e-12);
}

TEST(Reference, PointToPointShortMoveLowersPeakVelocity) {
  const double D = 200e-6, v = 0.1, a = 2, j = 200;  // too short to reach v_max
  check_move(D, v, a, j);
  const SCurve m(D, v, a, j);
  EXPECT_LT(m.peak_velocity_mps(), v);
  // Short move with neither limit reached: pure jerk phases, D = 2 j t^3 each side: T = 4 (D/(2j))^(1/3).
  const SCurve tiny(1e-6, 0.1, 2, 200);
  EXPECT_NEAR(tiny.duration_s(), 4 * std::cbrt(1e-6 / (2 * 200)), 1e-9);
  check_move(1e-6, 0.1, 2, 200);
}

TEST(Reference, PointToPointReferenceInMicrometres) {
  ReferenceParams p;
  p.kind = ReferenceKind::point_to_point;
  p.offset_um = 100;
  p.target_um = 20100;
  p.start_time_s = 0.01;
  p.max_velocity_mps = 0.1;
  p.max_acceleration_mps2 = 2;
  p.max_jerk_mps3 = 200;
  const Reference r(p);
  EXPECT_EQ(r.at(0.005).y_um, 100.0);
  EXPECT_NEAR(r.at(0.01 + r.move().duration_s()).y_um, 20100.0, 1e-9);
}

TEST(Reference, SecondSinusoidIsAdded) {
  ReferenceParams p;  // 50 um at 10 Hz, plus 7 um at 140 Hz with a phase
  p.amplitude2_um = 7;
  p.frequency2_hz = 140;
  p.phase2_rad = 0.4;
  const Reference r(p);
  const double w = kTwoPi * 10, w2 = kTwoPi * 140;
  for (double t : {0.0, 0.0031, 0.025, 0.07}) {
    const auto s = r.at(t);
    EXPECT_NEAR(s.y_um, 50 * std::sin(w * t) + 7 * std::sin(w2 * t + 0.4), 1e-12);
    EXPECT_NEAR(s.v_mps, 50e-6 * w * std::cos(w * t) + 7e-6 * w2 * std::cos(w2 * t + 0.4), 1e-15);
    EXPECT_NEAR(s.a_mps2, -50e-6 * w * w * std::sin(w * t) - 7e-6 * w2 * w2 * std::sin(w2 * t + 0.4), 1e-12);
  }
}

TEST(Reference, ReciprocatingMoveGoesBackAndForthContinuously) {
  ReferenceParams p;
  p.kind = ReferenceKind::point_to_point;
  p.offset_um = -500;
  p.target_um = 1500;
  p.start_time_s = 0.01;
  p.max_velocity_mps = 0.1;
  p.max_acceleration_mps2 = 5;
  p.max_jerk_mps3 = 2000;
  p.reciprocate = true;
  p.dwell_s = 0.004;
  const Reference r(p);
  const double leg = r.move().duration_s() + p.dwell_s;
  // At rest on each end after every leg, alternately.
  for (int n = 1; n <= 5; ++n) {
    const auto s = r.at(0.01 + n * leg - p.dwell_s / 2);
    EXPECT_NEAR(s.y_um, n % 2 ? 1500.0 : -500.0, 1e-9) << n;
    EXPECT_EQ(s.v_mps, 0.0);
  }
  // Continuous position and velocity (no jumps across leg boundaries); the integral of v is y.
  double y = r.at(0.0).y_um, max_dy = 0;
  const double dt = 1e-6;
  for (double t = dt; t < 0.01 + 6 * leg; t += dt) {
    const auto a = r.at(t - dt), b = r.at(t);
    y += 0.5 * (a.v_mps + b.v_mps) * dt * 1e6;
    max_dy = std::max(max_dy, std::fabs(b.y_um - a.y_um));
    ASSERT_LE(std::fabs(b.v_mps - a.v_mps), p.max_acceleration_mps2 * dt * 1.01) << t;
  }
  EXPECT_LE(max_dy, p.max_velocity_mps * dt * 1e6 * 1.01);
  EXPECT_NEAR(y, r.at(0.01 + 6 * leg - dt).y_um, 1e-3);
}
