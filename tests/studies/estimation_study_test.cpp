// The reproduction's claims (issue: Table III) on a reduced sweep: fewer seeds, a coarser grid,
// the two extreme amplitudes. The claims are the paper's, checked against the simulation.
#include <gtest/gtest.h>

#include "rkse/studies/estimation_study.hpp"

namespace {

using namespace rkse::studies;

// The reading chosen by the calibration on r = 50 (docs/reproduction.md).
Reading chosen_reading() {
  Reading r;
  r.name = "test";
  r.estimator_period_s = 1e-6;
  r.noise_period_s = 1e-6;
  r.accel_filter_order = 0;
  r.init_zero = true;
  r.pid_bandwidth_hz = 100;
  r.rms_window = {0.0, 0.1};
  r.max_window = {0.1, 0.2};
  return r;
}

SweepConfig reduced() {
  SweepConfig c;
  c.r_um = {50, 250};
  c.seeds = 2;
  c.bandwidths_hz = log_grid(10, 400, 8);
  c.quiet = true;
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
    const double rk = r.rkse.rms_um[r.rkse.best], ss = r.sse.rms_um[r.sse.best];
    EXPECT_LT(rk, ss);                                  // RKSE RMS < SSE RMS
    EXPECT_LT(ss, r.quantizer_rms_um);                  // SSE RMS < quantizer RMS
    EXPECT_LT(g[r.rkse.best], g[r.sse.best]);           // RKSE's best bandwidth below SSE's
    EXPECT_LT(r.rkse.max_um[r.rkse.best], r.sse.max_um[r.sse.best]);
    EXPECT_LT(r.rkse.max_um[r.rkse.best], 5.0);         // below Delta/2
    // The quantizer's error is uniform over a cell once the stage moves: close to Delta/sqrt(12).
    EXPECT_NEAR(r.quantizer_rms_um, 10.0 / std::sqrt(12.0), 0.5);
  }
  EXPECT_GT(g[rows[1].sse.best], g[rows[0].sse.best]);  // SSE's best bandwidth rises with r
}

TEST(EstimationStudy, DeterministicForASeedAndAnyThreadCount) {
  SweepConfig cfg = reduced();
  cfg.r_um = {100};
  cfg.bandwidths_hz = log_grid(20, 200, 4);
  cfg.threads = 1;
  const auto a = run_estimation_sweep(cfg, chosen_reading());
  cfg.threads = 2;
  const auto b = run_estimation_sweep(cfg, chosen_reading());
  ASSERT_EQ(a[0].rkse.rms_um.size(), b[0].rkse.rms_um.size());
  for (std::size_t i = 0; i < a[0].rkse.rms_um.size(); ++i) {
    EXPECT_EQ(a[0].rkse.rms_um[i], b[0].rkse.rms_um[i]);
    EXPECT_EQ(a[0].sse.rms_um[i], b[0].sse.rms_um[i]);
  }
  cfg.first_seed = 99;  // another seed gives other noise
  const auto c = run_estimation_sweep(cfg, chosen_reading());
  EXPECT_NE(a[0].rkse.rms_um[0], c[0].rkse.rms_um[0]);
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

}  // namespace
