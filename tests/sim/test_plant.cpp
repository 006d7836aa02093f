// Plant and friction against closed forms and an independent fine-step integration.
#include <gtest/gtest.h>

#include <cmath>

#include "rkse/sim/plant.hpp"

using namespace rkse::sim;

namespace {

constexpr double kH = 1e-6;

PlantParams at_origin(double payload_kg = 0) {
  PlantParams p;
  p.initial_position_um = 0;
  p.payload_kg = payload_kg;
  return p;
}

// Independent reference: RK4 at h/20 with std::exp everywhere, on the moving branch of sign s.
struct Reference {
  double m, kvf, kcf, ksf, sigma;
  double acc(double f, double v, int s) const {
    return (f - kvf * v - s * (kcf + ksf * std::exp(-s * v / sigma))) / m;
  }
  void step(double f, int s, double h, double& y, double& v) const {
    const double k1 = acc(f, v, s), k2 = acc(f, v + h / 2 * k1, s), k3 = acc(f, v + h / 2 * k2, s),
                 k4 = acc(f, v + h * k3, s);
    y += h / 6 * (v + 2 * (v + h / 2 * k1) + 2 * (v + h / 2 * k2) + (v + h * k3));
    v += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
};

}  // namespace

TEST(Friction, SticksBelowBreakawayWithoutChatterOrCreep) {
  FrictionParams f;
  for (double sign : {1.0, -1.0}) {
    Plant p(at_origin(), f);
    const double force = sign * 0.999 * f.breakaway_n();  // 14.785 N < k_cf + k_sf = 14.8 N
    for (int k = 0; k < 200000; ++k) {
      p.step(force, kH);
      ASSERT_EQ(p.v_mps(), 0.0) << k;  // exactly at rest: no chatter, no creep
      ASSERT_EQ(p.y_m(), 0.0) << k;
      ASSERT_TRUE(p.stuck());
    }
    EXPECT_EQ(p.acceleration_mps2(force), 0.0);
  }
}

TEST(Friction, BreaksAwayAboveBreakawayAtStaticLevel) {
  FrictionParams f;
  Plant p(at_origin(), f);
  const double force = 1.01 * f.breakaway_n(), m = 3.31;
  p.step(force, kH);
  EXPECT_FALSE(p.stuck());
  // At breakaway the friction is at its static level k_cf + k_sf: a(0+) = (F - k_cf - k_sf) / M.
  EXPECT_NEAR(p.v_mps() / ((force - f.breakaway_n()) * kH / m), 1.0, 1e-4);
  // Then it follows the moving branch of eq. (1): against the independent fine-step reference.
  const Reference ref{m, f.viscous_n_s_per_m, f.coulomb_n, f.static_n, f.stribeck_velocity_mps};
  double y = 0, v = 0;
  for (int j = 0; j < 20; ++j) ref.step(force, 1, kH / 20, y, v);
  for (int k = 1; k < 20000; ++k) {
    p.step(force, kH);
    for (int j = 0; j < 20; ++j) ref.step(force, 1, kH / 20, y, v);
  }
  EXPECT_NEAR(p.v_mps(), v, 1e-9 * v);
  EXPECT_NEAR(p.y_m(), y, 1e-9 * y);
}

// k_sf = 0: (M + m_p) dv/dt = F - k_cf - k_vf v from rest:
//   v(t) = v_inf (1 - exp(-t / tau)), y(t) = v_inf (t - tau (1 - exp(-t / tau))),
//   v_inf = (F - k_cf) / k_vf, tau = (M + m_p) / k_vf.
TEST(Plant, FreeAccelerationMatchesClosedForm) {
  FrictionParams f;
  f.static_n = 0;
  for (double payload : {0.0, 1.0}) {
    Plant p(at_origin(payload), f);
    const double F = 30, m = 3.31 + payload;
    const double v_inf = (F - f.coulomb_n) / f.viscous_n_s_per_m, tau = m / f.viscous_n_s_per_m;
    for (int k = 1; k <= 200000; ++k) {
      p.step(F, kH);
      if (k % 20000 == 0) {
        const double t = k * kH;
        const double v = v_inf * (1 - std::exp(-t / tau));
        const double y = v_inf * (t - tau * (1 - std::exp(-t / tau)));
        ASSERT_NEAR(p.v_mps(), v, 1e-11 * v_inf) << t;
        ASSERT_NEAR(p.y_m(), y, 1e-12 + 1e-10 * y) << t;
      }
    }
  }
}

TEST(Plant, FrictionlessIsExactDoubleIntegrator) {
  FrictionParams f;
  f.enabled = false;
  PlantParams pp = at_origin(0.5);
  pp.initial_velocity_mps = -0.01;
  Plant p(pp, f);
  const double F = 7.0, a = F / 3.81;
  for (int k = 0; k < 100000; ++k) p.step(F, kH);
  const double t = 0.1;
  EXPECT_NEAR(p.v_mps(), -0.01 + a * t, 1e-13);
  EXPECT_NEAR(p.y_m(), -0.01 * t + a * t * t / 2, 1e-13);
}

// With the Stribeck term: against an independent RK4 at h/20 with std::exp (no Taylor factor,
// no carried exponential).
TEST(Plant, StribeckAccelerationMatchesFineReference) {
  FrictionParams f;
  Plant p(at_origin(), f);
  const Reference ref{3.31, f.viscous_n_s_per_m, f.coulomb_n, f.static_n, f.stribeck_velocity_mps};
  double y = 0, v = 0;
  const double F = 20;
  for (int k = 0; k < 100000; ++k) {
    p.step(F, kH);
    for (int j = 0; j < 20; ++j) ref.step(F, 1, kH / 20, y, v);
  }
  EXPECT_NEAR(p.v_mps(), v, 1e-10 * v);
  EXPECT_NEAR(p.y_m(), y, 1e-10 * y);
}

// Energy: from v0 with Coulomb friction only, the kinetic energy M v0^2 / 2 is dissipated by
// k_cf over the stopping distance: d = M v0^2 / (2 k_cf), reached at t = M v0 / k_cf; then the
// stage stays at rest (F = 0 < breakaway).
TEST(Plant, CoulombStoppingDistanceFromEnergy) {
  FrictionParams f;
  f.viscous_n_s_per_m = 0;
  f.static_n = 0;
  PlantParams pp = at_origin();
  pp.initial_velocity_mps = 0.1;
  Plant p(pp, f);
  const double m = 3.31, v0 = 0.1;
  const double t_stop = m * v0 / f.coulomb_n, d = m * v0 * v0 / (2 * f.coulomb_n);
  double t_stuck = -1;
  for (int k = 1; k <= 60000; ++k) {
    p.step(0.0, kH);
    if (t_stuck < 0 && p.v_mps() == 0.0) t_stuck = k * kH;
    if (t_stuck >= 0) {
      ASSERT_EQ(p.v_mps(), 0.0);
    }
  }
  EXPECT_NEAR(t_stuck, t_stop, kH);
  EXPECT_NEAR(p.y_m(), d, 1e-12);
  EXPECT_TRUE(p.stuck());
}

// A slowly decreasing force F(t) = F0 - k t: the stage moves forward, decelerates to v = 0 at t0
// (from the fine reference), sticks exactly while |F| <= k_cf + k_sf, and breaks away backwards
// when F(t) = -(k_cf + k_sf), i.e. at t1 = (F0 + k_cf + k_sf) / k. The stick phase is t1 - t0.
TEST(Friction, VelocityReversalStickPhaseHasAnalyticLength) {
  FrictionParams f;
  PlantParams pp = at_origin();
  pp.initial_velocity_mps = 0.05;
  Plant p(pp, f);
  const Reference ref{3.31, f.viscous_n_s_per_m, f.coulomb_n, f.static_n, f.stribeck_velocity_mps};
  const double F0 = 30, rate = 100;  // N, N/s
  auto force = [&](int k) { return F0 - rate * k * kH; };  // held over each 1 us step
  // Reference zero crossing t0 (same held force, RK4 at h/20).
  double y = 0, v = 0.05, t0 = -1;
  for (int k = 0; k < 1000000 && t0 < 0; ++k)
    for (int j = 0; j < 20; ++j) {
      const double v_prev = v;
      ref.step(force(k), 1, kH / 20, y, v);
      if (v <= 0) {
        t0 = k * kH + (j + v_prev / (v_prev - v)) * kH / 20;
        break;
      }
    }
  ASSERT_GT(t0, 0);
  ASSERT_LT(std::fabs(force(static_cast<int>(t0 / kH))), f.breakaway_n());  // stops inside the band
  const double t1 = (F0 + f.breakaway_n()) / rate;
  double stick_start = -1, stick_end = -1;
  int sign_changes = 0;
  double v_prev = p.v_mps();
  for (int k = 0; k < 600000; ++k) {
    p.step(force(k), kH);
    const double vv = p.v_mps();
    if (stick_start < 0 && vv == 0.0) stick_start = (k + 1) * kH;
    if (stick_start >= 0 && stick_end < 0 && vv != 0.0) stick_end = k * kH;  // force of step k broke it
    if (stick_start >= 0 && stick_end < 0) {
      ASSERT_EQ(vv, 0.0);
    }
    if ((vv > 0) != (v_prev > 0) && vv != 0 && v_prev != 0) ++sign_changes;
    v_prev = vv;
  }
  EXPECT_NEAR(stick_start, t0, 2 * kH);
  EXPECT_NEAR(stick_end, t1, 2 * kH);
  EXPECT_NEAR(stick_end - stick_start, t1 - t0, 3 * kH);
  EXPECT_LT(p.v_mps(), 0.0);      // moving backwards after breakaway
  EXPECT_EQ(sign_changes, 0);     // the reversal went through rest, never across it
}

TEST(Plant, AmplifierSaturates) {
  Plant p(at_origin(), FrictionParams{});
  bool sat = false;
  EXPECT_DOUBLE_EQ(p.amplifier_force_n(12.0, &sat), 500.0);
  EXPECT_TRUE(sat);
  EXPECT_DOUBLE_EQ(p.amplifier_force_n(-3.0, &sat), -150.0);
  EXPECT_FALSE(sat);
}
