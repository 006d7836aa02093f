// The stored reading (scenarios/paper.reading.json, what `rkse reproduce` runs) against the search
// that wrote it (`rkse reproduce --calibrate`): on a reduced search, the stored reading and every
// reading one choice away from it, scored as the calibration's stage 2 scores (the same seeds,
// grid and rows), the stored reading must win and its score must be the one the file records.
// A change to the simulator, the estimators or the score that moves the winner fails here, so the
// file cannot drift from the code silently (re-run the calibration, docs/reproduction.md).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "rkse/studies/calibration.hpp"

namespace {

using namespace rkse::studies;

// The readings that differ from r in exactly one of the searched choices (candidate_readings()).
std::vector<Reading> one_change_away(const Reading& r) {
  std::vector<Reading> out;
  auto add = [&](Reading x) {
    for (const Reading& c : candidate_readings())
      if (c == x) {  // only readings the search itself contains
        out.push_back(x);
        return;
      }
  };
  Reading x = r;
  x.estimator_period_s = r.estimator_period_s == 1e-6 ? 50e-6 : 1e-6;
  add(x);
  x = r;
  x.noise_period_s = r.noise_period_s == 1e-6 ? 50e-6 : 1e-6;
  add(x);
  x = r;
  x.accel_filter_order = 1 - r.accel_filter_order;
  add(x);
  const std::vector<double> pid = {100, 150, 200, 300};
  for (std::size_t i = 0; i < pid.size(); ++i)
    if (pid[i] == r.pid_bandwidth_hz) {
      if (i > 0) (x = r).pid_bandwidth_hz = pid[i - 1], add(x);
      if (i + 1 < pid.size()) (x = r).pid_bandwidth_hz = pid[i + 1], add(x);
    }
  (x = r).friction = !r.friction, add(x);
  (x = r).feedforward = !r.feedforward, add(x);
  (x = r).first_reset_at_zero = !r.first_reset_at_zero, add(x);
  return out;
}

TEST(Calibration, StoredReadingWinsAgainstEveryReadingOneChoiceAway) {
  const StoredReading stored = load_reading_file(std::string(RKSE_SOURCE_DIR) + "/scenarios/paper.reading.json");
  const std::vector<Reading> near = one_change_away(stored.reading);
  ASSERT_GE(near.size(), 7u);  // every choice has at least one other value
  CalibrationConfig cfg;
  cfg.sweep.run.quiet = true;
  cfg.candidates = {stored.reading};
  cfg.candidates.insert(cfg.candidates.end(), near.begin(), near.end());
  // Stage 1 as stage 2 (so every candidate gets the stored score's seeds and grid).
  cfg.stage1_seeds = stored.seeds;
  cfg.stage2_seeds = stored.seeds;
  cfg.stage1_grid = rkse::studies::log_grid(5, 800, 16);
  cfg.stage2_grid = cfg.stage1_grid;
  cfg.stage2_count = cfg.candidates.size();
  const CalibrationResult res = calibrate(cfg);
  ASSERT_EQ(res.candidates.size(), cfg.candidates.size());
  for (const Candidate& c : res.candidates) EXPECT_EQ(c.stage, 2);
  EXPECT_EQ(res.chosen, 0u) << "the search picks '" << res.candidates[res.chosen].reading.name() << "' (score "
                            << res.candidates[res.chosen].score << ") over the stored '" << stored.reading.name()
                            << "' (" << res.candidates[0].score << ")";
  // The file's score is what the code computes for its reading (to rounding): the same seeds, grid, rows.
  EXPECT_NEAR(res.candidates[0].score, stored.score, 1e-9 * stored.score);
}

}  // namespace
