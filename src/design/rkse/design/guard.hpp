// Design of the sensor guard (rkse/sensor_guard.hpp): every threshold of GuardConfig from the
// resolution Delta, the period h and k_y of the guarded estimator, the accelerometer's noise,
// bias, range and quantisation step, and the estimator's own impulse responses, computed by
// stepping a copy of the core estimator (its linear part for the RKSE). docs/estimators.md
// "Sensor faults" derives each number; the tests check them against Monte-Carlo runs.
#pragma once
#include <optional>
#include <vector>

#include "rkse/design/baselines.hpp"
#include "rkse/kinematic_estimator.hpp"
#include "rkse/sensor_guard.hpp"

namespace rkse::design {

/// What the guard knows of the sensors, and the false-alarm rate it is built for.
struct GuardSpec {
  double accel_noise_mps2 = 0;    // std of one accelerometer sample's white noise (the sensor's), m/s^2
  double accel_bias_mps2 = 0;     // bound of an uncompensated accelerometer bias, m/s^2
  double adc_step_mps2 = 0;       // the accelerometer's quantisation step (0: continuous values)
  double accel_range_mps2 = 39.2; // the sensor's range (0: no saturation check)
  /// Per sample: the probability that a Gaussian noise term exceeds its bound, and that a clean
  /// accelerometer repeats itself for a whole dropout run.
  double false_alarm_probability = 1e-9;
  /// How far a reading may lie outside the cell of the true position (the encoder's edge error);
  /// default Delta / 4.
  std::optional<double> edge_allowance_um;
  bool encoder_check = true;      // glitch, lost counts, stuck encoder
  bool dropout_check = true;
  int reanchor_samples = 3;
  std::optional<int> accel_stuck_samples;  // overrides the derived dropout run length (0: off)
  double tracker_hz = 0;          // encoder-only acceleration tracker (0: off); pole frequency
  double bias_tau_s = 0;          // accelerometer-bias estimate (needs the tracker; 0: off)
  /// Bound of the initial velocity's error; not given: the start is unknown and the encoder check
  /// waits until the reference has settled (suspend_samples after init).
  std::optional<double> initial_v_error_mps;
  std::optional<double> initial_y_error_um;  // bound of the initial position's error; default Delta/2
};

/// Gains (alpha, beta, gamma) of the alpha-beta-gamma tracker x = A x^- + K (y - x^-_p) with
/// K = [alpha, beta / T, gamma / T^2] whose three closed-loop poles are all at lambda:
/// det(zI - (I - K C) A) = z^3 + (alpha + beta + gamma/2 - 3) z^2 + (3 - 2 alpha - beta + gamma/2) z
/// + (alpha - 1) = (z - lambda)^3.
struct AbgGains {
  double alpha, beta, gamma;
};
AbgGains abg_gains(double lambda);

/// Two-sided standard-normal quantile: P(|N(0,1)| > z) = p.
double normal_two_sided_quantile(double p);

/// The largest probability (over the signal's position between ADC levels) that n consecutive
/// samples of a_m = signal + N(0, sigma^2), quantised with step q, are identical.
double repeat_probability(double sigma, double q, int n);

struct GuardDesign {
  GuardSpec spec;
  double resolution_um = 0, step_s = 0, ky = 0;
  double z = 0;                      // normal_two_sided_quantile(false_alarm_probability)
  // The reference predictor: the steady-state kinematic Kalman filter for this noise.
  double reference_noise_psd_m2ps3 = 0, reference_bandwidth_hz = 0;
  // v_error_mps = v_quantisation + z v_noise_std + v_bias + v_motion_noise:
  double v_quantisation_mps = 0;     // Delta/2 x L1 of the velocity's response to one count
  double v_noise_std_mps = 0;        // sigma x L2 of the velocity's response to one a_m sample
  double v_bias_mps = 0;             // bias x L1 of that response
  double v_motion_noise_mps = 0;     // the motion bound's slack for a_m = a + noise (+ bias) instead of a
  double accel_l1_s = 0;             // L1 of the motion kernel: the velocity error per m/s^2 of a constant |a|
  std::vector<double> motion_kernel; // the velocity error's response to the true acceleration a(t_j)
  double repeat_probability = 0;     // of a dropout run on a clean accelerometer
  int response_samples = 0;          // length of the computed responses
  GuardConfig<double> config;
};

/// The reference predictor of the guard: design_kalman for the spec's noise held per sample
/// (floored so that its bandwidth is at least 10 Hz), R = Delta^2 / 12.
KalmanDesign guard_reference(const GuardSpec& spec, double delta_um, double step_s, double ky);

/// The guard for an estimator of resolution Delta, period h and scale k_y (every threshold is
/// the reference predictor's, not the estimator's: docs/estimators.md "Sensor faults").
GuardDesign design_guard(const GuardSpec& spec, double delta_um, double step_s, double ky);
/// The same, Delta, h and k_y read from an estimator's coefficients (EstimatorCoeffs,
/// KalmanCoeffs, PllCoeffs, DiffCoeffs, PfCoeffs).
template <class Coeffs>
GuardDesign design_guard(const GuardSpec& spec, const Coeffs& estimator) {
  return design_guard(spec, static_cast<double>(estimator.delta_um), static_cast<double>(estimator.step_s),
                      static_cast<double>(estimator.ky));
}

GuardConfig<float> to_float(const GuardConfig<double>& c);

}  // namespace rkse::design
