/* The coefficients written by `rkse design --emit-c --estimator NAME` (tests/capi/CMakeLists.txt,
 * RKSE_EMIT_CASES), as C99 code that includes the headers sees them (emitted_c_side.c). */
#ifndef RKSE_EMITTED_C_SIDE_H
#define RKSE_EMITTED_C_SIDE_H
#include <stdint.h>

#include "rkse/rkse.h"

#ifdef __cplusplus
extern "C" {
#endif

/* CTEST_EMITTED(X): X(case, object, coefficient struct) for every case. */
#define CTEST_EMITTED(X)                          \
  X(rkse, estimator, estimator_coeffs)            \
  X(rkse_paper, estimator, estimator_coeffs)      \
  X(sse_paper, estimator, estimator_coeffs)       \
  X(rkse_edge, estimator, estimator_coeffs)       \
  X(rkse_guard, estimator, estimator_coeffs)      \
  X(rkse_ct, crossing, crossing_coeffs)           \
  X(rkse_ct_edge, crossing, crossing_coeffs)      \
  X(rkse_bias, bias, bias_coeffs)                 \
  X(kkf, kkf, kalman_coeffs)                      \
  X(kkf_tv, kkf, kalman_coeffs)                   \
  X(kkf_bias, kkf_bias, kalman_coeffs)            \
  X(pll, pll, pll_coeffs)                         \
  X(diff, diff, diff_coeffs)

/* ctest_emitted_<case>_f() / _d(): the case's emitted coefficients. */
#define CTEST_EMITTED_DECL(name, obj, coeffs)            \
  const rkse_f_##coeffs* ctest_emitted_##name##_f(void); \
  const rkse_d_##coeffs* ctest_emitted_##name##_d(void);
CTEST_EMITTED(CTEST_EMITTED_DECL)
#undef CTEST_EMITTED_DECL

/* The reset modes the kinematic cases' headers define (<NAME>_RESET_MODE), float then double:
 * rkse, rkse_paper, sse_paper, rkse_edge, rkse_guard. */
void ctest_emitted_modes(uint8_t modes[10]);
/* The guard emitted beside rkse_guard's estimator. */
const rkse_f_guard_config* ctest_emitted_guard_f(void);
const rkse_d_guard_config* ctest_emitted_guard_d(void);

#ifdef __cplusplus
}
#endif
#endif
