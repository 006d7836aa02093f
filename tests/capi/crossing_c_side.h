/* The C side of the crossing-time and edge-timestamp C API tests (crossing_c_side.c, C99): runs
 * the C API over given samples and returns what it produced, for crossing_capi_test.cpp to
 * compare with the C++ core. */
#ifndef RKSE_CROSSING_C_SIDE_H
#define RKSE_CROSSING_C_SIDE_H
#include <stddef.h>
#include <stdint.h>

#include "rkse/rkse.h"

#ifdef __cplusplus
extern "C" {
#endif

size_t ctest_sizeof_f_crossing(void);
size_t ctest_sizeof_d_crossing(void);
size_t ctest_sizeof_f_crossing_coeffs(void);
size_t ctest_sizeof_d_crossing_coeffs(void);

/* n samples: count, a_m, the edge age (RKSE_NO_EDGE for none) and the period h (the nominal one
 * is passed through *_step_edge, others through *_step_edge_h); outputs per sample. With
 * use_edge = 0 the plain *_step / *_step_h calls are used and age is ignored. */
void ctest_run_crossing_f(const rkse_f_crossing_coeffs* c, int use_edge, int n, const int64_t* count, const float* a,
                          const float* age, const float* h, float* y_off, float* v, double* y_um, float* p_yy,
                          uint32_t* st);
void ctest_run_crossing_d(const rkse_d_crossing_coeffs* c, int use_edge, int n, const int64_t* count, const double* a,
                          const double* age, const double* h, double* y_off, double* v, double* y_um, double* p_yy,
                          uint32_t* st);
void ctest_run_estimator_edge_f(const rkse_f_estimator_coeffs* c, uint8_t mode, int n, const int64_t* count, const float* u,
                                const float* age, const float* h, double* y_um, float* v, uint32_t* st);
void ctest_run_estimator_edge_d(const rkse_d_estimator_coeffs* c, uint8_t mode, int n, const int64_t* count,
                                const double* u, const double* age, const double* h, double* y_um, double* v,
                                uint32_t* st);

/* Unconfigured, NULL and bad coefficients: every crossing call refuses with
 * RKSE_STATUS_INVALID_CONFIG and getters return 0. Returns the number of violations; c must be
 * valid coefficients (a copy with a bad field is refused). */
int ctest_crossing_refusals(const rkse_d_crossing_coeffs* c);

#ifdef __cplusplus
}
#endif
#endif
