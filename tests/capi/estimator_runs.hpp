// Runs of the C API's estimators (estimators_c_side.c) against the C++ core, sample by sample,
// bit for bit: shared by estimators_capi_test.cpp (coefficients designed there) and
// emit_estimator_test.cpp (coefficients from `rkse design --emit-c --estimator`).
#pragma once
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "cases.hpp"
#include "estimators_c_side.h"
#include "fields.hpp"
#include "rkse/bias_estimator.hpp"
#include "rkse/diff_estimator.hpp"
#include "rkse/kalman_estimator.hpp"
#include "rkse/pll_estimator.hpp"

namespace rkse::capi_test {

// The C side's arguments for scalar S.
template <class S>
using Args = std::conditional_t<std::is_same<S, float>::value, ctest_run_f, ctest_run_d>;

// The C side of a C++ coefficient struct: its C struct, the copy into it (the list's named copy)
// and the C side's run (estimators_c_side.c; `bias` picks kkf_bias for the Kalman coefficients).
template <class Cxx>
struct CSide;
#define RKSE_TEST_C_SIDE(Cxx, S, P, coeffs, copy, fn, fn_bias)                                   \
  template <>                                                                                      \
  struct CSide<Cxx<S>> {                                                                           \
    using C = rkse_##P##_##coeffs;                                                                 \
    static C from(const Cxx<S>& cc) {                                                              \
      C c{};                                                                                       \
      rkse::copy<C, Cxx<S>, S>(c, cc);                                                             \
      return c;                                                                                    \
    }                                                                                              \
    static void run(const C* c, const ctest_run_##P* r, bool bias) {                               \
      (bias ? ctest_run_##fn_bias##_##P : ctest_run_##fn##_##P)(c, r);                           \
    }                                                                                              \
  };
RKSE_TEST_C_SIDE(rkse::BiasCoeffs, float, f, bias_coeffs, copy_bias_coeff_fields, bias, bias)
RKSE_TEST_C_SIDE(rkse::BiasCoeffs, double, d, bias_coeffs, copy_bias_coeff_fields, bias, bias)
RKSE_TEST_C_SIDE(rkse::KalmanCoeffs, float, f, kalman_coeffs, copy_kalman_fields, kkf, kkf_bias)
RKSE_TEST_C_SIDE(rkse::KalmanCoeffs, double, d, kalman_coeffs, copy_kalman_fields, kkf, kkf_bias)
RKSE_TEST_C_SIDE(rkse::PllCoeffs, float, f, pll_coeffs, copy_pll_fields, pll, pll)
RKSE_TEST_C_SIDE(rkse::PllCoeffs, double, d, pll_coeffs, copy_pll_fields, pll, pll)
RKSE_TEST_C_SIDE(rkse::DiffCoeffs, float, f, diff_coeffs, copy_diff_fields, diff, diff)
RKSE_TEST_C_SIDE(rkse::DiffCoeffs, double, d, diff_coeffs, copy_diff_fields, diff, diff)
#undef RKSE_TEST_C_SIDE

// A run of the C side with coefficients cc (converted to the C struct).
template <class Cxx>
auto c_side(const Cxx& cc, bool bias = false) {
  return [c = CSide<Cxx>::from(cc), bias](const auto* r) { CSide<Cxx>::run(&c, r, bias); };
}

template <class C>
auto scalar_design(const C& c, double) {
  return c;
}
template <class C>
auto scalar_design(const C& c, float) {
  return rkse::design::to_float(c);
}

// What the C side returned.
template <class S>
struct Outputs {
  explicit Outputs(int n) : y_off(n), v(n), extra(n), y_um(n), st(n) {}
  std::vector<S> y_off, v, extra;
  std::vector<double> y_um;
  std::vector<std::uint32_t> st;
};

// Runs the C side (`c_run(args)`) and the C++ object `e` over the log, with init at the start
// (y0, v0, b0) and a reset after sample reset_at, and compares every sample bit for bit;
// `extra(e)` is the C side's extra output. Returns the OR of the statuses.
template <class S, class E, class CRun, class Extra, class Init>
std::uint32_t compare(E e, const Log& L, CRun&& c_run, Extra&& extra, Init&& init, bool init_at_start, int reset_at) {
  const int n = static_cast<int>(L.count.size());
  const std::vector<S> a = as<S>(L.a), h = as<S>(L.h);
  Outputs<S> out(n);
  Args<S> args{};
  args.n = n;
  args.count = L.count.data();
  args.a = a.data();
  args.h = h.data();
  args.init_at_start = init_at_start;
  args.y0 = S(2.5);
  args.v0 = S(0.01);
  args.b0 = S(0.03);
  args.reset_at = reset_at;
  args.y_off = out.y_off.data();
  args.v = out.v.data();
  args.extra = out.extra.data();
  args.y_um = out.y_um.data();
  args.st = out.st.data();
  c_run(&args);
  std::uint32_t all = 0;
  const E fresh = e;
  for (int k = 0; k < n; ++k) {
    rkse::Status s;
    if (k == 0 && init_at_start) s = init(e, L.count[0], a[0], args.y0, args.v0, args.b0);
    else if (h[k] == e.coeffs().step_s) s = e.step(L.count[k], a[k]);
    else s = e.step(L.count[k], a[k], h[k]);
    EXPECT_EQ(out.st[k], rkse::bits(s)) << "k = " << k;
    EXPECT_EQ(bits_of(out.y_off[k]), bits_of(e.y_offset_um())) << k;
    EXPECT_EQ(bits_of(out.v[k]), bits_of(e.v_mps())) << k;
    EXPECT_EQ(bits_of(out.y_um[k]), bits_of(e.y_um())) << k;
    EXPECT_EQ(bits_of(out.extra[k]), bits_of(extra(e))) << k;
    EXPECT_TRUE(std::isfinite(out.y_off[k]) && std::isfinite(out.v[k]) && std::isfinite(out.y_um[k])) << k;
    if (::testing::Test::HasFailure()) return all;
    all |= out.st[k];
    if (k == reset_at) e = fresh;  // reset: configured, not initialised
  }
  return all;
}

// Every path the log is meant to exercise was taken.
inline void expect_exercised(std::uint32_t all) {
  EXPECT_NE(all & RKSE_STATUS_NOT_INITIALIZED, 0u);
  EXPECT_NE(all & RKSE_STATUS_REDISCRETIZED, 0u);
  EXPECT_NE(all & RKSE_STATUS_STEP_REJECTED, 0u);
  EXPECT_EQ(all & RKSE_STATUS_INVALID_CONFIG, 0u);
}

}  // namespace rkse::capi_test
