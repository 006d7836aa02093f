/* The one field list of the kinematic estimator's coefficients. Everything that names the fields
 * is generated from it: the C++ struct rkse::EstimatorCoeffs<S> (kinematic_estimator.hpp) and its
 * validation, the C structs rkse_f/d_estimator_coeffs (rkse.h), the C API's copy between them
 * (src/capi/rkse_c.cpp), the float conversion (rkse::design::to_float), the C-header emitter
 * (rkse::io::emit_c_header) and the tests that compare them field by field.
 *
 * RKSE_ESTIMATOR_COEFF_FIELDS(SCALAR, VECTOR, MATRIX, CHOICE) expands
 *   SCALAR(name, default, comment)             one Scalar
 *   VECTOR(name, n, comment)                   Scalar name[n], default all zero
 *   MATRIX(name, n, comment)                   Scalar name[n][n], default the identity
 *   CHOICE(name, cpp_type, default, comment)   an enumeration: uint8_t in C, cpp_type in C++
 * in declaration order. Units: um, m/s, s. C99 and C++ alike. */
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
  MATRIX(phi, 2, "state transition over h: expm(A_e h) (paper form) or (I - K C) Phi_r (current)") \
  VECTOR(gamma_u, 2, "input column over h: ZOH of [0; b] through A_e (paper) or (I - K C) Gamma_r")  \
  SCALAR(k1, 0, "current form: correction gain K = [k1; k2] on y_q(k) - y_hat-(k); 0 in paper form") \
  SCALAR(k2, 0, "current form: correction gain K = [k1; k2]; 0 in paper form")                      \
  SCALAR(reset_interval_s, 0, "saturation reset interval T of eq. (22); 0 = every sample")           \
  CHOICE(form, DiscreteForm, paper, "RKSE_FORM_PAPER or RKSE_FORM_CURRENT")                          \
  CHOICE(transition, TransitionRule, boundary, "RKSE_TRANSITION_BOUNDARY or _IF_OUTSIDE")

#endif /* RKSE_ESTIMATOR_FIELDS_H */
