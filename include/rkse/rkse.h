/* rkse C API: the real-time core of Zheng & Fu (2009) -- SSE/RKSE estimator (15)-(28) (with edge
 * times: rkse_edge), acceleration and position DOBs (8), (51), IMP controller (48) and the composed
 * servo step of Fig. 6 -- and the other real-time estimators (the crossing-time estimator rkse_ct,
 * the bias-state RKSE rkse_bias, the kinematic Kalman filter kkf with or without its bias state,
 * the tracking loop pll, the differentiator diff) for C99 firmware. Implemented in src/capi/rkse_c.cpp over the header-only C++ core (the .hpp files of include/rkse/);
 * that file compiles with -fno-exceptions -fno-rtti, needs no heap, no C++ runtime library and no
 * static constructors: link it like a C object.
 *
 * Usage (docs/target.md, examples/firmware/main.c):
 *   static rkse_f_servo servo;                        // caller memory, no malloc
 *   rkse_f_servo_configure(&servo, &coeffs);          // coeffs from `rkse design --emit-c X.h --float`
 *   every T_s: st = rkse_f_servo_step(&servo, count, a_m_mps2, y_r_um); dac(rkse_f_servo_u(&servo));
 *
 * Two scalars: rkse_f_* (float, for an FPU such as the Cortex-M4F's) and rkse_d_* (double). Every
 * call returns the core's status flags (RKSE_STATUS_*, include/rkse/status.hpp); no call ever
 * returns NaN or Inf. A call on an object that was never configured (or a NULL pointer) returns
 * RKSE_STATUS_INVALID_CONFIG and getters return 0. Objects hold no pointers: they may be copied
 * with memcpy.
 *
 * Encoder counts are int64_t; rkse_unwrap_counter16/32 below extend a 16- or 32-bit hardware
 * counter into that count. */
#ifndef RKSE_RKSE_H
#define RKSE_RKSE_H

#include <stdint.h>

#include "rkse/control_fields.h"
#include "rkse/estimator_fields.h"
#include "rkse/guard_fields.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- status flags (rkse::Status), combined with | -------------------------------------------- */
typedef uint32_t rkse_status_t;
#define RKSE_STATUS_OK 0u
#define RKSE_STATUS_TRANSITION_RESET (1u << 0) /* eq. (26): the count changed, reset to the boundary */
#define RKSE_STATUS_SATURATION_RESET (1u << 1) /* eq. (27): estimate clamped to the cell */
#define RKSE_STATUS_MULTI_LEVEL_JUMP (1u << 2) /* the count moved by more than one level */
#define RKSE_STATUS_INPUT_REJECTED (1u << 3)   /* a non-finite input was ignored (last valid held) */
#define RKSE_STATUS_STEP_REJECTED (1u << 4)    /* h not finite and positive: sample ignored */
#define RKSE_STATUS_REDISCRETIZED (1u << 5)    /* off-nominal h: Phi, Gamma recomputed */
#define RKSE_STATUS_NOT_INITIALIZED (1u << 6)  /* first sample initialised the state */
#define RKSE_STATUS_OUTPUT_CLAMPED (1u << 7)   /* an output hit its limit */
#define RKSE_STATUS_INVALID_CONFIG (1u << 8)   /* bad coefficients (or unconfigured object): refused */
/* sensor-fault flags of the guarded estimator (rkse_*_guard_*, sensor_guard.hpp) */
#define RKSE_STATUS_ENCODER_GLITCH (1u << 9)     /* a count inconsistent with the motion was held back */
#define RKSE_STATUS_ENCODER_REANCHORED (1u << 10)/* the inconsistency persisted: re-anchored to it */
#define RKSE_STATUS_ENCODER_STUCK (1u << 11)     /* no count change while the estimate crossed cells */
#define RKSE_STATUS_ACCEL_SATURATED (1u << 12)   /* |a_m| at the range: fallback value used */
#define RKSE_STATUS_ACCEL_STUCK (1u << 13)       /* a_m repeated bit for bit while moving: dropout */
#define RKSE_STATUS_STATE_FALLBACK (1u << 14)    /* the state overflowed: restarted at the reading at rest */
/** Flags that mean the sample was not (fully) used. */
#define RKSE_STATUS_ERROR_MASK \
  (RKSE_STATUS_INPUT_REJECTED | RKSE_STATUS_STEP_REJECTED | RKSE_STATUS_INVALID_CONFIG | RKSE_STATUS_STATE_FALLBACK)

/* ---- enumerations of the coefficient structs ------------------------------------------------ */
#define RKSE_RESET_NONE 0u          /* SSE, eq. (15)-(16) */
#define RKSE_RESET 1u               /* RKSE, eq. (25)-(28) */
#define RKSE_DOB_NONE 0u
#define RKSE_DOB_ACCELERATION 1u    /* eq. (8), Exp A */
#define RKSE_DOB_POSITION 2u        /* eq. (51), Exp B */
#define RKSE_INPUT_ACCELERATION 0u  /* estimator driven by a_m (b = 1) */
#define RKSE_INPUT_CONTROL 1u       /* model-based SSE driven by u_c (b = k_f/M) */
/** edge_age_s of the *_step_edge calls when the capture unit has no edge time (any negative or
 * non-finite value means the same): the plain step. */
#define RKSE_NO_EDGE (-1.0)

/* ---- storage sizes of the objects (bytes; 8-byte aligned). Same on 32- and 64-bit targets. ---- */
#define RKSE_F_ESTIMATOR_STORAGE_BYTES 144
#define RKSE_F_ACCEL_DOB_STORAGE_BYTES 40
#define RKSE_F_POSITION_DOB_STORAGE_BYTES 144
#define RKSE_F_IMP_STORAGE_BYTES 104
#define RKSE_F_SERVO_STORAGE_BYTES 704
#define RKSE_F_GUARD_STORAGE_BYTES 344
#define RKSE_F_CROSSING_STORAGE_BYTES 152
#define RKSE_F_BIAS_STORAGE_BYTES 200
#define RKSE_F_KKF_STORAGE_BYTES 240
#define RKSE_F_KKF_BIAS_STORAGE_BYTES 248
#define RKSE_F_PLL_STORAGE_BYTES 56
#define RKSE_F_DIFF_STORAGE_BYTES 48
#define RKSE_F_SERVO_CROSSING_STORAGE_BYTES 656
#define RKSE_F_SERVO_BIAS_STORAGE_BYTES 720
#define RKSE_F_SERVO_KKF_STORAGE_BYTES 832
#define RKSE_F_SERVO_KKF_BIAS_STORAGE_BYTES 840
#define RKSE_F_SERVO_PLL_STORAGE_BYTES 504
#define RKSE_F_SERVO_DIFF_STORAGE_BYTES 496
#define RKSE_D_ESTIMATOR_STORAGE_BYTES 272
#define RKSE_D_ACCEL_DOB_STORAGE_BYTES 72
#define RKSE_D_POSITION_DOB_STORAGE_BYTES 256
#define RKSE_D_IMP_STORAGE_BYTES 192
#define RKSE_D_SERVO_STORAGE_BYTES 1344
#define RKSE_D_GUARD_STORAGE_BYTES 632
#define RKSE_D_CROSSING_STORAGE_BYTES 296
#define RKSE_D_BIAS_STORAGE_BYTES 376
#define RKSE_D_KKF_STORAGE_BYTES 464
#define RKSE_D_KKF_BIAS_STORAGE_BYTES 472
#define RKSE_D_PLL_STORAGE_BYTES 96
#define RKSE_D_DIFF_STORAGE_BYTES 80
#define RKSE_D_SERVO_CROSSING_STORAGE_BYTES 1272
#define RKSE_D_SERVO_BIAS_STORAGE_BYTES 1376
#define RKSE_D_SERVO_KKF_STORAGE_BYTES 1608
#define RKSE_D_SERVO_KKF_BIAS_STORAGE_BYTES 1616
#define RKSE_D_SERVO_PLL_STORAGE_BYTES 952
#define RKSE_D_SERVO_DIFF_STORAGE_BYTES 936

/* ---- hardware counter unwrapping ------------------------------------------------------------ */
/** The 64-bit count whose low 16 bits are `raw` and that is nearest to previous_count: a 16-bit
 * up/down counter (e.g. a timer in encoder mode) extended without loss, in either direction,
 * provided it moved by less than 2^15 counts since the previous read (a move of exactly +2^15
 * is read as -2^15). Call once per sample with the previous result. */
static inline int64_t rkse_unwrap_counter16(int64_t previous_count, uint16_t raw) {
  const uint16_t d = (uint16_t)(raw - (uint16_t)previous_count); /* raw - previous, modulo 2^16 */
  const int32_t delta = d >= 0x8000u ? (int32_t)d - 0x10000 : (int32_t)d;
  return previous_count + delta;
}
/** As rkse_unwrap_counter16 for a 32-bit counter: moves of less than 2^31 counts per read. */
static inline int64_t rkse_unwrap_counter32(int64_t previous_count, uint32_t raw) {
  const uint32_t d = raw - (uint32_t)previous_count; /* raw - previous, modulo 2^32 */
  const int64_t delta = d >= 0x80000000u ? (int64_t)d - (int64_t)0x100000000 : (int64_t)d;
  return previous_count + delta;
}

/* ---- the two halves: float (rkse_f_*) and double (rkse_d_*) --------------------------------- */
/* rkse/detail/rkse_scalar.h declares one half; it is included twice, with RKSE_S the scalar,
 * RKSE_N(name) the prefixed name (rkse_f_name, rkse_d_name) and RKSE_STORAGE(NAME) the storage
 * size of that scalar. It lists, in the order used below: the coefficient structs (the field
 * lists of rkse/estimator_fields.h, rkse/control_fields.h, rkse/guard_fields.h), the objects, and
 * the calls of each. Every call and struct below exists as rkse_f_... and as rkse_d_...:
 *
 *   rkse_f_estimator  SSE / RKSE / rkse_edge  configure(c, mode), init, step, step_h, step_edge,
 *                                             step_edge_h, hold_input, reset, get
 *   rkse_f_crossing   rkse_ct / rkse_ct_edge  configure, init, step, step_h, step_edge, step_edge_h,
 *                                             reset, get, covariance
 *   rkse_f_bias       rkse_bias               configure, init, step, step_h, reset, get, accel_bias
 *   rkse_f_kkf        kkf (2 states)          configure, init, step, step_h, reset, get, covariance
 *   rkse_f_kkf_bias   kkf with its bias state configure, init, step, step_h, reset, get, covariance,
 *                                             accel_bias
 *   rkse_f_pll        pll                     configure, init, step, step_h, reset, get
 *   rkse_f_diff       diff                    configure, init, step, step_h, reset, get
 *   rkse_f_guard      RKSE behind the sensor guard
 *   rkse_f_accel_dob, rkse_f_position_dob, rkse_f_imp
 *   rkse_f_servo      the servo of Fig. 6 with the SSE/RKSE: configure, step, estimator_step, reset,
 *                     u, u_c, u_d, estimate, step_edge, estimator_step_edge
 *   rkse_f_servo_crossing, _servo_bias, _servo_kkf, _servo_kkf_bias, _servo_pll, _servo_diff
 *                     the servo with another estimator: the same calls (the edge steps: crossing) */

/* Declarators of the field lists for the half being declared (RKSE_S its scalar). */
#define RKSE_C_SCALAR(name, def, doc) RKSE_S name;
#define RKSE_C_VECTOR(name, n, doc) RKSE_S name[n];
#define RKSE_C_MATRIX(name, n, def, doc) RKSE_S name[n][n];
#define RKSE_C_CHOICE(name, type, def, doc) uint8_t name;
#define RKSE_C_INTEGER(name, def, doc) int32_t name;
#define RKSE_C_FIELDS(LIST) LIST(RKSE_C_SCALAR, RKSE_C_VECTOR, RKSE_C_MATRIX, RKSE_C_CHOICE)
/* An object in caller memory: a magic word and 8-byte-aligned storage of RKSE_STORAGE(NAME) bytes. */
#define RKSE_C_OBJECT(name, NAME)                                                                     \
  typedef struct RKSE_N(name) {                                                                      \
    uint32_t magic;                                                                                  \
    union {                                                                                          \
      unsigned char bytes[RKSE_STORAGE(NAME)];                                                       \
      int64_t align_i;                                                                               \
      double align_d;                                                                                \
    } storage;                                                                                       \
  } RKSE_N(name);

#define RKSE_S float
#define RKSE_N(name) rkse_f_##name
#define RKSE_STORAGE(NAME) RKSE_F_##NAME##_STORAGE_BYTES
#include "rkse/detail/rkse_scalar.h"
#undef RKSE_S
#undef RKSE_N
#undef RKSE_STORAGE

#define RKSE_S double
#define RKSE_N(name) rkse_d_##name
#define RKSE_STORAGE(NAME) RKSE_D_##NAME##_STORAGE_BYTES
#include "rkse/detail/rkse_scalar.h"
#undef RKSE_S
#undef RKSE_N
#undef RKSE_STORAGE
#undef RKSE_C_SCALAR
#undef RKSE_C_VECTOR
#undef RKSE_C_MATRIX
#undef RKSE_C_CHOICE
#undef RKSE_C_INTEGER
#undef RKSE_C_FIELDS
#undef RKSE_C_OBJECT

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* RKSE_RKSE_H */
