/* The field lists of the servo's other parts: the two disturbance observers and the IMP
 * controller (disturbance_observer.hpp, imp_controller.hpp). As rkse/estimator_fields.h, every
 * place that names the fields is generated from the list: the C++ structs rkse::AccelDobCoeffs<S>,
 * PositionDobCoeffs<S>, ImpCoeffs<S> and their validation, the C structs rkse_f/d_accel_dob_coeffs,
 * _position_dob_coeffs, _imp_coeffs (rkse.h), the C API's copies, rkse::design::to_float and the
 * C-header emitter. The same four kinds of entry (SCALAR, VECTOR, MATRIX, CHOICE), in declaration
 * order; matrices row major. Units: um, m/s, V, N, kg, s. C99 and C++ alike. */
#ifndef RKSE_CONTROL_FIELDS_H
#define RKSE_CONTROL_FIELDS_H

/* The acceleration DOB of eq. (8) (rkse::design::design_accel_dob). */
#define RKSE_ACCEL_DOB_COEFF_FIELDS(SCALAR, VECTOR, MATRIX, CHOICE)                                   \
  SCALAR(kf_n_per_v, 50, "k_f, N/V")                                                                 \
  SCALAR(mass_kg, 3.31, "nominal M, kg")                                                             \
  SCALAR(tau, 0, "tau of eq. (8), N s/V (bandwidth k_f/(2 pi tau) Hz)")                              \
  SCALAR(gamma, 0, "per-sample integrator gain, V per N (T_s/tau for the ZOH integrator)")           \
  SCALAR(step_s, 2e-4, "controller period T_s, s")

/* The position DOB of eq. (51) (rkse::design::design_position_dob). */
#define RKSE_POSITION_DOB_COEFF_FIELDS(SCALAR, VECTOR, MATRIX, CHOICE)                                \
  MATRIX(phi, 3, identity, "expm(A T_s)")                                                           \
  VECTOR(gamma_u, 3, "ZOH column of B_u over T_s, per V")                                            \
  VECTOR(s_y, 3, "A^-1 B_y: jump of the state e per um of y_q")                                      \
  VECTOR(c, 3, "d_hat = C e, V")                                                                     \
  SCALAR(delta_um, 10, "encoder resolution, um per count")                                           \
  SCALAR(step_s, 2e-4, "controller period T_s, s")

/* The IMP controller of eq. (48) (rkse::design::design_imp). */
#define RKSE_IMP_COEFF_FIELDS(SCALAR, VECTOR, MATRIX, CHOICE)                                         \
  MATRIX(e_im, 2, zero, "Phi_im - I of the internal model")                                          \
  VECTOR(gamma_im, 2, "ZOH input column of the internal model, per um")                              \
  VECTOR(kq, 2, "gains on the internal-model state q (k1, k2 for the emulation)")                    \
  VECTOR(kx, 2, "gains on x_hat = [y_hat um; v_hat m/s] (k3, k4 for the emulation)")                 \
  SCALAR(u_limit_v, 10, "drive limit, V")                                                            \
  SCALAR(w0_rad_s, 2 * 3.14159265358979323846 * 10, "reference frequency w0 of eq. (39), rad/s")     \
  SCALAR(step_s, 2e-4, "controller period T_s, s")

#endif /* RKSE_CONTROL_FIELDS_H */
