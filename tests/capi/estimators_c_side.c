/* Compiled as C99 (-std=c99 -pedantic): rkse_bias, kkf, kkf_bias, pll and diff through the C API,
 * used from C as firmware would. */
#include "estimators_c_side.h"

#include <string.h>

/* One run of estimator `name` (object rkse_P_name, coefficients c) over r; INIT is its init call
 * after (e, count, a, y0, v0), EXTRA the per-sample extra output. */
#define CTEST_RUN(P, S, name, coeffs, INIT, EXTRA)                                                  \
  void ctest_run_##name##_##P(const rkse_##P##_##coeffs* c, const ctest_run_##P* r) {              \
    rkse_##P##_##name e;                                                                           \
    rkse_##P##_estimate x;                                                                         \
    int k;                                                                                         \
    rkse_##P##_##name##_configure(&e, c);                                                          \
    for (k = 0; k < r->n; ++k) {                                                                   \
      if (k == 0 && r->init_at_start)                                                              \
        r->st[k] = INIT;                                                                           \
      else if (r->h[k] == c->step_s)                                                               \
        r->st[k] = rkse_##P##_##name##_step(&e, r->count[k], r->a[k]);                             \
      else                                                                                         \
        r->st[k] = rkse_##P##_##name##_step_h(&e, r->count[k], r->a[k], r->h[k]);                  \
      rkse_##P##_##name##_get(&e, &x);                                                             \
      r->y_off[k] = x.y_offset_um;                                                                 \
      r->v[k] = x.v_mps;                                                                           \
      r->y_um[k] = x.y_um;                                                                         \
      r->extra[k] = EXTRA;                                                                         \
      if (k == r->reset_at) rkse_##P##_##name##_reset(&e);                                         \
    }                                                                                              \
  }
#define CTEST_INIT4(P, name) rkse_##P##_##name##_init(&e, r->count[0], r->a[0], r->y0, r->v0)
#define CTEST_INIT5(P, name) rkse_##P##_##name##_init(&e, r->count[0], r->a[0], r->y0, r->v0, r->b0)

CTEST_RUN(f, float, bias, bias_coeffs, CTEST_INIT5(f, bias), rkse_f_bias_accel_bias(&e))
CTEST_RUN(d, double, bias, bias_coeffs, CTEST_INIT5(d, bias), rkse_d_bias_accel_bias(&e))
CTEST_RUN(f, float, kkf, kalman_coeffs, CTEST_INIT4(f, kkf), rkse_f_kkf_covariance(&e, 0, 0))
CTEST_RUN(d, double, kkf, kalman_coeffs, CTEST_INIT4(d, kkf), rkse_d_kkf_covariance(&e, 0, 0))
CTEST_RUN(f, float, kkf_bias, kalman_coeffs, CTEST_INIT5(f, kkf_bias), rkse_f_kkf_bias_accel_bias(&e))
CTEST_RUN(d, double, kkf_bias, kalman_coeffs, CTEST_INIT5(d, kkf_bias), rkse_d_kkf_bias_accel_bias(&e))
CTEST_RUN(f, float, pll, pll_coeffs, CTEST_INIT4(f, pll), 0.0f)
CTEST_RUN(d, double, pll, pll_coeffs, CTEST_INIT4(d, pll), 0.0)
CTEST_RUN(f, float, diff, diff_coeffs, CTEST_INIT4(f, diff), 0.0f)
CTEST_RUN(d, double, diff, diff_coeffs, CTEST_INIT4(d, diff), 0.0)

void ctest_sizes(size_t objects[10], size_t coeffs[8]) {
  objects[0] = sizeof(rkse_f_bias);
  objects[1] = sizeof(rkse_f_kkf);
  objects[2] = sizeof(rkse_f_kkf_bias);
  objects[3] = sizeof(rkse_f_pll);
  objects[4] = sizeof(rkse_f_diff);
  objects[5] = sizeof(rkse_d_bias);
  objects[6] = sizeof(rkse_d_kkf);
  objects[7] = sizeof(rkse_d_kkf_bias);
  objects[8] = sizeof(rkse_d_pll);
  objects[9] = sizeof(rkse_d_diff);
  coeffs[0] = sizeof(rkse_f_bias_coeffs);
  coeffs[1] = sizeof(rkse_f_kalman_coeffs);
  coeffs[2] = sizeof(rkse_f_pll_coeffs);
  coeffs[3] = sizeof(rkse_f_diff_coeffs);
  coeffs[4] = sizeof(rkse_d_bias_coeffs);
  coeffs[5] = sizeof(rkse_d_kalman_coeffs);
  coeffs[6] = sizeof(rkse_d_pll_coeffs);
  coeffs[7] = sizeof(rkse_d_diff_coeffs);
}

/* The refusals of one estimator: zeroed, NULL, configured without coefficients, bad
 * coefficients (`broken`: a valid copy with delta_um = -1), then valid again. */
#define CTEST_REFUSALS(name, coeffs, INIT_ARGS)                                                     \
  do {                                                                                             \
    rkse_d_##name e;                                                                               \
    rkse_f_##name f;                                                                               \
    rkse_d_##coeffs broken = *name;                                                                \
    memset(&e, 0, sizeof e);                                                                       \
    memset(&f, 0, sizeof f);                                                                       \
    bad += rkse_d_##name##_step(&e, 1, 0.0) != RKSE_STATUS_INVALID_CONFIG;                         \
    bad += rkse_d_##name##_step_h(&e, 1, 0.0, 1e-4) != RKSE_STATUS_INVALID_CONFIG;                 \
    bad += rkse_d_##name##_init INIT_ARGS != RKSE_STATUS_INVALID_CONFIG;                          \
    bad += rkse_d_##name##_reset(&e) != RKSE_STATUS_INVALID_CONFIG;                                \
    bad += rkse_d_##name##_get(&e, &x) != RKSE_STATUS_INVALID_CONFIG || x.y_um != 0.0 || x.v_mps != 0.0 || \
           x.count != 0 || x.initialized != 0;                                                     \
    bad += rkse_f_##name##_step(&f, 1, 0.0f) != RKSE_STATUS_INVALID_CONFIG;                        \
    bad += rkse_d_##name##_step(NULL, 1, 0.0) != RKSE_STATUS_INVALID_CONFIG;                       \
    bad += rkse_d_##name##_get(NULL, &x) != RKSE_STATUS_INVALID_CONFIG;                            \
    bad += rkse_d_##name##_configure(NULL, name) != RKSE_STATUS_INVALID_CONFIG;                    \
    bad += rkse_d_##name##_configure(&e, NULL) != RKSE_STATUS_INVALID_CONFIG;                      \
    bad += rkse_d_##name##_step(&e, 1, 0.0) != RKSE_STATUS_INVALID_CONFIG; /* constructed, not valid */ \
    bad += rkse_d_##name##_configure(&e, name) != RKSE_STATUS_OK;                                  \
    bad += rkse_d_##name##_get(&e, NULL) != RKSE_STATUS_INVALID_CONFIG;                            \
    broken.delta_um = -1.0;                                                                        \
    bad += rkse_d_##name##_configure(&e, &broken) != RKSE_STATUS_INVALID_CONFIG;                   \
    bad += rkse_d_##name##_step(&e, 1, 0.0) != RKSE_STATUS_INVALID_CONFIG;                         \
    bad += rkse_d_##name##_reset(&e) != RKSE_STATUS_INVALID_CONFIG;                                \
    bad += rkse_d_##name##_configure(&e, name) != RKSE_STATUS_OK;                                  \
    bad += rkse_d_##name##_step(&e, 1, 0.0) != RKSE_STATUS_NOT_INITIALIZED;                        \
  } while (0)

int ctest_estimator_refusals(const rkse_d_bias_coeffs* bias, const rkse_d_kalman_coeffs* kkf,
                             const rkse_d_kalman_coeffs* kkf_bias, const rkse_d_pll_coeffs* pll,
                             const rkse_d_diff_coeffs* diff) {
  int bad = 0;
  rkse_d_estimate x;
  CTEST_REFUSALS(bias, bias_coeffs, (&e, 1, 0.0, 0.0, 0.0, 0.0));
  CTEST_REFUSALS(kkf, kalman_coeffs, (&e, 1, 0.0, 0.0, 0.0));
  CTEST_REFUSALS(kkf_bias, kalman_coeffs, (&e, 1, 0.0, 0.0, 0.0, 0.0));
  CTEST_REFUSALS(pll, pll_coeffs, (&e, 1, 0.0, 0.0, 0.0));
  CTEST_REFUSALS(diff, diff_coeffs, (&e, 1, 0.0, 0.0, 0.0));
  {
    /* getters of an unconfigured object and indices out of range */
    rkse_d_kkf k;
    rkse_d_kkf_bias kb;
    rkse_d_bias b;
    memset(&k, 0, sizeof k);
    memset(&kb, 0, sizeof kb);
    memset(&b, 0, sizeof b);
    bad += rkse_d_kkf_covariance(&k, 0, 0) != 0.0 || rkse_d_kkf_bias_accel_bias(&kb) != 0.0;
    bad += rkse_d_bias_accel_bias(&b) != 0.0 || rkse_d_bias_accel_bias(NULL) != 0.0;
    bad += rkse_d_kkf_configure(&k, kkf) != RKSE_STATUS_OK || rkse_d_kkf_bias_configure(&kb, kkf_bias) != RKSE_STATUS_OK;
    bad += rkse_d_kkf_covariance(&k, 2, 2) != 0.0 || rkse_d_kkf_covariance(&k, -1, 0) != 0.0;
    bad += rkse_d_kkf_bias_init(&kb, 1, 0.0, 0.0, 0.0, 0.0) != RKSE_STATUS_OK;
    bad += rkse_d_kkf_bias_covariance(&kb, 3, 0) != 0.0 || rkse_d_kkf_bias_covariance(&kb, 0, 0) != kkf_bias->p0[0][0];
  }
  return bad;
}
