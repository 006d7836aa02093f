// The sensor guard against faults injected into a known trajectory: each check compares the
// guarded estimate with the fault-free one (or with the true position).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <cstdio>
#include <vector>

#include <Eigen/Dense>

#include "alloc_guard.hpp"
#include "rkse/crossing_estimator.hpp"
#include "rkse/design/baselines.hpp"
#include "rkse/design/crossing.hpp"
#include "rkse/design/guard.hpp"
#include "rkse/design/kinematic.hpp"
#include "rkse/kalman_estimator.hpp"
#include "rkse/kinematic_estimator.hpp"
#include "rkse/sensor_guard.hpp"

namespace {

using rkse::Count;
using rkse::Status;
constexpr double kPi = 3.14159265358979323846;
using Est = rkse::KinematicEstimator<double>;
using Guard = rkse::SensorGuard<Est, double>;

struct Trajectory {
  std::vector<double> y, a;
  std::vector<Count> c;
};

// y = 100 sin(2 pi 10 t) um sampled every 50 us, exact acceleration.
Trajectory sinusoid(int n) {
  Trajectory t;
  const double w = 2 * kPi * 10, h = 50e-6;
  for (int k = 0; k < n; ++k) {
    t.y.push_back(100 * std::sin(w * k * h) + 3);
    t.a.push_back(-100e-6 * w * w * std::sin(w * k * h));
    t.c.push_back(rkse::quantize_count(t.y.back(), 10.0));
  }
  return t;
}

Est rkse_est() {
  rkse::design::KinematicSpec s;
  s.bandwidth_hz = 10;
  return Est(rkse::design::design_kinematic(s).coeffs, rkse::ResetMode::reset);
}

// The guard of the 10 Hz RKSE for exact accelerations (no noise): thresholds derived by
// rkse::design::design_guard. The exact a_m of these trajectories is noise-free, so a repeat is
// not improbable and the dropout run is given (20 samples).
rkse::design::GuardSpec spec() {
  rkse::design::GuardSpec s;
  s.accel_stuck_samples = 20;
  s.initial_v_error_mps = 1e-4;  // the tests start with the true velocity
  return s;
}
rkse::GuardConfig<double> config(const rkse::design::GuardSpec& s = spec()) {
  return rkse::design::design_guard(s, rkse_est().coeffs()).config;
}

rkse::GuardConfig<double> with_tracker(double hz = 60) {
  rkse::design::GuardSpec s = spec();
  s.tracker_hz = hz;
  return config(s);
}

// Runs a guarded and a plain estimator over (counts, a); returns the max |y_hat - y| after 0.2 s.
struct Outcome {
  double max_err_guarded = 0, max_err_plain = 0, max_verr_guarded = 0, max_verr_plain = 0;
  int glitches = 0, reanchors = 0, accel_stuck = 0, encoder_stuck = 0, saturated = 0;
};
Outcome run_faulted(const Trajectory& truth, const std::vector<Count>& c, const std::vector<double>& a, double y_shift = 0,
                    size_t shift_from = 0, const rkse::GuardConfig<double>& cfg = config()) {
  Guard g(rkse_est(), cfg);
  Est plain = rkse_est();
  const double w = 2 * kPi * 10;
  g.init(c[0], a[0], truth.y[0] - c[0] * 10.0, 100e-6 * w);
  plain.init(c[0], a[0], truth.y[0] - c[0] * 10.0, 100e-6 * w);
  Outcome r;
  for (size_t k = 1; k < c.size(); ++k) {
    const Status st = g.step(c[k], a[k]);
    plain.step(c[k], a[k]);
    r.glitches += rkse::has(st, Status::encoder_glitch);
    r.reanchors += rkse::has(st, Status::encoder_reanchored);
    r.accel_stuck += rkse::has(st, Status::accel_stuck);
    r.encoder_stuck += rkse::has(st, Status::encoder_stuck);
    r.saturated += rkse::has(st, Status::accel_saturated);
    EXPECT_TRUE(std::isfinite(g.y_um()) && std::isfinite(g.v_mps()));
    if (k > 4000) {
      const double shift = k >= shift_from ? y_shift : 0.0;
      r.max_err_guarded = std::max(r.max_err_guarded, std::fabs(g.y_um() - truth.y[k] - shift));
      r.max_err_plain = std::max(r.max_err_plain, std::fabs(plain.y_um() - truth.y[k] - shift));
      const double v = 100e-6 * w * std::cos(w * static_cast<double>(k) * 50e-6);
      r.max_verr_guarded = std::max(r.max_verr_guarded, std::fabs(g.v_mps() - v));
      r.max_verr_plain = std::max(r.max_verr_plain, std::fabs(plain.v_mps() - v));
    }
  }
  return r;
}

TEST(SensorGuard, FaultFreeDataPassesUntouched) {
  const Trajectory t = sinusoid(20000);
  const Outcome r = run_faulted(t, t.c, t.a);
  EXPECT_EQ(r.glitches + r.reanchors + r.accel_stuck + r.encoder_stuck + r.saturated, 0);
  EXPECT_EQ(r.max_err_guarded, r.max_err_plain);  // bit for bit the same estimator
  EXPECT_LT(r.max_err_guarded, 5.0);
}

TEST(SensorGuard, OneSampleGlitchIsHeldBack) {
  const Trajectory t = sinusoid(20000);
  std::vector<Count> c = t.c;
  for (int k : {6000, 9000, 13000}) c[k] += 6;  // spurious jump of 6 counts for one sample
  const Outcome r = run_faulted(t, c, t.a);
  EXPECT_EQ(r.glitches, 3);
  EXPECT_EQ(r.reanchors, 0);
  EXPECT_LT(r.max_err_guarded, 5.0);   // within the fault-free bound
  EXPECT_GT(r.max_err_plain, 20.0);    // the plain RKSE resets onto the wrong boundary
}

TEST(SensorGuard, PersistentMiscountIsReanchored) {
  const Trajectory t = sinusoid(20000);
  std::vector<Count> c = t.c;
  for (size_t k = 8000; k < c.size(); ++k) c[k] -= 4;  // 4 counts lost for good at k = 8000
  const Outcome r = run_faulted(t, c, t.a, -40.0, 8002);  // the reading is 40 um low from the re-anchor on
  EXPECT_EQ(r.reanchors, 1);
  EXPECT_EQ(r.glitches, 2);  // held back twice before the third inconsistent sample re-anchors
  // After re-anchoring the estimate follows the (shifted) encoder again.
  EXPECT_LT(r.max_err_guarded, 8.0);
}

// The crossing-time RKSE (rkse_ct) behind the guard: the guard wraps any estimator with the
// core's step interface and shift_count. On clean data nothing is flagged and the guarded
// estimate is the bare one bit for bit; one-sample glitches are held back, so the guarded error
// stays that of the clean run while the bare estimator measures the wrong cell. (The guard has
// no step_edge: the edge-time kinds rkse_edge and rkse_ct_edge are not guarded.)
TEST(SensorGuard, CrossingEstimatorBehindTheGuard) {
  using Ct = rkse::CrossingEstimator<double>;
  const Ct proto(rkse::design::design_crossing(rkse::design::CrossingSpec{}).coeffs);  // Delta 10 um, h 50 us
  const rkse::GuardConfig<double> cfg = rkse::design::design_guard(spec(), proto.coeffs()).config;
  const Trajectory t = sinusoid(20000);
  std::vector<Count> glitched = t.c;
  for (int k : {6000, 9000, 13000}) glitched[k] += 6;
  const double w = 2 * kPi * 10;
  double clean_err = 0;
  const std::vector<Count>* runs[] = {&t.c, &glitched};
  for (const std::vector<Count>* c : runs) {
    rkse::SensorGuard<Ct, double> g(proto, cfg);
    Ct plain = proto;
    g.init((*c)[0], t.a[0], t.y[0] - (*c)[0] * 10.0, 100e-6 * w);
    plain.init((*c)[0], t.a[0], t.y[0] - (*c)[0] * 10.0, 100e-6 * w);
    int glitches = 0, other = 0;
    double err_g = 0, err_p = 0;
    for (size_t k = 1; k < c->size(); ++k) {
      const Status st = g.step((*c)[k], t.a[k]);
      plain.step((*c)[k], t.a[k]);
      glitches += rkse::has(st, Status::encoder_glitch);
      other += rkse::has(st, Status::encoder_reanchored) + rkse::has(st, Status::encoder_stuck) +
               rkse::has(st, Status::accel_stuck) + rkse::has(st, Status::accel_saturated);
      if (c == &t.c) {
        ASSERT_EQ(g.y_um(), plain.y_um()) << k;
      }
      if (k > 4000) {
        err_g = std::max(err_g, std::fabs(g.y_um() - t.y[k]));
        err_p = std::max(err_p, std::fabs(plain.y_um() - t.y[k]));
      }
    }
    EXPECT_EQ(other, 0);
    if (c == &t.c) {
      EXPECT_EQ(glitches, 0);
      EXPECT_LT(err_g, 5.0);  // within half a cell
      clean_err = err_g;
    } else {
      EXPECT_EQ(glitches, 3);
      EXPECT_LE(err_g, clean_err + 1.0);
      EXPECT_GT(err_p, 20.0);
    }
  }
}

TEST(SensorGuard, AccelerometerDropoutAndSaturationAreFlagged) {
  const Trajectory t = sinusoid(20000);
  std::vector<double> a = t.a;
  for (size_t k = 10125; k < 12125; ++k) a[k] = a[10125];  // stuck at its peak value for 0.1 s
  a[15000] = 39.2;                                          // one saturated sample
  const Outcome r = run_faulted(t, t.c, a);
  EXPECT_GT(r.accel_stuck, 1900);  // flagged from the 20th identical sample on
  EXPECT_LT(r.accel_stuck, 2000);
  EXPECT_EQ(r.saturated, 1);
  // Encoder-only through the dropout: the position stays within two cells (the saturation reset
  // bounds it either way), and the velocity is better than integrating the stuck value.
  EXPECT_LT(r.max_err_guarded, 20.0);
  EXPECT_LT(r.max_verr_guarded, r.max_verr_plain);  // measured 0.011 vs 0.015 m/s: a small gain only
  // With the encoder-only tracker as the fallback the dropout costs less.
  const Outcome f = run_faulted(t, t.c, a, 0, 0, with_tracker());
  EXPECT_EQ(f.accel_stuck, r.accel_stuck);
  EXPECT_LT(f.max_verr_guarded, r.max_verr_guarded);
}

TEST(SensorGuard, StuckEncoderIsFlagged) {
  const Trajectory t = sinusoid(20000);
  std::vector<Count> c = t.c;
  for (size_t k = 10000; k < 11000; ++k) c[k] = c[10000];  // counter frozen while the stage moves
  const Outcome r = run_faulted(t, c, t.a);
  EXPECT_GT(r.encoder_stuck, 100);
}

// The false alarm: a stage oscillating inside one cell travels far (|v| h summed) without
// ever leaving it; the consistency interval knows it never left the cell: no flag.
TEST(SensorGuard, MotionInsideOneCellIsNotAStuckEncoder) {
  const double h = 50e-6, w = 2 * kPi * 50;
  Guard g(rkse_est(), config());
  const double y0 = 1, amp = 3.5;  // within [-5, 5]: count 0 throughout
  g.init(0, 0.0, y0, amp * 1e-6 * w);
  int flags = 0;
  double travel = 0;
  for (int k = 1; k < 20000; ++k) {
    const double t = k * h;
    const double y = y0 + amp * std::sin(w * t);
    ASSERT_EQ(rkse::quantize_count(y, 10.0), 0);
    const Status st = g.step(0, -amp * 1e-6 * w * w * std::sin(w * t));
    flags += rkse::has(st, Status::encoder_stuck) || rkse::has(st, Status::encoder_glitch);
    travel += std::fabs(amp * 1e-6 * w * std::cos(w * t)) * 1e6 * h;
    EXPECT_LE(g.lower_bound_um(), y + 1e-9);
    EXPECT_GE(g.upper_bound_um(), y - 1e-9);
  }
  EXPECT_EQ(flags, 0);
  EXPECT_GT(travel, 20 * 30.0);  // the old rule (30 um of |v| h) would have fired over and over
}

// The interval of consistent positions contains the true position at every sample of a clean
// run, for every core estimator behind its own guard, while the count moves.
template <class E>
void truth_stays_in_the_interval(const E& est, const rkse::GuardConfig<double>& cfg, const char* name) {
  const Trajectory t = sinusoid(20000);
  rkse::SensorGuard<E, double> g(est, cfg);
  const double w = 2 * kPi * 10;
  g.init(t.c[0], t.a[0], t.y[0] - t.c[0] * 10.0, 100e-6 * w);
  int flags = 0;
  for (size_t k = 1; k < t.c.size(); ++k) {
    const Status st = g.step(t.c[k], t.a[k]);
    flags += (rkse::bits(st) & 0x3e00u) != 0;  // the guard's flags
    ASSERT_LE(g.lower_bound_um(), t.y[k] + 1e-9) << name << " k = " << k;
    ASSERT_GE(g.upper_bound_um(), t.y[k] - 1e-9) << name << " k = " << k;
    ASSERT_LT(g.upper_bound_um() - g.lower_bound_um(), 10.0 + 2 * cfg.edge_allowance_um + 1e-9) << name;
  }
  EXPECT_EQ(flags, 0) << name;
}
TEST(SensorGuard, TheTruthStaysInTheConsistentInterval) {
  namespace d = rkse::design;
  const rkse::design::GuardSpec s = spec();
  truth_stays_in_the_interval(rkse_est(), config(s), "rkse current");
  d::KinematicSpec ks;
  ks.bandwidth_hz = 10;
  ks.form = rkse::DiscreteForm::paper;
  const auto paper = d::design_kinematic(ks).coeffs;
  truth_stays_in_the_interval(Est(paper, rkse::ResetMode::none), d::design_guard(s, paper).config,
                              "sse paper");
  d::KalmanSpec kk;
  const auto kal = d::design_kalman(kk).coeffs;
  truth_stays_in_the_interval(rkse::Kkf<double>(kal), d::design_guard(s, kal).config, "kkf");
  const auto pll = d::design_pll({40, 10, 50e-6, 1e6}).coeffs;
  truth_stays_in_the_interval(rkse::PllEstimator<double>(pll), d::design_guard(s, pll).config, "pll");
  const auto dif = d::design_diff({300, 10, 50e-6, 1e6}).coeffs;
  truth_stays_in_the_interval(rkse::DiffEstimator<double>(dif), d::design_guard(s, dif).config, "diff");
}

// The closed-form gains against the characteristic polynomial of the error dynamics
// F = (I - K C) A computed from the matrices: c2 = -tr F, c1 = sum of principal 2x2 minors,
// c0 = -det F must be those of (z - lambda)^3.
TEST(SensorGuard, TrackerGainsPlaceTheTriplePole) {
  const double T = 50e-6;
  for (double lam : {0.0, 0.5, 0.9, 0.98446, 0.9995}) {
    const auto g = rkse::design::abg_gains(lam);
    Eigen::Matrix3d A;
    A << 1, T, T * T / 2, 0, 1, T, 0, 0, 1;
    const Eigen::Vector3d K(g.alpha, g.beta / T, g.gamma / (T * T));
    const Eigen::RowVector3d C(1, 0, 0);
    const Eigen::Matrix3d F = (Eigen::Matrix3d::Identity() - K * C) * A;
    const double c2 = -F.trace();
    const double c1 = F(0, 0) * F(1, 1) - F(0, 1) * F(1, 0) + F(0, 0) * F(2, 2) - F(0, 2) * F(2, 0) + F(1, 1) * F(2, 2) -
                      F(1, 2) * F(2, 1);
    const double c0 = -F.determinant();
    EXPECT_NEAR(c2, -3 * lam, 1e-9) << lam;
    EXPECT_NEAR(c1, 3 * lam * lam, 1e-9) << lam;
    EXPECT_NEAR(c0, -lam * lam * lam, 1e-9) << lam;
  }
  const auto dead = rkse::design::abg_gains(0.0);  // deadbeat: (1, 3/2, 1) in this gain convention
  EXPECT_DOUBLE_EQ(dead.alpha, 1.0);
  EXPECT_DOUBLE_EQ(dead.beta, 1.5);
  EXPECT_DOUBLE_EQ(dead.gamma, 1.0);
}

// A constant acceleration seen through the 10 um encoder only: the tracker's acceleration is
// unbiased (its mean over the last 50 ms within 2 %) far from the origin.
TEST(SensorGuard, TrackerRecoversConstantAccelerationFromCounts) {
  rkse::GuardConfig<double> cfg = with_tracker();
  cfg.accel_stuck_samples = 0;  // the synthetic a_m is exact, hence constant
  Guard g(rkse_est(), cfg);
  const double a = 20, h = 50e-6, y0 = 3.7e8;  // 370 m of travel behind it: counts near 3.7e7
  g.init(rkse::quantize_count(y0, 10.0), a);
  double sum = 0;
  int n = 0;
  for (int k = 1; k <= 4000; ++k) {
    const double t = k * h;
    g.step(rkse::quantize_count(y0 + 0.5 * a * t * t * 1e6, 10.0), a);
    if (k > 3000) sum += g.encoder_accel_mps2(), ++n;
  }
  EXPECT_NEAR(sum / n, a, 0.02 * a);
}

// A fast move whose acceleration (+-60 m/s^2) exceeds the accelerometer's range (39.2): clipped,
// the plain RKSE integrates too little acceleration; the guard's fallback feeds the tracker's
// value wherever it exceeds the bound.
TEST(SensorGuard, SaturationFallsBackToTheEncoderBeyondTheRange) {
  Trajectory t;
  const double h = 50e-6;
  double y = 0, v = 0;
  for (int k = 0; k < 6000; ++k) {
    const double tk = k * h;
    const double acc = (tk >= 0.1 && tk < 0.104) ? 60.0 : (tk >= 0.104 && tk < 0.108) ? -60.0 : 0.0;
    t.y.push_back(y);
    t.a.push_back(acc);
    t.c.push_back(rkse::quantize_count(y, 10.0));
    y += (v * h + 0.5 * acc * h * h) * 1e6;
    v += acc * h;
  }
  std::vector<double> clipped = t.a;
  for (double& x : clipped) x = std::fmax(-39.2, std::fmin(39.2, x));
  auto verr = [&](const rkse::GuardConfig<double>& cfg, int* saturated) {
    Guard g(rkse_est(), cfg);
    g.init(t.c[0], clipped[0]);
    double worst = 0, vt = 0;
    for (size_t k = 1; k < t.c.size(); ++k) {
      *saturated += rkse::has(g.step(t.c[k], clipped[k]), Status::accel_saturated);
      vt += t.a[k - 1] * h;
      worst = std::max(worst, std::fabs(g.v_mps() - vt));
    }
    return worst;
  };
  int sat_plain = 0, sat_fb = 0;
  // A 4 ms pulse needs a fast tracker; its noise is small next to 40 m/s^2.
  const rkse::GuardConfig<double> fast = with_tracker(500);
  const double plain = verr(config(), &sat_plain), fallback = verr(fast, &sat_fb);
  EXPECT_EQ(sat_plain, 160);  // flagged either way: 8 ms at 50 us
  EXPECT_EQ(sat_fb, 160);
  EXPECT_GT(plain, 0.05);     // 20.8 m/s^2 missing for 4 ms: ~0.08 m/s
  EXPECT_LT(fallback, 0.8 * plain);  // measured 0.085 -> 0.063 m/s (0.035 without the 2 sigma margin)
  std::printf("saturation fallback: max velocity error %.4f m/s plain, %.4f with the 500 Hz tracker\n", plain, fallback);
}

// A bias step of 0.5 m/s^2 at t = 0: the complementary bias estimate converges to it, and the
// velocity error falls well below the plain estimator's.
TEST(SensorGuard, BiasEstimateConvergesAndCorrectsTheVelocity) {
  const Trajectory t = sinusoid(40000);
  std::vector<double> a = t.a;
  for (double& x : a) x += 0.5;
  rkse::design::GuardSpec bs = spec();
  bs.tracker_hz = 60;
  bs.bias_tau_s = 0.1;
  bs.accel_bias_mps2 = 0.5;  // the bias bound the guard is told of
  const rkse::GuardConfig<double> cfg = config(bs);
  Guard g(rkse_est(), cfg);
  Est plain = rkse_est();
  const double w = 2 * kPi * 10;
  g.init(t.c[0], a[0], t.y[0] - t.c[0] * 10.0, 100e-6 * w);
  plain.init(t.c[0], a[0], t.y[0] - t.c[0] * 10.0, 100e-6 * w);
  double vg = 0, vp = 0;
  int flags = 0;
  for (size_t k = 1; k < t.c.size(); ++k) {
    flags += (rkse::bits(g.step(t.c[k], a[k])) & 0x3e00u) != 0;
    plain.step(t.c[k], a[k]);
    if (k > 30000) {  // after 15 time constants
      const double v = 100e-6 * w * std::cos(w * static_cast<double>(k) * 50e-6);
      vg = std::max(vg, std::fabs(g.v_mps() - v));
      vp = std::max(vp, std::fabs(plain.v_mps() - v));
    }
  }
  EXPECT_NEAR(g.accel_bias_mps2(), 0.5, 0.05);
  EXPECT_LT(vg, 0.5 * vp);
  // The encoder is clean: no flag, although the RKSE's own velocity drifts under a bias above
  // w_n^2 Delta / (2 k_y) = 0.02 m/s^2 (its resets clamp the position error that would correct
  // it; 0.87 m/s after 1 s without the bias estimate): the guard's reference predictor is linear
  // and the bias is within what the guard was told of.
  EXPECT_EQ(flags, 0);
}

// An a_m that overflows the bias update must not poison the bias estimate (found in review: the
// bias became NaN for good and every later sample was rejected).
TEST(SensorGuard, BiasSurvivesOverflowingSamples) {
  rkse::design::GuardSpec bs = spec();
  bs.tracker_hz = 60;
  bs.bias_tau_s = 0.1;
  bs.accel_range_mps2 = 0;  // no range check: the extreme values reach the bias update
  bs.accel_stuck_samples = 0;
  const rkse::GuardConfig<double> cfg = config(bs);
  Guard g(rkse_est(), cfg);
  g.init(0, 0.0);
  g.step(0, std::numeric_limits<double>::max());
  g.step(0, -std::numeric_limits<double>::max());
  EXPECT_TRUE(std::isfinite(g.accel_bias_mps2()));
  EXPECT_FALSE(rkse::has(g.step(0, 0.1), Status::input_rejected));  // the accelerometer is used again
}

// Re-anchoring moves the estimator's anchor by the miscount and keeps the rest of its state: a
// Kalman filter's learned accelerometer bias survives 4 lost counts (init() would zero it), and
// right after the re-anchor the estimate follows the shifted reading within a cell.
TEST(SensorGuard, ReanchorKeepsTheEstimatorsStateAndShiftsByTheMiscount) {
  const Trajectory t = sinusoid(20000);
  rkse::design::KalmanSpec ks;
  ks.bias_state = true;
  ks.accel_noise_psd_m2ps3 = 1e-8;
  ks.bias_walk_psd_m2ps5 = 1e-4;
  using Kb = rkse::KkfBias<double>;
  const auto kb = rkse::design::design_kalman(ks).coeffs;
  rkse::design::GuardSpec bs = spec();
  bs.accel_bias_mps2 = 0.3;  // the accelerometer's bias, which the filter learns
  rkse::SensorGuard<Kb, double> g(Kb(kb), rkse::design::design_guard(bs, kb).config);
  const double w = 2 * kPi * 10;
  g.init(t.c[0], t.a[0] + 0.3, t.y[0] - t.c[0] * 10.0, 100e-6 * w);
  double bias_before = 0;
  int reanchors = 0;
  for (size_t k = 1; k < t.c.size(); ++k) {
    const Count c = t.c[k] - (k >= 15000 ? 4 : 0);  // 4 counts lost for good at k = 15000
    const Status st = g.step(c, t.a[k] + 0.3);       // a biased accelerometer
    if (k == 14999) bias_before = g.estimator().bias_mps2();
    if (rkse::has(st, Status::encoder_reanchored)) {
      ++reanchors;
      EXPECT_NEAR(g.estimator().bias_mps2(), bias_before, 0.02) << "k = " << k;
      EXPECT_LT(std::fabs(g.y_um() - (t.y[k] - 40.0)), 10.0) << "k = " << k;
    }
  }
  EXPECT_EQ(reanchors, 1);
  EXPECT_NEAR(bias_before, 0.3, 0.1);  // learned before the fault
}

TEST(SensorGuard, NeverAllocates) {
  const Trajectory t = sinusoid(5000);
  Guard g(rkse_est(), config());
  g.init(t.c[0], t.a[0]);
  const long n = rkse::test::allocations_during([&] {
    for (size_t k = 1; k < t.c.size(); ++k) g.step(t.c[k] + (k % 500 == 0 ? 9 : 0), t.a[k]);
  });
  EXPECT_EQ(n, 0);
}

}  // namespace
