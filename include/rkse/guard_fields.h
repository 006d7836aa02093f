/* The one field list of the sensor guard's configuration (rkse/sensor_guard.hpp). Everything that
 * names the fields is generated from it: the C++ struct rkse::GuardConfig<S> and its validation,
 * the C structs rkse_f/d_guard_config (rkse.h), the C API's copy between them
 * (src/capi/rkse_c.cpp), the float conversion (rkse::design::to_float), the C-header emitter
 * (rkse::io::emit_c_header) and the summary of `rkse replay --guard`.
 *
 * Every number is precomputed by rkse::design::design_guard (src/design/guard.cpp) from the
 * resolution Delta, the period h and k_y of the guarded estimator, the accelerometer's noise, bias,
 * range and quantisation step, and the estimator's own impulse responses; docs/estimators.md
 * "Sensor faults" derives them. Firmware takes them from `rkse design --emit-c FILE --guard`.
 *
 * RKSE_GUARD_CONFIG_FIELDS(SCALAR, INTEGER) expands
 *   SCALAR(name, default, comment)    one Scalar
 *   INTEGER(name, default, comment)   an int32_t (int in C++)
 * in declaration order. Units: um, m/s, m/s^2, s. C99 and C++ alike. */
#ifndef RKSE_GUARD_FIELDS_H
#define RKSE_GUARD_FIELDS_H

#define RKSE_GUARD_CONFIG_FIELDS(SCALAR, INTEGER)                                                          \
  INTEGER(encoder_check, 0, "1: every count is checked against the positions the motion allows (glitch, "  \
                            "lost counts, stuck encoder); 0: off")                                        \
  SCALAR(edge_allowance_um, 0, "how far a reading may lie outside the cell of the true position, um")      \
  INTEGER(reanchor_samples, 3, "consecutive inconsistent counts before re-anchoring (< 1 acts as 1)")      \
  SCALAR(ref_gain_y, 0, "the reference predictor's gain on the innovation, position (um per um)")          \
  SCALAR(ref_gain_v_per_um, 0, "the reference predictor's gain on the innovation, velocity (m/s per um)")   \
  SCALAR(v_error_mps, 0, "bound of the reference's velocity error from quantisation, noise and bias, m/s") \
  SCALAR(motion_spike_s, 0, "velocity-error bound per m/s^2 of the last sample's |a_m|, s")              \
  SCALAR(motion_gain_s, 0, "velocity-error bound per m/s^2 of the motion filter (|a_m| decayed), s")      \
  SCALAR(motion_pole, 0, "decay per sample of the motion filter, in [0, 1)")                               \
  SCALAR(initial_v_error_mps, 0, "velocity-error bound of the start (initial state), m/s")                 \
  SCALAR(initial_pole, 0, "decay per sample of the start's bound, in [0, 1)")                              \
  SCALAR(accel_fault_gain_s, 0, "the start's bound grows by this per m/s^2 of a stuck or non-finite a_m, s") \
  SCALAR(accel_noise_mps2, 0, "bound of one sample's accelerometer noise, z sigma, m/s^2")                \
  SCALAR(accel_bias_mps2, 0, "bound of the accelerometer's bias and rounding (half an ADC step), m/s^2")  \
  SCALAR(accel_error_gain_s, 0, "velocity-error bound per m/s^2 of a constant accelerometer error, s")      \
  INTEGER(suspend_samples, 0, "samples the encoder check stays off after a saturated a_m (settling)")      \
  INTEGER(initial_suspend_samples, 0, "samples the encoder check stays off after init (the start unknown)")  \
  SCALAR(accel_range_mps2, 39.2, "the accelerometer's range, m/s^2 (0: no saturation check)")              \
  INTEGER(accel_stuck_samples, 0, "identical a_m samples (count moving) taken as a dropout; 0: off")       \
  SCALAR(tracker_alpha, 0, "encoder-only acceleration tracker: gain alpha (0: no tracker)")                \
  SCALAR(tracker_beta_per_s, 0, "tracker gain beta / T, 1/s")                                              \
  SCALAR(tracker_gamma_per_s2, 0, "tracker gain gamma / T^2, 1/s^2")                                       \
  SCALAR(tracker_accel_noise_mps2, 0, "std of the tracker's acceleration from quantisation alone, m/s^2")  \
  SCALAR(bias_rate_per_s, 0, "1 / tau of the accelerometer-bias estimate, 1/s (0: off; needs the tracker)")

#endif /* RKSE_GUARD_FIELDS_H */
