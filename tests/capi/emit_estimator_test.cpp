// `rkse design --emit-c --estimator NAME` with each estimator's own settings (the cases of
// tests/capi/CMakeLists.txt, RKSE_EMIT_CASES): the headers, compiled as C99 with the C API
// (emitted_c_side.c), hold the bits of the same estimators designed here in C++ from the same
// settings written out (double, and float rounded once), and the C API configured from them runs
// bit for bit as the C++ object on the log of cases.hpp (every status, offset, velocity, y_hat).
#include <gtest/gtest.h>

#include <cstdint>
#include <type_traits>
#include <vector>

#include "cases.hpp"
#include "crossing_c_side.h"
#include "emitted_c_side.h"
#include "estimator_runs.hpp"
#include "fields.hpp"
#include "rkse/design/guard.hpp"

namespace {

namespace design = rkse::design;
using rkse::capi_test::as;
using rkse::capi_test::bits_of;
using rkse::capi_test::compare;
using rkse::capi_test::CSide;
using rkse::capi_test::expect_exercised;
using rkse::capi_test::expect_same_fields;
using rkse::capi_test::Log;
using rkse::capi_test::make_log;
using rkse::capi_test::scalar_design;

constexpr int kN = 1500;

// The settings of RKSE_EMIT_CASES, written out (the flags' defaults elsewhere).
design::KinematicSpec kinematic(double bw, double res, double h) {
  design::KinematicSpec k;
  k.bandwidth_hz = bw;
  k.resolution_um = res;
  k.step_s = h;
  return k;
}
design::KinematicSpec rkse_spec() {
  design::KinematicSpec k = kinematic(35, 5, 1e-4);
  k.zeta = 0.8;
  k.reset_interval_s = 2e-4;
  k.transition = rkse::TransitionRule::boundary;
  return k;
}
design::KinematicSpec rkse_paper_spec() {
  design::KinematicSpec k = kinematic(45, 2, 5e-5);
  k.form = rkse::DiscreteForm::paper;
  k.direction = design::ResetDirection::balanced_lyapunov;
  return k;
}
design::KinematicSpec sse_spec() {
  design::KinematicSpec k = kinematic(25, 10, 1.25e-4);
  k.form = rkse::DiscreteForm::paper;
  return k;
}
// The command designs through the registry (estimators::make): the edge clock of
// --edge-resolution-s for rkse_ct_edge only.
design::CrossingSpec crossing(double psd, double edge_resolution_s) {
  design::CrossingSpec c;
  c.step_s = 1.25e-4;
  c.accel_noise_psd_m2ps3 = psd;
  c.edge_resolution_s = edge_resolution_s;
  return c;
}
design::BiasSpec bias() {
  design::BiasSpec b;
  b.step_s = 1.25e-4;
  b.bandwidth_hz = 60;
  b.bias_bandwidth_hz = 15;
  b.reset_interval_s = 5e-4;
  return b;
}
design::KalmanSpec kalman(rkse::KalmanGainMode mode, bool bias_state) {
  design::KalmanSpec k;
  k.step_s = 1.25e-4;
  k.accel_noise_psd_m2ps3 = 4e-6;
  k.mode = mode;
  k.bias_state = bias_state;
  if (bias_state) k.bias_walk_psd_m2ps5 = 2e-6;
  return k;
}

// The emitted coefficients of scalar S: f() for float, d() for double.
template <class S, class F, class D>
auto pick(F* f, D* d) {
  if constexpr (std::is_same<S, float>::value) return f();
  else return d();
}
#define RKSE_EMITTED(S, name) pick<S>(ctest_emitted_##name##_f, ctest_emitted_##name##_d)

template <class S>
class EmittedEstimator : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(EmittedEstimator, Scalars);

// The kinematic estimator of an emitted header with its reset mode (plain steps, or the edge
// steps with the log's edge ages) against the core designed from spec.
template <class S, class C>
void kinematic_case(const C* emitted, std::uint8_t mode, rkse::ResetMode expected_mode, const design::KinematicSpec& spec,
                    bool edge, const char* what) {
  SCOPED_TRACE(what);
  const rkse::EstimatorCoeffs<S> cc = scalar_design(design::design_kinematic(spec).coeffs, S{});
  expect_same_fields(*emitted, cc);
  ASSERT_EQ(mode, static_cast<unsigned>(expected_mode));
  const Log L = make_log(kN, spec.step_s, spec.resolution_um);
  const std::vector<S> a = as<S>(L.a), h = as<S>(L.h);
  std::vector<S> age = as<S>(L.age), v(kN);
  if (!edge) age.assign(kN, S(RKSE_NO_EDGE));
  std::vector<double> y_um(kN);
  std::vector<std::uint32_t> st(kN);
  if constexpr (std::is_same<S, float>::value)
    ctest_run_estimator_edge_f(emitted, mode, kN, L.count.data(), a.data(), age.data(), h.data(), y_um.data(), v.data(), st.data());
  else
    ctest_run_estimator_edge_d(emitted, mode, kN, L.count.data(), a.data(), age.data(), h.data(), y_um.data(), v.data(), st.data());
  rkse::KinematicEstimator<S> e(cc, expected_mode);
  for (int k = 0; k < kN; ++k) {
    const bool nominal = h[k] == cc.step_s;
    const rkse::Status s = edge ? (nominal ? e.step_edge(L.count[k], a[k], age[k]) : e.step_edge(L.count[k], a[k], age[k], h[k]))
                                : (nominal ? e.step(L.count[k], a[k]) : e.step(L.count[k], a[k], h[k]));
    ASSERT_EQ(st[k], rkse::bits(s)) << k;
    ASSERT_EQ(bits_of(y_um[k]), bits_of(e.y_um())) << k;
    ASSERT_EQ(bits_of(v[k]), bits_of(e.v_mps())) << k;
  }
}

TYPED_TEST(EmittedEstimator, KinematicEstimatorsRunAsTheCoreDesignedFromTheSameSettings) {
  using S = TypeParam;
  std::uint8_t modes[10];
  ctest_emitted_modes(modes);
  const int o = std::is_same<S, float>::value ? 0 : 5;
  using rkse::ResetMode;
  design::KinematicSpec guarded = rkse::capi_test::kinematic_spec();
  guarded.bandwidth_hz = 30;  // the flags' defaults but the period
  guarded.step_s = 1.25e-4;
  kinematic_case<S>(RKSE_EMITTED(S, rkse), modes[o + 0], ResetMode::reset, rkse_spec(), false, "rkse");
  kinematic_case<S>(RKSE_EMITTED(S, rkse_paper), modes[o + 1], ResetMode::reset, rkse_paper_spec(), false, "rkse_paper");
  kinematic_case<S>(RKSE_EMITTED(S, sse_paper), modes[o + 2], ResetMode::none, sse_spec(), false, "sse_paper");
  kinematic_case<S>(RKSE_EMITTED(S, rkse_edge), modes[o + 3], ResetMode::reset, kinematic(40, 10, 1.25e-4), true, "rkse_edge");
  kinematic_case<S>(RKSE_EMITTED(S, rkse_guard), modes[o + 4], ResetMode::reset, guarded, false, "rkse_guard");
}

TYPED_TEST(EmittedEstimator, GuardOfTheEstimatorIsTheDesignsForIt) {
  using S = TypeParam;
  design::KinematicSpec k = kinematic(30, 10, 1.25e-4);
  design::GuardSpec g;
  g.accel_noise_mps2 = 0.2;
  g.tracker_hz = 250;  // rkse replay's default tracker at 8 kHz
  const auto gd = design::design_guard(g, design::design_kinematic(k).coeffs).config;
  rkse::GuardConfig<S> want;
  rkse::copy_guard_fields<rkse::GuardConfig<S>, rkse::GuardConfig<double>, S>(want, gd);
  rkse::GuardConfig<S> got;
  copy_fields(got, *pick<S>(ctest_emitted_guard_f, ctest_emitted_guard_d));
#define RKSE_EXPECT_FIELD(name, def, doc) EXPECT_EQ(bits_of(got.name), bits_of(want.name)) << #name;
#define RKSE_EXPECT_INTEGER(name, def, doc) EXPECT_EQ(got.name, want.name) << #name;
  RKSE_GUARD_CONFIG_FIELDS(RKSE_EXPECT_FIELD, RKSE_EXPECT_INTEGER)
#undef RKSE_EXPECT_FIELD
#undef RKSE_EXPECT_INTEGER
  EXPECT_EQ(got.encoder_check, 1);
}

TYPED_TEST(EmittedEstimator, CrossingEstimatorsRunAsTheCoreDesignedFromTheSameSettings) {
  using S = TypeParam;
  struct Case {
    const char* what;
    const typename std::remove_pointer<decltype(RKSE_EMITTED(S, rkse_ct))>::type* c;
    design::CrossingSpec spec;
    bool edge;
  } cases[] = {{"rkse_ct", RKSE_EMITTED(S, rkse_ct), crossing(4e-6, 0), false},
               {"rkse_ct_edge", RKSE_EMITTED(S, rkse_ct_edge), crossing(2e-6, 1e-6), true}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    const rkse::CrossingCoeffs<S> cc = scalar_design(design::design_crossing(c.spec).coeffs, S{});
    expect_same_fields(*c.c, cc);
    const Log L = make_log(kN, c.spec.step_s, c.spec.resolution_um);
    const std::vector<S> a = as<S>(L.a), age = as<S>(L.age), h = as<S>(L.h);
    std::vector<S> y_off(kN), v(kN), p_yy(kN);
    std::vector<double> y_um(kN);
    std::vector<std::uint32_t> st(kN);
    if constexpr (std::is_same<S, float>::value)
      ctest_run_crossing_f(c.c, c.edge, kN, L.count.data(), a.data(), age.data(), h.data(), y_off.data(), v.data(), y_um.data(),
                           p_yy.data(), st.data());
    else
      ctest_run_crossing_d(c.c, c.edge, kN, L.count.data(), a.data(), age.data(), h.data(), y_off.data(), v.data(), y_um.data(),
                           p_yy.data(), st.data());
    rkse::CrossingEstimator<S> e(cc);
    for (int k = 0; k < kN; ++k) {
      const bool nominal = h[k] == cc.step_s;
      const rkse::Status s = c.edge ? (nominal ? e.step_edge(L.count[k], a[k], age[k]) : e.step_edge(L.count[k], a[k], age[k], h[k]))
                                    : (nominal ? e.step(L.count[k], a[k]) : e.step(L.count[k], a[k], h[k]));
      ASSERT_EQ(st[k], rkse::bits(s)) << k;
      ASSERT_EQ(bits_of(y_um[k]), bits_of(e.y_um())) << k;
      ASSERT_EQ(bits_of(v[k]), bits_of(e.v_mps())) << k;
      ASSERT_EQ(bits_of(p_yy[k]), bits_of(e.p(0))) << k;
    }
  }
}

// An estimator of estimators_c_side.c with the emitted coefficients c against the core E designed
// from the same settings (cc): fields, then the runs (extra, init as estimator_runs.hpp's compare).
template <class S, class E, class C, class Extra, class Init>
void other_case(const typename E::CoeffsType& cc, const C* c, Extra&& extra, Init&& init, bool bias_state, const char* what) {
  SCOPED_TRACE(what);
  expect_same_fields(*c, cc);
  const Log L = make_log(kN, 1.25e-4, 10);
  const auto c_run = [c, bias_state](const auto* r) { CSide<typename E::CoeffsType>::run(c, r, bias_state); };
  expect_exercised(compare<S>(E(cc), L, c_run, extra, init, false, -1));
}

TYPED_TEST(EmittedEstimator, OtherEstimatorsRunAsTheCoreDesignedFromTheSameSettings) {
  using S = TypeParam;
  using M = rkse::KalmanGainMode;
  auto zero = [](const auto&) { return S(0); };
  auto p00 = [](const auto& e) { return e.p(0, 0); };
  auto bias_of = [](const auto& e) { return e.bias_mps2(); };
  auto init4 = [](auto& e, rkse::Count n, S a, S y, S v, S) { return e.init(n, a, y, v); };
  auto init5 = [](auto& e, rkse::Count n, S a, S y, S v, S b) { return e.init(n, a, y, v, b); };
  other_case<S, rkse::BiasEstimator<S>>(scalar_design(design::design_bias(bias()).coeffs, S{}), RKSE_EMITTED(S, rkse_bias),
                                        bias_of, init5, false, "rkse_bias");
  other_case<S, rkse::Kkf<S>>(scalar_design(design::design_kalman(kalman(M::steady_state, false)).coeffs, S{}),
                              RKSE_EMITTED(S, kkf), p00, init4, false, "kkf");
  other_case<S, rkse::Kkf<S>>(scalar_design(design::design_kalman(kalman(M::time_varying, false)).coeffs, S{}),
                              RKSE_EMITTED(S, kkf_tv), p00, init4, false, "kkf_tv");
  other_case<S, rkse::KkfBias<S>>(scalar_design(design::design_kalman(kalman(M::steady_state, true)).coeffs, S{}),
                                  RKSE_EMITTED(S, kkf_bias), bias_of, init5, true, "kkf_bias");
  other_case<S, rkse::PllEstimator<S>>(scalar_design(design::design_pll({60, 10, 1.25e-4, 1e6}).coeffs, S{}),
                                       RKSE_EMITTED(S, pll), zero, init4, false, "pll");
  other_case<S, rkse::DiffEstimator<S>>(scalar_design(design::design_diff({400, 10, 1.25e-4, 1e6}).coeffs, S{}),
                                        RKSE_EMITTED(S, diff), zero, init4, false, "diff");
}

}  // namespace
