#include "rkse/design/crossing.hpp"
#include "float_fields.hpp"

#include <cmath>

namespace rkse::design {

CrossingDesign design_crossing(const CrossingSpec& spec) {
  require_positive("accel_noise_psd_m2ps3", spec.accel_noise_psd_m2ps3);
  require_positive("resolution_um", spec.resolution_um);
  require_positive("step_s", spec.step_s);
  require_positive("ky", spec.ky);
  require_positive("initial_v_std_mps", spec.initial_v_std_mps);
  require_nonnegative("edge_resolution_s", spec.edge_resolution_s);
  if (!std::isfinite(spec.initial_y_std_um)) throw DesignError("initial_y_std_um", "must be finite");
  if (!std::isfinite(spec.boundary_std_um)) throw DesignError("boundary_std_um", "must be finite");
  if (spec.boundary_std_um == 0) throw DesignError("boundary_std_um", "must be > 0 (or < 0 for the default)");
  if (!rkse::detail::known_input_hold(spec.input_hold))
    throw DesignError("input_hold", "must be zoh, foh or newest");

  // The process noise of the kinematic Kalman filter's model (design_kalman: Van Loan for white
  // noise, sigma^2 Gamma Gamma^T for a held sample), 2 states.
  KalmanSpec ks;
  ks.accel_noise_psd_m2ps3 = spec.accel_noise_psd_m2ps3;
  ks.noise_model = spec.noise_model;
  ks.resolution_um = spec.resolution_um;
  ks.step_s = spec.step_s;
  ks.ky = spec.ky;
  const KalmanDesign kd = design_kalman(ks);

  CrossingDesign d;
  d.spec = spec;
  d.phi = kd.phi;
  d.q = kd.q;
  d.gamma_zoh = spec.ky * kd.gamma;
  // First-order hold: u linear from u0 to u1 over [0, h] is u0 + (u1 - u0) t / h; with the
  // augmented state [x; u; du/dt], expm([[A, B, 0], [0, 0, 1], [0, 0, 0]] h) gives
  // x(h) = Phi x0 + G1 u0 + G2 (u1 - u0) / h, so g_prev = G1 - G2 / h, g_new = G2 / h.
  const double h = spec.step_s;
  MatrixXd m = MatrixXd::Zero(4, 4);
  m(0, 1) = 1;
  m(1, 2) = spec.ky;
  m(2, 3) = 1;
  const MatrixXd e = expm(m * h);
  d.gamma_foh = MatrixXd(2, 2);
  d.gamma_foh.col(0) = e.block(0, 2, 2, 1) - e.block(0, 3, 2, 1) / h;
  d.gamma_foh.col(1) = e.block(0, 3, 2, 1) / h;

  CrossingCoeffs<double>& c = d.coeffs;
  c.ky = spec.ky;
  c.delta_um = spec.resolution_um;
  c.step_s = h;
  c.q_w = spec.ky * spec.ky * spec.accel_noise_psd_m2ps3;
  c.noise_held = spec.noise_model == AccelNoiseModel::held_per_sample ? 1 : 0;
  c.q[0] = d.q(0, 0);
  c.q[1] = d.q(0, 1);
  c.q[2] = d.q(1, 1);
  c.input_hold = spec.input_hold;
  const bool foh = spec.input_hold == CrossingInput::foh, newest = spec.input_hold == CrossingInput::newest;
  for (int i = 0; i < 2; ++i) {
    c.gamma_prev[i] = foh ? d.gamma_foh(i, 0) : newest ? 0.0 : d.gamma_zoh(i);  // newest: the ZOH column
    c.gamma_new[i] = foh ? d.gamma_foh(i, 1) : newest ? d.gamma_zoh(i) : 0.0;    // of the new sample
  }
  const double y_std = spec.initial_y_std_um < 0 ? spec.resolution_um / std::sqrt(12.0) : spec.initial_y_std_um;
  const double w_std = spec.ky * spec.initial_v_std_mps;
  c.p0[0] = y_std * y_std;
  c.p0[1] = 0;
  c.p0[2] = w_std * w_std;
  c.p_ww_max = w_std * w_std;
  c.p_yy_max = spec.resolution_um * spec.resolution_um / 12;
  const double b_std = spec.boundary_std_um < 0 ? 1e-3 * spec.resolution_um : spec.boundary_std_um;
  c.r_min_um2 = b_std * b_std;
  c.edge_std_s = spec.edge_resolution_s / std::sqrt(12.0);
  return d;
}

CrossingCoeffs<float> to_float(const CrossingCoeffs<double>& c) { return detail::float_fields(c); }

}  // namespace rkse::design
