// rkse_bias, kkf (steady-state and time-varying gain), kkf with its bias state, pll and diff through
// the C API, used from C99 (estimators_c_side.c), against the C++ core on the same inputs: every
// status and output bit for bit, float and double, nominal and off-nominal periods, a long gap,
// a refused period, a non-finite a_m, a multi-level jump, init and reset; storage sizes; NULL,
// unconfigured and bad coefficients refuse.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

#include "estimators_c_side.h"
#include "fields.hpp"
#include "cases.hpp"
#include "estimator_runs.hpp"
#include "rkse/bias_estimator.hpp"
#include "rkse/design/baselines.hpp"
#include "rkse/design/bias.hpp"
#include "rkse/diff_estimator.hpp"
#include "rkse/kalman_estimator.hpp"
#include "rkse/pll_estimator.hpp"

namespace {

using rkse::Count;
using rkse::capi_test::bits_of;
namespace design = rkse::design;
using rkse::capi_test::bias_spec;
using rkse::capi_test::kalman_spec;
constexpr double kStep = rkse::capi_test::kCaseStep;
constexpr double kDelta = rkse::capi_test::kCaseDelta;

using rkse::capi_test::as;
using rkse::capi_test::Log;
using rkse::capi_test::make_log;

using rkse::capi_test::c_side;
using rkse::capi_test::compare;
using rkse::capi_test::CSide;
using rkse::capi_test::expect_exercised;
using rkse::capi_test::scalar_design;

template <class S>
class EstimatorCApi : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(EstimatorCApi, Scalars);

constexpr int kN = 2000;

TYPED_TEST(EstimatorCApi, BiasBitForBit) {
  using S = TypeParam;
  const rkse::BiasCoeffs<S> cc = scalar_design(design::design_bias(bias_spec()).coeffs, S{});
  const Log L = make_log(kN, kStep, kDelta);
  for (bool init_at_start : {false, true}) {
    const std::uint32_t all = compare<S>(
        rkse::BiasEstimator<S>(cc), L, c_side(cc),
        [](const auto& e) { return e.bias_mps2(); },
        [](auto& e, Count n, S a, S y, S v, S b) { return e.init(n, a, y, v, b); }, init_at_start, 1500);
    expect_exercised(all);
    EXPECT_NE(all & RKSE_STATUS_TRANSITION_RESET, 0u);
    EXPECT_NE(all & RKSE_STATUS_SATURATION_RESET, 0u);
    EXPECT_NE(all & RKSE_STATUS_MULTI_LEVEL_JUMP, 0u);
    EXPECT_NE(all & RKSE_STATUS_INPUT_REJECTED, 0u);
  }
}

TYPED_TEST(EstimatorCApi, KkfBothGainModesWithAndWithoutTheBiasStateBitForBit) {
  using S = TypeParam;
  const Log L = make_log(kN, kStep, kDelta);
  for (auto mode : {rkse::KalmanGainMode::steady_state, rkse::KalmanGainMode::time_varying}) {
    for (bool bias : {false, true}) {
      const rkse::KalmanCoeffs<S> cc = scalar_design(design::design_kalman(kalman_spec(mode, bias)).coeffs, S{});
      const auto c_run = c_side(cc, bias);
      for (bool init_at_start : {false, true}) {
        std::uint32_t all = 0;
        if (bias)
          all = compare<S>(
              rkse::KkfBias<S>(cc), L, c_run, [](const auto& e) { return e.bias_mps2(); },
              [](auto& e, Count n, S a, S y, S v, S b) { return e.init(n, a, y, v, b); }, init_at_start, 1500);
        else
          all = compare<S>(
              rkse::Kkf<S>(cc), L, c_run, [](const auto& e) { return e.p(0, 0); },
              [](auto& e, Count n, S a, S y, S v, S) { return e.init(n, a, y, v); }, init_at_start, 1500);
        expect_exercised(all);
        EXPECT_NE(all & RKSE_STATUS_INPUT_REJECTED, 0u);
      }
    }
  }
}

TYPED_TEST(EstimatorCApi, PllAndDiffBitForBit) {
  using S = TypeParam;
  const Log L = make_log(kN, kStep, kDelta);
  const rkse::PllCoeffs<S> pc = scalar_design(design::design_pll(rkse::capi_test::pll_spec()).coeffs, S{});
  ASSERT_GE(static_cast<double>(pc.kp_per_s) * 40 * kStep, 1.0);  // the gap at k = 900 takes the sub-steps
  const rkse::DiffCoeffs<S> dc = scalar_design(design::design_diff(rkse::capi_test::diff_spec()).coeffs, S{});
  auto zero = [](const auto&) { return S(0); };
  auto init4 = [](auto& e, Count n, S a, S y, S v, S) { return e.init(n, a, y, v); };
  for (bool init_at_start : {false, true}) {
    expect_exercised(compare<S>(rkse::PllEstimator<S>(pc), L, c_side(pc), zero, init4,
                                init_at_start, 1500));
    expect_exercised(compare<S>(rkse::DiffEstimator<S>(dc), L, c_side(dc), zero, init4,
                                init_at_start, 1500));
  }
}

TEST(EstimatorCApi, ObjectSizesAgreeBetweenCAndCxxAndTheStorageIsTheObject) {
  size_t objects[10], coeffs[8];
  ctest_sizes(objects, coeffs);
  const size_t cxx_objects[10] = {sizeof(rkse_f_bias), sizeof(rkse_f_kkf), sizeof(rkse_f_kkf_bias), sizeof(rkse_f_pll),
                                  sizeof(rkse_f_diff), sizeof(rkse_d_bias), sizeof(rkse_d_kkf), sizeof(rkse_d_kkf_bias),
                                  sizeof(rkse_d_pll),  sizeof(rkse_d_diff)};
  const size_t cxx_coeffs[8] = {sizeof(rkse_f_bias_coeffs), sizeof(rkse_f_kalman_coeffs), sizeof(rkse_f_pll_coeffs),
                                sizeof(rkse_f_diff_coeffs), sizeof(rkse_d_bias_coeffs), sizeof(rkse_d_kalman_coeffs),
                                sizeof(rkse_d_pll_coeffs),  sizeof(rkse_d_diff_coeffs)};
  for (int i = 0; i < 10; ++i) EXPECT_EQ(objects[i], cxx_objects[i]) << i;
  for (int i = 0; i < 8; ++i) EXPECT_EQ(coeffs[i], cxx_coeffs[i]) << i;
  // The storage is the C++ object's size exactly (the header promises the same on 32-bit targets).
  EXPECT_EQ(sizeof(rkse_f_bias::storage), sizeof(rkse::BiasEstimator<float>));
  EXPECT_EQ(sizeof(rkse_d_bias::storage), sizeof(rkse::BiasEstimator<double>));
  EXPECT_EQ(sizeof(rkse_f_kkf::storage), sizeof(rkse::Kkf<float>));
  EXPECT_EQ(sizeof(rkse_d_kkf::storage), sizeof(rkse::Kkf<double>));
  EXPECT_EQ(sizeof(rkse_f_kkf_bias::storage), sizeof(rkse::KkfBias<float>));
  EXPECT_EQ(sizeof(rkse_d_kkf_bias::storage), sizeof(rkse::KkfBias<double>));
  EXPECT_EQ(sizeof(rkse_f_pll::storage), sizeof(rkse::PllEstimator<float>));
  EXPECT_EQ(sizeof(rkse_d_pll::storage), sizeof(rkse::PllEstimator<double>));
  EXPECT_EQ(sizeof(rkse_f_diff::storage), sizeof(rkse::DiffEstimator<float>));
  EXPECT_EQ(sizeof(rkse_d_diff::storage), sizeof(rkse::DiffEstimator<double>));
}

TEST(EstimatorCApi, UnconfiguredNullAndBadCoefficientsRefuse) {
  using rkse::KalmanGainMode;
  const auto b = CSide<rkse::BiasCoeffs<double>>::from(design::design_bias(bias_spec()).coeffs);
  const auto k = CSide<rkse::KalmanCoeffs<double>>::from(design::design_kalman(kalman_spec(KalmanGainMode::steady_state, false)).coeffs);
  const auto kb = CSide<rkse::KalmanCoeffs<double>>::from(design::design_kalman(kalman_spec(KalmanGainMode::time_varying, true)).coeffs);
  const auto p = CSide<rkse::PllCoeffs<double>>::from(design::design_pll(design::PllSpec{}).coeffs);
  const auto d = CSide<rkse::DiffCoeffs<double>>::from(design::design_diff(design::DiffSpec{}).coeffs);
  EXPECT_EQ(ctest_estimator_refusals(&b, &k, &kb, &p, &d), 0);
}

}  // namespace
