/* Compiled as C99 (-std=c99 -pedantic): the servo with each estimator through the C API. */
#include "servo_c_side.h"

#include <string.h>

/* The edge steps exist for the servo (kinematic) and servo_crossing only: the others run plain. */
#define CTEST_STEP_EDGE_servo(P, e, k) rkse_##P##_servo_step_edge(e, count[k], age[k], a[k], r[k])
#define CTEST_ESTEP_EDGE_servo(P, e, k) rkse_##P##_servo_estimator_step_edge(e, count[k], age[k], a[k])
#define CTEST_STEP_EDGE_servo_crossing(P, e, k) rkse_##P##_servo_crossing_step_edge(e, count[k], age[k], a[k], r[k])
#define CTEST_ESTEP_EDGE_servo_crossing(P, e, k) rkse_##P##_servo_crossing_estimator_step_edge(e, count[k], age[k], a[k])

#define CTEST_SERVO_RUN(P, S, name, coeffs, STEP_EDGE, ESTEP_EDGE)                                       \
  void ctest_servo_run_##name##_##P(const rkse_##P##_##coeffs* c, int edge, int n, const int64_t* count, const S* age, \
                              const S* a, const S* r, S* u, S* u_d, double* y_um, uint32_t* st) {        \
    rkse_##P##_##name s;                                                                                \
    rkse_##P##_estimate x;                                                                              \
    int k;                                                                                              \
    rkse_##P##_##name##_configure(&s, c);                                                               \
    for (k = 0; k < n; ++k) {                                                                           \
      const int controller = k % c->estimator_ratio == c->estimator_ratio - 1;                          \
      if (edge)                                                                                         \
        st[k] = controller ? STEP_EDGE(P, &s, k) : ESTEP_EDGE(P, &s, k);                                \
      else                                                                                              \
        st[k] = controller ? rkse_##P##_##name##_step(&s, count[k], a[k], r[k])                         \
                           : rkse_##P##_##name##_estimator_step(&s, count[k], a[k]);                    \
      rkse_##P##_##name##_estimate(&s, &x);                                                             \
      u[k] = rkse_##P##_##name##_u(&s);                                                                 \
      u_d[k] = rkse_##P##_##name##_u_d(&s);                                                             \
      y_um[k] = x.y_um;                                                                                 \
    }                                                                                                   \
  }
/* Estimators without edge times: `edge` is not used (the step is the plain one). */
#define CTEST_NO_EDGE(P, e, k) ((void)age, RKSE_STATUS_INVALID_CONFIG)
#define CTEST_SERVO_RUN_PLAIN(P, S, name, coeffs) CTEST_SERVO_RUN(P, S, name, coeffs, CTEST_NO_EDGE, CTEST_NO_EDGE)
#define CTEST_SERVO_RUNS(P, S)                                                                          \
  CTEST_SERVO_RUN(P, S, servo, servo_coeffs, CTEST_STEP_EDGE_servo, CTEST_ESTEP_EDGE_servo)             \
  CTEST_SERVO_RUN(P, S, servo_crossing, servo_crossing_coeffs, CTEST_STEP_EDGE_servo_crossing,          \
                  CTEST_ESTEP_EDGE_servo_crossing)                                                      \
  CTEST_SERVO_RUN_PLAIN(P, S, servo_bias, servo_bias_coeffs)                                            \
  CTEST_SERVO_RUN_PLAIN(P, S, servo_kkf, servo_kalman_coeffs)                                           \
  CTEST_SERVO_RUN_PLAIN(P, S, servo_kkf_bias, servo_kalman_coeffs)                                      \
  CTEST_SERVO_RUN_PLAIN(P, S, servo_pll, servo_pll_coeffs)                                              \
  CTEST_SERVO_RUN_PLAIN(P, S, servo_diff, servo_diff_coeffs)
CTEST_SERVO_RUNS(f, float)
CTEST_SERVO_RUNS(d, double)

int ctest_servo_refusals(const rkse_d_servo_pll_coeffs* c) {
  int bad = 0;
  rkse_d_servo_pll s;
  rkse_f_servo_kkf_bias f;
  rkse_d_servo_crossing x;
  rkse_d_estimate e;
  rkse_d_servo_pll_coeffs broken = *c;
  memset(&s, 0, sizeof s); /* zeroed memory, as in .bss: not a configured object */
  memset(&f, 0, sizeof f);
  memset(&x, 0, sizeof x);
  bad += rkse_d_servo_pll_step(&s, 1, 0.0, 0.0) != RKSE_STATUS_INVALID_CONFIG;
  bad += rkse_d_servo_pll_estimator_step(&s, 1, 0.0) != RKSE_STATUS_INVALID_CONFIG;
  bad += rkse_d_servo_pll_reset(&s) != RKSE_STATUS_INVALID_CONFIG;
  bad += rkse_d_servo_pll_u(&s) != 0.0 || rkse_d_servo_pll_u_c(&s) != 0.0 || rkse_d_servo_pll_u_d(&s) != 0.0;
  bad += rkse_d_servo_pll_estimate(&s, &e) != RKSE_STATUS_INVALID_CONFIG || e.y_um != 0.0 || e.initialized != 0;
  bad += rkse_f_servo_kkf_bias_step(&f, 1, 0.0f, 0.0f) != RKSE_STATUS_INVALID_CONFIG;
  bad += rkse_d_servo_crossing_step_edge(&x, 1, 1e-6, 0.0, 0.0) != RKSE_STATUS_INVALID_CONFIG;
  bad += rkse_d_servo_crossing_estimator_step_edge(NULL, 1, 1e-6, 0.0) != RKSE_STATUS_INVALID_CONFIG;
  bad += rkse_d_servo_pll_configure(NULL, c) != RKSE_STATUS_INVALID_CONFIG;
  bad += rkse_d_servo_pll_configure(&s, NULL) != RKSE_STATUS_INVALID_CONFIG;
  bad += rkse_d_servo_pll_step(&s, 1, 0.0, 0.0) != RKSE_STATUS_INVALID_CONFIG; /* constructed, not valid */
  broken.estimator_input = RKSE_INPUT_CONTROL; /* the model-based SSE only */
  bad += rkse_d_servo_pll_configure(&s, &broken) != RKSE_STATUS_INVALID_CONFIG;
  broken = *c;
  broken.estimator.kp_per_s = -1.0;
  bad += rkse_d_servo_pll_configure(&s, &broken) != RKSE_STATUS_INVALID_CONFIG;
  bad += rkse_d_servo_pll_configure(&s, c) != RKSE_STATUS_OK;
  bad += rkse_d_servo_pll_estimate(&s, NULL) != RKSE_STATUS_INVALID_CONFIG;
  bad += (rkse_d_servo_pll_step(&s, 1, 0.0, 0.0) & RKSE_STATUS_NOT_INITIALIZED) == 0;
  return bad;
}
