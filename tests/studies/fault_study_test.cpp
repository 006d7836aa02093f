// The fault study's rows against what the guard promises (docs/estimators.md, sensor faults).
#include <gtest/gtest.h>

#include <map>

#include "rkse/studies/fault_study.hpp"

namespace {

using namespace rkse::studies;

TEST(FaultStudy, GuardHoldsBackGlitchesAndNothingEverGoesNaN) {
  const auto rows = run_fault_study(FaultStudyConfig{});
  std::map<std::string, FaultRow> by;
  for (const FaultRow& r : rows) {
    EXPECT_FALSE(r.nan_seen) << r.fault << " / " << r.estimator;
    by[r.fault + "/" + r.estimator] = r;
  }
  auto at = [&](const std::string& f, const std::string& e) { return by.at(f + "/" + e); };
  ASSERT_EQ(rows.size(), 11u * 5u);
  // A one-sample glitch of 6 counts: the plain RKSE resets onto the wrong boundary, the guarded
  // one is unaffected (its error stays its fault-free error).
  EXPECT_GT(at("encoder_glitch", "rkse").peak_error_um, 40.0);
  EXPECT_LE(at("encoder_glitch", "rkse_guarded").peak_error_um, at("encoder_glitch", "rkse_guarded").clean_error_um + 0.1);
  // Lost counts: the guarded estimators re-anchor to the shifted reading at once.
  EXPECT_TRUE(at("encoder_lost_counts", "kkf_guarded").recovered);
  EXPECT_LE(at("encoder_lost_counts", "kkf_guarded").peak_error_um, at("encoder_lost_counts", "kkf").peak_error_um);
  // Timing faults are propagated exactly: no error beyond the fault-free one.
  for (const char* e : {"sse", "rkse", "kkf"})
    for (const char* f : {"late_sample", "missing_samples", "jitter"})
      EXPECT_LE(at(f, e).peak_error_um, at(f, e).clean_error_um + 0.5) << f << " / " << e;
  // A bias step is not observable by these estimators: the error stays above the fault-free one.
  EXPECT_FALSE(at("accel_bias_step", "rkse").recovered);
}

}  // namespace
