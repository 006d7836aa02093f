/* The C side of the servo variants' C API tests (servo_c_side.c, C99): the composed servo with each
 * estimator over given samples, for servo_capi_test.cpp to compare with rkse::Servo<S, Est>. */
#ifndef RKSE_SERVO_C_SIDE_H
#define RKSE_SERVO_C_SIDE_H
#include <stdint.h>

#include "rkse/rkse.h"

#ifdef __cplusplus
extern "C" {
#endif

/* n estimator ticks: count, its edge age (used by the edge steps when `edge`), a_m and y_r; the
 * controller runs on the ticks k % ratio == ratio - 1 (*_step), the others are *_estimator_step;
 * per tick the status, u, u_d and y_hat. */
#define CTEST_SERVO_RUN_DECL(P, S, name, coeffs)                                                          \
  void ctest_servo_run_##name##_##P(const rkse_##P##_##coeffs* c, int edge, int n, const int64_t* count, const S* age, \
                              const S* a, const S* r, S* u, S* u_d, double* y_um, uint32_t* st);
#define CTEST_SERVOS(X, P, S)                                \
  X(P, S, servo, servo_coeffs)                               \
  X(P, S, servo_crossing, servo_crossing_coeffs)             \
  X(P, S, servo_bias, servo_bias_coeffs)                     \
  X(P, S, servo_kkf, servo_kalman_coeffs)                    \
  X(P, S, servo_kkf_bias, servo_kalman_coeffs)               \
  X(P, S, servo_pll, servo_pll_coeffs)                       \
  X(P, S, servo_diff, servo_diff_coeffs)
CTEST_SERVOS(CTEST_SERVO_RUN_DECL, f, float)
CTEST_SERVOS(CTEST_SERVO_RUN_DECL, d, double)

/* NULL, unconfigured and bad coefficients: every call of the servo variants refuses. c must be
 * valid pll-servo coefficients. Returns the number of violations. */
int ctest_servo_refusals(const rkse_d_servo_pll_coeffs* c);

#ifdef __cplusplus
}
#endif
#endif
