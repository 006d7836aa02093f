/* Compiled as C99 (-std=c99 -pedantic): the C API used from C exactly as firmware would. */
#include "capi_c_side.h"

#include <string.h>

#include "rkse_ctest_a_d.h"
#include "rkse_ctest_a_f.h"
#include "rkse_ctest_b_d.h"
#include "rkse_ctest_b_f.h"
#include "rkse_ctest_stage_a_d.h"
#include "rkse_ctest_stage_a_f.h"
#include "rkse_ctest_stage_b_d.h"
#include "rkse_ctest_stage_b_f.h"
#include "rkse_ctest_stage_example_d.h"
#include "rkse_ctest_stage_example_f.h"

const rkse_f_servo_coeffs* ctest_coeffs_a_f(void) { return &rkse_ctest_a_f_servo; }
const rkse_d_servo_coeffs* ctest_coeffs_a_d(void) { return &rkse_ctest_a_d_servo; }
const rkse_f_servo_coeffs* ctest_coeffs_b_f(void) { return &rkse_ctest_b_f_servo; }
const rkse_d_servo_coeffs* ctest_coeffs_b_d(void) { return &rkse_ctest_b_d_servo; }
const rkse_f_guard_config* ctest_guard_a_f(void) { return &rkse_ctest_a_f_guard; }
const rkse_d_guard_config* ctest_guard_a_d(void) { return &rkse_ctest_a_d_guard; }
const rkse_f_servo_coeffs* ctest_coeffs_stage_a_f(void) { return &rkse_ctest_stage_a_f_servo; }
const rkse_d_servo_coeffs* ctest_coeffs_stage_a_d(void) { return &rkse_ctest_stage_a_d_servo; }
const rkse_f_servo_coeffs* ctest_coeffs_stage_b_f(void) { return &rkse_ctest_stage_b_f_servo; }
const rkse_d_servo_coeffs* ctest_coeffs_stage_b_d(void) { return &rkse_ctest_stage_b_d_servo; }
const rkse_f_servo_coeffs* ctest_coeffs_stage_example_f(void) { return &rkse_ctest_stage_example_f_servo; }
const rkse_d_servo_coeffs* ctest_coeffs_stage_example_d(void) { return &rkse_ctest_stage_example_d_servo; }
const rkse_f_guard_config* ctest_guard_stage_a_f(void) { return &rkse_ctest_stage_a_f_guard; }
const rkse_d_guard_config* ctest_guard_stage_a_d(void) { return &rkse_ctest_stage_a_d_guard; }

size_t ctest_sizeof_f_servo(void) { return sizeof(rkse_f_servo); }
size_t ctest_sizeof_d_servo(void) { return sizeof(rkse_d_servo); }
size_t ctest_sizeof_f_servo_coeffs(void) { return sizeof(rkse_f_servo_coeffs); }

#define CTEST_RUNS(P, S)                                                                                         \
  void ctest_run_estimator_##P(const rkse_##P##_estimator_coeffs* c, uint8_t mode, int n, const int64_t* count,  \
                               const S* u, S* y_off, S* v, double* y_um, uint32_t* st) {                         \
    rkse_##P##_estimator e;                                                                                      \
    rkse_##P##_estimate x;                                                                                       \
    int k;                                                                                                       \
    rkse_##P##_estimator_configure(&e, c, mode);                                                                 \
    for (k = 0; k < n; ++k) {                                                                                    \
      st[k] = rkse_##P##_estimator_step(&e, count[k], u[k]);                                                     \
      rkse_##P##_estimator_get(&e, &x);                                                                          \
      y_off[k] = x.y_offset_um;                                                                                  \
      v[k] = x.v_mps;                                                                                            \
      y_um[k] = x.y_um;                                                                                          \
    }                                                                                                            \
  }                                                                                                              \
  void ctest_run_guard_##P(const rkse_##P##_estimator_coeffs* c, const rkse_##P##_guard_config* g, int n,         \
                           const int64_t* count, const S* a, double* y_um, S* a_enc, uint32_t* st) {             \
    rkse_##P##_guard e;                                                                                          \
    rkse_##P##_estimate x;                                                                                       \
    int k;                                                                                                       \
    rkse_##P##_guard_configure(&e, c, RKSE_RESET, g);                                                            \
    for (k = 0; k < n; ++k) {                                                                                    \
      st[k] = rkse_##P##_guard_step(&e, count[k], a[k]);                                                         \
      rkse_##P##_guard_get(&e, &x);                                                                              \
      y_um[k] = x.y_um;                                                                                          \
      a_enc[k] = rkse_##P##_guard_encoder_accel(&e);                                                             \
    }                                                                                                            \
  }                                                                                                              \
  void ctest_run_accel_dob_##P(const rkse_##P##_accel_dob_coeffs* c, int n, const S* a, const S* u_prev, S* u_d, \
                               uint32_t* st) {                                                                   \
    rkse_##P##_accel_dob d;                                                                                      \
    int k;                                                                                                       \
    rkse_##P##_accel_dob_configure(&d, c);                                                                       \
    for (k = 0; k < n; ++k) {                                                                                    \
      st[k] = rkse_##P##_accel_dob_step(&d, a[k], u_prev[k]);                                                    \
      u_d[k] = rkse_##P##_accel_dob_u_d(&d);                                                                     \
    }                                                                                                            \
  }                                                                                                              \
  void ctest_run_position_dob_##P(const rkse_##P##_position_dob_coeffs* c, int n, const int64_t* count,          \
                                  const S* u_prev, S* d_hat, uint32_t* st) {                                     \
    rkse_##P##_position_dob d;                                                                                   \
    int k;                                                                                                       \
    rkse_##P##_position_dob_configure(&d, c);                                                                    \
    for (k = 0; k < n; ++k) {                                                                                    \
      st[k] = rkse_##P##_position_dob_step(&d, count[k], u_prev[k]);                                             \
      d_hat[k] = rkse_##P##_position_dob_d_hat(&d);                                                              \
    }                                                                                                            \
  }                                                                                                              \
  void ctest_run_imp_##P(const rkse_##P##_imp_coeffs* c, int n, const S* y, const S* v, const S* r,              \
                         const S* u_other, S* u_c, uint32_t* st) {                                               \
    rkse_##P##_imp m;                                                                                            \
    int k;                                                                                                       \
    rkse_##P##_imp_configure(&m, c);                                                                             \
    for (k = 0; k < n; ++k) {                                                                                    \
      st[k] = rkse_##P##_imp_step(&m, y[k], v[k], r[k], u_other[k]);                                             \
      u_c[k] = rkse_##P##_imp_u_c(&m);                                                                           \
    }                                                                                                            \
  }                                                                                                              \
  void ctest_run_servo_##P(const rkse_##P##_servo_coeffs* c, int n, const int64_t* count, const S* a,            \
                           const S* r, S* u, S* u_d, double* y_um, uint32_t* st) {                               \
    /* A copy made with memcpy keeps working: the objects hold no pointers. */                                   \
    rkse_##P##_servo s, copy;                                                                                    \
    rkse_##P##_estimate x;                                                                                       \
    int k;                                                                                                       \
    const int ratio = c->estimator_ratio;                                                                        \
    rkse_##P##_servo_configure(&s, c);                                                                           \
    memcpy(&copy, &s, sizeof copy);                                                                              \
    for (k = 0; k < n; ++k) {                                                                                    \
      if (k % ratio != ratio - 1) {                                                                              \
        st[k] = rkse_##P##_servo_estimator_step(&copy, count[k], a[k]);                                          \
      } else {                                                                                                   \
        st[k] = rkse_##P##_servo_step(&copy, count[k], a[k], r[k]);                                              \
      }                                                                                                          \
      u[k] = rkse_##P##_servo_u(&copy);                                                                          \
      u_d[k] = rkse_##P##_servo_u_d(&copy);                                                                      \
      rkse_##P##_servo_estimate(&copy, &x);                                                                      \
      y_um[k] = x.y_um;                                                                                          \
    }                                                                                                            \
  }

CTEST_RUNS(f, float)
CTEST_RUNS(d, double)

int ctest_unconfigured(void) {
  int bad = 0;
  rkse_f_servo s;
  rkse_d_estimator e;
  rkse_f_accel_dob d;
  rkse_d_imp m;
  rkse_f_estimate x;
  memset(&s, 0, sizeof s); /* zeroed memory, as in .bss: not a configured object */
  memset(&e, 0, sizeof e);
  memset(&d, 0, sizeof d);
  memset(&m, 0, sizeof m);
  bad += rkse_f_servo_step(&s, 1, 0.0f, 0.0f) != RKSE_STATUS_INVALID_CONFIG;
  bad += rkse_f_servo_estimator_step(&s, 1, 0.0f) != RKSE_STATUS_INVALID_CONFIG;
  bad += rkse_f_servo_reset(&s) != RKSE_STATUS_INVALID_CONFIG;
  bad += rkse_f_servo_u(&s) != 0.0f;
  bad += rkse_f_servo_estimate(&s, &x) != RKSE_STATUS_INVALID_CONFIG || x.y_um != 0.0 || x.initialized != 0;
  bad += rkse_d_estimator_step(&e, 3, 1.0) != RKSE_STATUS_INVALID_CONFIG;
  bad += rkse_d_estimator_init(&e, 3, 1.0, 0.0, 0.0) != RKSE_STATUS_INVALID_CONFIG;
  bad += rkse_f_accel_dob_step(&d, 1.0f, 1.0f) != RKSE_STATUS_INVALID_CONFIG;
  bad += rkse_f_accel_dob_u_d(&d) != 0.0f;
  bad += rkse_d_imp_step(&m, 1.0, 0.0, 0.0, 0.0) != RKSE_STATUS_INVALID_CONFIG;
  bad += rkse_d_imp_u_c(&m) != 0.0;
  bad += rkse_f_servo_step(NULL, 1, 0.0f, 0.0f) != RKSE_STATUS_INVALID_CONFIG;
  bad += rkse_f_servo_configure(NULL, &rkse_ctest_a_f_servo) != RKSE_STATUS_INVALID_CONFIG;
  bad += rkse_f_servo_configure(&s, NULL) != RKSE_STATUS_INVALID_CONFIG;
  bad += rkse_f_servo_step(&s, 1, 0.0f, 0.0f) != RKSE_STATUS_INVALID_CONFIG; /* constructed, not valid */
  bad += rkse_f_servo_estimate(&s, NULL) != RKSE_STATUS_INVALID_CONFIG;
  bad += rkse_d_estimator_configure(&e, &rkse_ctest_a_d_servo.estimator, 7u) != RKSE_STATUS_INVALID_CONFIG;
  bad += rkse_d_estimator_step(&e, 3, 1.0) != RKSE_STATUS_INVALID_CONFIG;
  return bad;
}

/* SplitMix64: a portable generator for the random walks. */
static uint64_t splitmix64(uint64_t* s) {
  uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

int ctest_unwrap(int64_t* wraps16, int64_t* wraps32) {
  int bad = 0;
  uint64_t seed = 7;
  int pass;
  *wraps16 = 0;
  *wraps32 = 0;
  for (pass = 0; pass < 4; ++pass) {
    /* Start near the wrap point and near both int64 signs; steps up to half range minus one. */
    const int64_t starts[4] = {-3, 65530, -((int64_t)1 << 40), ((int64_t)1 << 40) + 0x7FFFFFF0};
    int64_t truth16 = starts[pass], truth32 = starts[pass], est16 = starts[pass], est32 = starts[pass];
    uint16_t prev16 = (uint16_t)truth16;
    uint32_t prev32 = (uint32_t)truth32;
    int k;
    for (k = 0; k < 20000; ++k) {
      const uint64_t r = splitmix64(&seed);
      int64_t step16, step32;
      uint16_t hw16;
      uint32_t hw32;
      /* Mostly random moves, often the largest allowed ones (2^15 - 1, 2^31 - 1), either way. */
      switch (r & 3u) {
        case 0: step16 = 32767; break;
        case 1: step16 = -32767; break;
        default: step16 = (int64_t)((r >> 8) % 65535u) - 32767; break;
      }
      truth16 += step16;
      hw16 = (uint16_t)truth16; /* what a 16-bit counter reads: the low 16 bits */
      est16 = rkse_unwrap_counter16(est16, hw16);
      bad += est16 != truth16;
      if ((step16 > 0 && hw16 < prev16) || (step16 < 0 && hw16 > prev16)) ++*wraps16;
      prev16 = hw16;
      switch ((r >> 2) & 3u) {
        case 0: step32 = 2147483647; break;
        case 1: step32 = -2147483647; break;
        default: step32 = (int64_t)((r >> 16) % 4294967295u) - 2147483647; break;
      }
      truth32 += step32;
      hw32 = (uint32_t)truth32;
      est32 = rkse_unwrap_counter32(est32, hw32);
      bad += est32 != truth32;
      if ((step32 > 0 && hw32 < prev32) || (step32 < 0 && hw32 > prev32)) ++*wraps32;
      prev32 = hw32;
    }
  }
  /* Exactly half range is read as the negative half. */
  bad += rkse_unwrap_counter16(0, 0x8000u) != -32768;
  bad += rkse_unwrap_counter16(0, 0x7FFFu) != 32767;
  bad += rkse_unwrap_counter32(0, 0x80000000u) != -(int64_t)2147483648;
  bad += rkse_unwrap_counter32(5, 4u) != 4;
  bad += rkse_unwrap_counter16(65535, 0u) != 65536;
  bad += rkse_unwrap_counter16(0, 65535u) != -1;
  return bad;
}
