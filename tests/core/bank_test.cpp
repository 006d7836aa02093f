// Estimator banks (estimator_bank.hpp) against the scalar estimators they bank: every lane of a
// KinematicBank must follow a KinematicEstimator with the same coefficients, and every lane of a
// KalmanBank a Kkf, over 1e6 samples of a quantised trajectory with noise, multi-level count
// jumps, saturation at an interval T > h, off-nominal periods, refused and overflowing inputs;
// the per-sample reset counts and status flags must be those of the scalar objects. Both copies of
// the loop (portable and AVX-512, where the CPU has it) are checked, in double and in float.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "rkse/design/baselines.hpp"
#include "rkse/design/kinematic.hpp"
#include "rkse/estimator_bank.hpp"
#include "rkse/kalman_estimator.hpp"
#include "rkse/kinematic_estimator.hpp"

namespace {

using rkse::BankKernel;
using rkse::BankStatus;
using rkse::Count;
using rkse::DiscreteForm;
using rkse::ResetMode;
using rkse::Status;
using rkse::TransitionRule;
namespace design = rkse::design;
constexpr double kPi = 3.14159265358979323846;
constexpr double kStep = 50e-6, kDelta = 10;
constexpr int kSamples = 1000000;

// Test input only: SplitMix64 uniforms; a sum of four is a rough normal deviate.
struct Noise {
  std::uint64_t s;
  double uniform() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return static_cast<double>(z >> 11) * 0x1.0p-53;
  }
  double normal() { return (uniform() + uniform() + uniform() + uniform() - 2) * std::sqrt(3.0); }
};

// One sample of the input: the encoder count, a_m, and the period since the previous sample
// (kStep, or an off-nominal value; NaN marks a refused period).
struct Sample {
  Count count;
  double a_m;
  double h;
};

// A 300 um, 7 Hz sinusoid plus a 30 um, 140 Hz one, quantised to 10 um; every 0.1 s a fast
// move of 2 mm in 2 ms (peak 1.6 m/s, up to 8 counts per sample) out and back; a_m the true
// acceleration with N(0, 0.5^2) noise. Off-nominal periods: every 997th sample a jitter of
// +-30 %, and from 20 s to 20.5 s a constant 62.5 us. Refused inputs: every 49 999th a_m is NaN
// or +-inf, one period is NaN.
std::vector<Sample> trajectory() {
  std::vector<Sample> out;
  out.reserve(kSamples);
  Noise noise{2024};
  double t = 0;
  for (int k = 0; k < kSamples; ++k) {
    double h = kStep;
    if (k % 997 == 500) h = kStep * (1 + 0.3 * (2 * noise.uniform() - 1));
    if (t >= 20 && t < 20.5) h = 62.5e-6;
    if (k > 0) t += h;
    const double w1 = 2 * kPi * 7, w2 = 2 * kPi * 140;
    double y = 300 * std::sin(w1 * t) + 30 * std::sin(w2 * t);                          // um
    double a = -300e-6 * w1 * w1 * std::sin(w1 * t) - 30e-6 * w2 * w2 * std::sin(w2 * t);  // m/s^2
    // Fast move: raised-cosine out over 2 ms, back over the next 2 ms, starting at each 0.1 s.
    const double tm = std::fmod(t, 0.1), tau = 2e-3, dist = 2000;
    if (tm < 2 * tau) {
      const double ph = tm < tau ? tm / tau : (tm - tau) / tau;
      const double sgn = tm < tau ? 1 : -1;
      y += tm < tau ? dist * (1 - std::cos(kPi * ph)) / 2 : dist * (1 + std::cos(kPi * ph)) / 2;
      a += sgn * dist * 1e-6 * (kPi / tau) * (kPi / tau) / 2 * std::cos(kPi * ph);
    }
    double a_m = a + 0.5 * noise.normal();
    if (k % 49999 == 17) a_m = (k / 49999) % 3 == 0 ? std::nan("") : ((k / 49999) % 3 == 1 ? HUGE_VAL : -HUGE_VAL);
    if (k == 777777) h = std::nan("");
    out.push_back({rkse::quantize_count(y, kDelta), a_m, h});
  }
  return out;
}

const std::vector<Sample>& input() {
  static const std::vector<Sample> in = trajectory();
  return in;
}

TEST(BankInput, HasWhatTheTestNeeds) {
  // The trajectory must exercise what the banks are checked on: multi-level jumps, off-nominal
  // periods, non-finite inputs.
  int jumps = 0, off = 0, bad = 0;
  for (std::size_t k = 1; k < input().size(); ++k) {
    const Count d = input()[k].count - input()[k - 1].count;
    jumps += (d > 1 || d < -1);
    off += std::isfinite(input()[k].h) && input()[k].h != kStep;
    bad += !std::isfinite(input()[k].a_m);
  }
  EXPECT_GT(jumps, 1000);
  EXPECT_GT(off, 5000);
  EXPECT_GE(bad, 20);
}

struct LaneSpec {
  double f_n;
  DiscreteForm form;
  ResetMode mode;
  TransitionRule rule;
  int t_steps;  // T = t_steps * h (0: every sample)
};

// Every combination of form, mode, rule and T at a few bandwidths, in an order that mixes them.
std::vector<LaneSpec> kinematic_lanes() {
  std::vector<LaneSpec> v;
  for (double f : {8.0, 40.0, 150.0})
    for (DiscreteForm form : {DiscreteForm::paper, DiscreteForm::current})
      for (TransitionRule rule : {TransitionRule::boundary, TransitionRule::if_outside})
        for (int t : {0, 1, 4})
          for (ResetMode mode : {ResetMode::reset, ResetMode::none}) v.push_back({f, form, mode, rule, t});
  return v;  // 72 lanes
}

template <class S>
rkse::EstimatorCoeffs<S> kinematic_coeffs(const LaneSpec& l) {
  design::KinematicSpec s;
  s.bandwidth_hz = l.f_n;
  s.step_s = kStep;
  s.resolution_um = kDelta;
  s.form = l.form;
  s.transition = l.rule;
  s.reset_interval_s = l.t_steps * kStep;
  const auto c = design::design_kinematic(s).coeffs;
  if constexpr (std::is_same<S, float>::value) return design::to_float(c);
  else return c;
}

// Worst differences between bank and scalar over a run, and a count of disagreements in the
// statuses.
struct Diff {
  double y_um = 0, v_mps = 0;
  long status_mismatches = 0;
  long transition_resets = 0, saturation_resets = 0, rediscretized = 0, fallbacks = 0;
};

// Steps every bank of `banks` (the same lanes, different copies of the loop) and one scalar
// object per lane with the same samples; returns the differences per bank.
template <class S, class Bank, class Scalar>
std::vector<Diff> compare(const std::vector<Bank*>& banks, std::vector<Scalar>& scalars) {
  std::vector<Diff> diffs(banks.size());
  const auto& in = input();
  for (std::size_t k = 0; k < in.size(); ++k) {
    const Sample& smp = in[k];
    const S a = static_cast<S>(smp.a_m);
    const bool nominal = smp.h == kStep;
    Status any = Status::ok;
    std::uint32_t n_tr = 0, n_sat = 0;
    for (auto& e : scalars) {
      const Status st = k == 0 ? e.init(smp.count, a)
                               : (nominal ? e.step(smp.count, a) : e.step(smp.count, a, static_cast<S>(smp.h)));
      any = any | st;
      n_tr += rkse::has(st, Status::transition_reset);
      n_sat += rkse::has(st, Status::saturation_reset);
    }
    for (std::size_t b = 0; b < banks.size(); ++b) {
      Bank& bank = *banks[b];
      Diff& d = diffs[b];
      BankStatus bs;
      if (k == 0) bs.flags = bank.init(smp.count, a);
      else bs = nominal ? bank.step(smp.count, a) : bank.step(smp.count, a, static_cast<S>(smp.h));
      if (any != bs.flags || n_tr != bs.transition_resets || n_sat != bs.saturation_resets) ++d.status_mismatches;
      d.transition_resets += bs.transition_resets;
      d.saturation_resets += bs.saturation_resets;
      d.rediscretized += rkse::has(bs.flags, Status::rediscretized);
      d.fallbacks += bs.fallbacks;
      for (std::size_t i = 0; i < scalars.size(); ++i) {
        const double dy = std::fabs(bank.y_um(i) - scalars[i].y_um());
        const double dv = std::fabs(static_cast<double>(bank.v_mps(i)) - static_cast<double>(scalars[i].v_mps()));
        d.y_um = std::max(d.y_um, std::isnan(dy) ? HUGE_VAL : dy);
        d.v_mps = std::max(d.v_mps, std::isnan(dv) ? HUGE_VAL : dv);
        if (!std::isfinite(bank.y_um(i)) || !std::isfinite(bank.v_mps(i))) d.y_um = HUGE_VAL;
      }
    }
  }
  return diffs;
}

// Every copy of the loops this build and this CPU have.
std::vector<BankKernel> kernels() {
  std::vector<BankKernel> k;
  for (BankKernel c : {BankKernel::portable, BankKernel::avx2, BankKernel::avx512})
    if (rkse::detail::bank_kernel_available(c)) k.push_back(c);
  return k;
}

const char* kernel_name(BankKernel k) {
  return k == BankKernel::avx512 ? "avx512" : (k == BankKernel::avx2 ? "avx2" : "portable");
}

// Tolerances: double as issue 16 asks; float about two ulps of an offset within Delta/2 (5 um)
// and of a velocity of 0.1 m/s. The bank does the scalar object's arithmetic in the same order
// without contraction, so what is observed is no difference at all (printed below); a difference
// in one rounding could flip a reset decision and then show as up to Delta/2.
template <class S>
constexpr double tol_y_um() {
  return std::is_same<S, double>::value ? 1e-9 : 1e-6;
}
template <class S>
constexpr double tol_v_mps() {
  return std::is_same<S, double>::value ? 1e-12 : 1e-8;
}

// One bank per copy of the loop (the pointers for compare(), the owners to keep them).
template <class Bank>
struct Banks {
  std::vector<std::unique_ptr<Bank>> owned;
  std::vector<Bank*> banks;
  Banks() {
    for (BankKernel kern : kernels()) {
      owned.push_back(std::make_unique<Bank>());
      banks.push_back(owned.back().get());
      EXPECT_TRUE(banks.back()->use_kernel(kern));
    }
  }
};

template <class S>
void check_kinematic_bank(const std::vector<LaneSpec>& specs, const char* which, bool shared_clock) {
  Banks<rkse::KinematicBank<S, 128>> set;
  const auto& banks = set.banks;
  std::vector<rkse::KinematicEstimator<S>> scalars;
  for (const LaneSpec& l : specs) {
    const auto c = kinematic_coeffs<S>(l);
    for (auto* b : banks) ASSERT_EQ(b->add(c, l.mode), Status::ok);
    scalars.emplace_back(c, l.mode);
  }
  for (auto* b : banks) ASSERT_EQ(b->shares_reset_clock(), shared_clock);
  const std::vector<Diff> diffs = compare<S>(banks, scalars);
  for (std::size_t b = 0; b < banks.size(); ++b) {
    const Diff& d = diffs[b];
    const std::string what = std::string(which) + ", " + (std::is_same<S, double>::value ? "double" : "float") +
                             ", " + kernel_name(banks[b]->kernel());
    EXPECT_LE(d.y_um, tol_y_um<S>()) << what;
    EXPECT_LE(d.v_mps, tol_v_mps<S>()) << what;
    EXPECT_EQ(d.status_mismatches, 0) << what;
    // The run exercised the resets and the off-nominal path; no state overflowed.
    EXPECT_GT(d.transition_resets, 100000) << what;
    EXPECT_GT(d.saturation_resets, 10000) << what;
    EXPECT_GT(d.rediscretized, 5000) << what;
    EXPECT_EQ(d.fallbacks, 0) << what;
    std::printf("kinematic bank, %s: max |dy| = %.3g um, max |dv| = %.3g m/s over %d samples x %zu lanes\n",
                what.c_str(), d.y_um, d.v_mps, kSamples, specs.size());
  }
}

// All combinations: the lanes' reset intervals differ, so each lane runs its own reset clock.
TEST(KinematicBank, FollowsScalarEstimatorsDouble) { check_kinematic_bank<double>(kinematic_lanes(), "T per lane", false); }
TEST(KinematicBank, FollowsScalarEstimatorsFloat) { check_kinematic_bank<float>(kinematic_lanes(), "T per lane", false); }

// Every RKSE lane with T = 4 h: the bank runs one reset clock for all of them (its other path).
std::vector<LaneSpec> one_interval_lanes() {
  std::vector<LaneSpec> v;
  for (const LaneSpec& l : kinematic_lanes())
    if (l.t_steps == 4 && l.f_n != 40.0) v.push_back(l);
  return v;
}
TEST(KinematicBank, SharedResetClockDouble) { check_kinematic_bank<double>(one_interval_lanes(), "one T", true); }
TEST(KinematicBank, SharedResetClockFloat) { check_kinematic_bank<float>(one_interval_lanes(), "one T", true); }

template <class S>
rkse::KalmanCoeffs<S> kalman_coeffs(double sigma, double delta) {
  design::KalmanSpec s;
  s.accel_noise_psd_m2ps3 = design::accel_psd_from_sample_std(sigma, kStep);
  s.resolution_um = delta;
  s.step_s = kStep;
  const auto c = design::design_kalman(s).coeffs;
  if constexpr (std::is_same<S, float>::value) return design::to_float(c);
  else return c;
}

template <class S>
void check_kalman_bank() {
  Banks<rkse::KalmanBank<S, 64>> set;
  const auto& banks = set.banks;
  std::vector<rkse::Kkf<S>> scalars;
  // 30 candidates as in the comparison: assumed noise levels from 0.01 to 10 m/s^2.
  for (int i = 0; i < 30; ++i) {
    const auto c = kalman_coeffs<S>(0.01 * std::pow(1000.0, i / 29.0), kDelta);
    for (auto* b : banks) ASSERT_EQ(b->add(c), Status::ok);
    scalars.emplace_back(c);
  }
  const std::vector<Diff> diffs = compare<S>(banks, scalars);
  for (std::size_t b = 0; b < banks.size(); ++b) {
    const Diff& d = diffs[b];
    const std::string what = std::string(std::is_same<S, double>::value ? "double" : "float") + ", " +
                             kernel_name(banks[b]->kernel());
    EXPECT_LE(d.y_um, tol_y_um<S>()) << what;
    EXPECT_LE(d.v_mps, tol_v_mps<S>()) << what;
    EXPECT_EQ(d.status_mismatches, 0) << what;
    EXPECT_GT(d.rediscretized, 5000) << what;
    std::printf("kalman bank, %s: max |dy| = %.3g um, max |dv| = %.3g m/s over %d samples x 30 lanes\n", what.c_str(),
                d.y_um, d.v_mps, kSamples);
  }
}

TEST(KalmanBank, FollowsScalarFiltersDouble) { check_kalman_bank<double>(); }
TEST(KalmanBank, FollowsScalarFiltersFloat) { check_kalman_bank<float>(); }

// A state that overflows falls back to the reading at rest in every lane, as in the scalar
// objects; the bank counts the lanes.
template <class S>
void check_fallback() {
  const S huge = std::numeric_limits<S>::max() / 4;
  for (BankKernel kern : kernels()) {
    rkse::KinematicBank<S, 8> kb;
    rkse::KalmanBank<S, 8> fb;
    ASSERT_TRUE(kb.use_kernel(kern));
    ASSERT_TRUE(fb.use_kernel(kern));
    const auto kc = kinematic_coeffs<S>({30, DiscreteForm::current, ResetMode::none, TransitionRule::boundary, 0});
    const auto fc = kalman_coeffs<S>(0.5, kDelta);
    rkse::KinematicEstimator<S> ke(kc, ResetMode::none);
    rkse::Kkf<S> fe(fc);
    for (int i = 0; i < 3; ++i) {
      ASSERT_EQ(kb.add(kc, ResetMode::none), Status::ok);
      ASSERT_EQ(fb.add(fc), Status::ok);
    }
    // y_off = v = huge: phi[0][1] v = k_y h v overflows.
    ASSERT_EQ(kb.init(3, 0, huge, huge), Status::ok);
    ASSERT_EQ(ke.init(3, 0, huge, huge), Status::ok);
    ASSERT_EQ(fb.init(3, 0, huge, huge / fc.ky), Status::ok);
    ASSERT_EQ(fe.init(3, 0, huge, huge / fc.ky), Status::ok);
    const BankStatus ks = kb.step(4, 0), fs = fb.step(4, 0);
    const Status kst = ke.step(4, 0), fst = fe.step(4, 0);
    EXPECT_TRUE(rkse::has(kst, Status::state_fallback));  // a state that overflowed, not a bad input
    EXPECT_TRUE(rkse::has(fst, Status::state_fallback));
    EXPECT_FALSE(rkse::has(kst, Status::input_rejected));
    EXPECT_FALSE(rkse::has(fst, Status::input_rejected));
    EXPECT_EQ(ks.flags, kst);
    EXPECT_EQ(fs.flags, fst);
    EXPECT_EQ(ks.fallbacks, 3u);
    EXPECT_EQ(fs.fallbacks, 3u);
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_EQ(kb.y_um(i), ke.y_um());
      EXPECT_EQ(kb.v_mps(i), ke.v_mps());
      EXPECT_EQ(fb.y_um(i), fe.y_um());
      EXPECT_EQ(fb.v_mps(i), fe.v_mps());
    }
    EXPECT_EQ(kb.y_um(0), 40.0);  // the reading at rest: count 4, Delta 10
  }
}

TEST(Banks, OverflowFallsBackLikeTheScalarObjects) {
  check_fallback<double>();
  check_fallback<float>();
}

// The banks refuse what the scalar objects refuse, and a full bank refuses another lane.
TEST(KinematicBank, RefusesWhatTheEstimatorRefuses) {
  rkse::KinematicBank<double, 2> bank;
  rkse::EstimatorCoeffs<double> bad = kinematic_coeffs<double>({30, DiscreteForm::paper, ResetMode::reset, TransitionRule::boundary, 0});
  bad.h1 = 0.5;
  EXPECT_EQ(rkse::KinematicEstimator<double>(bad, ResetMode::reset).valid(), false);
  EXPECT_EQ(bank.add(bad, ResetMode::reset), Status::invalid_config);
  bad.h1 = 1;
  bad.phi[0][1] = std::nan("");
  EXPECT_EQ(bank.add(bad, ResetMode::reset), Status::invalid_config);
  EXPECT_EQ(bank.size(), 0u);
  EXPECT_EQ(bank.init(0, 0), Status::invalid_config);  // empty
  const auto good = kinematic_coeffs<double>({30, DiscreteForm::current, ResetMode::reset, TransitionRule::boundary, 0});
  EXPECT_EQ(bank.add(good, ResetMode::reset), Status::ok);
  EXPECT_EQ(bank.add(good, ResetMode::none), Status::ok);
  EXPECT_EQ(bank.add(good, ResetMode::none), Status::invalid_config);  // full
  EXPECT_EQ(bank.size(), 2u);
  // Stepped before init: initialises, as the scalar object does.
  EXPECT_TRUE(rkse::has(bank.step(5, 0.1).flags, Status::not_initialized));
  EXPECT_EQ(bank.count(), 5);
  EXPECT_EQ(bank.step(5, 0.1, -1.0).flags, Status::step_rejected);
}

TEST(KalmanBank, RefusesTimeVaryingAndInvalid) {
  rkse::KalmanBank<double, 4> bank;
  auto c = kalman_coeffs<double>(0.5, kDelta);
  c.mode = rkse::KalmanGainMode::time_varying;
  EXPECT_EQ(bank.add(c), Status::invalid_config);
  c.mode = rkse::KalmanGainMode::steady_state;
  c.r_um2 = -1;
  EXPECT_EQ(bank.add(c), Status::invalid_config);
  EXPECT_EQ(bank.size(), 0u);
}

}  // namespace

namespace {
TEST(KinematicBank, SaturateNowIsTheScalarOnesOnEveryRkseLane) {
  using rkse::KinematicEstimator;
  rkse::design::KinematicSpec s;
  s.form = rkse::DiscreteForm::paper;
  std::vector<rkse::EstimatorCoeffs<double>> cs;
  for (double f : {10.0, 40.0, 150.0}) {
    s.bandwidth_hz = f;
    cs.push_back(rkse::design::design_kinematic(s).coeffs);
  }
  rkse::KinematicBank<double, 8> bank;
  std::vector<KinematicEstimator<double>> ref;
  for (const auto& c : cs)
    for (auto m : {rkse::ResetMode::reset, rkse::ResetMode::none}) {
      bank.add(c, m);
      ref.emplace_back(c, m);
    }
  bank.init(2, 0.5, -9.0, 0.01);
  for (auto& e : ref) e.init(2, 0.5, -9.0, 0.01);
  const rkse::BankStatus st = bank.saturate_now();
  EXPECT_EQ(st.saturation_resets, 3u);
  for (auto& e : ref) e.saturate_now();
  for (int k = 0; k < 200; ++k) {  // and the runs stay identical afterwards
    for (std::size_t i = 0; i < ref.size(); ++i) {
      ASSERT_EQ(bank.y_um(i), ref[i].y_um()) << i << " " << k;
      ASSERT_EQ(bank.v_mps(i), ref[i].v_mps()) << i << " " << k;
    }
    const rkse::Count c = 2 + (k / 40);
    bank.step(c, 0.1 * k);
    for (auto& e : ref) e.step(c, 0.1 * k);
  }
}
}  // namespace
