// The fault study's rows against what the guard promises (docs/estimators.md, sensor faults).
#include <gtest/gtest.h>

#include <map>

#include "rkse/status.hpp"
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
  ASSERT_EQ(rows.size(), 14u * 13u);
  // A one-sample glitch of 6 counts: the plain RKSE resets onto the wrong boundary, the guarded
  // one is unaffected (its error stays its fault-free error).
  EXPECT_GT(at("encoder_glitch", "rkse_paper").peak_error_um, 40.0);
  EXPECT_LE(at("encoder_glitch", "rkse_paper_guarded").peak_error_um, at("encoder_glitch", "rkse_paper_guarded").clean_error_um + 0.1);
  // Lost counts: the guarded estimators re-anchor to the shifted reading at once.
  EXPECT_TRUE(at("encoder_lost_counts", "kkf_guarded").recovered);
  EXPECT_LE(at("encoder_lost_counts", "kkf_guarded").peak_error_um, at("encoder_lost_counts", "kkf").peak_error_um);
  // Timing faults are propagated exactly: no error beyond the fault-free one.
  for (const char* e : {"sse_paper", "rkse_paper", "kkf"})
    for (const char* f : {"late_sample", "missing_samples", "jitter"})
      EXPECT_LE(at(f, e).peak_error_um, at(f, e).clean_error_um + 0.5) << f << " / " << e;
  // A bias step is not observable by these estimators: the error stays above the fault-free one;
  // the RKSE's resets keep it within a cell.
  EXPECT_FALSE(at("accel_bias_step", "rkse_paper").recovered);
  EXPECT_LE(at("accel_bias_step", "rkse_paper").peak_error_um, 10.0 + 1e-6);
  // With a bias state it is: rkse_bias recovers in a finite time (measured 28.7 ms) and ends at
  // its fault-free error; so does the Kalman filter whose bias walk is fast enough (32.3 ms),
  // not the one with the design's default q_b = 1e-6 within the 200 ms left.
  for (const char* e : {"rkse_bias", "kkf_bias_fast"}) {
    const FaultRow r = at("accel_bias_step", e);
    EXPECT_TRUE(r.recovered) << e;
    EXPECT_LT(r.recovery_ms, 100.0) << e;
    EXPECT_LT(r.late_rms_um, r.clean_late_rms_um + 0.1) << e;
  }
  EXPECT_FALSE(at("accel_bias_step", "kkf_bias").recovered);
  // A drifting bias: the 2-state estimators' late error grows to several times their clean one,
  // rkse_bias's stays at its clean one (a constant lag of the ramp, rate / l3 = 0.6 um at 2.5 m/s^2/s).
  for (const char* e : {"rkse_paper", "kkf"})
    EXPECT_GT(at("accel_bias_drift", e).late_rms_um, 3 * at("accel_bias_drift", e).clean_late_rms_um) << e;
  EXPECT_LT(at("accel_bias_drift", "rkse_bias").late_rms_um, at("accel_bias_drift", "rkse_bias").clean_late_rms_um + 0.2);
  EXPECT_LT(at("accel_bias_drift", "rkse_bias").late_rms_um, 0.25 * at("accel_bias_drift", "rkse_paper").late_rms_um);
  // Accelerometer dropout: the encoder-only tracker stands in; the guarded RKSE keeps its
  // fault-free error (measured 2.56 um against 8.57 / 5.96 um unguarded).
  for (const char* f : {"accel_dropout_stuck", "accel_dropout_zero"}) {
    EXPECT_LE(at(f, "rkse_paper_guarded").peak_error_um, at(f, "rkse_paper_guarded").clean_error_um + 0.1) << f;
    EXPECT_LT(at(f, "rkse_paper_guarded").peak_error_um, 0.6 * at(f, "rkse_paper").peak_error_um) << f;
  }
  // A fast move through the sensor's range: the clipped a_m throws the Kalman filter 150 um off,
  // the guard's fallback beyond the range cuts that (measured 93 um); the RKSE's resets bound it.
  // The encoder is clean there: no guard flags it (the check is suspended while the
  // accelerometer is saturated).
  EXPECT_LT(at("accel_saturation_fast_move", "kkf_guarded").peak_error_um,
            0.7 * at("accel_saturation_fast_move", "kkf").peak_error_um);
  EXPECT_LE(at("accel_saturation_fast_move", "rkse_paper").peak_error_um, 10.0 + 1e-6);
  const std::uint32_t encoder_flags = rkse::bits(rkse::Status::encoder_glitch | rkse::Status::encoder_reanchored |
                                                 rkse::Status::encoder_stuck);
  // (rkse_guarded_bias is left out: its bias estimate, fed by a 250 Hz tracker that lags the
  // 60 m/s^2 pulses, is off by more than the RKSE's resets absorb, and the guard says so.)
  for (const char* e : {"rkse_paper_guarded", "kkf_guarded", "rkse_guarded"})
    EXPECT_EQ(at("accel_saturation_fast_move", e).status_bits & encoder_flags, 0u) << e;
  // A stuck counter (20 ms of a 6 mm/s motion in one cell) is reported where the stage moves
  // faster than the bound of the estimator's velocity error (rkse_guarded's is larger:
  // its reset direction moves the velocity).
  for (const char* e : {"rkse_paper_guarded", "rkse_paper_guarded_bias", "kkf_guarded"})
    EXPECT_NE(at("encoder_stuck", e).status_bits & rkse::bits(rkse::Status::encoder_stuck), 0u) << e;
  // The timing faults are no sensor faults, and the guard does not see the edge capture: no flag.
  for (const char* e : {"rkse_paper_guarded", "rkse_paper_guarded_bias", "kkf_guarded", "rkse_guarded"})
    for (const char* f : {"late_sample", "missing_samples", "jitter", "edge_missed"})
      EXPECT_EQ(at(f, e).status_bits & (encoder_flags | 0x3000u), 0u) << f << " / " << e;
  // The scenario's form and the other one (the current form here) behind their guards alike.
  EXPECT_LE(at("encoder_glitch", "rkse_guarded").peak_error_um,
            at("encoder_glitch", "rkse_guarded").clean_error_um + 0.1);
  EXPECT_GT(at("encoder_glitch", "rkse").peak_error_um, 40.0);
  for (const char* f : {"accel_dropout_stuck", "accel_dropout_zero"})
    EXPECT_LE(at(f, "rkse_guarded").peak_error_um, at(f, "rkse_guarded").clean_error_um + 0.1) << f;
  // A capture that misses the edges for 20 ms: the edge estimators take the stale capture for no
  // edge time (the plain transition reset) and lose nothing beyond their fault-free error.
  for (const char* e : {"rkse_edge", "rkse_ct_edge"}) {
    EXPECT_LE(at("edge_missed", e).peak_error_um, at("edge_missed", e).clean_error_um + 0.5) << e;
    EXPECT_TRUE(at("edge_missed", e).recovered) << e;
  }
}

}  // namespace
