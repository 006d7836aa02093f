// Guarantees as properties over many seeded random cases: no estimator ever emits NaN or Inf
// whatever it is fed; the RKSE error stays bounded for bounded noise (Lemma 1) and lands within
// one sample's travel after a transition reset; float keeps its precision far from the origin
// over long horizons. Inputs come from mt19937_64's raw bits (portable), mapped by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include "rkse/design/baselines.hpp"
#include "rkse/design/kinematic.hpp"
#include "rkse/diff_estimator.hpp"
#include "rkse/kalman_estimator.hpp"
#include "rkse/kinematic_estimator.hpp"
#include "rkse/design/guard.hpp"
#include "rkse/sensor_guard.hpp"
#include "rkse/pll_estimator.hpp"

namespace {

using rkse::Count;
constexpr double kPi = 3.14159265358979323846;

struct Rng {
  std::mt19937_64 g;
  explicit Rng(std::uint64_t seed) : g(seed) {}
  double uniform() { return static_cast<double>(g() >> 11) * 0x1.0p-53; }  // [0, 1)
  double symmetric(double a) { return a * (2 * uniform() - 1); }
  std::uint64_t below(std::uint64_t n) { return g() % n; }
};

// A hostile input: mostly plausible, sometimes absurd or non-finite.
double hostile_double(Rng& r, double typical) {
  switch (r.below(12)) {
    case 0: return std::numeric_limits<double>::quiet_NaN();
    case 1: return std::numeric_limits<double>::infinity();
    case 2: return -std::numeric_limits<double>::infinity();
    case 3: return r.symmetric(1e30);
    case 4: return std::numeric_limits<double>::denorm_min();
    case 5: return r.symmetric(1e300);
    default: return r.symmetric(typical);
  }
}
Count hostile_count(Rng& r, Count prev) {
  switch (r.below(20)) {
    case 0: return std::numeric_limits<Count>::max();
    case 1: return std::numeric_limits<Count>::min();
    case 2: return static_cast<Count>(r.g());
    // Offsets wrap around the int64 range (computed unsigned: defined behaviour, like a counter).
    case 3: return static_cast<Count>(static_cast<std::uint64_t>(prev) + r.below(1000) - 500);
    default: return static_cast<Count>(static_cast<std::uint64_t>(prev) + r.below(3) - 1);
  }
}

template <class E>
void fuzz_estimator(E est, std::uint64_t seed, const char* name) {
  Rng r(seed);
  for (int c = 0; c < 300; ++c) {
    Count q = static_cast<Count>(r.below(2000)) - 1000;
    est.init(q, 0.0);
    for (int k = 0; k < 200; ++k) {
      q = hostile_count(r, q);
      const double a = hostile_double(r, 30);
      if (r.below(3) == 0) {
        est.step(q, static_cast<decltype(est.v_mps())>(a),
                 static_cast<decltype(est.v_mps())>(r.below(4) == 0 ? hostile_double(r, 1e-3) : 50e-6 * (0.5 + r.uniform())));
      } else {
        est.step(q, static_cast<decltype(est.v_mps())>(a));
      }
      ASSERT_TRUE(std::isfinite(est.y_um())) << name << " case " << c << " step " << k;
      ASSERT_TRUE(std::isfinite(static_cast<double>(est.v_mps()))) << name << " case " << c << " step " << k;
    }
  }
}

TEST(Property, NoEstimatorEverEmitsNaNOrInf) {
  namespace d = rkse::design;
  const auto kin = d::design_kinematic({}).coeffs;
  d::KalmanSpec ks;
  const auto kal = d::design_kalman(ks).coeffs;
  ks.mode = rkse::KalmanGainMode::time_varying;
  const auto kal_tv = d::design_kalman(ks).coeffs;
  const auto pll = d::design_pll({}).coeffs;
  const auto diff = d::design_diff({}).coeffs;
  fuzz_estimator(rkse::KinematicEstimator<double>(kin, rkse::ResetMode::none), 1, "sse");
  fuzz_estimator(rkse::KinematicEstimator<double>(kin, rkse::ResetMode::reset), 2, "rkse");
  fuzz_estimator(rkse::KinematicEstimator<float>(d::to_float(kin), rkse::ResetMode::reset), 3, "rkse float");
  fuzz_estimator(rkse::Kkf<double>(kal), 4, "kkf");
  fuzz_estimator(rkse::Kkf<double>(kal_tv), 5, "kkf_tv");
  fuzz_estimator(rkse::PllEstimator<double>(pll), 6, "pll");
  fuzz_estimator(rkse::DiffEstimator<double>(diff), 7, "diff");
  // The guard with every check, the encoder-only tracker and the bias estimate on, both scalars.
  d::GuardSpec gs;
  gs.accel_noise_mps2 = 0.05;
  gs.accel_stuck_samples = 3;
  gs.tracker_hz = 250;
  gs.bias_tau_s = 0.05;
  const rkse::GuardConfig<double> g = d::design_guard(gs, kin).config;
  using KD = rkse::KinematicEstimator<double>;
  fuzz_estimator(rkse::SensorGuard<KD, double>(KD(kin, rkse::ResetMode::reset), g), 8, "guarded rkse");
  fuzz_estimator(rkse::SensorGuard<rkse::Kkf<double>, double>(rkse::Kkf<double>(kal), d::design_guard(gs, kal).config),
                 9, "guarded kkf");
  using KF = rkse::KinematicEstimator<float>;
  fuzz_estimator(rkse::SensorGuard<KF, float>(KF(d::to_float(kin), rkse::ResetMode::reset), d::to_float(g)), 10,
                 "guarded rkse float");
  // Hostile guard settings (NaN, Inf, negative, zero, huge) must not make the guard emit NaN either:
  // every field of the list picks its value at random.
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(), -1.0, 0.0, 1e300, 1e-300};
  Rng pick(11);
  for (int c = 0; c < 12; ++c) {
    rkse::GuardConfig<double> h = g;
    auto any = [&] { return bad[pick.below(6)]; };
#define RKSE_HOSTILE_SCALAR(name, def, doc) \
  if (pick.below(2)) h.name = any();
#define RKSE_HOSTILE_INTEGER(name, def, doc) \
  if (pick.below(2)) h.name = static_cast<int>(pick.below(5)) - 2;
    RKSE_GUARD_CONFIG_FIELDS(RKSE_HOSTILE_SCALAR, RKSE_HOSTILE_INTEGER)
#undef RKSE_HOSTILE_SCALAR
#undef RKSE_HOSTILE_INTEGER
    fuzz_estimator(rkse::SensorGuard<KD, double>(KD(kin, rkse::ResetMode::reset), h), 20 + static_cast<std::uint64_t>(c),
                   "guard with hostile settings");
  }
}

// shift_count(dc) moves the estimate by exactly dc * Delta and leaves the velocity alone, for every
// core estimator; an overflowing shift is refused and changes nothing.
template <class E>
void check_shift(E e, const char* name) {
  e.init(1000, 0.0, 2.5, 0.01);
  for (int k = 1; k < 50; ++k) e.step(1000 + k / 10, 0.1);
  const double y = e.y_um(), v = static_cast<double>(e.v_mps());
  EXPECT_EQ(rkse::bits(e.shift_count(-4)), 0u) << name;
  EXPECT_DOUBLE_EQ(e.y_um(), y - 40.0) << name;
  EXPECT_EQ(static_cast<double>(e.v_mps()), v) << name;
  EXPECT_EQ(e.count(), 1000 + 49 / 10 - 4) << name;
  EXPECT_TRUE(rkse::has(e.shift_count(std::numeric_limits<Count>::max()), rkse::Status::step_rejected)) << name;
  EXPECT_DOUBLE_EQ(e.y_um(), y - 40.0) << name;
}

TEST(Property, ShiftCountMovesTheEstimateByWholeCells) {
  namespace d = rkse::design;
  const auto kin = d::design_kinematic({}).coeffs;
  d::KalmanSpec ks;
  check_shift(rkse::KinematicEstimator<double>(kin, rkse::ResetMode::reset), "rkse");
  check_shift(rkse::KinematicEstimator<double>(kin, rkse::ResetMode::none), "sse");
  check_shift(rkse::Kkf<double>(d::design_kalman(ks).coeffs), "kkf");
  check_shift(rkse::PllEstimator<double>(d::design_pll({}).coeffs), "pll");
  check_shift(rkse::DiffEstimator<double>(d::design_diff({}).coeffs), "diff");
}

// Random smooth trajectories (two sinusoids) with bounded accelerometer noise |n_a| <= n_bar.
TEST(Property, RkseErrorIsBoundedAndResetsLandWithinOneSampleTravel) {
  Rng r(11);
  const double h = 50e-6, delta = 10;
  for (int c = 0; c < 400; ++c) {
    rkse::design::KinematicSpec spec;
    spec.bandwidth_hz = 5 + 200 * r.uniform();
    rkse::KinematicEstimator<double> e(rkse::design::design_kinematic(spec).coeffs, rkse::ResetMode::reset);
    const double a1 = 20 + 300 * r.uniform(), f1 = 1 + 20 * r.uniform(), a2 = 20 * r.uniform(), f2 = 20 + 80 * r.uniform();
    const double n_bar = 2 * r.uniform(), y0 = r.symmetric(1e4);
    auto y_at = [&](double t) { return y0 + a1 * std::sin(2 * kPi * f1 * t) + a2 * std::sin(2 * kPi * f2 * t); };
    auto v_at = [&](double t) {
      return 1e-6 * (a1 * 2 * kPi * f1 * std::cos(2 * kPi * f1 * t) + a2 * 2 * kPi * f2 * std::cos(2 * kPi * f2 * t));
    };
    auto a_at = [&](double t) {
      return -1e-6 * (a1 * std::pow(2 * kPi * f1, 2) * std::sin(2 * kPi * f1 * t) + a2 * std::pow(2 * kPi * f2, 2) * std::sin(2 * kPi * f2 * t));
    };
    const double v_max = 1e-6 * (a1 * 2 * kPi * f1 + a2 * 2 * kPi * f2);
    e.init(rkse::quantize_count(y_at(0), delta), a_at(0), 0, 0);
    double ev_first = 0, ev_second = 0;
    const int n = 8000;
    for (int k = 1; k <= n; ++k) {
      const double t = k * h;
      const rkse::Status st = e.step(rkse::quantize_count(y_at(t), delta), a_at(t) + r.symmetric(n_bar));
      const double ey = std::fabs(e.y_um() - y_at(t));
      // Saturation reset every sample: |y_hat - y_q| <= Delta/2, so |y_hat - y| <= Delta.
      ASSERT_LE(ey, delta * (1 + 1e-12)) << "case " << c << " t " << t;
      if (rkse::has(st, rkse::Status::transition_reset) && !rkse::has(st, rkse::Status::multi_level_jump)) {
        // The stage crossed the boundary within the last sample: at most v_max h away from it.
        ASSERT_LE(ey, 1e6 * v_max * h * (1 + 1e-9) + 1e-9) << "case " << c << " t " << t;
      }
      const double ev = std::fabs(e.v_mps() - v_at(t));
      (k <= n / 2 ? ev_first : ev_second) = std::max(k <= n / 2 ? ev_first : ev_second, ev);
    }
    // Lemma 1 (UBIBS): the velocity error does not grow over time for bounded noise.
    EXPECT_LE(ev_second, 2 * ev_first + 1e-4) << "case " << c;
  }
}

TEST(Property, FloatKeepsItsPrecisionFarFromTheOriginOverLongHorizons) {
  // 2e7 samples at 20 kHz (1000 s) of slow motion 2^40 counts (11000 km at 10 um) from the origin:
  // float and double estimates differ by float precision of the in-cell offset, not of the
  // absolute position, and the float error does not drift.
  rkse::design::KinematicSpec spec;
  spec.step_s = 50e-6;
  spec.bandwidth_hz = 30;
  const auto c = rkse::design::design_kinematic(spec).coeffs;
  rkse::KinematicEstimator<double> ed(c, rkse::ResetMode::reset);
  rkse::KinematicEstimator<float> ef(rkse::design::to_float(c), rkse::ResetMode::reset);
  const Count base = Count{1} << 40;
  const double w = 2 * kPi * 0.5;
  ed.init(base, 0.0);
  ef.init(base, 0.0f);
  double max_diff = 0, first_err = 0, last_err = 0;
  const long n = 20000000;
  for (long k = 1; k <= n; ++k) {
    const double t = static_cast<double>(k) * 50e-6;
    const double off = 200 * std::sin(w * t);  // um relative to base*Delta
    const Count q = base + rkse::quantize_count(off, 10.0);
    const double a = -200e-6 * w * w * std::sin(w * t);
    ed.step(q, a);
    ef.step(q, static_cast<float>(a));
    if ((k & 1023) == 0) {
      max_diff = std::max(max_diff, std::fabs(ed.y_um() - ef.y_um()));
      const double err = std::fabs(ef.y_um() - (static_cast<double>(base) * 10.0 + off));
      if (k < n / 10) first_err = std::max(first_err, err);
      if (k > n - n / 10) last_err = std::max(last_err, err);
    }
  }
  EXPECT_LT(max_diff, 1e-3);             // ~1e-7 of a few-um offset, accumulated
  EXPECT_LT(last_err, first_err + 0.5);  // no drift between the first and the last 100 s
  EXPECT_LT(last_err, 10.0);
}

}  // namespace
