// Edge timestamps in the estimators (step_edge of KinematicEstimator and CrossingEstimator):
// against a constant-velocity motion whose crossing instants are known exactly, and against the
// plain step when there is no edge time (none given, or a stale capture).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "rkse/crossing_estimator.hpp"
#include "rkse/design/crossing.hpp"
#include "rkse/design/kinematic.hpp"
#include "rkse/kinematic_estimator.hpp"

namespace {

using rkse::Count;
namespace design = rkse::design;
constexpr double kKy = 1e6;

// y(t) = y0 + v t (um, v in m/s), sampled every h, with the exact age of the latest crossing.
struct Ramp {
  double y0, v, h, delta;
  double y(double t) const { return y0 + v * kKy * t; }
  Count count(double t) const { return static_cast<Count>(std::floor(y(t) / delta + 0.5)); }
  // t_k - (the instant of the last boundary crossed at or before t_k), or NaN if none.
  double age(int k) const {
    const double t = k * h;
    const Count c = count(t);
    const double b = (static_cast<double>(c) + (v > 0 ? -0.5 : 0.5)) * delta;
    const double te = (b - y0) / (v * kKy);
    return te >= 0 ? t - te : std::numeric_limits<double>::quiet_NaN();
  }
};

TEST(EdgeTimes, RkseEdgeResetsToTheBoundaryPropagatedFromTheEdge) {
  design::KinematicSpec s;
  s.form = rkse::DiscreteForm::current;
  s.bandwidth_hz = 30;
  s.step_s = 250e-6;  // 4 kHz
  s.resolution_um = 10;
  s.direction = design::ResetDirection::position_only;  // h2 = 0: the reset leaves v_hat alone
  const auto c = design::design_kinematic(s).coeffs;
  ASSERT_EQ(c.h2, 0.0);
  const Ramp r{1.0, 0.1, s.step_s, s.resolution_um};  // 2.5 cells per sample
  rkse::KinematicEstimator<double> e(c, rkse::ResetMode::reset), plain(c, rkse::ResetMode::reset);
  e.init(r.count(0), 0, r.y(0) - r.count(0) * r.delta, r.v);
  plain.init(r.count(0), 0, r.y(0) - r.count(0) * r.delta, r.v);
  double ms_edge = 0, ms_plain = 0, worst_identity = 0;
  for (int k = 1; k < 400; ++k) {
    const double t = k * r.h;
    e.step_edge(r.count(t), 0, r.age(k));
    plain.step(r.count(t), 0);
    // Every sample has a crossing here; the reset puts y_hat at b + k_y v_hat tau while the stage
    // is at b + k_y v tau, so the error is exactly k_y (v_hat - v) tau (no acceleration).
    const double tau = std::min(r.age(k), r.h);
    worst_identity = std::max(worst_identity, std::fabs((e.y_um() - r.y(t)) - kKy * (e.v_mps() - r.v) * tau));
    ms_edge += (e.y_um() - r.y(t)) * (e.y_um() - r.y(t));
    ms_plain += (plain.y_um() - r.y(t)) * (plain.y_um() - r.y(t));
  }
  EXPECT_LT(worst_identity, 1e-9);
  EXPECT_LT(ms_edge, 0.05 * ms_plain);  // without the edge time the crossing instant is unknown
}

TEST(EdgeTimes, NoEdgeTimeIsThePlainStepBitForBit) {
  design::KinematicSpec s;
  s.form = rkse::DiscreteForm::current;
  s.step_s = 100e-6;
  const auto c = design::design_kinematic(s).coeffs;
  rkse::KinematicEstimator<double> a(c, rkse::ResetMode::reset), b(c, rkse::ResetMode::reset);
  design::CrossingSpec cs;
  cs.step_s = s.step_s;
  rkse::CrossingEstimator<double> ca(design::design_crossing(cs).coeffs), cb(design::design_crossing(cs).coeffs);
  a.init(0, 0);
  b.init(0, 0);
  ca.init(0, 0);
  cb.init(0, 0);
  const Ramp r{0.0, 0.02, s.step_s, 10};
  for (int k = 1; k < 3000; ++k) {
    const double t = k * r.h, am = 0.3 * std::sin(0.01 * k);
    // No edge time: NaN, negative, or an age beyond the period (a capture that missed this
    // sample's edge still holds one at least 1.5 periods old).
    const double none = k % 3 == 0 ? std::numeric_limits<double>::quiet_NaN() : (k % 3 == 1 ? -1.0 : 1.5 * r.h + k * 1e-9);
    EXPECT_EQ(a.step(r.count(t), am), b.step_edge(r.count(t), am, none));
    EXPECT_EQ(ca.step(r.count(t), am), cb.step_edge(r.count(t), am, none));
    ASSERT_EQ(a.y_offset_um(), b.y_offset_um());
    ASSERT_EQ(a.v_mps(), b.v_mps());
    ASSERT_EQ(ca.y_offset_um(), cb.y_offset_um());
    ASSERT_EQ(ca.v_mps(), cb.v_mps());
  }
}

TEST(EdgeTimes, CrossingEstimatorLearnsPositionAndSpeedFromExactEdges) {
  design::CrossingSpec cs;
  cs.step_s = 125e-6;
  cs.resolution_um = 10;
  cs.accel_noise_psd_m2ps3 = 1e-6;
  rkse::CrossingEstimator<double> e(design::design_crossing(cs).coeffs);
  const Ramp r{2.0, 0.03, cs.step_s, cs.resolution_um};  // 0.375 cells per sample
  e.init(r.count(0), 0);  // starts at the cell centre at rest: wrong position, wrong speed
  for (int k = 1; k < 2000; ++k) e.step_edge(r.count(k * r.h), 0, r.age(k));
  const double t = 1999 * r.h;
  EXPECT_NEAR(e.v_mps(), r.v, 1e-6 * r.v);
  EXPECT_NEAR(e.y_um(), r.y(t), 1e-4);
}

// The boundary of the period: an edge exactly one period old (the stage crossed at t_{k-1}^+) is
// still this sample's; 1e-6 of a period later it is a stale capture.
TEST(EdgeTimes, AnEdgeOnePeriodOldCountsAndAnOlderOneDoesNot) {
  double tau = -1;
  EXPECT_TRUE(rkse::detail::edge_in_period(100e-6, 100e-6, tau));
  EXPECT_EQ(tau, 100e-6);
  EXPECT_TRUE(rkse::detail::edge_in_period(100e-6 * (1 + 5e-7), 100e-6, tau));
  EXPECT_EQ(tau, 100e-6);  // clamped to h
  EXPECT_TRUE(rkse::detail::edge_in_period(0.0, 100e-6, tau));
  EXPECT_EQ(tau, 0.0);
  EXPECT_FALSE(rkse::detail::edge_in_period(100e-6 * (1 + 2e-6), 100e-6, tau));
  EXPECT_FALSE(rkse::detail::edge_in_period(-1e-9, 100e-6, tau));
  EXPECT_FALSE(rkse::detail::edge_in_period(std::numeric_limits<double>::quiet_NaN(), 100e-6, tau));
  float tau_f = -1;
  EXPECT_FALSE(rkse::detail::edge_in_period(std::numeric_limits<float>::infinity(), 1e-4f, tau_f));
  EXPECT_TRUE(rkse::detail::edge_in_period(1e-4f, 1e-4f, tau_f));
}

}  // namespace
