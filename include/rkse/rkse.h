/* rkse C API: the real-time core of Zheng & Fu (2009) -- SSE/RKSE estimator (15)-(28), acceleration
 * and position DOBs (8), (51), IMP controller (48) and the composed servo step of Fig. 6 -- for C99
 * firmware. Implemented in src/capi/rkse_c.cpp over the header-only C++ core (the .hpp files of include/rkse/);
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
#define RKSE_F_CROSSING_STORAGE_BYTES 160
#define RKSE_D_ESTIMATOR_STORAGE_BYTES 272
#define RKSE_D_ACCEL_DOB_STORAGE_BYTES 72
#define RKSE_D_POSITION_DOB_STORAGE_BYTES 256
#define RKSE_D_IMP_STORAGE_BYTES 192
#define RKSE_D_SERVO_STORAGE_BYTES 1344
#define RKSE_D_GUARD_STORAGE_BYTES 632
#define RKSE_D_CROSSING_STORAGE_BYTES 296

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

/* Declarators for the field list of rkse/estimator_fields.h. */
#define RKSE_C_F_SCALAR(name, def, doc) float name;
#define RKSE_C_F_VECTOR(name, n, doc) float name[n];
#define RKSE_C_F_MATRIX(name, n, doc) float name[n][n];
#define RKSE_C_D_SCALAR(name, def, doc) double name;
#define RKSE_C_D_VECTOR(name, n, doc) double name[n];
#define RKSE_C_D_MATRIX(name, n, doc) double name[n][n];
#define RKSE_C_CHOICE(name, type, def, doc) uint8_t name;
#define RKSE_C_INTEGER(name, def, doc) int32_t name;

/* ---- float (rkse_f_*) --------------------------------------------------------------------- */

/** Coefficients of the kinematic estimator (EstimatorCoeffs<float>, kinematic_estimator.hpp): the
 * fields of rkse/estimator_fields.h, in its order, as float (enumerations as uint8_t):
 * ky, b, l1, l2, h1, h2, delta_um, step_s, phi[2][2], gamma_u[2], k1, k2, reset_interval_s, form,
 * transition. */
typedef struct rkse_f_estimator_coeffs {
  RKSE_ESTIMATOR_COEFF_FIELDS(RKSE_C_F_SCALAR, RKSE_C_F_VECTOR, RKSE_C_F_MATRIX, RKSE_C_CHOICE)
} rkse_f_estimator_coeffs;

/** Coefficients of the crossing-time estimator rkse_ct (CrossingCoeffs<float>,
 * crossing_estimator.hpp; from rkse::design::design_crossing): the fields of
 * RKSE_CROSSING_COEFF_FIELDS in rkse/estimator_fields.h, in its order, as float (input_hold as
 * uint8_t, RKSE_INPUT_HOLD_ZOH, _FOH or _NEWEST). */
typedef struct rkse_f_crossing_coeffs {
  RKSE_CROSSING_COEFF_FIELDS(RKSE_C_F_SCALAR, RKSE_C_F_VECTOR, RKSE_C_F_MATRIX, RKSE_C_CHOICE)
} rkse_f_crossing_coeffs;

/** Coefficients of the acceleration DOB, eq. (8) (AccelDobCoeffs<float>). */
typedef struct rkse_f_accel_dob_coeffs {
  float kf_n_per_v; /* k_f, N/V */
  float mass_kg;    /* nominal M, kg */
  float tau;        /* tau of eq. (8), N s/V */
  float gamma;      /* per-sample integrator gain, V per N */
  float step_s;     /* controller period T_s, s */
} rkse_f_accel_dob_coeffs;

/** Coefficients of the position DOB, eq. (51) (PositionDobCoeffs<float>), row major. */
typedef struct rkse_f_position_dob_coeffs {
  float phi[3][3];  /* expm(A T_s) */
  float gamma_u[3]; /* ZOH column of B_u over T_s, per V */
  float s_y[3];     /* A^-1 B_y: jump of the state per um of y_q */
  float c[3];       /* d_hat = C e, V */
  float delta_um;   /* encoder resolution, um per count */
  float step_s;     /* controller period T_s, s */
} rkse_f_position_dob_coeffs;

/** Coefficients of the IMP controller, eq. (48) (ImpCoeffs<float>). */
typedef struct rkse_f_imp_coeffs {
  float e_im[2][2];  /* Phi_im - I of the internal model */
  float gamma_im[2]; /* ZOH input column of the internal model, per um */
  float kq[2];       /* gains on the internal-model state q */
  float kx[2];       /* gains on x_hat = [y_hat um; v_hat m/s] */
  float u_limit_v;   /* drive limit, V */
  float w0_rad_s;    /* reference frequency w0 of eq. (39), rad/s */
  float step_s;      /* controller period T_s, s */
} rkse_f_imp_coeffs;

/** Coefficients of the composed servo of Fig. 6 (ServoCoeffs<float>, servo.hpp). */
typedef struct rkse_f_servo_coeffs {
  uint8_t dob;             /* RKSE_DOB_NONE, RKSE_DOB_ACCELERATION (Exp A) or RKSE_DOB_POSITION (Exp B) */
  rkse_f_accel_dob_coeffs accel_dob;
  rkse_f_position_dob_coeffs position_dob;
  rkse_f_estimator_coeffs estimator;
  uint8_t reset_mode;      /* RKSE_RESET_NONE (SSE) or RKSE_RESET (RKSE) */
  uint8_t estimator_input; /* RKSE_INPUT_ACCELERATION or RKSE_INPUT_CONTROL */
  rkse_f_imp_coeffs imp;
  float step_s;         /* controller period T_s, s */
  int32_t estimator_ratio; /* N = T_s / T, >= 1 */
  float encoder_offset_um; /* the encoder counts y + this (a homing offset); y_r is in the frame of y */
} rkse_f_servo_coeffs;

/* Objects in caller memory: declare one (static, on the stack or inside your own struct) and call
 * *_configure() first. The storage size is fixed at compile time; rkse_c.cpp checks with
 * static_assert that the C++ object fits and is aligned. */
typedef struct rkse_f_estimator {
  uint32_t magic;
  union { unsigned char bytes[RKSE_F_ESTIMATOR_STORAGE_BYTES]; int64_t align_i; double align_d; } storage;
} rkse_f_estimator;
typedef struct rkse_f_accel_dob {
  uint32_t magic;
  union { unsigned char bytes[RKSE_F_ACCEL_DOB_STORAGE_BYTES]; int64_t align_i; double align_d; } storage;
} rkse_f_accel_dob;
typedef struct rkse_f_position_dob {
  uint32_t magic;
  union { unsigned char bytes[RKSE_F_POSITION_DOB_STORAGE_BYTES]; int64_t align_i; double align_d; } storage;
} rkse_f_position_dob;
typedef struct rkse_f_imp {
  uint32_t magic;
  union { unsigned char bytes[RKSE_F_IMP_STORAGE_BYTES]; int64_t align_i; double align_d; } storage;
} rkse_f_imp;
typedef struct rkse_f_guard {
  uint32_t magic;
  union { unsigned char bytes[RKSE_F_GUARD_STORAGE_BYTES]; int64_t align_i; double align_d; } storage;
} rkse_f_guard;
typedef struct rkse_f_crossing {
  uint32_t magic;
  union { unsigned char bytes[RKSE_F_CROSSING_STORAGE_BYTES]; int64_t align_i; double align_d; } storage;
} rkse_f_crossing;
/** Configuration of the sensor guard (GuardConfig<float>, sensor_guard.hpp): the fields of
 * rkse/guard_fields.h, in its order, every number precomputed by `rkse design --emit-c FILE --guard`
 * (rkse::design::design_guard; docs/estimators.md "Sensor faults"). k_y, Delta and the nominal
 * period are the estimator's. */
typedef struct rkse_f_guard_config {
  RKSE_GUARD_CONFIG_FIELDS(RKSE_C_F_SCALAR, RKSE_C_INTEGER)
} rkse_f_guard_config;
typedef struct rkse_f_servo {
  uint32_t magic;
  union { unsigned char bytes[RKSE_F_SERVO_STORAGE_BYTES]; int64_t align_i; double align_d; } storage;
} rkse_f_servo;

/** Estimate of the kinematic estimator after a step. */
typedef struct rkse_f_estimate {
  int64_t count;        /* latest encoder count */
  float y_offset_um; /* y_hat - count * Delta, um */
  float v_mps;       /* v_hat, m/s */
  double y_um;          /* y_hat = count * Delta + offset, um, computed in double */
  int32_t initialized;  /* 1 once a sample (or *_init) has set the state */
} rkse_f_estimate;

/* -- SSE / RKSE (KinematicEstimator) -- */
/** Constructs the estimator in e and installs c; mode RKSE_RESET_NONE = SSE (15)-(16),
 * RKSE_RESET = RKSE (25)-(28). Returns RKSE_STATUS_INVALID_CONFIG for bad coefficients. */
rkse_status_t rkse_f_estimator_configure(rkse_f_estimator* e, const rkse_f_estimator_coeffs* c, uint8_t mode);
/** State at t_0: count, first input u0, offset from count*Delta (um) and velocity (m/s). */
rkse_status_t rkse_f_estimator_init(rkse_f_estimator* e, int64_t count, float u0, float y_offset_um, float v_mps);
/** One sample at the nominal period: count of sample k and input u(k) (a_m in m/s^2 or u_c in V). */
rkse_status_t rkse_f_estimator_step(rkse_f_estimator* e, int64_t count, float u);
/** One sample after an arbitrary period h_s (Phi, Gamma recomputed when h_s is off-nominal). */
rkse_status_t rkse_f_estimator_step_h(rkse_f_estimator* e, int64_t count, float u, float h_s);
/** One sample with the age of the latest encoder edge, edge_age_s = t_k - t_edge (s; a timer
 * capture's time of the last count change; RKSE_NO_EDGE if none): on a count change the
 * transition reset puts y_hat on the boundary propagated from the edge (rkse_edge,
 * docs/estimators.md "Edge timestamps"). rkse_f_estimator_step_edge_h: after a period h_s. */
rkse_status_t rkse_f_estimator_step_edge(rkse_f_estimator* e, int64_t count, float u, float edge_age_s);
rkse_status_t rkse_f_estimator_step_edge_h(rkse_f_estimator* e, int64_t count, float u, float edge_age_s,
                                            float h_s);
/** Replaces the held input of the current sample. */
rkse_status_t rkse_f_estimator_hold_input(rkse_f_estimator* e, float u);
/** Back to not initialised (the next step initialises at its count); coefficients kept. */
rkse_status_t rkse_f_estimator_reset(rkse_f_estimator* e);
/** Copies the estimate to *out (all zero and RKSE_STATUS_INVALID_CONFIG if not configured). */
rkse_status_t rkse_f_estimator_get(const rkse_f_estimator* e, rkse_f_estimate* out);

/* -- crossing-time estimator rkse_ct (CrossingEstimator, docs/estimators.md "Beyond the paper") -- */
/** Constructs the estimator in e and installs c (RKSE_STATUS_INVALID_CONFIG for bad coefficients). */
rkse_status_t rkse_f_crossing_configure(rkse_f_crossing* e, const rkse_f_crossing_coeffs* c);
/** State at t_0: count, a_m(0) (m/s^2), offset from count*Delta (um), velocity (m/s); P = P0. */
rkse_status_t rkse_f_crossing_init(rkse_f_crossing* e, int64_t count, float a_m0, float y_offset_um, float v_mps);
/** One sample at the nominal period: count and a_m (m/s^2) of sample k. */
rkse_status_t rkse_f_crossing_step(rkse_f_crossing* e, int64_t count, float a_m_mps2);
/** One sample after an arbitrary period h_s (input columns and Q recomputed when off-nominal). */
rkse_status_t rkse_f_crossing_step_h(rkse_f_crossing* e, int64_t count, float a_m_mps2, float h_s);
/** With the age of the latest edge (rkse_ct_edge): the count change measures y(t_edge) = boundary. */
rkse_status_t rkse_f_crossing_step_edge(rkse_f_crossing* e, int64_t count, float a_m_mps2, float edge_age_s);
rkse_status_t rkse_f_crossing_step_edge_h(rkse_f_crossing* e, int64_t count, float a_m_mps2, float edge_age_s,
                                           float h_s);
/** Back to not initialised (the next step initialises at its count); coefficients kept. */
rkse_status_t rkse_f_crossing_reset(rkse_f_crossing* e);
/** Copies the estimate to *out (all zero and RKSE_STATUS_INVALID_CONFIG if not configured). */
rkse_status_t rkse_f_crossing_get(const rkse_f_crossing* e, rkse_f_estimate* out);
/** The covariance after the last step: i = 0 P_yy (um^2), 1 P_yw (um^2/s), 2 P_ww (um^2/s^2); 0 otherwise. */
float rkse_f_crossing_covariance(const rkse_f_crossing* e, int i);

/* -- SSE / RKSE behind the sensor guard (SensorGuard<KinematicEstimator>) -- */
/** Constructs the guarded estimator: c and mode as rkse_f_estimator_configure, g the guard. */
rkse_status_t rkse_f_guard_configure(rkse_f_guard* e, const rkse_f_estimator_coeffs* c, uint8_t mode,
                                      const rkse_f_guard_config* g);
rkse_status_t rkse_f_guard_init(rkse_f_guard* e, int64_t count, float a_m_mps2, float y_offset_um, float v_mps);
/** One sample (count, a_m) at the nominal period; the result carries the RKSE_STATUS_ENCODER_*,
 * RKSE_STATUS_ACCEL_* flags of what the guard did. */
rkse_status_t rkse_f_guard_step(rkse_f_guard* e, int64_t count, float a_m_mps2);
/** As rkse_f_guard_step over a measured interval h_s (late, missing or jittered samples). */
rkse_status_t rkse_f_guard_step_h(rkse_f_guard* e, int64_t count, float a_m_mps2, float h_s);
rkse_status_t rkse_f_guard_get(const rkse_f_guard* e, rkse_f_estimate* out);
/** The count the estimator last used (the previous one while a glitch is held back). */
int64_t rkse_f_guard_accepted_count(const rkse_f_guard* e);
/** The encoder-only tracker's acceleration and the bias estimate, m/s^2 (0 when off). */
float rkse_f_guard_encoder_accel(const rkse_f_guard* e);
float rkse_f_guard_accel_bias(const rkse_f_guard* e);

/* -- acceleration DOB, eq. (8) -- */
rkse_status_t rkse_f_accel_dob_configure(rkse_f_accel_dob* d, const rkse_f_accel_dob_coeffs* c);
/** Sample k: a_m(k) measured over [t_{k-1}, t_k) (m/s^2), u(k-1) applied over it (V). */
rkse_status_t rkse_f_accel_dob_step(rkse_f_accel_dob* d, float a_m_mps2, float u_prev_v);
rkse_status_t rkse_f_accel_dob_reset(rkse_f_accel_dob* d);
/** Compensation u_d(k), V (0 if not configured). */
float rkse_f_accel_dob_u_d(const rkse_f_accel_dob* d);
/** k_f u_d, N: the disturbance force estimate (0 if not configured). */
float rkse_f_accel_dob_force_n(const rkse_f_accel_dob* d);

/* -- position DOB, eq. (51) -- */
rkse_status_t rkse_f_position_dob_configure(rkse_f_position_dob* d, const rkse_f_position_dob_coeffs* c);
rkse_status_t rkse_f_position_dob_init(rkse_f_position_dob* d, int64_t count);
rkse_status_t rkse_f_position_dob_step(rkse_f_position_dob* d, int64_t count, float u_prev_v);
/** Back to not initialised (the next step initialises at its count). */
rkse_status_t rkse_f_position_dob_reset(rkse_f_position_dob* d);
/** Compensation d_hat(k), V (0 if not configured). */
float rkse_f_position_dob_d_hat(const rkse_f_position_dob* d);

/* -- IMP controller, eq. (48) -- */
rkse_status_t rkse_f_imp_configure(rkse_f_imp* m, const rkse_f_imp_coeffs* c);
/** Sample k: x_hat(k) = [y_hat um; v_hat m/s], reference y_r(k) um, u_other_v added downstream. */
rkse_status_t rkse_f_imp_step(rkse_f_imp* m, float y_hat_um, float v_hat_mps, float y_r_um, float u_other_v);
rkse_status_t rkse_f_imp_reset(rkse_f_imp* m);
/** u_c(k) of the last step, V (0 if not configured). */
float rkse_f_imp_u_c(const rkse_f_imp* m);

/* -- composed servo, Fig. 6 (servo.hpp) -- */
rkse_status_t rkse_f_servo_configure(rkse_f_servo* s, const rkse_f_servo_coeffs* c);
/** Controller tick at t_k: encoder count, measured acceleration (m/s^2), reference y_r (um).
 * rkse_f_servo_u() is then the drive voltage u(k) to hold over [t_k, t_{k+1}). */
rkse_status_t rkse_f_servo_step(rkse_f_servo* s, int64_t count, float a_m_mps2, float y_r_um);
/** Estimator tick between controller ticks (estimator_ratio N > 1). */
rkse_status_t rkse_f_servo_estimator_step(rkse_f_servo* s, int64_t count, float a_m_mps2);
/** Back to the start: the next step initialises the estimator at its count, everything at rest. */
rkse_status_t rkse_f_servo_reset(rkse_f_servo* s);
/** Drive voltage u(k) = u_c(k) + u_d(k), V; never NaN (0 if not configured). */
float rkse_f_servo_u(const rkse_f_servo* s);
/** Controller output u_c(k) and DOB compensation u_d(k), V. */
float rkse_f_servo_u_c(const rkse_f_servo* s);
float rkse_f_servo_u_d(const rkse_f_servo* s);
/** The servo's estimator state (count, offset, velocity, y_hat in double). */
rkse_status_t rkse_f_servo_estimate(const rkse_f_servo* s, rkse_f_estimate* out);

/* ---- double (rkse_d_*) --------------------------------------------------------------------- */

/** Coefficients of the kinematic estimator (EstimatorCoeffs<double>, kinematic_estimator.hpp): the
 * fields of rkse/estimator_fields.h, in its order, as double (enumerations as uint8_t):
 * ky, b, l1, l2, h1, h2, delta_um, step_s, phi[2][2], gamma_u[2], k1, k2, reset_interval_s, form,
 * transition. */
typedef struct rkse_d_estimator_coeffs {
  RKSE_ESTIMATOR_COEFF_FIELDS(RKSE_C_D_SCALAR, RKSE_C_D_VECTOR, RKSE_C_D_MATRIX, RKSE_C_CHOICE)
} rkse_d_estimator_coeffs;

/** Coefficients of the crossing-time estimator rkse_ct (CrossingCoeffs<double>,
 * crossing_estimator.hpp; from rkse::design::design_crossing): the fields of
 * RKSE_CROSSING_COEFF_FIELDS in rkse/estimator_fields.h, in its order, as double (input_hold as
 * uint8_t, RKSE_INPUT_HOLD_ZOH, _FOH or _NEWEST). */
typedef struct rkse_d_crossing_coeffs {
  RKSE_CROSSING_COEFF_FIELDS(RKSE_C_D_SCALAR, RKSE_C_D_VECTOR, RKSE_C_D_MATRIX, RKSE_C_CHOICE)
} rkse_d_crossing_coeffs;

/** Coefficients of the acceleration DOB, eq. (8) (AccelDobCoeffs<double>). */
typedef struct rkse_d_accel_dob_coeffs {
  double kf_n_per_v; /* k_f, N/V */
  double mass_kg;    /* nominal M, kg */
  double tau;        /* tau of eq. (8), N s/V */
  double gamma;      /* per-sample integrator gain, V per N */
  double step_s;     /* controller period T_s, s */
} rkse_d_accel_dob_coeffs;

/** Coefficients of the position DOB, eq. (51) (PositionDobCoeffs<double>), row major. */
typedef struct rkse_d_position_dob_coeffs {
  double phi[3][3];  /* expm(A T_s) */
  double gamma_u[3]; /* ZOH column of B_u over T_s, per V */
  double s_y[3];     /* A^-1 B_y: jump of the state per um of y_q */
  double c[3];       /* d_hat = C e, V */
  double delta_um;   /* encoder resolution, um per count */
  double step_s;     /* controller period T_s, s */
} rkse_d_position_dob_coeffs;

/** Coefficients of the IMP controller, eq. (48) (ImpCoeffs<double>). */
typedef struct rkse_d_imp_coeffs {
  double e_im[2][2];  /* Phi_im - I of the internal model */
  double gamma_im[2]; /* ZOH input column of the internal model, per um */
  double kq[2];       /* gains on the internal-model state q */
  double kx[2];       /* gains on x_hat = [y_hat um; v_hat m/s] */
  double u_limit_v;   /* drive limit, V */
  double w0_rad_s;    /* reference frequency w0 of eq. (39), rad/s */
  double step_s;      /* controller period T_s, s */
} rkse_d_imp_coeffs;

/** Coefficients of the composed servo of Fig. 6 (ServoCoeffs<double>, servo.hpp). */
typedef struct rkse_d_servo_coeffs {
  uint8_t dob;             /* RKSE_DOB_NONE, RKSE_DOB_ACCELERATION (Exp A) or RKSE_DOB_POSITION (Exp B) */
  rkse_d_accel_dob_coeffs accel_dob;
  rkse_d_position_dob_coeffs position_dob;
  rkse_d_estimator_coeffs estimator;
  uint8_t reset_mode;      /* RKSE_RESET_NONE (SSE) or RKSE_RESET (RKSE) */
  uint8_t estimator_input; /* RKSE_INPUT_ACCELERATION or RKSE_INPUT_CONTROL */
  rkse_d_imp_coeffs imp;
  double step_s;         /* controller period T_s, s */
  int32_t estimator_ratio; /* N = T_s / T, >= 1 */
  double encoder_offset_um; /* the encoder counts y + this (a homing offset); y_r is in the frame of y */
} rkse_d_servo_coeffs;

/* Objects in caller memory: declare one (static, on the stack or inside your own struct) and call
 * *_configure() first. The storage size is fixed at compile time; rkse_c.cpp checks with
 * static_assert that the C++ object fits and is aligned. */
typedef struct rkse_d_estimator {
  uint32_t magic;
  union { unsigned char bytes[RKSE_D_ESTIMATOR_STORAGE_BYTES]; int64_t align_i; double align_d; } storage;
} rkse_d_estimator;
typedef struct rkse_d_accel_dob {
  uint32_t magic;
  union { unsigned char bytes[RKSE_D_ACCEL_DOB_STORAGE_BYTES]; int64_t align_i; double align_d; } storage;
} rkse_d_accel_dob;
typedef struct rkse_d_position_dob {
  uint32_t magic;
  union { unsigned char bytes[RKSE_D_POSITION_DOB_STORAGE_BYTES]; int64_t align_i; double align_d; } storage;
} rkse_d_position_dob;
typedef struct rkse_d_imp {
  uint32_t magic;
  union { unsigned char bytes[RKSE_D_IMP_STORAGE_BYTES]; int64_t align_i; double align_d; } storage;
} rkse_d_imp;
typedef struct rkse_d_guard {
  uint32_t magic;
  union { unsigned char bytes[RKSE_D_GUARD_STORAGE_BYTES]; int64_t align_i; double align_d; } storage;
} rkse_d_guard;
typedef struct rkse_d_crossing {
  uint32_t magic;
  union { unsigned char bytes[RKSE_D_CROSSING_STORAGE_BYTES]; int64_t align_i; double align_d; } storage;
} rkse_d_crossing;
/** Configuration of the sensor guard (GuardConfig<double>, sensor_guard.hpp): the fields of
 * rkse/guard_fields.h, in its order, every number precomputed by `rkse design --emit-c FILE --guard`
 * (rkse::design::design_guard; docs/estimators.md "Sensor faults"). k_y, Delta and the nominal
 * period are the estimator's. */
typedef struct rkse_d_guard_config {
  RKSE_GUARD_CONFIG_FIELDS(RKSE_C_D_SCALAR, RKSE_C_INTEGER)
} rkse_d_guard_config;
typedef struct rkse_d_servo {
  uint32_t magic;
  union { unsigned char bytes[RKSE_D_SERVO_STORAGE_BYTES]; int64_t align_i; double align_d; } storage;
} rkse_d_servo;

/** Estimate of the kinematic estimator after a step. */
typedef struct rkse_d_estimate {
  int64_t count;        /* latest encoder count */
  double y_offset_um; /* y_hat - count * Delta, um */
  double v_mps;       /* v_hat, m/s */
  double y_um;          /* y_hat = count * Delta + offset, um, computed in double */
  int32_t initialized;  /* 1 once a sample (or *_init) has set the state */
} rkse_d_estimate;

/* -- SSE / RKSE (KinematicEstimator) -- */
/** Constructs the estimator in e and installs c; mode RKSE_RESET_NONE = SSE (15)-(16),
 * RKSE_RESET = RKSE (25)-(28). Returns RKSE_STATUS_INVALID_CONFIG for bad coefficients. */
rkse_status_t rkse_d_estimator_configure(rkse_d_estimator* e, const rkse_d_estimator_coeffs* c, uint8_t mode);
/** State at t_0: count, first input u0, offset from count*Delta (um) and velocity (m/s). */
rkse_status_t rkse_d_estimator_init(rkse_d_estimator* e, int64_t count, double u0, double y_offset_um, double v_mps);
/** One sample at the nominal period: count of sample k and input u(k) (a_m in m/s^2 or u_c in V). */
rkse_status_t rkse_d_estimator_step(rkse_d_estimator* e, int64_t count, double u);
/** One sample after an arbitrary period h_s (Phi, Gamma recomputed when h_s is off-nominal). */
rkse_status_t rkse_d_estimator_step_h(rkse_d_estimator* e, int64_t count, double u, double h_s);
/** One sample with the age of the latest encoder edge, edge_age_s = t_k - t_edge (s; a timer
 * capture's time of the last count change; RKSE_NO_EDGE if none): on a count change the
 * transition reset puts y_hat on the boundary propagated from the edge (rkse_edge,
 * docs/estimators.md "Edge timestamps"). rkse_d_estimator_step_edge_h: after a period h_s. */
rkse_status_t rkse_d_estimator_step_edge(rkse_d_estimator* e, int64_t count, double u, double edge_age_s);
rkse_status_t rkse_d_estimator_step_edge_h(rkse_d_estimator* e, int64_t count, double u, double edge_age_s,
                                            double h_s);
/** Replaces the held input of the current sample. */
rkse_status_t rkse_d_estimator_hold_input(rkse_d_estimator* e, double u);
/** Back to not initialised (the next step initialises at its count); coefficients kept. */
rkse_status_t rkse_d_estimator_reset(rkse_d_estimator* e);
/** Copies the estimate to *out (all zero and RKSE_STATUS_INVALID_CONFIG if not configured). */
rkse_status_t rkse_d_estimator_get(const rkse_d_estimator* e, rkse_d_estimate* out);

/* -- crossing-time estimator rkse_ct (CrossingEstimator, docs/estimators.md "Beyond the paper") -- */
/** Constructs the estimator in e and installs c (RKSE_STATUS_INVALID_CONFIG for bad coefficients). */
rkse_status_t rkse_d_crossing_configure(rkse_d_crossing* e, const rkse_d_crossing_coeffs* c);
/** State at t_0: count, a_m(0) (m/s^2), offset from count*Delta (um), velocity (m/s); P = P0. */
rkse_status_t rkse_d_crossing_init(rkse_d_crossing* e, int64_t count, double a_m0, double y_offset_um, double v_mps);
/** One sample at the nominal period: count and a_m (m/s^2) of sample k. */
rkse_status_t rkse_d_crossing_step(rkse_d_crossing* e, int64_t count, double a_m_mps2);
/** One sample after an arbitrary period h_s (input columns and Q recomputed when off-nominal). */
rkse_status_t rkse_d_crossing_step_h(rkse_d_crossing* e, int64_t count, double a_m_mps2, double h_s);
/** With the age of the latest edge (rkse_ct_edge): the count change measures y(t_edge) = boundary. */
rkse_status_t rkse_d_crossing_step_edge(rkse_d_crossing* e, int64_t count, double a_m_mps2, double edge_age_s);
rkse_status_t rkse_d_crossing_step_edge_h(rkse_d_crossing* e, int64_t count, double a_m_mps2, double edge_age_s,
                                           double h_s);
/** Back to not initialised (the next step initialises at its count); coefficients kept. */
rkse_status_t rkse_d_crossing_reset(rkse_d_crossing* e);
/** Copies the estimate to *out (all zero and RKSE_STATUS_INVALID_CONFIG if not configured). */
rkse_status_t rkse_d_crossing_get(const rkse_d_crossing* e, rkse_d_estimate* out);
/** The covariance after the last step: i = 0 P_yy (um^2), 1 P_yw (um^2/s), 2 P_ww (um^2/s^2); 0 otherwise. */
double rkse_d_crossing_covariance(const rkse_d_crossing* e, int i);

/* -- SSE / RKSE behind the sensor guard (SensorGuard<KinematicEstimator>) -- */
/** Constructs the guarded estimator: c and mode as rkse_d_estimator_configure, g the guard. */
rkse_status_t rkse_d_guard_configure(rkse_d_guard* e, const rkse_d_estimator_coeffs* c, uint8_t mode,
                                      const rkse_d_guard_config* g);
rkse_status_t rkse_d_guard_init(rkse_d_guard* e, int64_t count, double a_m_mps2, double y_offset_um, double v_mps);
/** One sample (count, a_m) at the nominal period; the result carries the RKSE_STATUS_ENCODER_*,
 * RKSE_STATUS_ACCEL_* flags of what the guard did. */
rkse_status_t rkse_d_guard_step(rkse_d_guard* e, int64_t count, double a_m_mps2);
/** As rkse_d_guard_step over a measured interval h_s (late, missing or jittered samples). */
rkse_status_t rkse_d_guard_step_h(rkse_d_guard* e, int64_t count, double a_m_mps2, double h_s);
rkse_status_t rkse_d_guard_get(const rkse_d_guard* e, rkse_d_estimate* out);
/** The count the estimator last used (the previous one while a glitch is held back). */
int64_t rkse_d_guard_accepted_count(const rkse_d_guard* e);
/** The encoder-only tracker's acceleration and the bias estimate, m/s^2 (0 when off). */
double rkse_d_guard_encoder_accel(const rkse_d_guard* e);
double rkse_d_guard_accel_bias(const rkse_d_guard* e);

/* -- acceleration DOB, eq. (8) -- */
rkse_status_t rkse_d_accel_dob_configure(rkse_d_accel_dob* d, const rkse_d_accel_dob_coeffs* c);
/** Sample k: a_m(k) measured over [t_{k-1}, t_k) (m/s^2), u(k-1) applied over it (V). */
rkse_status_t rkse_d_accel_dob_step(rkse_d_accel_dob* d, double a_m_mps2, double u_prev_v);
rkse_status_t rkse_d_accel_dob_reset(rkse_d_accel_dob* d);
/** Compensation u_d(k), V (0 if not configured). */
double rkse_d_accel_dob_u_d(const rkse_d_accel_dob* d);
/** k_f u_d, N: the disturbance force estimate (0 if not configured). */
double rkse_d_accel_dob_force_n(const rkse_d_accel_dob* d);

/* -- position DOB, eq. (51) -- */
rkse_status_t rkse_d_position_dob_configure(rkse_d_position_dob* d, const rkse_d_position_dob_coeffs* c);
rkse_status_t rkse_d_position_dob_init(rkse_d_position_dob* d, int64_t count);
rkse_status_t rkse_d_position_dob_step(rkse_d_position_dob* d, int64_t count, double u_prev_v);
/** Back to not initialised (the next step initialises at its count). */
rkse_status_t rkse_d_position_dob_reset(rkse_d_position_dob* d);
/** Compensation d_hat(k), V (0 if not configured). */
double rkse_d_position_dob_d_hat(const rkse_d_position_dob* d);

/* -- IMP controller, eq. (48) -- */
rkse_status_t rkse_d_imp_configure(rkse_d_imp* m, const rkse_d_imp_coeffs* c);
/** Sample k: x_hat(k) = [y_hat um; v_hat m/s], reference y_r(k) um, u_other_v added downstream. */
rkse_status_t rkse_d_imp_step(rkse_d_imp* m, double y_hat_um, double v_hat_mps, double y_r_um, double u_other_v);
rkse_status_t rkse_d_imp_reset(rkse_d_imp* m);
/** u_c(k) of the last step, V (0 if not configured). */
double rkse_d_imp_u_c(const rkse_d_imp* m);

/* -- composed servo, Fig. 6 (servo.hpp) -- */
rkse_status_t rkse_d_servo_configure(rkse_d_servo* s, const rkse_d_servo_coeffs* c);
/** Controller tick at t_k: encoder count, measured acceleration (m/s^2), reference y_r (um).
 * rkse_d_servo_u() is then the drive voltage u(k) to hold over [t_k, t_{k+1}). */
rkse_status_t rkse_d_servo_step(rkse_d_servo* s, int64_t count, double a_m_mps2, double y_r_um);
/** Estimator tick between controller ticks (estimator_ratio N > 1). */
rkse_status_t rkse_d_servo_estimator_step(rkse_d_servo* s, int64_t count, double a_m_mps2);
/** Back to the start: the next step initialises the estimator at its count, everything at rest. */
rkse_status_t rkse_d_servo_reset(rkse_d_servo* s);
/** Drive voltage u(k) = u_c(k) + u_d(k), V; never NaN (0 if not configured). */
double rkse_d_servo_u(const rkse_d_servo* s);
/** Controller output u_c(k) and DOB compensation u_d(k), V. */
double rkse_d_servo_u_c(const rkse_d_servo* s);
double rkse_d_servo_u_d(const rkse_d_servo* s);
/** The servo's estimator state (count, offset, velocity, y_hat in double). */
rkse_status_t rkse_d_servo_estimate(const rkse_d_servo* s, rkse_d_estimate* out);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* RKSE_RKSE_H */
