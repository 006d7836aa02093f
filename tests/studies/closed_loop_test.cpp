// The closed-loop experiments (Section VII, issue 5 items 6-7) on a reduced sweep: r = 50 and 250,
// a coarse bandwidth grid, two seeds, a shorter settle. Asserted: what the physics guarantees
// (the accelerometer DOB rejects friction and the payload far better than the 100 Hz position
// DOB), the wiring (a noise-free, friction-free loop with a fine encoder tracks with the IMP's
// zero steady-state error), and determinism for a seed and any thread count.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "rkse/studies/estimation_study.hpp"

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
  c.form_r_um = {};
  c.run.quiet = true;
  return c;
}

const Tuned& row(const std::vector<Tuned>& rows, double r, double m, Experiment e) {
  for (const Tuned& t : rows)
    if (t.problem.r_um == r && t.problem.payload_kg == m && t.problem.exp == e) return t;
  throw std::runtime_error("row not found");
}

TEST(ClosedLoop, AccelerometerLoopBeatsPositionDobAndIsRobustToPayload) {
  // Without accelerometer noise and with the encoder aligned as in the paper's set-up, the
  // comparison is deterministic and shows the physics, not the seeds (the study itself averages
  // over noise and alignments).
  ClosedLoopConfig cfg0 = reduced();
  cfg0.variant.noise_scale = 0;
  cfg0.random_alignment = false;
  const ClosedLoopResult res = run_closed_loop_study(cfg0);
  ASSERT_EQ(res.rows.size(), 8u);
  for (const Tuned& t : res.rows) {
    EXPECT_TRUE(t.best.ok);
    EXPECT_GE(t.bandwidth_hz, t.problem.exp == Experiment::a ? 5.0 : 100.0);
    EXPECT_LE(t.bandwidth_hz, 1000.0);
    EXPECT_LE(t.best.max_u_v(), 10.0);                 // u_limit_v at the amplifier's limit
    EXPECT_LE(t.best.rms_et_um(), t.best.max_et_um());   // RMS never above the max
  }
  for (double r : {50.0, 250.0}) {
    SCOPED_TRACE("r = " + std::to_string(r));
    const Tuned &a = row(res.rows, r, 0, Experiment::a), &b = row(res.rows, r, 0, Experiment::b);
    const Tuned &a1 = row(res.rows, r, 1, Experiment::a), &b1 = row(res.rows, r, 1, Experiment::b);
    EXPECT_LT(a.best.rms_et_um(), b.best.rms_et_um());  // Exp A beats Exp B
    EXPECT_LT(a.best.rms_u_v(), b.best.rms_u_v());
    // The 600 Hz acceleration DOB makes the plant nominal for the payload (eq. (9): Delta_m only
    // moves the DOB's own pole); the model-based SSE of Exp B sees the mass error.
    EXPECT_LT(std::fabs(a1.best.rms_et_um() - a.best.rms_et_um()), std::fabs(b1.best.rms_et_um() - b.best.rms_et_um()));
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
  const ClosedLoopConfig& cfg = cfg0;
  const Tuned& a50 = row(res.rows, 50, 0, Experiment::a);
  const Indices one = simulate_closed_loop(cfg, a50.problem, a50.bandwidth_hz, cfg.first_seed);
  EXPECT_NEAR(std::sqrt(ss / 2501.0), one.rms_et_um(), 1e-9 * one.rms_et_um());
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
      EXPECT_LT(x.rms_et_um(), (e == Experiment::a ? 2e-4 : 1e-2) * p.r_um);
      // u of the nominal plant: M a_r / k_f = 3.31 * 100e-6 * (2 pi 10)^2 / 50 = 0.0261 V amplitude.
      EXPECT_NEAR(x.max_u_v(), 3.31 * 100e-6 * std::pow(2 * M_PI * 10, 2) / 50, 0.1 * 0.0261);
    }
}

TEST(ClosedLoop, DeterministicForASeedAndAnyThreadCount) {
  ClosedLoopConfig cfg = reduced();
  cfg.r_um = {100};
  cfg.payloads_kg = {0};
  cfg.run.threads = 1;
  const ClosedLoopResult one = run_closed_loop_study(cfg);
  cfg.run.threads = 2;
  const ClosedLoopResult two = run_closed_loop_study(cfg);
  ASSERT_EQ(one.rows.size(), two.rows.size());
  for (std::size_t i = 0; i < one.rows.size(); ++i) {
    EXPECT_EQ(one.rows[i].bandwidth_hz, two.rows[i].bandwidth_hz);
    EXPECT_EQ(one.rows[i].best.rms_et_um(), two.rows[i].best.rms_et_um());
    EXPECT_EQ(one.rows[i].best.max_u_v(), two.rows[i].best.max_u_v());
    EXPECT_EQ(one.rows[i].evaluated, two.rows[i].evaluated);
  }
  // Another seed draws other accelerometer noise and another encoder alignment: Exp A's error changes.
  const Tuned& a = row(one.rows, 100, 0, Experiment::a);
  const Indices s1 = simulate_closed_loop(cfg, a.problem, a.bandwidth_hz, 1);
  const Indices s1b = simulate_closed_loop(cfg, a.problem, a.bandwidth_hz, 1);
  const Indices s2 = simulate_closed_loop(cfg, a.problem, a.bandwidth_hz, 2);
  EXPECT_EQ(s1.rms_et_um(), s1b.rms_et_um());
  EXPECT_NE(s1.rms_et_um(), s2.rms_et_um());
}

TEST(ClosedLoop, EachSeedHasItsOwnEncoderAlignment) {
  ClosedLoopConfig cfg = reduced();
  std::vector<double> offs;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    const double o = encoder_offset_um(cfg, 10.0, seed);
    EXPECT_GE(o, 0.0);
    EXPECT_LT(o, 10.0);
    EXPECT_EQ(o, encoder_offset_um(cfg, 10.0, seed));  // from the seed alone
    offs.push_back(o);
  }
  // Uniform in the cell: mean ~5, every fifth of the cell visited.
  double m = 0;
  int bins[5] = {0, 0, 0, 0, 0};
  for (double o : offs) {
    m += o / offs.size();
    ++bins[static_cast<int>(o / 2.0)];
  }
  EXPECT_NEAR(m, 5.0, 0.6);
  for (int b : bins) EXPECT_GT(b, 20);
  // The scenario and the servo both get it: the encoder counts y + offset, the servo removes it.
  Problem p;
  const auto s = closed_loop_scenario(cfg, p, 7);
  EXPECT_EQ(s.encoder.offset_um, encoder_offset_um(cfg, 10.0, 7));
  EXPECT_EQ(closed_loop_servo_spec(cfg, p, 50, 7).encoder_offset_um, s.encoder.offset_um);
  cfg.random_alignment = false;
  EXPECT_EQ(encoder_offset_um(cfg, 10.0, 7), 0.0);
}

TEST(ClosedLoop, CoarserPlantStepGivesTheSameIndicesWithinTheSeedSpread) {
  // The study integrates the plant at 20 us instead of the scenario's 1 us (10 plant steps per
  // controller period; the friction's stick band is landed on either way). Seed by seed the two
  // can differ: Exp A reads a_m, the mean acceleration of the last plant step, which near a
  // friction reversal (a jump of ~9 m/s^2) depends on the step, and the stick-slip loop is
  // sensitive enough to turn such a difference (or, rarely, the integration's own, for Exp B) into
  // another realisation of the same error, per-seed differences up to ~0.6 um, as between two
  // seeds. The mean over seeds must agree within the seeds' spread (two standard errors).
  ClosedLoopConfig fine = reduced(), coarse = reduced();
  fine.plant_step_s = 1e-6;
  coarse.plant_step_s = 20e-6;
  for (Experiment e : {Experiment::a, Experiment::b}) {
    Problem p;
    p.exp = e;
    p.r_um = 50;
    std::vector<double> f, c;
    for (std::uint64_t seed = 1; seed <= 12; ++seed) {
      const double bw = e == Experiment::a ? 100 : 600;
      f.push_back(simulate_closed_loop(fine, p, bw, seed).rms_et_um());
      c.push_back(simulate_closed_loop(coarse, p, bw, seed).rms_et_um());
    }
    const rkse::studies::SeedSpread sf = rkse::studies::spread_of(f), sc = rkse::studies::spread_of(c);
    SCOPED_TRACE(e == Experiment::a ? "A" : "B");
    EXPECT_LT(std::fabs(sc.mean - sf.mean), 2 * std::hypot(sf.sem(), sc.sem()) + 1e-3);
  }
}

TEST(ClosedLoop, BracketingSearchFindsTheDenseGridsOptimum) {
  // The objective (RMS(e_t) pooled over seeds) is smooth only to within its seed noise: the
  // search must come within a few percent of the best point of a grid four times as dense.
  ClosedLoopConfig cfg = reduced();
  cfg.r_um = {50};
  cfg.payloads_kg = {0};
  cfg.seeds = 4;
  cfg.grid_per_decade = 3;
  cfg.refine_iterations = 6;
  const std::vector<Problem> ps{Problem{Experiment::a, 50, 0, 10, {}}, Problem{Experiment::b, 50, 0, 10, {}}};
  const std::vector<Tuned> t = tune(cfg, ps);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const bool a = ps[i].exp == Experiment::a;
    double best = 1e300;
    for (double bw : log_grid(a ? cfg.bw_min_hz_a : cfg.bw_min_hz_b, a ? cfg.bw_max_hz_a : 2400, 12)) {
      const double rms = [&] {
        double ms = 0;
        for (int k = 0; k < cfg.seeds; ++k) {
          const double r = simulate_closed_loop(cfg, ps[i], bw, cfg.first_seed + static_cast<std::uint64_t>(k)).rms_et_um();
          ms += r * r;
        }
        return std::sqrt(ms / cfg.seeds);
      }();
      best = std::min(best, rms);
    }
    SCOPED_TRACE(a ? "A" : "B");
    EXPECT_LT(t[i].best.rms_et_um(), best * 1.04);  // the search: grid 3/decade + 6 golden steps
  }
}

TEST(ClosedLoop, ResolutionScansFollowTheirTauRules) {
  ClosedLoopConfig cfg = reduced();
  cfg.r_um = {50};
  cfg.payloads_kg = {0};
  cfg.resolution_equivalence = true;
  cfg.resolution_scan_um = {10, 5};
  cfg.tau_choices_s = {0.0016, 0.0008};
  const ClosedLoopResult res = run_closed_loop_study(cfg);
  ASSERT_EQ(res.equivalence.size(), 3u);
  const ResolutionEquivalence &fixed = res.equivalence[0], &capped = res.equivalence[1], &sq = res.equivalence[2];
  EXPECT_EQ(fixed.rule, TauRule::fixed);
  EXPECT_EQ(capped.rule, TauRule::chatter_capped);
  EXPECT_EQ(sq.rule, TauRule::sqrt_rule);
  for (const ResolutionEquivalence* eq : {&fixed, &capped, &sq}) {
    ASSERT_EQ(eq->levels.size(), 2u);
    EXPECT_EQ(eq->levels[0].resolution_um, 10.0);  // coarse to fine
    EXPECT_EQ(eq->target_rms_et_um, row(res.rows, 50, 0, Experiment::a).best.rms_et_um());
    if (eq->reached) {
      EXPECT_GT(eq->exp_b_resolution_um, 0.0);
      EXPECT_NEAR(eq->ratio, 10.0 / eq->exp_b_resolution_um, 1e-12);
    }
  }
  for (const Level& l : fixed.levels) EXPECT_EQ(l.tau_s, 0.0016);
  EXPECT_NEAR(sq.levels[1].tau_s, 0.0016 * std::sqrt(0.5), 1e-15);
  // The cap is Exp B's own chatter at 10 um with the paper's tau; a capped level's chosen tau
  // keeps RMS(du) under it, and it is the best such tau.
  EXPECT_EQ(capped.du_cap_v, fixed.levels[0].best.best.rms_du_v());
  for (const Level& l : capped.levels) {
    ASSERT_EQ(l.all.size(), 2u);
    if (!l.within_cap) continue;
    EXPECT_LE(l.best.best.rms_du_v(), capped.du_cap_v * (1 + 1e-12));
    for (const Tuned& t : l.all)
      if (t.best.rms_du_v() <= capped.du_cap_v) {
        EXPECT_LE(l.best.best.rms_et_um(), t.best.rms_et_um());
      }
  }
}

}  // namespace
