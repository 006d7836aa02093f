// Design of the crossing-time estimator (rkse_ct, include/rkse/crossing_estimator.hpp,
// docs/estimators.md "The crossing-time estimator"): its process noise, input columns, prior and
// caps from the accelerometer's noise model, the encoder and the period.
#pragma once
#include "rkse/crossing_estimator.hpp"
#include "rkse/design/baselines.hpp"

namespace rkse::design {

struct CrossingSpec {
  double accel_noise_psd_m2ps3 = 1.25e-7;  // q_a, two-sided, as KalmanSpec
  AccelNoiseModel noise_model = AccelNoiseModel::held_per_sample;
  CrossingInput input_hold = CrossingInput::foh;
  double resolution_um = 10;               // Delta
  double step_s = 50e-6;                   // h
  double ky = 1e6;                         // um per m
  double initial_v_std_mps = 0.1;          // prior speed std: P0_ww, and the cap of P_ww
  double initial_y_std_um = -1;            // P0_yy std; < 0: Delta / sqrt(12) (uniform in the cell)
  double boundary_std_um = -1;             // std of where a boundary lies (r_min); < 0: 1e-3 Delta
  double edge_resolution_s = 0;            // capture clock period of the edge times (step_edge); the
                                           // timing error is uniform over it: edge_std = this / sqrt(12)
};

struct CrossingDesign {
  CrossingSpec spec;
  MatrixXd phi;        // expm(A h) of the double integrator (balanced units)
  VectorXd gamma_zoh;  // ZOH column of k_y a_m
  MatrixXd gamma_foh;  // [g_prev, g_new] of the first-order hold, from expm of the augmented system
  MatrixXd q;          // discrete process noise (design_kalman's Van Loan / held-sample Q)
  CrossingCoeffs<double> coeffs;
};

/// Throws DesignError naming the parameter: accel_noise_psd_m2ps3, resolution_um, step_s, ky,
/// initial_v_std_mps > 0, edge_resolution_s >= 0; input_hold and noise_model known.
CrossingDesign design_crossing(const CrossingSpec& spec);

CrossingCoeffs<float> to_float(const CrossingCoeffs<double>& c);

}  // namespace rkse::design
