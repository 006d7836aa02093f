/* The one field list of each real-time estimator's coefficients. Everything that names the fields
 * is generated from its list: the C++ struct (e.g. rkse::EstimatorCoeffs<S>, kinematic_estimator.hpp)
 * and its validation, the C structs (rkse_f/d_estimator_coeffs, rkse.h), the C API's copy between
 * them (src/capi/rkse_c.cpp), the float conversion (rkse::design::to_float), the C-header emitter
 * (rkse::io::emit_c_header) and the tests that compare them field by field
 * (rkse/detail/field_list.hpp has the C++ side).
 *
 * Every list here (and in rkse/control_fields.h) is a macro LIST(SCALAR, VECTOR, MATRIX, CHOICE)
 * that expands
 *   SCALAR(name, default, comment)             one Scalar
 *   VECTOR(name, n, comment)                   Scalar name[n], default all zero
 *   MATRIX(name, n, default, comment)          Scalar name[n][n], default identity or zero
 *   CHOICE(name, cpp_type, default, comment)   an enumeration: uint8_t in C, cpp_type in C++
 * in declaration order. Units: um, m/s, s. C99 and C++ alike. The lists: the kinematic estimator
 * (SSE/RKSE, rkse_edge), the crossing-time estimator (rkse_ct, rkse_ct_edge), the bias-state RKSE
 * (rkse_bias), the kinematic Kalman filter (kkf, both gain modes, with or without the bias
 * state), the tracking loop (pll) and the differentiator (diff). */
#ifndef RKSE_ESTIMATOR_FIELDS_H
#define RKSE_ESTIMATOR_FIELDS_H

/* Values of the CHOICE fields (C spelling; C++: rkse::DiscreteForm, rkse::TransitionRule). */
#define RKSE_FORM_PAPER 0u   /* phi, gamma_u: the continuous estimator (15) over h, y_q held (the paper's) */
#define RKSE_FORM_CURRENT 1u /* phi, gamma_u: predict with the kinematic model, correct with y_q(k) */
#define RKSE_TRANSITION_BOUNDARY 0u  /* eq. (26): the estimate is set to the boundary crossed */
#define RKSE_TRANSITION_IF_OUTSIDE 1u /* only an estimate still outside the new cell is moved to it */

#define RKSE_ESTIMATOR_COEFF_FIELDS(SCALAR, VECTOR, MATRIX, CHOICE)                                   \
  SCALAR(ky, 1e6, "position scale k_y, um per m, eq. (12)")                                          \
  SCALAR(b, 1, "input scale of B_r = [0; b]: 1 for a_m, k_f/M for u_c")                              \
  SCALAR(l1, 0, "L = [l1; l2] of the continuous design, eq. (15), (33)")                             \
  SCALAR(l2, 0, "L = [l1; l2] of the continuous design, eq. (15), (33)")                             \
  SCALAR(h1, 1, "reset direction H = [h1; h2], eq. (17); h1 must be 1")                              \
  SCALAR(h2, 0, "reset direction H = [h1; h2], eq. (17)")                                            \
  SCALAR(delta_um, 10, "encoder resolution Delta, eq. (3), um per count")                            \
  SCALAR(step_s, 50e-6, "nominal sample period h, s")                                                \
  MATRIX(phi, 2, identity, "state transition over h: expm(A_e h) (paper form) or (I - K C) Phi_r (current)") \
  VECTOR(gamma_u, 2, "input column over h: ZOH of [0; b] through A_e (paper) or (I - K C) Gamma_r")  \
  SCALAR(k1, 0, "current form: correction gain K = [k1; k2] on y_q(k) - y_hat-(k); 0 in paper form") \
  SCALAR(k2, 0, "current form: correction gain K = [k1; k2]; 0 in paper form")                      \
  SCALAR(reset_interval_s, 0, "saturation reset interval T of eq. (22); 0 = every sample")           \
  CHOICE(form, DiscreteForm, paper, "RKSE_FORM_PAPER or RKSE_FORM_CURRENT")                          \
  CHOICE(transition, TransitionRule, boundary, "RKSE_TRANSITION_BOUNDARY or _IF_OUTSIDE")

/* The first three fields of every list below: k_y, the encoder and the nominal period. */
#define RKSE_ENCODER_FIELDS(SCALAR)                                                                   \
  SCALAR(ky, 1e6, "position scale k_y, um per m, eq. (12)")                                          \
  SCALAR(delta_um, 10, "encoder resolution Delta, eq. (3), um per count")                            \
  SCALAR(step_s, 50e-6, "nominal sample period h, s")

/* The crossing-time estimator's coefficients (rkse::CrossingCoeffs<S>, crossing_estimator.hpp;
 * C: rkse_f/d_crossing_coeffs), the same four kinds of entry. Balanced units: y in um, w = k_y v
 * in um/s; P entries [P_yy, P_yw, P_ww] in um^2, um^2/s, um^2/s^2. */
#define RKSE_INPUT_HOLD_ZOH 0u /* a_m(k-1) held over [t_{k-1}, t_k] */
#define RKSE_INPUT_HOLD_FOH 1u /* a_m linear from a_m(k-1) to a_m(k) over [t_{k-1}, t_k] */
#define RKSE_INPUT_HOLD_NEWEST 2u /* a_m(k) held over [t_{k-1}, t_k]: a force held over the period, read at its end */

#define RKSE_CROSSING_COEFF_FIELDS(SCALAR, VECTOR, MATRIX, CHOICE)                                     \
  RKSE_ENCODER_FIELDS(SCALAR)                                                                        \
  SCALAR(q_w, 0, "k_y^2 q_a: two-sided density of the accelerometer noise, um^2/s^3")               \
  SCALAR(noise_held, 1, "1: the a_m noise is one sample held over h; 0: continuous white")           \
  VECTOR(q, 3, "process noise over the nominal h: [Q_yy, Q_yw, Q_ww]")                              \
  VECTOR(gamma_prev, 2, "input column of k_y a_m(k-1) over the nominal h, [y; w]")                 \
  VECTOR(gamma_new, 2, "input column of k_y a_m(k) over the nominal h (0 for the ZOH input)")       \
  VECTOR(p0, 3, "covariance at init: [P_yy, P_yw, P_ww]")                                           \
  SCALAR(p_yy_max, 100.0 / 12, "largest P_yy, um^2 (Delta^2/12): beyond it the cell is a measurement")\
  SCALAR(p_ww_max, 1e16, "cap on P_ww, um^2/s^2 (no less certain of the speed than the prior)")      \
  SCALAR(r_min_um2, 1e-4, "variance floor of a crossing measurement (boundary placement), um^2")     \
  SCALAR(edge_std_s, 0, "std of an edge timestamp's error (capture clock period / sqrt(12)), s")     \
  CHOICE(input_hold, CrossingInput, foh, "RKSE_INPUT_HOLD_ZOH, RKSE_INPUT_HOLD_FOH or RKSE_INPUT_HOLD_NEWEST")

/* The bias-state RKSE's coefficients (rkse::BiasCoeffs<S>, bias_estimator.hpp): state
 * x = [y; v; b_a] in um, m/s, m/s^2, the current form only (predict with a_m - b_a, correct with
 * y_q(k)); matrices row major. */
#define RKSE_BIAS_COEFF_FIELDS(SCALAR, VECTOR, MATRIX, CHOICE)                                        \
  RKSE_ENCODER_FIELDS(SCALAR)                                                                        \
  VECTOR(phi, 9, "(I - K C) Phi_r over the nominal h, row major")                                    \
  VECTOR(gamma_u, 3, "(I - K C) Gamma_r: the column of a_m(k-1) over the nominal h")                \
  VECTOR(k, 3, "correction gain K on y_q(k) - y_hat-(k): [um/um, (m/s)/um, (m/s^2)/um]")            \
  VECTOR(h, 3, "reset direction H of eq. (17) for the 3-state error dynamics; h[0] must be 1")       \
  SCALAR(reset_interval_s, 0, "saturation reset interval T of eq. (22); 0 = every sample")           \
  CHOICE(transition, TransitionRule, if_outside, "RKSE_TRANSITION_BOUNDARY or _IF_OUTSIDE")

/* The kinematic Kalman filter's coefficients (rkse::KalmanCoeffs<S>, kalman_estimator.hpp; C:
 * rkse_f/d_kalman_coeffs), both gain modes and either state count: 3 x 3 storage, the 2-state
 * filter (kkf) uses the upper-left 2 x 2, the 3-state one (kkf with its bias state) all of it.
 * Balanced units: y in um, w = k_y v in um/s, beta = k_y b_a in um/s^2. */
#define RKSE_GAIN_STEADY_STATE 0u /* the design-time (DARE) gain k, P not propagated */
#define RKSE_GAIN_TIME_VARYING 1u /* the full filter: P propagated from p0, the gain from it */

#define RKSE_KALMAN_COEFF_FIELDS(SCALAR, VECTOR, MATRIX, CHOICE)                                       \
  RKSE_ENCODER_FIELDS(SCALAR)                                                                        \
  SCALAR(q_w, 0, "k_y^2 q_a, um^2/s^3: continuous two-sided density of the accelerometer noise")     \
  SCALAR(q_beta, 0, "bias random-walk density, um^2/s^5 (3-state filter only)")                      \
  SCALAR(noise_held, 0, "1: the a_m noise is one sample held over h; 0: continuous white")           \
  SCALAR(r_um2, 100.0 / 12, "measurement variance R = Delta^2 / 12, um^2")                           \
  CHOICE(mode, KalmanGainMode, steady_state, "RKSE_GAIN_STEADY_STATE or RKSE_GAIN_TIME_VARYING")     \
  MATRIX(phi, 3, identity, "state transition over the nominal h")                                    \
  VECTOR(gamma, 3, "input column of k_y a_m over the nominal h")                                     \
  MATRIX(q, 3, zero, "discrete process noise Q over the nominal h")                                  \
  VECTOR(k, 3, "steady-state (a posteriori) gain, balanced units")                                   \
  MATRIX(p0, 3, zero, "covariance at init (time-varying mode)")

/* The encoder tracking loop's coefficients (rkse::PllCoeffs<S>, pll_estimator.hpp; C:
 * rkse_f/d_pll_coeffs; from rkse::design::design_pll). */
#define RKSE_PLL_COEFF_FIELDS(SCALAR, VECTOR, MATRIX, CHOICE)                                          \
  RKSE_ENCODER_FIELDS(SCALAR)                                                                        \
  SCALAR(kp_per_s, 0, "k_p = 2 w, 1/s")                                                              \
  SCALAR(ki_per_s2, 0, "k_i = w^2, 1/s^2")

/* The encoder differentiator's coefficients (rkse::DiffCoeffs<S>, diff_estimator.hpp; C:
 * rkse_f/d_diff_coeffs; from rkse::design::design_diff). */
#define RKSE_DIFF_COEFF_FIELDS(SCALAR, VECTOR, MATRIX, CHOICE)                                         \
  RKSE_ENCODER_FIELDS(SCALAR)                                                                        \
  SCALAR(cutoff_rad_s, 0, "corner w_c = 2 pi f_c of the velocity low-pass, rad/s")                   \
  SCALAR(alpha, 0, "exp(-w_c h) for the nominal h")

#endif /* RKSE_ESTIMATOR_FIELDS_H */
