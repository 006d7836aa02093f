#include "rkse/design/kinematic.hpp"
#include "rkse/constants.hpp"

#include <cmath>

#include "rkse/design/names.hpp"
#include "rkse/detail/current_form.hpp"
#include "float_fields.hpp"

namespace rkse::design {

namespace {
}

Eigen::Vector2d gain_from_bandwidth(double bandwidth_hz, double zeta, double ky) {
  require_positive("bandwidth_hz", bandwidth_hz);
  require_positive("zeta", zeta);
  require_positive("ky", ky);
  return {4 * kPi * zeta * bandwidth_hz, 4 * kPi * kPi * bandwidth_hz * bandwidth_hz / ky};  // eq. (33)
}

Eigen::Matrix2d kinematic_a(double ky) {
  Eigen::Matrix2d a;
  a << 0, ky, 0, 0;  // eq. (14)
  return a;
}

Eigen::Matrix2d error_matrix(const Eigen::Vector2d& l, double ky) {
  Eigen::Matrix2d a = kinematic_a(ky);
  a.col(0) -= l;  // A_e = A_r - L C_r, C_r = [1 0]
  return a;
}

const char* form_name(DiscreteForm f) { return choice_name(kDiscreteFormNames, f); }
DiscreteForm parse_form(const std::string& parameter, const std::string& name) {
  return require_choice(kDiscreteFormNames, parameter, name);
}
const char* transition_name(TransitionRule t) { return choice_name(kTransitionRuleNames, t); }
TransitionRule parse_transition(const std::string& parameter, const std::string& name) {
  return require_choice(kTransitionRuleNames, parameter, name);
}
const char* reset_direction_name(ResetDirection d) { return choice_name(kResetDirectionNames, d); }
ResetDirection parse_reset_direction(const std::string& parameter, const std::string& name) {
  return require_choice(kResetDirectionNames, parameter, name);
}

void require_reset_interval(double reset_interval_s, double step_s) {
  require_finite("reset_interval_s", reset_interval_s);
  if (reset_interval_s < 0)
    throw DesignError("reset_interval_s", "= " + format_value(reset_interval_s) + ": must be >= 0 (0 = every sample)");
  if (reset_interval_s > 0) {
    const double ratio = reset_interval_s / step_s;
    if (ratio < 1 - 1e-9 || std::fabs(ratio - std::round(ratio)) > 1e-6 * ratio)
      throw DesignError("reset_interval_s", "= " + format_value(reset_interval_s) +
                                                ": must be a whole multiple of step_s = " + format_value(step_s));
  }
}

TransitionRule default_transition(DiscreteForm form) {
  return form == DiscreteForm::current ? TransitionRule::if_outside : TransitionRule::boundary;
}

ResetWeight reset_weight(const MatrixXd& err, bool discrete, ResetDirection direction, const VectorXd& balance) {
  const Eigen::Index n = err.rows();
  const MatrixXd eye = MatrixXd::Identity(n, n);
  const auto solve = [&](const MatrixXd& a) -> MatrixXd { return discrete ? dlyapunov(a, eye) : lyapunov(a, eye); };
  ResetWeight w;
  switch (direction) {
    case ResetDirection::paper_lyapunov:
    case ResetDirection::position_only:
      // The identity weight in the state's units (eq. (18) for the paper form).
      w.p = solve(err);
      break;
    case ResetDirection::balanced_lyapunov: {
      // Identity weight in the balanced units (y [um], k_y v [um/s], ...): P = T^T P_w T.
      const MatrixXd t = balance.asDiagonal(), t_inv = balance.cwiseInverse().asDiagonal();
      w.p = t * solve(t * err * t_inv) * t;
      break;
    }
  }
  if (direction == ResetDirection::position_only) {
    w.h = VectorXd::Unit(n, 0);
  } else {
    const VectorXd pic = w.p.ldlt().solve(VectorXd::Unit(n, 0));  // P^-1 C^T, C = [1, 0, ...]
    w.h = pic / pic(0);                                            // eq. (17)
  }
  w.h(0) = 1;  // C H = 1 by construction; make it exact so the reset lands on the boundary
  return w;
}

KinematicDesign design_kinematic(const KinematicSpec& spec_in) {
  KinematicSpec spec = spec_in;
  spec.transition = spec_in.transition.value_or(default_transition(spec_in.form));
  require_positive("ky", spec.ky);
  require_finite("b", spec.b);
  require_positive("resolution_um", spec.resolution_um);
  require_positive("step_s", spec.step_s);
  require_reset_interval(spec.reset_interval_s, spec.step_s);
  KinematicDesign d;
  d.spec = spec;
  if (spec.explicit_gain) {
    require_finite("L[0]", spec.l(0));
    require_finite("L[1]", spec.l(1));
    d.l = spec.l;
  } else {
    d.l = gain_from_bandwidth(spec.bandwidth_hz, spec.zeta, spec.ky);
  }
  d.a_e = error_matrix(d.l, spec.ky);
  if (!is_hurwitz(d.a_e)) {
    throw DesignError("L", "= [" + format_value(d.l(0)) + ", " + format_value(d.l(1)) +
                               "]: A_r - L C_r is not Hurwitz (needs l1 > 0 and l2 > 0)");
  }
  d.ae_eigenvalues = eigenvalues(d.a_e);
  if (spec.form != DiscreteForm::paper && spec.form != DiscreteForm::current)
    throw DesignError("discrete_form", "is not paper or current");
  if (*spec.transition != TransitionRule::boundary && *spec.transition != TransitionRule::if_outside)
    throw DesignError("transition_reset", "is not boundary or if_outside");
  // The discrete error dynamics d.phi and the inputs of the chosen form.
  if (spec.form == DiscreteForm::paper) {
    Eigen::Matrix2d bin;
    bin << 0, d.l(0), spec.b, d.l(1);  // inputs [u; y_q]: [B_r, L]
    const Zoh z = zoh(d.a_e, bin, spec.step_s);
    d.phi = z.phi;
    d.gamma = z.gamma;
  } else {
    double phi[2][2], gamma[2], k[2];
    rkse::detail::current_form_kinematic(d.l(0), d.l(1), spec.ky, spec.b, spec.step_s, phi, gamma, k);
    d.phi << phi[0][0], phi[0][1], phi[1][0], phi[1][1];
    d.k = Eigen::Vector2d(k[0], k[1]);
    d.gamma << gamma[0], k[0], gamma[1], k[1];
  }
  d.phi_eigenvalues = eigenvalues(d.phi);
  // The Lyapunov equation of the error dynamics: (18) in continuous time for the paper form, its
  // discrete analogue Phi^T P Phi - P + I = 0 for the current form (docs/estimators.md). Either
  // way V = e^T P e decreases along the error dynamics and does not increase at a reset along H.
  const ResetWeight w = reset_weight(spec.form == DiscreteForm::paper ? MatrixXd(d.a_e) : MatrixXd(d.phi),
                                     spec.form == DiscreteForm::current, spec.direction, Eigen::Vector2d(1, spec.ky));
  d.p = w.p;
  d.h = w.h;

  EstimatorCoeffs<double>& k = d.coeffs;
  k.ky = spec.ky;
  k.b = spec.b;
  k.l1 = d.l(0);
  k.l2 = d.l(1);
  k.h1 = d.h(0);
  k.h2 = d.h(1);
  k.delta_um = spec.resolution_um;
  k.step_s = spec.step_s;
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) k.phi[i][j] = d.phi(i, j);
    k.gamma_u[i] = d.gamma(i, 0);
  }
  k.reset_interval_s = spec.reset_interval_s;
  k.form = spec.form;
  k.k1 = d.k(0);
  k.k2 = d.k(1);
  k.transition = *spec.transition;
  return d;
}

EstimatorCoeffs<float> to_float(const EstimatorCoeffs<double>& c) { return detail::float_fields(c); }

}  // namespace rkse::design
