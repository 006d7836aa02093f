/* The C side of the C API tests of rkse_bias, kkf, kkf_bias, pll and diff (estimators_c_side.c,
 * C99): runs each estimator of the C API over given samples and returns what it produced, for
 * estimators_capi_test.cpp to compare with the C++ core. */
#ifndef RKSE_ESTIMATORS_C_SIDE_H
#define RKSE_ESTIMATORS_C_SIDE_H
#include <stddef.h>
#include <stdint.h>

#include "rkse/rkse.h"

#ifdef __cplusplus
extern "C" {
#endif

/* n samples: count, a_m and the period h (the nominal one, c->step_s, through *_step, any other
 * through *_step_h); per sample the status, the estimate (*_get) and `extra`: the bias estimate
 * (bias, kkf_bias), P[0][0] (kkf) or 0 (pll, diff). With init_at_start the first sample is
 * *_init(count[0], a[0], y0, v0 [, b0]) instead of a step (its status in st[0]). After sample
 * `reset_at` (-1: never) the object is *_reset. */
#define CTEST_RUN_ARGS(P, S) \
  typedef struct ctest_run_##P {  \
    int n;                        \
    const int64_t* count;         \
    const S* a;                   \
    const S* h;                   \
    int init_at_start;            \
    S y0, v0, b0;                 \
    int reset_at;                 \
    S *y_off, *v, *extra;         \
    double* y_um;                 \
    uint32_t* st;                 \
  } ctest_run_##P;
CTEST_RUN_ARGS(f, float)
CTEST_RUN_ARGS(d, double)

void ctest_run_bias_f(const rkse_f_bias_coeffs* c, const ctest_run_f* r);
void ctest_run_bias_d(const rkse_d_bias_coeffs* c, const ctest_run_d* r);
void ctest_run_kkf_f(const rkse_f_kalman_coeffs* c, const ctest_run_f* r);
void ctest_run_kkf_d(const rkse_d_kalman_coeffs* c, const ctest_run_d* r);
void ctest_run_kkf_bias_f(const rkse_f_kalman_coeffs* c, const ctest_run_f* r);
void ctest_run_kkf_bias_d(const rkse_d_kalman_coeffs* c, const ctest_run_d* r);
void ctest_run_pll_f(const rkse_f_pll_coeffs* c, const ctest_run_f* r);
void ctest_run_pll_d(const rkse_d_pll_coeffs* c, const ctest_run_d* r);
void ctest_run_diff_f(const rkse_f_diff_coeffs* c, const ctest_run_f* r);
void ctest_run_diff_d(const rkse_d_diff_coeffs* c, const ctest_run_d* r);

/* sizeof of the objects and coefficient structs as C sees them, in the order bias, kkf,
 * kkf_bias, pll, diff (objects) and bias, kalman, pll, diff (coefficients); float then double. */
void ctest_sizes(size_t objects[10], size_t coeffs[8]);

/* Unconfigured (zeroed, as in .bss), NULL and bad coefficients: every call of the five
 * estimators refuses with RKSE_STATUS_INVALID_CONFIG and getters return 0. Returns the number of
 * violations; the coefficients must be valid (a copy with a bad field is refused). */
int ctest_estimator_refusals(const rkse_d_bias_coeffs* bias, const rkse_d_kalman_coeffs* kkf,
                             const rkse_d_kalman_coeffs* kkf_bias, const rkse_d_pll_coeffs* pll,
                             const rkse_d_diff_coeffs* diff);

#ifdef __cplusplus
}
#endif
#endif
