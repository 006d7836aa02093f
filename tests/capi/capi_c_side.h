/* The C side of the C API tests: functions compiled as C99 (capi_c_side.c) that drive the C API
 * and return what it produced, for capi_test.cpp to compare with the C++ core. */
#ifndef RKSE_CAPI_C_SIDE_H
#define RKSE_CAPI_C_SIDE_H
#include <stddef.h>
#include <stdint.h>

#include "rkse/rkse.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The coefficients of the emitted headers (tests/capi/gen_headers). */
const rkse_f_servo_coeffs* ctest_coeffs_a_f(void);
const rkse_d_servo_coeffs* ctest_coeffs_a_d(void);
const rkse_f_servo_coeffs* ctest_coeffs_b_f(void);
const rkse_d_servo_coeffs* ctest_coeffs_b_d(void);
/* The guard emitted with design a (rkse::design::design_guard for its estimator). */
const rkse_f_guard_config* ctest_guard_a_f(void);
const rkse_d_guard_config* ctest_guard_a_d(void);
/* ... and of `rkse design --emit-c --stage` on tests/capi/stage_{a,b}.toml, scenarios/stage_example.toml. */
const rkse_f_servo_coeffs* ctest_coeffs_stage_a_f(void);
const rkse_d_servo_coeffs* ctest_coeffs_stage_a_d(void);
const rkse_f_servo_coeffs* ctest_coeffs_stage_b_f(void);
const rkse_d_servo_coeffs* ctest_coeffs_stage_b_d(void);
const rkse_f_servo_coeffs* ctest_coeffs_stage_example_f(void);
const rkse_d_servo_coeffs* ctest_coeffs_stage_example_d(void);
/* The guard emitted beside stage a (`--stage tests/capi/stage_a.toml --guard ...`). */
const rkse_f_guard_config* ctest_guard_stage_a_f(void);
const rkse_d_guard_config* ctest_guard_stage_a_d(void);

/* sizeof of the C objects as C sees them. */
size_t ctest_sizeof_f_servo(void);
size_t ctest_sizeof_d_servo(void);
size_t ctest_sizeof_f_servo_coeffs(void);

/* Runs over n samples; outputs per sample. */
void ctest_run_estimator_f(const rkse_f_estimator_coeffs* c, uint8_t mode, int n, const int64_t* count, const float* u,
                           float* y_off, float* v, double* y_um, uint32_t* st);
void ctest_run_estimator_d(const rkse_d_estimator_coeffs* c, uint8_t mode, int n, const int64_t* count, const double* u,
                           double* y_off, double* v, double* y_um, uint32_t* st);
void ctest_run_guard_f(const rkse_f_estimator_coeffs* c, const rkse_f_guard_config* g, int n, const int64_t* count,
                       const float* a, double* y_um, float* a_enc, uint32_t* st);
void ctest_run_guard_d(const rkse_d_estimator_coeffs* c, const rkse_d_guard_config* g, int n, const int64_t* count,
                       const double* a, double* y_um, double* a_enc, uint32_t* st);
void ctest_run_accel_dob_f(const rkse_f_accel_dob_coeffs* c, int n, const float* a, const float* u_prev, float* u_d, uint32_t* st);
void ctest_run_accel_dob_d(const rkse_d_accel_dob_coeffs* c, int n, const double* a, const double* u_prev, double* u_d, uint32_t* st);
void ctest_run_position_dob_f(const rkse_f_position_dob_coeffs* c, int n, const int64_t* count, const float* u_prev, float* d_hat,
                              uint32_t* st);
void ctest_run_position_dob_d(const rkse_d_position_dob_coeffs* c, int n, const int64_t* count, const double* u_prev,
                              double* d_hat, uint32_t* st);
void ctest_run_imp_f(const rkse_f_imp_coeffs* c, int n, const float* y, const float* v, const float* r, const float* u_other,
                     float* u_c, uint32_t* st);
void ctest_run_imp_d(const rkse_d_imp_coeffs* c, int n, const double* y, const double* v, const double* r,
                     const double* u_other, double* u_c, uint32_t* st);
/* Servo: estimator_step on the ratio-1 ticks that are not controller ticks (k % ratio != ratio - 1). */
void ctest_run_servo_f(const rkse_f_servo_coeffs* c, int n, const int64_t* count, const float* a, const float* r, float* u,
                       float* u_d, double* y_um, uint32_t* st);
void ctest_run_servo_d(const rkse_d_servo_coeffs* c, int n, const int64_t* count, const double* a, const double* r, double* u,
                       double* u_d, double* y_um, uint32_t* st);

/* Objects never configured, or NULL: every call must refuse with RKSE_STATUS_INVALID_CONFIG and
 * getters return 0. Returns the number of violations. */
int ctest_unconfigured(void);
/* rkse_unwrap_counter16/32 over long random walks against the true 64-bit count. Returns the
 * number of mismatches; *wraps counts the hardware counter wrap-arounds seen (both directions). */
int ctest_unwrap(int64_t* wraps16, int64_t* wraps32);

#ifdef __cplusplus
}
#endif
#endif
