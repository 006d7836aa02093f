// The closed-loop experiments (Section VII, issue 5 items 6-7) on a reduced sweep: r = 50 and 250,
// a coarse bandwidth grid, two seeds, a shorter settle. Asserted: what the physics guarantees
// (the accelerometer DOB rejects friction and the payload far better than the 100 Hz position
// DOB), the wiring (a noise-free, friction-free loop with a fine encoder tracks with the IMP's
// zero steady-state error), and determinism for a seed and any thread count.
#include <gtest/gtest.h>

#include <cmath>

#include "rkse/studies/closed_loop.hpp"

namespace {

using namespace rkse::studies;
using rkse::design::Experiment;

ClosedLoopConfig reduced() {
  ClosedLoopConfig c;
  c.r_um = {50, 250};
  c.payloads_kg = {0, 1};
  c.settle_s = 0.2;
  c.grid_per_decade = 2;
  c.refine_iterations = 3;
  c.seeds = 2;
  c.resolution_equivalence = false;
  c.sensitivity = false;
  c.quiet = true;
  return c;
}

const Tuned& row(const std::vector<Tuned>& rows, double r, double m, Experiment e) {
  for (const Tuned& t : rows)
    if (t.problem.r_um == r && t.problem.payload_kg == m && t.problem.exp == e) return t;
  throw std::runtime_error("row not found");
}

TEST(ClosedLoop, AccelerometerLoopBeatsPositionDobAndIsRobustToPayload) {
  const ClosedLoopResult res = run_closed_loop_study(reduced());
  ASSERT_EQ(res.rows.size(), 8u);
  for (const Tuned& t : res.rows) {
    EXPECT_TRUE(t.best.ok);
    EXPECT_GE(t.bandwidth_hz, t.problem.exp == Experiment::a ? 5.0 : 100.0);
    EXPECT_LE(t.bandwidth_hz, 1000.0);
    EXPECT_LE(t.best.max_u_v, 10.0);                 // u_limit_v at the amplifier's limit
    EXPECT_LE(t.best.rms_et_um, t.best.max_et_um);   // RMS never above the max
  }
  for (double r : {50.0, 250.0}) {
    SCOPED_TRACE("r = " + std::to_string(r));
    const Tuned &a = row(res.rows, r, 0, Experiment::a), &b = row(res.rows, r, 0, Experiment::b);
    const Tuned &a1 = row(res.rows, r, 1, Experiment::a), &b1 = row(res.rows, r, 1, Experiment::b);
    EXPECT_LT(a.best.rms_et_um, b.best.rms_et_um);  // Exp A beats Exp B
    EXPECT_LT(a.best.rms_u_v, b.best.rms_u_v);
    // The 600 Hz acceleration DOB makes the plant nominal for the payload (eq. (9): Delta_m only
    // moves the DOB's own pole); the model-based SSE of Exp B sees the mass error.
    EXPECT_LT(std::fabs(a1.best.rms_et_um - a.best.rms_et_um), std::fabs(b1.best.rms_et_um - b.best.rms_et_um));
  }
  // Fig. 10 traces: the window of 2501 controller samples, e_t = y_r - y, and the trace's own
  // RMS equals the seed-1 index recomputed independently.
  ASSERT_EQ(res.trace_a.size(), 2501u);
  ASSERT_EQ(res.trace_b.size(), 2501u);
  double ss = 0;
  for (const TracePoint& p : res.trace_a) {
    EXPECT_DOUBLE_EQ(p.e_t_um, p.y_r_um - p.y_um);
    ss += p.e_t_um * p.e_t_um;
  }
  const ClosedLoopConfig cfg = reduced();
  const Tuned& a50 = row(res.rows, 50, 0, Experiment::a);
  const Indices one = simulate_closed_loop(cfg, a50.problem, a50.bandwidth_hz, cfg.first_seed);
  EXPECT_NEAR(std::sqrt(ss / 2501.0), one.rms_et_um, 1e-9 * one.rms_et_um);
  EXPECT_NEAR(res.trace_a.front().t_s, cfg.settle_s, 1e-9);
  EXPECT_NEAR(res.trace_a.back().t_s - res.trace_a.front().t_s, 2500 * cfg.step_s, 1e-9);
}

TEST(ClosedLoop, NoiseFreeFrictionFreeLoopTracksWithZeroSteadyStateError) {
  // Wiring check: the estimator callback before the controller on the same tick, N = 1 and N = 4,
  // both experiments. With no friction, no noise and a 1 nm encoder Exp A keeps only the IMP's
  // exact internal model error (measured 3e-5 r); Exp B keeps the residual of its sampled
  // position DOB, which the model-based SSE does not see (measured 4.5e-3 r at N = 1, 6e-4 r at
  // N = 4; the servo test's bound for Exp B is 1e-2 r).
  ClosedLoopConfig cfg = reduced();
  cfg.settle_s = 0.5;
  for (Experiment e : {Experiment::a, Experiment::b})
    for (int n : {1, 4}) {
      Problem p;
      p.exp = e;
      p.r_um = 100;
      p.resolution_um = 1e-3;
      p.variant.friction = false;
      p.variant.noise_scale = 0;
      p.variant.estimator_ratio = n;
      const Indices x = simulate_closed_loop(cfg, p, e == Experiment::a ? 100 : 500, 1);
      SCOPED_TRACE(std::string(e == Experiment::a ? "A" : "B") + ", N = " + std::to_string(n));
      EXPECT_TRUE(x.ok);
      EXPECT_LT(x.rms_et_um, (e == Experiment::a ? 2e-4 : 1e-2) * p.r_um);
      // u of the nominal plant: M a_r / k_f = 3.31 * 100e-6 * (2 pi 10)^2 / 50 = 0.0261 V amplitude.
      EXPECT_NEAR(x.max_u_v, 3.31 * 100e-6 * std::pow(2 * M_PI * 10, 2) / 50, 0.1 * 0.0261);
    }
}

TEST(ClosedLoop, DeterministicForASeedAndAnyThreadCount) {
  ClosedLoopConfig cfg = reduced();
  cfg.r_um = {100};
  cfg.payloads_kg = {0};
  cfg.threads = 1;
  const ClosedLoopResult one = run_closed_loop_study(cfg);
  cfg.threads = 2;
  const ClosedLoopResult two = run_closed_loop_study(cfg);
  ASSERT_EQ(one.rows.size(), two.rows.size());
  for (std::size_t i = 0; i < one.rows.size(); ++i) {
    EXPECT_EQ(one.rows[i].bandwidth_hz, two.rows[i].bandwidth_hz);
    EXPECT_EQ(one.rows[i].best.rms_et_um, two.rows[i].best.rms_et_um);
    EXPECT_EQ(one.rows[i].best.max_u_v, two.rows[i].best.max_u_v);
    EXPECT_EQ(one.rows[i].evaluated, two.rows[i].evaluated);
  }
  // Another seed draws other accelerometer noise: Exp A's error changes.
  const Tuned& a = row(one.rows, 100, 0, Experiment::a);
  const Indices s1 = simulate_closed_loop(cfg, a.problem, a.bandwidth_hz, 1);
  const Indices s1b = simulate_closed_loop(cfg, a.problem, a.bandwidth_hz, 1);
  const Indices s2 = simulate_closed_loop(cfg, a.problem, a.bandwidth_hz, 2);
  EXPECT_EQ(s1.rms_et_um, s1b.rms_et_um);
  EXPECT_NE(s1.rms_et_um, s2.rms_et_um);
}

}  // namespace
