// The crossing-time estimator (rkse_*_crossing_*) and the edge-timestamp steps
// (rkse_*_estimator_step_edge*, rkse_*_crossing_step_edge*) of the C API, used from C99
// (crossing_c_side.c), against the C++ core on the same inputs: every output and status bit for
// bit, float and double, nominal and off-nominal periods, with and without edge times; bad
// coefficients and unconfigured objects refuse.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "crossing_c_side.h"
#include "fields.hpp"
#include "cases.hpp"
#include "rkse/crossing_estimator.hpp"
#include "rkse/design/crossing.hpp"
#include "rkse/design/kinematic.hpp"
#include "rkse/kinematic_estimator.hpp"

namespace {

using rkse::Count;
namespace design = rkse::design;

using rkse::capi_test::bits_of;

using rkse::capi_test::as;
using rkse::capi_test::Log;
using rkse::capi_test::make_log;

template <class S>
struct Api;
template <>
struct Api<float> {
  using Coeffs = rkse_f_crossing_coeffs;
  using KCoeffs = rkse_f_estimator_coeffs;
  static constexpr auto crossing = ctest_run_crossing_f;
  static constexpr auto estimator_edge = ctest_run_estimator_edge_f;
  static rkse::CrossingCoeffs<float> coeffs(const rkse::CrossingCoeffs<double>& c) { return design::to_float(c); }
  static rkse::EstimatorCoeffs<float> coeffs(const rkse::EstimatorCoeffs<double>& c) { return design::to_float(c); }
};
template <>
struct Api<double> {
  using Coeffs = rkse_d_crossing_coeffs;
  using KCoeffs = rkse_d_estimator_coeffs;
  static constexpr auto crossing = ctest_run_crossing_d;
  static constexpr auto estimator_edge = ctest_run_estimator_edge_d;
  static rkse::CrossingCoeffs<double> coeffs(const rkse::CrossingCoeffs<double>& c) { return c; }
  static rkse::EstimatorCoeffs<double> coeffs(const rkse::EstimatorCoeffs<double>& c) { return c; }
};

template <class S>
class CrossingCApi : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(CrossingCApi, Scalars);

TYPED_TEST(CrossingCApi, SameBitsAsTheCoreWithAndWithoutEdgeTimes) {
  using S = TypeParam;
  const design::CrossingSpec cs = rkse::capi_test::crossing_spec(true);
  const rkse::CrossingCoeffs<S> cc = Api<S>::coeffs(design::design_crossing(cs).coeffs);
  typename Api<S>::Coeffs c{};
  rkse::copy_crossing_fields<typename Api<S>::Coeffs, rkse::CrossingCoeffs<S>, S>(c, cc);
  const int n = 2000;
  const Log L = make_log(n, cs.step_s, cs.resolution_um);
  const std::vector<S> a = as<S>(L.a), age = as<S>(L.age), h = as<S>(L.h);
  int transitions = 0, edges_used = 0, rediscretized = 0;
  for (int use_edge = 0; use_edge < 2; ++use_edge) {
    std::vector<S> y_off(n), v(n), p_yy(n);
    std::vector<double> y_um(n);
    std::vector<std::uint32_t> st(n);
    Api<S>::crossing(&c, use_edge, n, L.count.data(), a.data(), age.data(), h.data(), y_off.data(), v.data(),
                     y_um.data(), p_yy.data(), st.data());
    rkse::CrossingEstimator<S> e(cc);
    for (int k = 0; k < n; ++k) {
      const bool nominal = h[k] == cc.step_s;
      const rkse::Status s = use_edge ? (nominal ? e.step_edge(L.count[k], a[k], age[k])
                                                 : e.step_edge(L.count[k], a[k], age[k], h[k]))
                                      : (nominal ? e.step(L.count[k], a[k]) : e.step(L.count[k], a[k], h[k]));
      ASSERT_EQ(st[k], rkse::bits(s)) << "k = " << k << " edge " << use_edge;
      ASSERT_EQ(bits_of(y_off[k]), bits_of(e.y_offset_um())) << k;
      ASSERT_EQ(bits_of(v[k]), bits_of(e.v_mps())) << k;
      ASSERT_EQ(bits_of(y_um[k]), bits_of(e.y_um())) << k;
      ASSERT_EQ(bits_of(p_yy[k]), bits_of(e.p(0))) << k;
      transitions += (st[k] & RKSE_STATUS_TRANSITION_RESET) != 0;
      edges_used += use_edge && (st[k] & RKSE_STATUS_TRANSITION_RESET) && age[k] >= 0;
      rediscretized += (st[k] & RKSE_STATUS_REDISCRETIZED) != 0;
    }
  }
  // The log exercises what it claims to: crossings with edge times, the off-nominal periods.
  EXPECT_GT(transitions, 400);
  EXPECT_GT(edges_used, 200);
  EXPECT_EQ(rediscretized, 6);  // k = 400, 401, 900, with and without edge times
}

TYPED_TEST(CrossingCApi, KinematicEdgeStepSameBitsAsTheCore) {
  using S = TypeParam;
  const design::KinematicSpec ks = rkse::capi_test::kinematic_spec();
  const rkse::EstimatorCoeffs<S> kc = Api<S>::coeffs(design::design_kinematic(ks).coeffs);
  typename Api<S>::KCoeffs c{};
  rkse::copy_coeff_fields<typename Api<S>::KCoeffs, rkse::EstimatorCoeffs<S>, S>(c, kc);
  const int n = 2000;
  const Log L = make_log(n, ks.step_s, ks.resolution_um);
  const std::vector<S> a = as<S>(L.a), age = as<S>(L.age), h = as<S>(L.h);
  for (std::uint8_t mode : {std::uint8_t(RKSE_RESET_NONE), std::uint8_t(RKSE_RESET)}) {
    std::vector<double> y_um(n);
    std::vector<S> v(n);
    std::vector<std::uint32_t> st(n);
    Api<S>::estimator_edge(&c, mode, n, L.count.data(), a.data(), age.data(), h.data(), y_um.data(), v.data(),
                           st.data());
    rkse::KinematicEstimator<S> e(kc, static_cast<rkse::ResetMode>(mode));
    for (int k = 0; k < n; ++k) {
      const rkse::Status s = h[k] == kc.step_s ? e.step_edge(L.count[k], a[k], age[k])
                                               : e.step_edge(L.count[k], a[k], age[k], h[k]);
      ASSERT_EQ(st[k], rkse::bits(s)) << k;
      ASSERT_EQ(bits_of(y_um[k]), bits_of(e.y_um())) << k;
      ASSERT_EQ(bits_of(v[k]), bits_of(e.v_mps())) << k;
    }
  }
}

TEST(CrossingCApi, ObjectSizesAgreeBetweenCAndCxx) {
  EXPECT_EQ(ctest_sizeof_f_crossing(), sizeof(rkse_f_crossing));
  EXPECT_EQ(ctest_sizeof_d_crossing(), sizeof(rkse_d_crossing));
  EXPECT_EQ(ctest_sizeof_f_crossing_coeffs(), sizeof(rkse_f_crossing_coeffs));
  EXPECT_EQ(ctest_sizeof_d_crossing_coeffs(), sizeof(rkse_d_crossing_coeffs));
  // The storage is the C++ object's size exactly (the header promises the same on 32-bit targets).
  EXPECT_EQ(sizeof(rkse_f_crossing::storage), sizeof(rkse::CrossingEstimator<float>));
  EXPECT_EQ(sizeof(rkse_d_crossing::storage), sizeof(rkse::CrossingEstimator<double>));
}

TEST(CrossingCApi, UnconfiguredNullAndBadCoefficientsRefuse) {
  const rkse::CrossingCoeffs<double> cc = design::design_crossing(design::CrossingSpec{}).coeffs;
  rkse_d_crossing_coeffs c{};
  rkse::copy_crossing_fields<rkse_d_crossing_coeffs, rkse::CrossingCoeffs<double>, double>(c, cc);
  EXPECT_EQ(ctest_crossing_refusals(&c), 0);
}

}  // namespace
