/* One half of the C API of rkse/rkse.h, included by it twice: RKSE_S is float or double,
 * RKSE_N(name) is rkse_f_name or rkse_d_name, RKSE_STORAGE(NAME) the storage size of that scalar.
 * Include rkse/rkse.h, not this file. (No include guard: it is meant to be read twice.) */
#ifndef RKSE_RKSE_H
#error "include rkse/rkse.h, not rkse/detail/rkse_scalar.h"
#endif

/* ---- coefficients: the field lists, in their order, as RKSE_S (enumerations as uint8_t) ------ */

/** The kinematic estimator (EstimatorCoeffs, kinematic_estimator.hpp; RKSE_ESTIMATOR_COEFF_FIELDS):
 * ky, b, l1, l2, h1, h2, delta_um, step_s, phi[2][2], gamma_u[2], k1, k2, reset_interval_s, form,
 * transition. */
typedef struct RKSE_N(estimator_coeffs) {
  RKSE_C_FIELDS(RKSE_ESTIMATOR_COEFF_FIELDS)
} RKSE_N(estimator_coeffs);

/** The crossing-time estimator rkse_ct (CrossingCoeffs, crossing_estimator.hpp; from
 * rkse::design::design_crossing; RKSE_CROSSING_COEFF_FIELDS; input_hold RKSE_INPUT_HOLD_ZOH, _FOH
 * or _NEWEST). */
typedef struct RKSE_N(crossing_coeffs) {
  RKSE_C_FIELDS(RKSE_CROSSING_COEFF_FIELDS)
} RKSE_N(crossing_coeffs);

/** The bias-state RKSE rkse_bias (BiasCoeffs, bias_estimator.hpp; from rkse::design::design_bias;
 * RKSE_BIAS_COEFF_FIELDS; matrices row major). */
typedef struct RKSE_N(bias_coeffs) {
  RKSE_C_FIELDS(RKSE_BIAS_COEFF_FIELDS)
} RKSE_N(bias_coeffs);

/** The kinematic Kalman filter kkf, both gain modes, 2 or 3 states (KalmanCoeffs,
 * kalman_estimator.hpp; from rkse::design::design_kalman; RKSE_KALMAN_COEFF_FIELDS; mode
 * RKSE_GAIN_STEADY_STATE or RKSE_GAIN_TIME_VARYING; balanced units). For rkse_*_kkf (2 states)
 * and rkse_*_kkf_bias (3 states: designed with the bias state). */
typedef struct RKSE_N(kalman_coeffs) {
  RKSE_C_FIELDS(RKSE_KALMAN_COEFF_FIELDS)
} RKSE_N(kalman_coeffs);

/** The encoder tracking loop pll (PllCoeffs, pll_estimator.hpp; from rkse::design::design_pll;
 * RKSE_PLL_COEFF_FIELDS). */
typedef struct RKSE_N(pll_coeffs) {
  RKSE_C_FIELDS(RKSE_PLL_COEFF_FIELDS)
} RKSE_N(pll_coeffs);

/** The encoder differentiator diff (DiffCoeffs, diff_estimator.hpp; from rkse::design::design_diff;
 * RKSE_DIFF_COEFF_FIELDS). */
typedef struct RKSE_N(diff_coeffs) {
  RKSE_C_FIELDS(RKSE_DIFF_COEFF_FIELDS)
} RKSE_N(diff_coeffs);

/** The acceleration DOB, eq. (8) (AccelDobCoeffs; RKSE_ACCEL_DOB_COEFF_FIELDS of
 * rkse/control_fields.h): kf_n_per_v, mass_kg, tau, gamma, step_s. */
typedef struct RKSE_N(accel_dob_coeffs) {
  RKSE_C_FIELDS(RKSE_ACCEL_DOB_COEFF_FIELDS)
} RKSE_N(accel_dob_coeffs);

/** The position DOB, eq. (51) (PositionDobCoeffs; RKSE_POSITION_DOB_COEFF_FIELDS), row major:
 * phi[3][3], gamma_u[3], s_y[3], c[3], delta_um, step_s. */
typedef struct RKSE_N(position_dob_coeffs) {
  RKSE_C_FIELDS(RKSE_POSITION_DOB_COEFF_FIELDS)
} RKSE_N(position_dob_coeffs);

/** The IMP controller, eq. (48) (ImpCoeffs; RKSE_IMP_COEFF_FIELDS): e_im[2][2] = Phi_im - I,
 * gamma_im[2], kq[2], kx[2], u_limit_v, w0_rad_s, step_s. */
typedef struct RKSE_N(imp_coeffs) {
  RKSE_C_FIELDS(RKSE_IMP_COEFF_FIELDS)
} RKSE_N(imp_coeffs);

/** The composed servo of Fig. 6 (ServoCoeffs, servo.hpp) with the estimator of coefficients `est`:
 * rkse_*_servo_coeffs (the kinematic SSE/RKSE, the paper's servo), and rkse_*_servo_<est>_coeffs for
 * the other estimators (crossing, bias, kalman, pll, diff). */
#define RKSE_DECL_SERVO_COEFFS(name, est)                                                             \
  typedef struct RKSE_N(name) {                                                                      \
    uint8_t dob; /* RKSE_DOB_NONE, RKSE_DOB_ACCELERATION (Exp A) or RKSE_DOB_POSITION (Exp B) */     \
    RKSE_N(accel_dob_coeffs) accel_dob;                                                              \
    RKSE_N(position_dob_coeffs) position_dob;                                                        \
    RKSE_N(est) estimator;                                                                           \
    uint8_t reset_mode;       /* the kinematic estimator: RKSE_RESET_NONE (SSE) or RKSE_RESET (RKSE) */ \
    uint8_t estimator_input;  /* RKSE_INPUT_ACCELERATION, or RKSE_INPUT_CONTROL (kinematic only) */    \
    RKSE_N(imp_coeffs) imp;                                                                          \
    RKSE_S step_s;            /* controller period T_s, s */                                         \
    int32_t estimator_ratio;  /* N = T_s / T, >= 1 */                                                \
    RKSE_S encoder_offset_um; /* the encoder counts y + this (a homing offset); y_r is in the frame of y */ \
  } RKSE_N(name);
RKSE_DECL_SERVO_COEFFS(servo_coeffs, estimator_coeffs)
RKSE_DECL_SERVO_COEFFS(servo_crossing_coeffs, crossing_coeffs)
RKSE_DECL_SERVO_COEFFS(servo_bias_coeffs, bias_coeffs)
RKSE_DECL_SERVO_COEFFS(servo_kalman_coeffs, kalman_coeffs)
RKSE_DECL_SERVO_COEFFS(servo_pll_coeffs, pll_coeffs)
RKSE_DECL_SERVO_COEFFS(servo_diff_coeffs, diff_coeffs)
#undef RKSE_DECL_SERVO_COEFFS

/** Configuration of the sensor guard (GuardConfig, sensor_guard.hpp): the fields of
 * rkse/guard_fields.h, in its order, every number precomputed by `rkse design --emit-c FILE --guard`
 * (rkse::design::design_guard; docs/estimators.md "Sensor faults"). k_y, Delta and the nominal
 * period are the estimator's. */
typedef struct RKSE_N(guard_config) {
  RKSE_GUARD_CONFIG_FIELDS(RKSE_C_SCALAR, RKSE_C_INTEGER)
} RKSE_N(guard_config);

/* ---- objects in caller memory -------------------------------------------------------------- */
/* Declare one (static, on the stack or inside your own struct) and call *_configure() first. The
 * storage size is fixed at compile time; rkse_c.cpp checks with static_assert that the C++ object
 * fits, is aligned and is trivially copyable (objects may be copied with memcpy). */
RKSE_C_OBJECT(estimator, ESTIMATOR)
RKSE_C_OBJECT(crossing, CROSSING)
RKSE_C_OBJECT(bias, BIAS)
RKSE_C_OBJECT(kkf, KKF)
RKSE_C_OBJECT(kkf_bias, KKF_BIAS)
RKSE_C_OBJECT(pll, PLL)
RKSE_C_OBJECT(diff, DIFF)
RKSE_C_OBJECT(guard, GUARD)
RKSE_C_OBJECT(accel_dob, ACCEL_DOB)
RKSE_C_OBJECT(position_dob, POSITION_DOB)
RKSE_C_OBJECT(imp, IMP)
RKSE_C_OBJECT(servo, SERVO)
RKSE_C_OBJECT(servo_crossing, SERVO_CROSSING)
RKSE_C_OBJECT(servo_bias, SERVO_BIAS)
RKSE_C_OBJECT(servo_kkf, SERVO_KKF)
RKSE_C_OBJECT(servo_kkf_bias, SERVO_KKF_BIAS)
RKSE_C_OBJECT(servo_pll, SERVO_PLL)
RKSE_C_OBJECT(servo_diff, SERVO_DIFF)

/** Estimate of any estimator after a step. */
typedef struct RKSE_N(estimate) {
  int64_t count;       /* latest encoder count */
  RKSE_S y_offset_um;  /* y_hat - count * Delta, um (0 for diff: its position is the count) */
  RKSE_S v_mps;        /* v_hat, m/s */
  double y_um;         /* y_hat = count * Delta + offset, um, computed in double */
  int32_t initialized; /* 1 once a sample (or *_init) has set the state */
} RKSE_N(estimate);

/* ---- estimators -----------------------------------------------------------------------------
 * Every estimator has: configure (constructs the object in e and installs c;
 * RKSE_STATUS_INVALID_CONFIG for bad coefficients), init (the state at t_0: count, first input
 * a_m(0), offset from count*Delta in um, velocity in m/s), step (one sample at the nominal period:
 * count and a_m of sample k), step_h (one sample after an arbitrary period h_s: the matrices
 * recomputed when off-nominal), reset (back to not initialised, the coefficients kept: the next
 * step initialises at its count) and get (the estimate; all zero and RKSE_STATUS_INVALID_CONFIG
 * if not configured). pll and diff are encoder-only: their a_m arguments are ignored. The
 * kinematic estimator's input may also be u_c (the model-based SSE of Exp B). */
#define RKSE_DECL_STEP_CALLS(name)                                                                       \
  rkse_status_t RKSE_N(name##_step)(RKSE_N(name)* e, int64_t count, RKSE_S a_m_mps2);                 \
  rkse_status_t RKSE_N(name##_step_h)(RKSE_N(name)* e, int64_t count, RKSE_S a_m_mps2, RKSE_S h_s);   \
  rkse_status_t RKSE_N(name##_reset)(RKSE_N(name)* e);                                                \
  rkse_status_t RKSE_N(name##_get)(const RKSE_N(name)* e, RKSE_N(estimate)* out);
#define RKSE_DECL_CONFIGURE_INIT(name, coeffs)                                                           \
  rkse_status_t RKSE_N(name##_configure)(RKSE_N(name)* e, const RKSE_N(coeffs)* c);                   \
  rkse_status_t RKSE_N(name##_init)(RKSE_N(name)* e, int64_t count, RKSE_S a_m0, RKSE_S y_offset_um, RKSE_S v_mps);
/* init with the bias estimate b_a at t_0 (m/s^2) too, and the bias estimate after a step (0 if
 * not configured). */
#define RKSE_DECL_CONFIGURE_INIT_BIAS(name, coeffs)                                                      \
  rkse_status_t RKSE_N(name##_configure)(RKSE_N(name)* e, const RKSE_N(coeffs)* c);                   \
  rkse_status_t RKSE_N(name##_init)(RKSE_N(name)* e, int64_t count, RKSE_S a_m0, RKSE_S y_offset_um, RKSE_S v_mps, \
                                    RKSE_S bias_mps2);                                                \
  RKSE_S RKSE_N(name##_accel_bias)(const RKSE_N(name)* e);
/* One sample with the age of the latest encoder edge, edge_age_s = t_k - t_edge (s; a timer
 * capture's time of the last count change; RKSE_NO_EDGE if none); *_step_edge_h: after a period h_s. */
#define RKSE_DECL_EDGE_CALLS(name)                                                                       \
  rkse_status_t RKSE_N(name##_step_edge)(RKSE_N(name)* e, int64_t count, RKSE_S a_m_mps2, RKSE_S edge_age_s); \
  rkse_status_t RKSE_N(name##_step_edge_h)(RKSE_N(name)* e, int64_t count, RKSE_S a_m_mps2, RKSE_S edge_age_s, \
                                           RKSE_S h_s);

/* -- SSE / RKSE (KinematicEstimator); rkse_edge with the edge steps -- */
/** mode RKSE_RESET_NONE = SSE (15)-(16), RKSE_RESET = RKSE (25)-(28). */
rkse_status_t RKSE_N(estimator_configure)(RKSE_N(estimator)* e, const RKSE_N(estimator_coeffs)* c, uint8_t mode);
rkse_status_t RKSE_N(estimator_init)(RKSE_N(estimator)* e, int64_t count, RKSE_S u0, RKSE_S y_offset_um, RKSE_S v_mps);
RKSE_DECL_STEP_CALLS(estimator)
/** On a count change the transition reset puts y_hat on the boundary propagated from the edge
 * (rkse_edge, docs/estimators.md "Edge timestamps"). */
RKSE_DECL_EDGE_CALLS(estimator)
/** Replaces the held input of the current sample. */
rkse_status_t RKSE_N(estimator_hold_input)(RKSE_N(estimator)* e, RKSE_S u);

/* -- crossing-time estimator rkse_ct (CrossingEstimator, docs/estimators.md "Beyond the paper"); init: P = P0 -- */
RKSE_DECL_CONFIGURE_INIT(crossing, crossing_coeffs)
RKSE_DECL_STEP_CALLS(crossing)
/** With the age of the latest edge (rkse_ct_edge): the count change measures y(t_edge) = boundary. */
RKSE_DECL_EDGE_CALLS(crossing)
/** The covariance after the last step: i = 0 P_yy (um^2), 1 P_yw (um^2/s), 2 P_ww (um^2/s^2); 0 otherwise. */
RKSE_S RKSE_N(crossing_covariance)(const RKSE_N(crossing)* e, int i);

/* -- bias-state RKSE rkse_bias (BiasEstimator, docs/estimators.md "Accelerometer bias as a state");
 * off-nominal h: predicted exactly over h, corrected with the nominal gain -- */
RKSE_DECL_CONFIGURE_INIT_BIAS(bias, bias_coeffs)
RKSE_DECL_STEP_CALLS(bias)

/* -- kinematic Kalman filter kkf, 2 states (Kkf; steady-state or time-varying gain as c->mode;
 * init: P = P0; off-nominal h: Phi, Gamma, Q recomputed, the steady-state gain kept) -- */
RKSE_DECL_CONFIGURE_INIT(kkf, kalman_coeffs)
RKSE_DECL_STEP_CALLS(kkf)
/** P[i][j] after the last step (balanced units um, um/s; P0 in steady-state mode); 0 outside 0..1. */
RKSE_S RKSE_N(kkf_covariance)(const RKSE_N(kkf)* e, int i, int j);

/* -- kinematic Kalman filter with its accelerometer-bias state, 3 states (KkfBias) -- */
RKSE_DECL_CONFIGURE_INIT_BIAS(kkf_bias, kalman_coeffs)
RKSE_DECL_STEP_CALLS(kkf_bias)
/** P[i][j] (um, um/s, um/s^2); 0 outside 0..2. */
RKSE_S RKSE_N(kkf_bias_covariance)(const RKSE_N(kkf_bias)* e, int i, int j);

/* -- encoder tracking loop pll (PllEstimator; encoder-only; off-nominal h: the gains scaled by h,
 * a long gap as 2^m sub-steps, pll_estimator.hpp) -- */
RKSE_DECL_CONFIGURE_INIT(pll, pll_coeffs)
RKSE_DECL_STEP_CALLS(pll)

/* -- encoder differentiator diff (DiffEstimator; encoder-only, y_hat = count * Delta: init's
 * y_offset_um is ignored; off-nominal h: alpha = exp(-w_c h) recomputed) -- */
RKSE_DECL_CONFIGURE_INIT(diff, diff_coeffs)
RKSE_DECL_STEP_CALLS(diff)

/* -- SSE / RKSE behind the sensor guard (SensorGuard<KinematicEstimator>) -- */
/** Constructs the guarded estimator: c and mode as *_estimator_configure, g the guard. */
rkse_status_t RKSE_N(guard_configure)(RKSE_N(guard)* e, const RKSE_N(estimator_coeffs)* c, uint8_t mode,
                                      const RKSE_N(guard_config)* g);
rkse_status_t RKSE_N(guard_init)(RKSE_N(guard)* e, int64_t count, RKSE_S a_m_mps2, RKSE_S y_offset_um, RKSE_S v_mps);
/** One sample (count, a_m) at the nominal period; the result carries the RKSE_STATUS_ENCODER_*,
 * RKSE_STATUS_ACCEL_* flags of what the guard did. */
rkse_status_t RKSE_N(guard_step)(RKSE_N(guard)* e, int64_t count, RKSE_S a_m_mps2);
/** As *_guard_step over a measured interval h_s (late, missing or jittered samples). */
rkse_status_t RKSE_N(guard_step_h)(RKSE_N(guard)* e, int64_t count, RKSE_S a_m_mps2, RKSE_S h_s);
rkse_status_t RKSE_N(guard_get)(const RKSE_N(guard)* e, RKSE_N(estimate)* out);
/** The count the estimator last used (the previous one while a glitch is held back). */
int64_t RKSE_N(guard_accepted_count)(const RKSE_N(guard)* e);
/** The encoder-only tracker's acceleration and the bias estimate, m/s^2 (0 when off). */
RKSE_S RKSE_N(guard_encoder_accel)(const RKSE_N(guard)* e);
RKSE_S RKSE_N(guard_accel_bias)(const RKSE_N(guard)* e);

/* -- acceleration DOB, eq. (8) -- */
rkse_status_t RKSE_N(accel_dob_configure)(RKSE_N(accel_dob)* d, const RKSE_N(accel_dob_coeffs)* c);
/** Sample k: a_m(k) measured over [t_{k-1}, t_k) (m/s^2), u(k-1) applied over it (V). */
rkse_status_t RKSE_N(accel_dob_step)(RKSE_N(accel_dob)* d, RKSE_S a_m_mps2, RKSE_S u_prev_v);
rkse_status_t RKSE_N(accel_dob_reset)(RKSE_N(accel_dob)* d);
/** Compensation u_d(k), V (0 if not configured). */
RKSE_S RKSE_N(accel_dob_u_d)(const RKSE_N(accel_dob)* d);
/** k_f u_d, N: the disturbance force estimate (0 if not configured). */
RKSE_S RKSE_N(accel_dob_force_n)(const RKSE_N(accel_dob)* d);

/* -- position DOB, eq. (51) -- */
rkse_status_t RKSE_N(position_dob_configure)(RKSE_N(position_dob)* d, const RKSE_N(position_dob_coeffs)* c);
rkse_status_t RKSE_N(position_dob_init)(RKSE_N(position_dob)* d, int64_t count);
rkse_status_t RKSE_N(position_dob_step)(RKSE_N(position_dob)* d, int64_t count, RKSE_S u_prev_v);
/** Back to not initialised (the next step initialises at its count). */
rkse_status_t RKSE_N(position_dob_reset)(RKSE_N(position_dob)* d);
/** Compensation d_hat(k), V (0 if not configured). */
RKSE_S RKSE_N(position_dob_d_hat)(const RKSE_N(position_dob)* d);

/* -- IMP controller, eq. (48) -- */
rkse_status_t RKSE_N(imp_configure)(RKSE_N(imp)* m, const RKSE_N(imp_coeffs)* c);
/** Sample k: x_hat(k) = [y_hat um; v_hat m/s], reference y_r(k) um, u_other_v added downstream. */
rkse_status_t RKSE_N(imp_step)(RKSE_N(imp)* m, RKSE_S y_hat_um, RKSE_S v_hat_mps, RKSE_S y_r_um, RKSE_S u_other_v);
rkse_status_t RKSE_N(imp_reset)(RKSE_N(imp)* m);
/** u_c(k) of the last step, V (0 if not configured). */
RKSE_S RKSE_N(imp_u_c)(const RKSE_N(imp)* m);

/* -- composed servo, Fig. 6 (servo.hpp): rkse_*_servo with the kinematic estimator (the paper's),
 * rkse_*_servo_<est> with another (crossing: rkse_ct; bias: rkse_bias; kkf, kkf_bias; pll; diff) -- */
#define RKSE_DECL_SERVO_CALLS(name, coeffs)                                                           \
  rkse_status_t RKSE_N(name##_configure)(RKSE_N(name)* s, const RKSE_N(coeffs)* c);                   \
  /* Controller tick at t_k: encoder count, measured acceleration (m/s^2), reference y_r (um);       \
   * *_u() is then the drive voltage u(k) to hold over [t_k, t_{k+1}). */                            \
  rkse_status_t RKSE_N(name##_step)(RKSE_N(name)* s, int64_t count, RKSE_S a_m_mps2, RKSE_S y_r_um);  \
  /* Estimator tick between controller ticks (estimator_ratio N > 1). */                             \
  rkse_status_t RKSE_N(name##_estimator_step)(RKSE_N(name)* s, int64_t count, RKSE_S a_m_mps2);       \
  /* Back to the start: the next step initialises the estimator at its count, everything at rest. */ \
  rkse_status_t RKSE_N(name##_reset)(RKSE_N(name)* s);                                                \
  /* Drive voltage u(k) = u_c(k) + u_d(k), V; never NaN (0 if not configured). */                    \
  RKSE_S RKSE_N(name##_u)(const RKSE_N(name)* s);                                                     \
  /* Controller output u_c(k) and DOB compensation u_d(k), V. */                                      \
  RKSE_S RKSE_N(name##_u_c)(const RKSE_N(name)* s);                                                   \
  RKSE_S RKSE_N(name##_u_d)(const RKSE_N(name)* s);                                                   \
  /* The servo's estimator state (count, offset, velocity, y_hat in double). */                      \
  rkse_status_t RKSE_N(name##_estimate)(const RKSE_N(name)* s, RKSE_N(estimate)* out);
/* With the edge age of the latest count change passed with the count (rkse_edge, rkse_ct_edge). */
#define RKSE_DECL_SERVO_EDGE_CALLS(name)                                                              \
  rkse_status_t RKSE_N(name##_step_edge)(RKSE_N(name)* s, int64_t count, RKSE_S edge_age_s, RKSE_S a_m_mps2, \
                                         RKSE_S y_r_um);                                              \
  rkse_status_t RKSE_N(name##_estimator_step_edge)(RKSE_N(name)* s, int64_t count, RKSE_S edge_age_s, RKSE_S a_m_mps2);
RKSE_DECL_SERVO_CALLS(servo, servo_coeffs)
RKSE_DECL_SERVO_EDGE_CALLS(servo)
RKSE_DECL_SERVO_CALLS(servo_crossing, servo_crossing_coeffs)
RKSE_DECL_SERVO_EDGE_CALLS(servo_crossing)
RKSE_DECL_SERVO_CALLS(servo_bias, servo_bias_coeffs)
RKSE_DECL_SERVO_CALLS(servo_kkf, servo_kalman_coeffs)
RKSE_DECL_SERVO_CALLS(servo_kkf_bias, servo_kalman_coeffs)
RKSE_DECL_SERVO_CALLS(servo_pll, servo_pll_coeffs)
RKSE_DECL_SERVO_CALLS(servo_diff, servo_diff_coeffs)
#undef RKSE_DECL_SERVO_CALLS
#undef RKSE_DECL_SERVO_EDGE_CALLS

#undef RKSE_DECL_STEP_CALLS
#undef RKSE_DECL_CONFIGURE_INIT
#undef RKSE_DECL_CONFIGURE_INIT_BIAS
#undef RKSE_DECL_EDGE_CALLS
