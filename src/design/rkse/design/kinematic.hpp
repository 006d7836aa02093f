// Design of the kinematic estimators (SSE/RKSE) of Zheng & Fu (2009), Section V.
#pragma once
#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "rkse/design/linalg.hpp"
#include "rkse/kinematic_estimator.hpp"

namespace rkse::design {

/// eq. (33): L = [4 pi zeta f_n; 4 pi^2 f_n^2 / k_y], placing the poles of A_e at
/// 2 pi f_n (-zeta +- j sqrt(1 - zeta^2)).
Eigen::Vector2d gain_from_bandwidth(double bandwidth_hz, double zeta, double ky);

/// eq. (14): A_r, and A_e = A_r - L C_r.
Eigen::Matrix2d kinematic_a(double ky);
Eigen::Matrix2d error_matrix(const Eigen::Vector2d& l, double ky);

/// How the reset direction H is chosen.
enum class ResetDirection {
  /// The paper's eq. (17)-(18): P from A_e^T P + P A_e + I = 0 in the state's own units
  /// (y in um, v in m/s). With k_y = 1e6 this weights position and velocity very unequally and
  /// makes h2 tiny: the paper's reset moves the position and leaves the velocity almost alone.
  paper_lyapunov,
  /// Same Lyapunov weight I but in the balanced coordinates (y in um, v in um/s) so that
  /// both components count; H = [1; h2] with h2 of a useful size (an alternative for studies).
  balanced_lyapunov,
  /// H = [1; 0]: reset the position only.
  position_only,
};

/// rkse::DiscreteForm, rkse::TransitionRule (kinematic_estimator.hpp) and ResetDirection by name,
/// for the CLI, scenario files and JSON: "current" | "paper", "boundary" | "if_outside",
/// "paper" | "balanced" | "position" (the tables of design/names.hpp). parse_* throw
/// DesignError(parameter, ...) listing the accepted names.
const char* form_name(DiscreteForm f);
DiscreteForm parse_form(const std::string& parameter, const std::string& name);
const char* transition_name(TransitionRule t);
TransitionRule parse_transition(const std::string& parameter, const std::string& name);
const char* reset_direction_name(ResetDirection d);
ResetDirection parse_reset_direction(const std::string& parameter, const std::string& name);

/// The Lyapunov weight P of the error dynamics `err` and the reset direction H of eq. (17) for n
/// states, C = [1, 0, ...]: P solves (18), A^T P + P A + I = 0 (discrete = false, err = A_e), or
/// its discrete analogue A^T P A - P + I = 0 (discrete = true, err = the discrete error dynamics),
/// with the identity weight in the state's units (paper_lyapunov, position_only) or in the units
/// diag(balance) x (balanced_lyapunov: P = T^T P_w T, T = diag(balance)); H = P^-1 C^T / (C P^-1 C^T)
/// with h1 = 1 exactly, or [1; 0; ...] for position_only.
struct ResetWeight {
  MatrixXd p;
  VectorXd h;
};
ResetWeight reset_weight(const MatrixXd& err, bool discrete, ResetDirection direction, const VectorXd& balance);

struct KinematicSpec {
  double bandwidth_hz = 30;     // f_n of eq. (33)
  double zeta = 0.707;          // eq. (33)
  bool explicit_gain = false;   // use l below instead of (bandwidth_hz, zeta)
  Eigen::Vector2d l{0, 0};      // explicit L
  double ky = 1e6;              // um per m
  double b = 1;                 // input scale of B_r = [0; b]
  double resolution_um = 10;    // Delta
  double step_s = 50e-6;        // nominal sample period
  double reset_interval_s = 0;  // saturation reset interval T; 0 = every sample
  ResetDirection direction = ResetDirection::paper_lyapunov;
  /// current: predict with the kinematic model, correct with the newest count, poles at
  /// exp(lambda h) (the default for users); paper: the continuous estimator integrated exactly
  /// with the count held (the paper's, kept for the reproduction). docs/estimators.md.
  DiscreteForm form = DiscreteForm::current;
  /// The RKSE's transition reset (26); empty: the form's default (default_transition).
  std::optional<TransitionRule> transition;
};

/// boundary (eq. (26)) for the paper form, if_outside for the current form: at a drive's rate the
/// crossing lies anywhere in the last period and an estimate already inside the new cell is better
/// than the boundary (docs/estimators.md, "Discrete-time forms", measured there).
TransitionRule default_transition(DiscreteForm form);

/// The saturation reset interval T: finite, >= 0 (0 = every sample) and, when > 0, a whole
/// multiple of the step h (step_s > 0 checked by the caller); DesignError("reset_interval_s") otherwise.
void require_reset_interval(double reset_interval_s, double step_s);

struct KinematicDesign {
  KinematicSpec spec;     // as used: transition is set (the form's default when it was empty)
  Eigen::Vector2d l;
  Eigen::Matrix2d a_e;
  Eigen::Matrix2d p;     // eq. (18) (for paper_lyapunov; the balanced P mapped back otherwise)
  Eigen::Vector2d h;     // eq. (17)
  std::vector<std::complex<double>> ae_eigenvalues;
  Eigen::Matrix2d phi;   // error dynamics over h: expm(A_e h) (paper) or (I - K C) Phi_r (current)
  Eigen::Matrix2d gamma; // input matrix for [u(k-1); y_q]: y_q(k-1) in the paper form, y_q(k) (= K) in the current form
  Eigen::Vector2d k{0, 0};  // current form: the correction gain K; zero in the paper form
  std::vector<std::complex<double>> phi_eigenvalues;  // of phi: exp(lambda_i h) in both forms
  EstimatorCoeffs<double> coeffs;  // what the real-time core consumes
};

/// Validates the spec (bandwidth > 0, 0 < zeta, finite positive k_y, Delta, step, T >= 0, and
/// T a whole multiple of the step), computes L, checks A_e is Hurwitz, forms the discrete
/// matrices of the chosen form, solves the Lyapunov equation ((18) for the paper form, its
/// discrete analogue Phi^T P Phi - P + I = 0 for the current form), forms H (17). Throws
/// DesignError naming the offending parameter.
KinematicDesign design_kinematic(const KinematicSpec& spec);

/// The coefficients converted to float for a float core.
EstimatorCoeffs<float> to_float(const EstimatorCoeffs<double>& c);

}  // namespace rkse::design
