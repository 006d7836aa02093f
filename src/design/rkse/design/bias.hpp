// Design of the RKSE with an accelerometer-bias state (rkse_bias, include/rkse/bias_estimator.hpp;
// docs/estimators.md "Accelerometer bias as a state").
#pragma once
#include <complex>
#include <optional>
#include <vector>

#include "rkse/bias_estimator.hpp"
#include "rkse/design/kinematic.hpp"
#include "rkse/design/linalg.hpp"

namespace rkse::design {

struct BiasSpec {
  double bandwidth_hz = 40;       // f_n of the 2-state design's pole pair, eq. (33)
  double zeta = 0.707;            // its damping
  double bias_bandwidth_hz = 10;  // the third, real pole at -2 pi f_b: how fast the bias is learnt
  double ky = 1e6;                // um per m
  double resolution_um = 10;      // Delta
  double step_s = 50e-6;          // h
  double reset_interval_s = 0;    // T of eq. (22), 0 = every sample
  std::optional<TransitionRule> transition;               // empty: the current form's default (if_outside)
  ResetDirection direction = ResetDirection::paper_lyapunov;
};

/// L = [a2; a1 / k_y; -a0 / k_y] for the poles of A_e at 2 pi f_n (-zeta +- j sqrt(1 - zeta^2))
/// and -2 pi f_b, s^3 + a2 s^2 + a1 s + a0 = (s^2 + 2 zeta w_n s + w_n^2)(s + w_b): the
/// characteristic polynomial of A_e = A - L C is s^3 + l1 s^2 + k_y l2 s - k_y l3.
Eigen::Vector3d bias_gain_from_bandwidth(double bandwidth_hz, double zeta, double bias_bandwidth_hz, double ky);
/// A = [[0, k_y, 0], [0, 0, -1], [0, 0, 0]] (x = [y; v; b_a], dv/dt = a_m - b_a) and A_e = A - L C.
Eigen::Matrix3d bias_a(double ky);
Eigen::Matrix3d bias_error_matrix(const Eigen::Vector3d& l, double ky);

/// The discrete model over h: Phi_r = expm(A h), Gamma_r (the ZOH of [0; 1; 0]).
Eigen::Matrix3d bias_phi_r(double ky, double h);
Eigen::Vector3d bias_gamma_r(double ky, double h);

struct BiasDesign {
  BiasSpec spec;           // as used (transition set)
  Eigen::Vector3d l;       // continuous design
  Eigen::Matrix3d a_e;
  std::vector<std::complex<double>> ae_eigenvalues;  // the designed poles lambda_i
  Eigen::Matrix3d phi;     // the discrete error dynamics (I - K C) Phi_r
  Eigen::Vector3d gamma;   // (I - K C) Gamma_r
  Eigen::Vector3d k;       // K: the eigenvalues of phi are exp(lambda_i h)
  std::vector<std::complex<double>> phi_eigenvalues;
  Eigen::Matrix3d p;       // Phi^T P Phi - P + I = 0 (in the direction's units)
  Eigen::Vector3d h;       // eq. (17) for three states, h(0) = 1
  BiasCoeffs<double> coeffs;
};

/// Validates the spec (bandwidths, zeta, k_y, Delta, h > 0; T >= 0 a whole multiple of h), places
/// the poles, forms K by Ackermann's formula for the pair (Phi_r, C Phi_r) with
/// p(z) = prod (z - exp(lambda_i h)) evaluated as prod ((Phi_r - I) + (1 - exp(lambda_i h)) I)
/// (expm1, so that h -> 0 loses nothing), solves the discrete Lyapunov equation and forms H.
/// Throws DesignError naming the parameter.
BiasDesign design_bias(const BiasSpec& spec);

BiasCoeffs<float> to_float(const BiasCoeffs<double>& c);

}  // namespace rkse::design
