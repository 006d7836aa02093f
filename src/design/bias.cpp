#include "rkse/design/bias.hpp"
#include "rkse/constants.hpp"

#include <cmath>

#include "rkse/design/errors.hpp"
#include "float_fields.hpp"

namespace rkse::design {

namespace {
}

Eigen::Vector3d bias_gain_from_bandwidth(double bandwidth_hz, double zeta, double bias_bandwidth_hz, double ky) {
  require_positive("bandwidth_hz", bandwidth_hz);
  require_positive("zeta", zeta);
  require_positive("bias_bandwidth_hz", bias_bandwidth_hz);
  require_positive("ky", ky);
  const double wn = 2 * kPi * bandwidth_hz, wb = 2 * kPi * bias_bandwidth_hz;
  const double a2 = 2 * zeta * wn + wb, a1 = wn * wn + 2 * zeta * wn * wb, a0 = wn * wn * wb;
  return {a2, a1 / ky, -a0 / ky};
}

Eigen::Matrix3d bias_a(double ky) {
  Eigen::Matrix3d a;
  a << 0, ky, 0, 0, 0, -1, 0, 0, 0;
  return a;
}

Eigen::Matrix3d bias_error_matrix(const Eigen::Vector3d& l, double ky) {
  return bias_a(ky) - l * Eigen::RowVector3d(1, 0, 0);
}

Eigen::Matrix3d bias_phi_r(double ky, double h) {
  Eigen::Matrix3d p;
  p << 1, ky * h, -ky * h * h / 2, 0, 1, -h, 0, 0, 1;
  return p;
}

Eigen::Vector3d bias_gamma_r(double ky, double h) { return {ky * h * h / 2, h, 0}; }

BiasDesign design_bias(const BiasSpec& spec_in) {
  BiasSpec spec = spec_in;
  spec.transition = spec_in.transition.value_or(default_transition(DiscreteForm::current));
  require_positive("ky", spec.ky);
  require_positive("resolution_um", spec.resolution_um);
  require_positive("step_s", spec.step_s);
  require_reset_interval(spec.reset_interval_s, spec.step_s);
  if (*spec.transition != TransitionRule::boundary && *spec.transition != TransitionRule::if_outside)
    throw DesignError("transition_reset", "is not boundary or if_outside");
  BiasDesign d;
  d.spec = spec;
  d.l = bias_gain_from_bandwidth(spec.bandwidth_hz, spec.zeta, spec.bias_bandwidth_hz, spec.ky);
  d.a_e = bias_error_matrix(d.l, spec.ky);
  d.ae_eigenvalues = eigenvalues(d.a_e);

  // K by Ackermann's formula for the observer of (Phi_r, C Phi_r): the eigenvalues of
  // Phi_r - K C Phi_r are the roots of p(z) = (z - z1)(z - z2)(z - z3), z_i = exp(lambda_i h).
  // With N = Phi_r - I and d_i = 1 - z_i: p(Phi_r) = (N^2 + (d1 + d2) N + d1 d2 I)(N + d3 I).
  const double h = spec.step_s, wn = 2 * kPi * spec.bandwidth_hz, wb = 2 * kPi * spec.bias_bandwidth_hz;
  const Eigen::Matrix3d phi_r = bias_phi_r(spec.ky, h), eye = Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d n = phi_r - eye;
  const auto pair = rkse::detail::pair_expm1(2 * spec.zeta * wn, wn * wn, h);  // expm1(lambda_{1,2} h)
  const double d3 = -std::expm1(-wb * h);
  const Eigen::Matrix3d p_phi = (n * n - pair.sum * n + pair.prod * eye) * (n + d3 * eye);
  const Eigen::RowVector3d c(1, 0, 0);
  Eigen::Matrix3d obs;
  obs.row(0) = c * phi_r;
  obs.row(1) = c * phi_r * phi_r;
  obs.row(2) = c * phi_r * phi_r * phi_r;
  d.k = p_phi * obs.fullPivLu().solve(Eigen::Vector3d::Unit(2));
  const Eigen::Matrix3d ikc = eye - d.k * c;
  d.phi = ikc * phi_r;
  d.gamma = ikc * bias_gamma_r(spec.ky, h);
  d.phi_eigenvalues = eigenvalues(d.phi);
  if (!is_schur(d.phi))
    throw DesignError("bias_bandwidth_hz", "= " + format_value(spec.bias_bandwidth_hz) +
                                               ": the discrete error dynamics are not stable at step_s = " +
                                               format_value(h));

  const ResetWeight w = reset_weight(d.phi, true, spec.direction, Eigen::Vector3d(1, spec.ky, spec.ky));
  d.p = w.p;
  d.h = w.h;

  BiasCoeffs<double>& k = d.coeffs;
  k.ky = spec.ky;
  k.delta_um = spec.resolution_um;
  k.step_s = h;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) k.phi[3 * i + j] = d.phi(i, j);
    k.gamma_u[i] = d.gamma(i);
    k.k[i] = d.k(i);
    k.h[i] = d.h(i);
  }
  k.reset_interval_s = spec.reset_interval_s;
  k.transition = *spec.transition;
  return d;
}

BiasCoeffs<float> to_float(const BiasCoeffs<double>& c) { return detail::float_fields(c); }

}  // namespace rkse::design
