// The servo with each estimator through the C API (rkse_*_servo, rkse_*_servo_crossing, _bias,
// _kkf, _kkf_bias, _pll, _diff), used from C99 (servo_c_side.c), against rkse::Servo<S, Est> on
// the same inputs: every status, u, u_d and y_hat bit for bit, float and double, at N = 2, with
// the edge steps for the kinematic and the crossing-time estimators; sizes; refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "cases.hpp"
#include "fields.hpp"
#include "rkse/bias_estimator.hpp"
#include "rkse/crossing_estimator.hpp"
#include "rkse/design/control.hpp"
#include "rkse/diff_estimator.hpp"
#include "rkse/kalman_estimator.hpp"
#include "rkse/pll_estimator.hpp"
#include "rkse/servo.hpp"
#include "servo_c_side.h"

namespace {

namespace design = rkse::design;
namespace cases = rkse::capi_test;
using rkse::Count;
using rkse::capi_test::as;
using rkse::capi_test::bits_of;
using rkse::capi_test::Log;
using rkse::capi_test::make_log;

constexpr int kRatio = 2;
constexpr double kTs = 2e-4, kT = kTs / kRatio, kDelta = 10;

// Exp A's servo at N = 2 (design_servo), its estimator at T = T_s / 2.
const rkse::ServoCoeffs<double>& exp_a() {
  static const rkse::ServoCoeffs<double> c = [] {
    design::ServoSpec s;
    s.experiment = design::Experiment::a;
    s.estimator_ratio = kRatio;
    s.estimator.resolution_um = kDelta;
    return design::design_servo(s).coeffs;
  }();
  return c;
}
template <class Spec>
Spec at_period(Spec s) {
  s.step_s = kT;
  return s;
}
// The estimator of each family at T (the designs of cases.hpp at that period; the kinematic one:
// Exp A's own).
template <template <class> class Family>
auto estimator_design() {
  using E = Family<double>;
  if constexpr (std::is_same<E, rkse::KinematicEstimator<double>>::value) return exp_a().estimator;
  else if constexpr (std::is_same<E, rkse::CrossingEstimator<double>>::value)
    return design::design_crossing(at_period(cases::crossing_spec(true))).coeffs;
  else if constexpr (std::is_same<E, rkse::BiasEstimator<double>>::value) return design::design_bias(at_period(cases::bias_spec())).coeffs;
  else if constexpr (std::is_same<E, rkse::Kkf<double>>::value)
    return design::design_kalman(at_period(cases::kalman_spec(rkse::KalmanGainMode::time_varying, false))).coeffs;
  else if constexpr (std::is_same<E, rkse::KkfBias<double>>::value)
    return design::design_kalman(at_period(cases::kalman_spec(rkse::KalmanGainMode::steady_state, true))).coeffs;
  else if constexpr (std::is_same<E, rkse::PllEstimator<double>>::value)
    return design::design_pll(at_period(design::PllSpec{200, kDelta, kT, 1e6})).coeffs;
  else
    return design::design_diff(at_period(cases::diff_spec())).coeffs;
}
// The servo with Family's estimator in scalar S (float: every part rounded once from double).
template <class S, template <class> class Family>
rkse::ServoCoeffs<S, Family<S>> servo_coeffs() {
  if constexpr (std::is_same<S, double>::value) return rkse::with_estimator<Family<S>>(exp_a(), estimator_design<Family>());
  else return rkse::with_estimator<Family<S>>(design::to_float(exp_a()), design::to_float(estimator_design<Family>()));
}

// The servo coefficients in C: the parts' fields copied (copy_fields_to, detail/field_list.hpp).
template <class C, class S, class Est>
C to_c(const rkse::ServoCoeffs<S, Est>& r) {
  C c{};
  c.dob = static_cast<std::uint8_t>(r.dob);
  copy_fields_to(c.accel_dob, r.accel_dob);
  copy_fields_to(c.position_dob, r.position_dob);
  copy_fields_to(c.estimator, r.estimator);
  c.reset_mode = static_cast<std::uint8_t>(r.reset_mode);
  c.estimator_input = static_cast<std::uint8_t>(r.estimator_input);
  copy_fields_to(c.imp, r.imp);
  c.step_s = r.step_s;
  c.estimator_ratio = r.estimator_ratio;
  c.encoder_offset_um = r.encoder_offset_um;
  return c;
}

// The C side's run and coefficient struct of each servo, by scalar.
#define RKSE_TEST_SERVO(name, coeffs, Family)                                                                 \
  template <class S>                                                                                       \
  void run_c(const rkse::ServoCoeffs<S, Family<S>>& cc, bool edge, const Count* count, const S* age,       \
             const S* a, const S* r, S* u, S* u_d, double* y_um, std::uint32_t* st, int n) {               \
    if constexpr (std::is_same<S, float>::value) {                                                         \
      const auto c = to_c<rkse_f_##coeffs>(cc);                                                            \
      ctest_servo_run_##name##_f(&c, edge, n, count, age, a, r, u, u_d, y_um, st);                               \
    } else {                                                                                               \
      const auto c = to_c<rkse_d_##coeffs>(cc);                                                            \
      ctest_servo_run_##name##_d(&c, edge, n, count, age, a, r, u, u_d, y_um, st);                               \
    }                                                                                                      \
  }
RKSE_TEST_SERVO(servo, servo_coeffs, rkse::KinematicEstimator)
RKSE_TEST_SERVO(servo_crossing, servo_crossing_coeffs, rkse::CrossingEstimator)
RKSE_TEST_SERVO(servo_bias, servo_bias_coeffs, rkse::BiasEstimator)
RKSE_TEST_SERVO(servo_kkf, servo_kalman_coeffs, rkse::Kkf)
RKSE_TEST_SERVO(servo_pll, servo_pll_coeffs, rkse::PllEstimator)
RKSE_TEST_SERVO(servo_diff, servo_diff_coeffs, rkse::DiffEstimator)
#undef RKSE_TEST_SERVO
// kkf with its bias state shares the Kalman coefficient struct with kkf: its own object.
template <class S>
void run_c_kkf_bias(const rkse::ServoCoeffs<S, rkse::KkfBias<S>>& cc, const Count* count, const S* age, const S* a,
                    const S* r, S* u, S* u_d, double* y_um, std::uint32_t* st, int n) {
  if constexpr (std::is_same<S, float>::value) {
    const auto c = to_c<rkse_f_servo_kalman_coeffs>(cc);
    ctest_servo_run_servo_kkf_bias_f(&c, 0, n, count, age, a, r, u, u_d, y_um, st);
  } else {
    const auto c = to_c<rkse_d_servo_kalman_coeffs>(cc);
    ctest_servo_run_servo_kkf_bias_d(&c, 0, n, count, age, a, r, u, u_d, y_um, st);
  }
}

template <class S>
class ServoCApi : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(ServoCApi, Scalars);

constexpr int kN = 2000;

// The C servo (c_run) against rkse::Servo<S, E> on the log of cases.hpp at T (its counts, edge
// ages and a_m; a 10 Hz reference): every tick bit for bit.
template <class S, class E, class CRun>
void compare(const rkse::ServoCoeffs<S, E>& cc, bool edge, CRun&& c_run, const char* what) {
  SCOPED_TRACE(what);
  const Log L = make_log(kN, kT, kDelta);
  const std::vector<S> a = as<S>(L.a), age = as<S>(L.age);
  std::vector<S> r(kN), u(kN), u_d(kN);
  for (int k = 0; k < kN; ++k) r[k] = static_cast<S>(3e6 + 100 * std::sin(2 * 3.14159265358979323846 * 10 * k * kT));
  std::vector<double> y_um(kN);
  std::vector<std::uint32_t> st(kN);
  c_run(cc, edge, L.count.data(), age.data(), a.data(), r.data(), u.data(), u_d.data(), y_um.data(), st.data(), kN);
  rkse::Servo<S, E> ref(cc);
  ASSERT_TRUE(ref.valid());
  for (int k = 0; k < kN; ++k) {
    const bool controller = k % kRatio == kRatio - 1;
    rkse::Status s;
    if constexpr (rkse::detail::has_step_edge<E>::value) {
      if (edge) s = controller ? ref.step_edge(L.count[k], age[k], a[k], r[k]) : ref.estimator_step_edge(L.count[k], age[k], a[k]);
      else s = controller ? ref.step(L.count[k], a[k], r[k]) : ref.estimator_step(L.count[k], a[k]);
    } else {
      s = controller ? ref.step(L.count[k], a[k], r[k]) : ref.estimator_step(L.count[k], a[k]);
    }
    ASSERT_EQ(st[k], rkse::bits(s)) << k;
    ASSERT_EQ(bits_of(u[k]), bits_of(ref.u())) << k;
    ASSERT_EQ(bits_of(u_d[k]), bits_of(ref.u_d())) << k;
    ASSERT_EQ(bits_of(y_um[k]), bits_of(ref.y_hat_um())) << k;
    ASSERT_TRUE(std::isfinite(u[k])) << k;
  }
}

TYPED_TEST(ServoCApi, EveryServoBitForBitAsTheCore) {
  using S = TypeParam;
  const auto run_servo = [](const auto& c, bool edge, auto... x) { run_c<S>(c, edge, x...); };
  compare(servo_coeffs<S, rkse::KinematicEstimator>(), false, run_servo, "servo (rkse)");
  compare(servo_coeffs<S, rkse::KinematicEstimator>(), true, run_servo, "servo step_edge (rkse_edge)");
  compare(servo_coeffs<S, rkse::CrossingEstimator>(), false, run_servo, "servo_crossing (rkse_ct)");
  compare(servo_coeffs<S, rkse::CrossingEstimator>(), true, run_servo, "servo_crossing step_edge (rkse_ct_edge)");
  compare(servo_coeffs<S, rkse::BiasEstimator>(), false, run_servo, "servo_bias");
  compare(servo_coeffs<S, rkse::Kkf>(), false, run_servo, "servo_kkf");
  compare(servo_coeffs<S, rkse::KkfBias>(), false,
          [](const auto& c, bool, auto... x) { run_c_kkf_bias<S>(c, x...); }, "servo_kkf_bias");
  compare(servo_coeffs<S, rkse::PllEstimator>(), false, run_servo, "servo_pll");
  compare(servo_coeffs<S, rkse::DiffEstimator>(), false, run_servo, "servo_diff");
}

TEST(ServoCApi, StorageIsTheObjectAndRefusals) {
  EXPECT_EQ(sizeof(rkse_f_servo_crossing::storage), sizeof(rkse::Servo<float, rkse::CrossingEstimator<float>>));
  EXPECT_EQ(sizeof(rkse_d_servo_crossing::storage), sizeof(rkse::Servo<double, rkse::CrossingEstimator<double>>));
  EXPECT_EQ(sizeof(rkse_f_servo_bias::storage), sizeof(rkse::Servo<float, rkse::BiasEstimator<float>>));
  EXPECT_EQ(sizeof(rkse_d_servo_bias::storage), sizeof(rkse::Servo<double, rkse::BiasEstimator<double>>));
  EXPECT_EQ(sizeof(rkse_f_servo_kkf::storage), sizeof(rkse::Servo<float, rkse::Kkf<float>>));
  EXPECT_EQ(sizeof(rkse_d_servo_kkf_bias::storage), sizeof(rkse::Servo<double, rkse::KkfBias<double>>));
  EXPECT_EQ(sizeof(rkse_f_servo_pll::storage), sizeof(rkse::Servo<float, rkse::PllEstimator<float>>));
  EXPECT_EQ(sizeof(rkse_d_servo_diff::storage), sizeof(rkse::Servo<double, rkse::DiffEstimator<double>>));
  const auto c = to_c<rkse_d_servo_pll_coeffs>(servo_coeffs<double, rkse::PllEstimator>());
  EXPECT_EQ(ctest_servo_refusals(&c), 0);
}

}  // namespace
