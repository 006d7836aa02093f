// The reproduction's claims (issue: Table III) on a reduced sweep: fewer seeds, a coarser grid,
// the two extreme amplitudes. The claims are the paper's, checked against the simulation.
#include <gtest/gtest.h>

#include <cmath>

#include "rkse/studies/estimation_study.hpp"

namespace {

using namespace rkse::studies;
namespace sim = rkse::sim;
namespace common = rkse::common;

// A reading of the kind the calibration picks (docs/reproduction.md, "The reading").
Reading chosen_reading() {
  Reading r;
  r.estimator_period_s = 1e-6;
  r.noise_period_s = 1e-6;
  r.accel_filter_order = 0;
  r.init_zero = true;
  r.pid_bandwidth_hz = 100;
  r.rms_window = {0.0, 0.1};
  r.max_window = {0.05, 0.1};
  return r;
}

SweepConfig reduced() {
  SweepConfig c;
  c.r_um = {50, 250};
  c.seeds = 2;
  c.bandwidths_hz = log_grid(10, 400, 8);
  c.run.quiet = true;
  return c;
}

TEST(EstimationStudy, PaperClaimsHoldOnAReducedSweep) {
  const SweepConfig cfg = reduced();
  const auto rows = run_estimation_sweep(cfg, chosen_reading());
  ASSERT_EQ(rows.size(), 2u);
  const auto& g = cfg.bandwidths_hz;
  for (const RowResult& r : rows) {
    SCOPED_TRACE("r = " + std::to_string(r.r_um));
    EXPECT_TRUE(r.runs_ok);
    const double rk = r.rkse.rms_um(), ss = r.sse.rms_um();
    EXPECT_LT(rk, ss);                                  // RKSE RMS < SSE RMS
    EXPECT_LT(ss, r.quantizer.rms);                     // SSE RMS < quantizer RMS
    EXPECT_LT(g[r.rkse.best], g[r.sse.best]);           // RKSE's best bandwidth below SSE's
    EXPECT_LT(r.rkse.max[r.rkse.best].max_seeds.mean, r.sse.max[r.sse.best].max_seeds.mean);
    EXPECT_LT(r.rkse.max[r.rkse.best].max_seeds.mean, 5.0);  // below Delta/2
    // The quantizer's error is uniform over a cell once the stage moves: close to Delta/sqrt(12).
    EXPECT_NEAR(r.quantizer.rms, 10.0 / std::sqrt(12.0), 0.5);
    // The unclipped Section V.C sensor: no sample at the range.
    for (std::int64_t c : r.clipped_samples) EXPECT_EQ(c, 0);
  }
  EXPECT_GT(g[rows[1].sse.best], g[rows[0].sse.best]);  // SSE's best bandwidth rises with r
}

TEST(EstimationStudy, DeterministicForASeedAndAnyThreadCount) {
  SweepConfig cfg = reduced();
  cfg.r_um = {100};
  cfg.bandwidths_hz = log_grid(20, 200, 4);
  cfg.run.threads = 1;
  const auto a = run_estimation_sweep(cfg, chosen_reading());
  cfg.run.threads = 2;
  const auto b = run_estimation_sweep(cfg, chosen_reading());
  ASSERT_EQ(a[0].rkse.rms.size(), b[0].rkse.rms.size());
  for (std::size_t i = 0; i < a[0].rkse.rms.size(); ++i) {
    EXPECT_EQ(a[0].rkse.rms[i].rms, b[0].rkse.rms[i].rms);
    EXPECT_EQ(a[0].sse.rms[i].rms, b[0].sse.rms[i].rms);
    EXPECT_EQ(a[0].rkse.max[i].max_seeds.mean, b[0].rkse.max[i].max_seeds.mean);
  }
  cfg.first_seed = 99;  // another seed gives other noise
  const auto c = run_estimation_sweep(cfg, chosen_reading());
  EXPECT_NE(a[0].rkse.rms[0].rms, c[0].rkse.rms[0].rms);
}

TEST(EstimationStudy, TraceResetsLandOnBoundaries) {
  SweepConfig cfg = reduced();
  const auto trace = run_trace(cfg, chosen_reading(), 50, 30, 100, 1);
  int transitions = 0;
  for (const TraceRow& t : trace)
    if (t.transition_reset) {
      ++transitions;
      // eq. (21): the estimate sits on a cell boundary, half a step from the new reading
      EXPECT_DOUBLE_EQ(std::fabs(t.rkse_um - t.y_q_um), 5.0);
      // and the true position is within one sample's travel of it
      EXPECT_LT(std::fabs(t.rkse_um - t.y_um), 0.05);
    }
  EXPECT_GT(transitions, 10);
}

TEST(EstimationStudy, ReadingChoicesReachTheScenario) {
  SweepConfig cfg = reduced();
  Reading r = chosen_reading();
  r.friction = false;
  r.feedforward = false;
  r.pid_bandwidth_hz = 300;
  sim::Scenario s = job_scenario(cfg, r, 150, 7);
  EXPECT_FALSE(s.friction.enabled);
  EXPECT_FALSE(s.controller.acceleration_feedforward);
  EXPECT_EQ(s.controller.bandwidth_hz, 300);
  EXPECT_EQ(s.reference.amplitude_um, 150);
  EXPECT_EQ(s.seed, 7u);
  EXPECT_GT(s.accelerometer.range_mps2, 1e6);  // unclipped unless the reading says otherwise
  r.accel_clip = true;
  EXPECT_EQ(job_scenario(cfg, r, 150, 7).accelerometer.range_mps2, cfg.base.accelerometer.range_mps2);
  cfg.steady_window = common::TimeWindow{0.1, 0.2};
  EXPECT_GE(job_scenario(cfg, r, 150, 7).loop.duration_s, 0.2);
}

TEST(EstimationStudy, FirstResetAtZeroClampsTheZeroStartAtOnce) {
  // From the zero state with y(0) = 23 um (y_q(0) = 20), a saturation reset at t = 0 puts y_hat at
  // y_q - Delta/2 = 15 um at once; the first reset at T = 50 us leaves it near 0 until then.
  SweepConfig cfg = reduced();
  Reading r = chosen_reading();
  r.first_reset_at_zero = true;
  const auto at0 = run_trace(cfg, r, 50, 30, 100, 1);
  r.first_reset_at_zero = false;
  const auto atT = run_trace(cfg, r, 50, 30, 100, 1);
  EXPECT_DOUBLE_EQ(at0.front().rkse_um, 15.0);
  EXPECT_TRUE(at0.front().saturation_reset);
  EXPECT_LT(std::fabs(atT.front().rkse_um), 1e-9);
  EXPECT_LT(std::fabs(atT[10].rkse_um), 1.0);  // 10 us later, before the first reset at 50 us
}

}  // namespace
