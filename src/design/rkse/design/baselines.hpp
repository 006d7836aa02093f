// Design of the baseline estimators of issue 6 (docs/baselines.md): the kinematic Kalman filter
// (kkf, Jeon & Tomizuka 2007), the encoder tracking loop (pll) and the encoder differentiator
// (diff). Each function validates its spec, throws DesignError naming the offending parameter,
// and returns the plain coefficient struct the real-time core consumes.
#pragma once
#include <cmath>
#include <complex>
#include <vector>

#include "rkse/design/linalg.hpp"
#include "rkse/diff_estimator.hpp"
#include "rkse/kalman_estimator.hpp"
#include "rkse/pll_estimator.hpp"

namespace rkse::design {

/// How the accelerometer noise n_a enters the model.
enum class AccelNoiseModel {
  /// Continuous white noise of two-sided density q_a: Q by Van Loan's integral.
  white,
  /// One independent sample per period h, held over it (what a sampled a_m is): variance
  /// sigma^2 = q_a / h, Q = sigma^2 Gamma Gamma^T exactly.
  held_per_sample,
};

/// Two-sided density q_a ((m/s^2)^2/Hz = m^2/s^3) of a held sample noise of std sigma over h.
double accel_psd_from_sample_std(double sigma_mps2, double step_s);

/// Standard gravity, m/s^2 per g (the unit of a datasheet's noise density).
inline constexpr double kStandardGravityMps2 = 9.80665;
/// The datasheet's noise density n (ug/sqrt(Hz), one-sided amplitude spectral density, as
/// datasheets print it) as the two-sided PSD q_a the estimators take: q_a = (n 9.80665e-6)^2 / 2
/// ((m/s^2)^2/Hz). The one conversion (docs/estimators.md "Settings").
inline double accel_psd_from_density_ug(double ug_per_sqrt_hz) {
  const double a = ug_per_sqrt_hz * 1e-6 * kStandardGravityMps2;
  return 0.5 * a * a;
}
/// Its inverse: n = sqrt(2 q_a) / 9.80665e-6.
inline double accel_density_ug_from_psd(double q_a) { return std::sqrt(2 * q_a) / (1e-6 * kStandardGravityMps2); }

struct KalmanSpec {
  double accel_noise_psd_m2ps3 = 1.25e-7;  // q_a (default: sigma = 0.05 m/s^2 per 50 us sample)
  AccelNoiseModel noise_model = AccelNoiseModel::held_per_sample;
  bool bias_state = false;                 // 3 states: accelerometer bias b_a
  double bias_walk_psd_m2ps5 = 1e-6;       // q_b of the bias random walk ((m/s^3)^2/Hz); > 0 with bias_state
  double resolution_um = 10;               // Delta; R = Delta^2 / 12
  double step_s = 50e-6;                   // h
  double ky = 1e6;                         // um per m
  KalmanGainMode mode = KalmanGainMode::steady_state;
  double initial_v_std_mps = 0.01;         // P0 velocity std (time-varying mode)
  double initial_bias_std_mps2 = 0.1;      // P0 bias std (3 states)
};

struct KalmanDesign {
  KalmanSpec spec;
  int states = 2;
  MatrixXd a;        // continuous A, balanced units (um, um/s, um/s^2)
  MatrixXd phi;      // expm(A h)
  VectorXd gamma;    // ZOH column of the input k_y a_m
  MatrixXd q;        // discrete process noise
  double r_um2 = 0;  // Delta^2 / 12
  MatrixXd p_prior;  // DARE solution: steady-state a priori covariance
  MatrixXd p_post;   // steady-state a posteriori covariance (I - K C) P_prior
  VectorXd k;        // steady-state gain P_prior C^T / (C P_prior C^T + R)
  std::vector<Complex> eigenvalues;  // of (I - K C) Phi: the filter's discrete poles
  KalmanCoeffs<double> coeffs;
};

/// Phi, Gamma and Q from expm / Van Loan (independent of the closed forms of the core), the DARE
/// (filter form, dare(Phi^T, C^T, Q, R)), the gain and P0. Throws DesignError naming the
/// parameter: accel_noise_psd_m2ps3 > 0, bias_walk_psd_m2ps5 > 0 with bias_state,
/// resolution_um, step_s, ky > 0, initial_*_std >= 0 and finite.
KalmanDesign design_kalman(const KalmanSpec& spec);
KalmanCoeffs<float> to_float(const KalmanCoeffs<double>& c);

struct PllSpec {
  double bandwidth_hz = 30;   // w / (2 pi); the -3 dB bandwidth is 2.48 times this
  double resolution_um = 10;
  double step_s = 50e-6;
  double ky = 1e6;
};

struct PllDesign {
  PllSpec spec;
  double w_rad_s = 0;
  double kp_per_s = 0;         // 2 w
  double ki_per_s2 = 0;        // w^2
  double minus3db_hz = 0;      // continuous loop: sqrt(3 + sqrt(10)) w / (2 pi)
  std::vector<Complex> eigenvalues;  // of the discrete loop at h
  PllCoeffs<double> coeffs;
};

/// k_p = 2 w, k_i = w^2. Throws DesignError("bandwidth_hz") unless k_p h < 1 (the firmware's
/// stability rule; the discrete loop is then stable by Jury's test) and bandwidth_hz > 0.
PllDesign design_pll(const PllSpec& spec);
PllCoeffs<float> to_float(const PllCoeffs<double>& c);

/// -3 dB frequency of (2 w s + w^2) / (s + w)^2 divided by w: sqrt(3 + sqrt(10)) = 2.4824.
double pll_minus3db_ratio();

struct DiffSpec {
  double cutoff_hz = 500;     // f_c of the velocity low-pass
  double resolution_um = 10;
  double step_s = 50e-6;
  double ky = 1e6;
};

struct DiffDesign {
  DiffSpec spec;
  double cutoff_rad_s = 0;
  double alpha = 0;           // exp(-2 pi f_c h)
  DiffCoeffs<double> coeffs;
};

/// Throws DesignError("cutoff_hz") unless 0 < f_c < 1 / (2 h).
DiffDesign design_diff(const DiffSpec& spec);
DiffCoeffs<float> to_float(const DiffCoeffs<double>& c);

}  // namespace rkse::design
