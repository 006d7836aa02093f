// rkse::Servo<S, Est> with every real-time estimator: each step is the documented composition of
// the parts (estimator, DOB, IMP) written out here, bit for bit, in float and double, at N = 2 and
// with the edge-time steps where the estimator has them; each closes a stable loop on the exact
// sampled plant; no step allocates; the model-based input and bad periods are refused.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <type_traits>
#include <vector>

#include "../core/alloc_guard.hpp"
#include "rkse/bias_estimator.hpp"
#include "rkse/crossing_estimator.hpp"
#include "rkse/design/baselines.hpp"
#include "rkse/design/bias.hpp"
#include "rkse/design/control.hpp"
#include "rkse/design/crossing.hpp"
#include "rkse/diff_estimator.hpp"
#include "rkse/kalman_estimator.hpp"
#include "rkse/pll_estimator.hpp"
#include "rkse/servo.hpp"

namespace {

namespace design = rkse::design;
using rkse::Count;
using rkse::Status;
constexpr double kPi = 3.14159265358979323846;
constexpr double kKf = 50, kM = 3.31, kKy = 1e6, kTs = 2e-4, kW0 = 2 * kPi * 10, kDelta = 10;
constexpr int kRatio = 2;  // estimator at T = 100 us
constexpr double kT = kTs / kRatio;

// Exp A's DOB and IMP (design_servo) with the estimator E designed for T = T_s / 2 (the kinematic
// one: design_servo's own).
template <class E>
typename E::CoeffsType estimator_coeffs();
template <>
rkse::CrossingCoeffs<double> estimator_coeffs<rkse::CrossingEstimator<double>>() {
  design::CrossingSpec c;
  c.step_s = kT;
  c.resolution_um = kDelta;
  c.accel_noise_psd_m2ps3 = 1e-6;
  c.edge_resolution_s = 1e-6;
  return design::design_crossing(c).coeffs;
}
template <>
rkse::BiasCoeffs<double> estimator_coeffs<rkse::BiasEstimator<double>>() {
  design::BiasSpec b;
  b.step_s = kT;
  b.resolution_um = kDelta;
  return design::design_bias(b).coeffs;
}
rkse::KalmanCoeffs<double> kalman(rkse::KalmanGainMode mode, bool bias_state) {
  design::KalmanSpec k;
  k.step_s = kT;
  k.resolution_um = kDelta;
  k.accel_noise_psd_m2ps3 = 1e-6;
  k.mode = mode;
  k.bias_state = bias_state;
  return design::design_kalman(k).coeffs;
}
template <>
rkse::KalmanCoeffs<double> estimator_coeffs<rkse::Kkf<double>>() {
  return kalman(rkse::KalmanGainMode::time_varying, false);
}
template <>
rkse::KalmanCoeffs<double> estimator_coeffs<rkse::KkfBias<double>>() {
  return kalman(rkse::KalmanGainMode::steady_state, true);
}
template <>
rkse::PllCoeffs<double> estimator_coeffs<rkse::PllEstimator<double>>() {
  return design::design_pll({200, kDelta, kT, kKy}).coeffs;  // at 40 Hz Exp A's IMP loop is unstable with it (measured)
}
template <>
rkse::DiffCoeffs<double> estimator_coeffs<rkse::DiffEstimator<double>>() {
  return design::design_diff({300, kDelta, kT, kKy}).coeffs;
}

template <class S, template <class> class Family>
rkse::ServoCoeffs<S, Family<S>> servo_coeffs(rkse::DiscreteForm form = rkse::DiscreteForm::current) {
  design::ServoSpec s;
  s.experiment = design::Experiment::a;
  s.estimator_ratio = kRatio;
  s.estimator.resolution_um = kDelta;
  s.estimator.form = form;
  const design::ServoDesign d = design::design_servo(s);
  const auto e = [&] {  // the kinematic estimator: the servo design's own
    if constexpr (std::is_same<Family<double>, rkse::KinematicEstimator<double>>::value) return d.coeffs.estimator;
    else return estimator_coeffs<Family<double>>();
  }();
  if constexpr (std::is_same<S, float>::value)
    return rkse::with_estimator<Family<S>>(design::to_float(d.coeffs), design::to_float(e));
  else
    return rkse::with_estimator<Family<S>>(d.coeffs, e);
}

// Exact sampled plant at T = T_s / 2: over each estimator period the acceleration is constant,
// (k_f u - w) / M with u held over the controller period.
struct Plant {
  double w_n = 0, y_um = 3, v = 0, a = 0;
  void advance(double u) {
    a = (kKf * u - w_n) / kM;
    y_um += kKy * (v * kT + a * kT * kT / 2);
    v += a * kT;
  }
};

// One estimator tick: the plain step or, with edge times, the step with the age of the latest
// count change (the crossing of the boundary next to the new level, inside the last period).
template <class E, class S>
Status est_step(E& e, Count c, S a, S age, bool edge) {
  if constexpr (rkse::detail::has_step_edge<E>::value)
    if (edge) return e.step_edge(c, a, age);
  return e.step(c, a);
}
template <class Sv, class S>
Status servo_tick(Sv& sv, bool controller, Count c, S a, S yr, S age, bool edge) {
  if constexpr (rkse::detail::has_step_edge<std::decay_t<decltype(sv.estimator())>>::value)
    if (edge) return controller ? sv.step_edge(c, age, a, yr) : sv.estimator_step_edge(c, age, a);
  return controller ? sv.step(c, a, yr) : sv.estimator_step(c, a);
}

// The servo against the parts composed as servo.hpp documents it, on a stage moving through the
// cells: u, u_c, u_d, y_hat and every status bit for bit.
template <class S, template <class> class Family>
void composition(const char* what, bool edge, rkse::DiscreteForm form = rkse::DiscreteForm::current) {
  SCOPED_TRACE(what);
  using E = Family<S>;
  const auto c = servo_coeffs<S, Family>(form);
  rkse::Servo<S, E> servo(c);
  ASSERT_TRUE(servo.valid());
  E est;
  if constexpr (std::is_same<E, rkse::KinematicEstimator<S>>::value) est.configure(c.estimator, c.reset_mode);
  else est.configure(c.estimator);
  rkse::AccelDob<S> dob(c.accel_dob);
  rkse::ImpController<S> imp(c.imp);
  S u_prev = 0, a_sum = 0;
  int a_n = 0, resets = 0;
  double last_edge = -1;
  auto y = [](double t) { return 1e4 + 300 * std::sin(2 * kPi * 7 * t) + 2e3 * t; };
  Count prev = rkse::quantize_count(y(0), kDelta);
  for (int j = 0; j < 1200; ++j) {  // estimator ticks
    const double t = j * kT;
    const Count count = rkse::quantize_count(y(t), kDelta);
    if (j > 0 && count != prev) {
      const double b = (static_cast<double>(count) + (count > prev ? -0.5 : 0.5)) * kDelta;
      double lo = t - kT, hi = t;
      for (int i = 0; i < 50; ++i) {
        const double mid = 0.5 * (lo + hi);
        ((y(mid) - b) * (y(hi) - b) > 0 ? hi : lo) = mid;
      }
      last_edge = hi;
    }
    prev = count;
    const S age = static_cast<S>(last_edge < 0 ? -1.0 : t - last_edge);
    const S a_m = static_cast<S>(-300e-6 * 4 * kPi * kPi * 49 * std::sin(2 * kPi * 7 * t) + 0.05 * std::cos(2 * kPi * 31 * t));
    const bool controller = j % kRatio == kRatio - 1;
    const S yr = static_cast<S>(1e4 + 20 * std::sin(kW0 * t));
    const Status s = servo_tick(servo, controller, count, a_m, yr, age, edge);
    Status r = est_step(est, count, a_m, age, edge);
    a_sum += a_m;
    ++a_n;
    resets += rkse::has(r, Status::transition_reset) || rkse::has(r, Status::saturation_reset);
    if (controller) {
      r |= static_cast<Status>(rkse::bits(dob.step(a_sum / static_cast<S>(a_n), u_prev)) & ~rkse::bits(Status::not_initialized));
      a_sum = 0;
      a_n = 0;
      const S y_hat = static_cast<S>(est.count()) * c.estimator.delta_um + (est.y_offset_um() - c.encoder_offset_um);
      r |= imp.step(y_hat, est.v_mps(), yr, dob.u_d());
      const S u = imp.u_c() + dob.u_d();
      ASSERT_EQ(servo.u(), u) << j;
      ASSERT_EQ(servo.u_c(), imp.u_c()) << j;
      ASSERT_EQ(servo.u_d(), dob.u_d()) << j;
      u_prev = u;
    }
    ASSERT_EQ(rkse::bits(s), rkse::bits(r)) << j;
    ASSERT_EQ(servo.y_hat_um(), est.y_um()) << j;
    ASSERT_EQ(servo.v_hat_mps(), est.v_mps()) << j;
  }
  if constexpr (!std::is_same<E, rkse::DiffEstimator<S>>::value && !std::is_same<E, rkse::PllEstimator<S>>::value &&
                !std::is_same<E, rkse::Kkf<S>>::value && !std::is_same<E, rkse::KkfBias<S>>::value) {
    EXPECT_GT(resets, 50);  // the resets of the estimators that have them were exercised
  }
}

template <class S>
class ServoEstimators : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(ServoEstimators, Scalars);

TYPED_TEST(ServoEstimators, EachStepIsTheDocumentedCompositionOfTheParts) {
  using S = TypeParam;
  composition<S, rkse::KinematicEstimator>("rkse (current form)", false);
  composition<S, rkse::KinematicEstimator>("rkse_paper", false, rkse::DiscreteForm::paper);
  composition<S, rkse::KinematicEstimator>("rkse_edge", true);
  composition<S, rkse::CrossingEstimator>("rkse_ct", false);
  composition<S, rkse::CrossingEstimator>("rkse_ct_edge", true);
  composition<S, rkse::BiasEstimator>("rkse_bias", false);
  composition<S, rkse::Kkf>("kkf (time-varying gain)", false);
  composition<S, rkse::KkfBias>("kkf with its bias state", false);
  composition<S, rkse::PllEstimator>("pll", false);
  composition<S, rkse::DiffEstimator>("diff", false);
}

// The closed loop on the plant with a constant disturbance force, 10 Hz reference of 100 um:
// the RMS tracking error of the last 0.5 s. Returns it.
template <template <class> class Family>
double closed_loop_rms(bool edge) {
  using E = Family<double>;
  rkse::Servo<double, E> servo(servo_coeffs<double, Family>());
  EXPECT_TRUE(servo.valid());
  Plant p;
  p.w_n = 3;
  double ss = 0, last_edge = -1, u = 0;
  int n = 0;
  Count prev = rkse::quantize_count(p.y_um, kDelta);
  const int ticks = 2 * 12500;  // 2.5 s
  for (int j = 0; j < ticks; ++j) {
    const double t = j * kT;
    const double y_before = p.y_um;
    if (j > 0) p.advance(u);
    const Count count = rkse::quantize_count(p.y_um, kDelta);
    if (count != prev) {  // the crossing inside the last period, from the plant's exact motion
      const double b = (static_cast<double>(count) + (count > prev ? -0.5 : 0.5)) * kDelta;
      const double v0 = p.v - p.a * kT;  // velocity at the start of the period
      double lo = 0, hi = kT;
      for (int i = 0; i < 50; ++i) {
        const double mid = 0.5 * (lo + hi);
        const double ym = y_before + kKy * (v0 * mid + p.a * mid * mid / 2);
        ((ym - b) * (p.y_um - b) > 0 ? hi : lo) = mid;
      }
      last_edge = t - kT + hi;
    }
    prev = count;
    const double yr = 100 * std::sin(kW0 * t);
    const bool controller = j % kRatio == kRatio - 1;
    servo_tick(servo, controller, count, p.a, yr, last_edge < 0 ? -1.0 : t - last_edge, edge);
    if (controller) u = servo.u();
    if (controller && j >= ticks - 2 * 2500) {
      ss += (yr - p.y_um) * (yr - p.y_um);
      ++n;
    }
  }
  return std::sqrt(ss / n);
}

TEST(ServoEstimators, EveryEstimatorClosesAStableLoop) {
  // A 10 um encoder: the bound is the encoder's resolution; the estimators that use a_m track
  // well inside it (the paper's RKSE at a few um), the encoder-only ones near the quantisation.
  struct Row {
    const char* name;
    double rms_um;
  } rows[] = {
      {"rkse", closed_loop_rms<rkse::KinematicEstimator>(false)},   {"rkse_edge", closed_loop_rms<rkse::KinematicEstimator>(true)},
      {"rkse_ct", closed_loop_rms<rkse::CrossingEstimator>(false)}, {"rkse_ct_edge", closed_loop_rms<rkse::CrossingEstimator>(true)},
      {"rkse_bias", closed_loop_rms<rkse::BiasEstimator>(false)},   {"kkf", closed_loop_rms<rkse::Kkf>(false)},
      {"kkf_bias", closed_loop_rms<rkse::KkfBias>(false)}, {"pll", closed_loop_rms<rkse::PllEstimator>(false)},
      {"diff", closed_loop_rms<rkse::DiffEstimator>(false)},
  };
  for (const Row& r : rows) {
    std::printf("closed loop, 10 um encoder, 100 um at 10 Hz: %s RMS error %.3g um\n", r.name, r.rms_um);
    EXPECT_LT(r.rms_um, kDelta) << r.name;
  }
}

template <class S, template <class> class Family>
long allocations(bool edge) {
  rkse::Servo<S, Family<S>> s(servo_coeffs<S, Family>());
  EXPECT_TRUE(s.valid());
  return rkse::test::allocations_during([&] {
    for (int k = 0; k < 1000; ++k) servo_tick(s, k % 2 == 1, Count{k / 7}, S(0.1), S(5), S(1e-5), edge);
  });
}

TYPED_TEST(ServoEstimators, StepsNeverAllocate) {
  using S = TypeParam;
  EXPECT_EQ((allocations<S, rkse::KinematicEstimator>(true)), 0);
  EXPECT_EQ((allocations<S, rkse::CrossingEstimator>(false)), 0);
  EXPECT_EQ((allocations<S, rkse::CrossingEstimator>(true)), 0);
  EXPECT_EQ((allocations<S, rkse::BiasEstimator>(false)), 0);
  EXPECT_EQ((allocations<S, rkse::Kkf>(false)), 0);
  EXPECT_EQ((allocations<S, rkse::KkfBias>(false)), 0);
  EXPECT_EQ((allocations<S, rkse::PllEstimator>(false)), 0);
  EXPECT_EQ((allocations<S, rkse::DiffEstimator>(false)), 0);
}

TEST(ServoEstimators, ControlInputAndInconsistentPeriodsAreRefused) {
  // Only the kinematic estimator is the model-based SSE of Exp B (input u_c, b = k_f/M).
  auto c = servo_coeffs<double, rkse::PllEstimator>();
  c.estimator_input = rkse::EstimatorInput::control;
  rkse::Servo<double, rkse::PllEstimator<double>> s(c);
  EXPECT_FALSE(s.valid());
  EXPECT_EQ(s.step(0, 0.0, 0.0), Status::invalid_config);
  EXPECT_EQ(s.u(), 0.0);
  auto b = servo_coeffs<double, rkse::CrossingEstimator>();
  b.estimator_ratio = 1;  // the estimator is designed for T_s / 2
  rkse::Servo<double, rkse::CrossingEstimator<double>> sb(b);
  EXPECT_FALSE(sb.valid());
  EXPECT_EQ(sb.step_edge(0, 1e-5, 0.0, 0.0), Status::invalid_config);
  auto k = servo_coeffs<double, rkse::Kkf>();
  k.estimator.r_um2 = -1;  // the estimator's own check
  EXPECT_FALSE((rkse::Servo<double, rkse::Kkf<double>>(k).valid()));
  // Non-finite inputs never reach the output.
  rkse::Servo<float, rkse::BiasEstimator<float>> f(servo_coeffs<float, rkse::BiasEstimator>());
  f.step(0, 0.0f, 0.0f);
  EXPECT_TRUE(rkse::has(f.step(0, std::numeric_limits<float>::quiet_NaN(), 1.0f), Status::input_rejected));
  EXPECT_TRUE(std::isfinite(f.u()));
}

}  // namespace
