// The sensor guard on the clean set (issue 13 item 5): every clean log, every estimator, replayed
// through `rkse replay`'s path with and without --guard. A right guard flags no sample and leaves
// every estimate as it is (the RMS against the truth is the same to the last bit).
#include <gtest/gtest.h>

#include <set>

#include "rkse/studies/guard_clean.hpp"

namespace {

using namespace rkse::studies;

TEST(GuardCleanSet, NoFlagOnAnyCleanLogForAnyEstimator) {
  GuardCleanConfig cfg;
  cfg.duration_s = 0.5;
  cfg.pf_particles = 200;
  cfg.run.quiet = true;
  const std::vector<GuardCleanRow> rows = run_guard_clean(cfg);
  ASSERT_EQ(rows.size(), cfg.logs.size() * 7);
  std::set<std::string> estimators;
  double max_cells = 0, max_a = 0;
  std::uint64_t samples = 0;
  for (const GuardCleanRow& r : rows) {
    estimators.insert(r.estimator);
    samples += r.guarded.rows;
    EXPECT_EQ(r.flagged(), 0u) << r.log << " / " << r.estimator << ": " << r.guarded.encoder_glitches << " glitches, "
                               << r.guarded.encoder_reanchors << " re-anchors, " << r.guarded.encoder_stuck << " stuck, "
                               << r.guarded.accel_stuck << " dropout, " << r.guarded.accel_saturated << " saturated";
    EXPECT_EQ(r.guarded.truth_rms_um, r.plain.truth_rms_um) << r.log << " / " << r.estimator;
    EXPECT_EQ(r.guarded.rows, r.plain.rows);
    ASSERT_TRUE(r.guarded.guard_design.has_value());
    // The logs are clean: the accelerometer stays below its range.
    EXPECT_LT(r.max_abs_a_m, 39.2) << r.log;
    max_cells = std::max(max_cells, r.max_cells_per_sample);
    max_a = std::max(max_a, r.max_abs_a_m);
  }
  EXPECT_EQ(estimators.size(), 7u);
  // The set reaches what it claims: several cells per sample (fast moves at 4 kHz), accelerations
  // near the sensor's range (with the noise), over 0.5 million samples per estimator.
  EXPECT_GE(max_cells, 5.0);
  EXPECT_GT(max_a, 25.0);
  EXPECT_GT(samples / 7, 400000u);
}

// The logs with an 8-bit accelerometer really repeat themselves (the dropout run has to allow
// for it): consecutive identical a_m on more than 10 % of the samples at 4 kHz.
TEST(GuardCleanSet, CoarseAdcLogsRepeatThemselves) {
  CleanLog log;
  log.motion = "sine_1hz_5mm_adc8bit";
  log.rate_hz = 4e3;
  const auto rows = simulate_clean_log(clean_log_scenario(rkse::sim::Scenario{}, log, 1, 0.5));
  std::size_t repeats = 0;
  for (std::size_t k = 1; k < rows.size(); ++k) repeats += rows[k].a_m_mps2 == rows[k - 1].a_m_mps2;
  EXPECT_GT(repeats, rows.size() / 10);
}

}  // namespace
