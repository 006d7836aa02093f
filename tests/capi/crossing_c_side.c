/* Compiled as C99 (-std=c99 -pedantic): the crossing-time estimator and the edge steps of the C API
 * used from C as firmware would. */
#include "crossing_c_side.h"

#include <string.h>

size_t ctest_sizeof_f_crossing(void) { return sizeof(rkse_f_crossing); }
size_t ctest_sizeof_d_crossing(void) { return sizeof(rkse_d_crossing); }
size_t ctest_sizeof_f_crossing_coeffs(void) { return sizeof(rkse_f_crossing_coeffs); }
size_t ctest_sizeof_d_crossing_coeffs(void) { return sizeof(rkse_d_crossing_coeffs); }

#define CTEST_CROSSING_RUNS(P, S)                                                                                \
  void ctest_run_crossing_##P(const rkse_##P##_crossing_coeffs* c, int use_edge, int n, const int64_t* count,    \
                              const S* a, const S* age, const S* h, S* y_off, S* v, double* y_um, S* p_yy,        \
                              uint32_t* st) {                                                                     \
    rkse_##P##_crossing e;                                                                                        \
    rkse_##P##_estimate x;                                                                                        \
    int k;                                                                                                        \
    rkse_##P##_crossing_configure(&e, c);                                                                         \
    for (k = 0; k < n; ++k) {                                                                                     \
      const int nominal = h[k] == c->step_s;                                                                      \
      if (use_edge)                                                                                               \
        st[k] = nominal ? rkse_##P##_crossing_step_edge(&e, count[k], a[k], age[k])                               \
                        : rkse_##P##_crossing_step_edge_h(&e, count[k], a[k], age[k], h[k]);                      \
      else                                                                                                        \
        st[k] = nominal ? rkse_##P##_crossing_step(&e, count[k], a[k]) : rkse_##P##_crossing_step_h(&e, count[k], a[k], h[k]); \
      rkse_##P##_crossing_get(&e, &x);                                                                            \
      y_off[k] = x.y_offset_um;                                                                                   \
      v[k] = x.v_mps;                                                                                             \
      y_um[k] = x.y_um;                                                                                           \
      p_yy[k] = rkse_##P##_crossing_covariance(&e, 0);                                                            \
    }                                                                                                             \
  }                                                                                                               \
  void ctest_run_estimator_edge_##P(const rkse_##P##_estimator_coeffs* c, uint8_t mode, int n, const int64_t* count, \
                                    const S* u, const S* age, const S* h, double* y_um, S* v, uint32_t* st) {     \
    rkse_##P##_estimator e;                                                                                       \
    rkse_##P##_estimate x;                                                                                        \
    int k;                                                                                                        \
    rkse_##P##_estimator_configure(&e, c, mode);                                                                  \
    for (k = 0; k < n; ++k) {                                                                                     \
      st[k] = h[k] == c->step_s ? rkse_##P##_estimator_step_edge(&e, count[k], u[k], age[k])                      \
                                : rkse_##P##_estimator_step_edge_h(&e, count[k], u[k], age[k], h[k]);             \
      rkse_##P##_estimator_get(&e, &x);                                                                           \
      y_um[k] = x.y_um;                                                                                           \
      v[k] = x.v_mps;                                                                                             \
    }                                                                                                             \
  }

CTEST_CROSSING_RUNS(f, float)
CTEST_CROSSING_RUNS(d, double)

int ctest_crossing_refusals(const rkse_d_crossing_coeffs* c) {
  int bad = 0;
  rkse_d_crossing e;
  rkse_f_crossing f;
  rkse_d_estimate x;
  rkse_d_crossing_coeffs broken = *c;
  memset(&e, 0, sizeof e); /* zeroed memory, as in .bss: not a configured object */
  memset(&f, 0, sizeof f);
  bad += rkse_d_crossing_step(&e, 1, 0.0) != RKSE_STATUS_INVALID_CONFIG;
  bad += rkse_d_crossing_step_edge(&e, 1, 0.0, 1e-6) != RKSE_STATUS_INVALID_CONFIG;
  bad += rkse_d_crossing_init(&e, 1, 0.0, 0.0, 0.0) != RKSE_STATUS_INVALID_CONFIG;
  bad += rkse_d_crossing_reset(&e) != RKSE_STATUS_INVALID_CONFIG;
  bad += rkse_d_crossing_get(&e, &x) != RKSE_STATUS_INVALID_CONFIG || x.y_um != 0.0 || x.initialized != 0;
  bad += rkse_d_crossing_covariance(&e, 0) != 0.0;
  bad += rkse_f_crossing_step_h(&f, 1, 0.0f, 1e-4f) != RKSE_STATUS_INVALID_CONFIG;
  bad += rkse_d_crossing_step(NULL, 1, 0.0) != RKSE_STATUS_INVALID_CONFIG;
  bad += rkse_d_crossing_configure(NULL, c) != RKSE_STATUS_INVALID_CONFIG;
  bad += rkse_d_crossing_configure(&e, NULL) != RKSE_STATUS_INVALID_CONFIG;
  bad += rkse_d_crossing_step(&e, 1, 0.0) != RKSE_STATUS_INVALID_CONFIG; /* constructed, not valid */
  bad += rkse_d_crossing_get(&e, NULL) != RKSE_STATUS_INVALID_CONFIG;
  broken.delta_um = -1.0;
  bad += rkse_d_crossing_configure(&e, &broken) != RKSE_STATUS_INVALID_CONFIG;
  bad += rkse_d_crossing_step(&e, 1, 0.0) != RKSE_STATUS_INVALID_CONFIG;
  broken = *c;
  broken.input_hold = 9u; /* not a hold the core knows */
  bad += rkse_d_crossing_configure(&e, &broken) != RKSE_STATUS_INVALID_CONFIG;
  bad += rkse_d_crossing_configure(&e, c) != RKSE_STATUS_OK;
  bad += rkse_d_crossing_covariance(&e, 3) != 0.0 || rkse_d_crossing_covariance(&e, -1) != 0.0;
  return bad;
}
