// Design of the closed loop of Zheng & Fu (2009): acceleration DOB (Section IV, eq. (7)-(10)),
// position DOB (eq. (51)), IMP state feedback (Section VI, eq. (36)-(48)) and the composed servo
// of Fig. 6. Produces the plain coefficient structs of include/rkse/*.hpp. Derivations:
// docs/control.md. Every function validates its spec and throws DesignError naming the value.
#pragma once
#include <complex>
#include <vector>

#include "rkse/constants.hpp"
#include "rkse/design/kinematic.hpp"
#include "rkse/design/linalg.hpp"
#include "rkse/disturbance_observer.hpp"
#include "rkse/imp_controller.hpp"
#include "rkse/servo.hpp"

namespace rkse::design {

/// Nominal plant of eq. (11) / Table II.
struct PlantNominal {
  double kf_n_per_v = 50;  // k_f, N/V
  double mass_kg = 3.31;   // M, kg
  double ky = 1e6;         // k_y, um/m
};

// ---- acceleration DOB, eq. (8) ------------------------------------------------------------

enum class AccelDobDiscretisation {
  /// Exact ZOH of the loop's integrator tau du_d/dt = k_f u_c - M a_m: gamma = T_s/tau. Keeps the
  /// integral gain of eq. (9) (low-frequency rejection tau w/k_f); sampled loop pole 1 - w_b T_s.
  integrator_zoh,
  /// gamma = (1 - exp(-w_b T_s))/k_f: ZOH of F_d acting on d_hat; sampled loop pole exp(-w_b T_s).
  pole_matched,
};

struct AccelDobSpec {
  double bandwidth_hz = 600;  // k_f / (2 pi tau), Section VII
  double step_s = 2e-4;       // T_s
  PlantNominal plant{};
  AccelDobDiscretisation method = AccelDobDiscretisation::integrator_zoh;
};

struct AccelDobDesign {
  AccelDobSpec spec;
  double tau = 0;        // eq. (8), N s/V
  double loop_pole = 0;  // nominal sampled pole of the DOB loop, 1 - gamma k_f
  AccelDobCoeffs<double> coeffs;
};

/// Requires 0 < bandwidth_hz < 1/(2 step_s) (Nyquist) and a stable sampled loop (integrator_zoh:
/// bandwidth_hz < 1/(pi step_s)); k_f, M, step_s positive.
AccelDobDesign design_accel_dob(const AccelDobSpec& spec);

/// eq. (9): the continuous closed-loop responses of the acceleration DOB at s.
struct DobResponse {
  std::complex<double> uc_to_a, na_to_a, w_to_a;  // (m/s^2)/V, 1, (m/s^2)/N for w = d + F_f
};
DobResponse accel_dob_response(double tau, double kf, double mass, double delta_m, std::complex<double> s);

// ---- position DOB, eq. (51) ---------------------------------------------------------------

struct PositionDobSpec {
  double tau_s = 0.0016;       // tau of eq. (51), s
  double step_s = 2e-4;        // T_s
  double resolution_um = 10;   // Delta, um per count
  PlantNominal plant{};
};

struct PositionDobDesign {
  PositionDobSpec spec;
  double bandwidth_hz = 0;     // 1 / (2 pi tau)
  // Continuous realisation: dx/dt = A x + B_u u + B_y y_q, d_hat = C x + D_y y_q.
  Eigen::Matrix3d a;
  Eigen::Vector3d b_u, b_y;
  Eigen::RowVector3d c;
  double d_y = 0;
  Eigen::Matrix3d phi;         // expm(A T_s)
  Eigen::Vector3d gamma_u;     // ZOH of B_u
  Eigen::Vector3d s_y;         // A^{-1} B_y
  PositionDobCoeffs<double> coeffs;
};

/// Requires tau_s > 0 with 1/(2 pi tau_s) below the Nyquist frequency 1/(2 step_s).
PositionDobDesign design_position_dob(const PositionDobSpec& spec);

/// eq. (51): F_d(s), and P_n(s) of eq. (11).
std::complex<double> position_dob_fd(double tau_s, std::complex<double> s);
std::complex<double> nominal_plant(const PlantNominal& p, std::complex<double> s);

// ---- IMP state feedback, eq. (36)-(48) ----------------------------------------------------

enum class ImpDiscretisation {
  /// Gains kq, kx by pole placement on the sampled loop (ZOH plant + ZOH internal model) at
  /// exp(p_i T_s): the discrete closed loop has exactly the design's poles.
  exact_poles,
  /// kq = [k1 k2], kx = [k3 k4] of the continuous K (eq. (45)) with the ZOH internal model.
  emulation,
};

struct ImpSpec {
  std::vector<std::complex<double>> poles{{-88.8, 88.9}, {-88.8, -88.9}, {-107, 107}, {-107, -107}};  // rad/s
  double w0_rad_s = kTwoPi * 10;  // eq. (39)
  double step_s = 2e-4;                              // T_s
  double u_limit_v = 10;                             // drive limit
  PlantNominal plant{};
  ImpDiscretisation method = ImpDiscretisation::exact_poles;
};

struct ImpDesign {
  ImpSpec spec;
  Eigen::Matrix4d f;               // eq. (43)
  Eigen::Vector4d g;               // eq. (43)
  Eigen::RowVector4d k;            // eq. (45)-(46): continuous K = [k1 k2 k3 k4]
  Eigen::Matrix2d phi_im;          // ZOH of the internal model, eig = exp(+-j w0 T_s)
  Eigen::Vector2d gamma_im;
  Eigen::Vector2d kq, kx;          // the discrete law u_c = kq q - kx x_hat
  Eigen::Matrix4d closed_loop;     // sampled closed loop on [y, v, q1, q2] (nominal plant)
  std::vector<std::complex<double>> target_poles;    // exp(p_i T_s)
  std::vector<std::complex<double>> achieved_poles;  // eig(closed_loop)
  ImpCoeffs<double> coeffs;
};

/// eq. (43): F and G of the error system z = [e_t, de_t/dt, xi].
Eigen::Matrix4d imp_error_f(double w0_rad_s, const PlantNominal& p);
Eigen::Vector4d imp_error_g(const PlantNominal& p);

/// Requires 4 finite poles closed under conjugation with Re < 0 and |Im| T_s < pi (no aliasing
/// at T_s), 0 < w0 T_s < pi, u_limit_v > 0; for emulation, a stable sampled closed loop.
ImpDesign design_imp(const ImpSpec& spec);

// ---- the composed servo -------------------------------------------------------------------

enum class Experiment { a, b };  // A: accel DOB + RKSE(a_m); B: position DOB + SSE(u_c)

struct ServoSpec {
  Experiment experiment = Experiment::a;
  PlantNominal plant{};
  double step_s = 2e-4;      // T_s; overrides the parts' step_s
  int estimator_ratio = 1;   // N: estimator period T = step_s / N
  double encoder_offset_um = 0;  // the encoder counts y + this; y_r in the frame of y (ServoCoeffs)
  double u_limit_v = 10;     // overrides imp.u_limit_v
  KinematicSpec estimator{}; // bandwidth, zeta, resolution, reset interval; b and step_s are set here
  AccelDobSpec accel_dob{};
  PositionDobSpec position_dob{};  // resolution_um is taken from estimator.resolution_um
  ImpSpec imp{};
};

struct ServoDesign {
  ServoSpec spec;  // as used (overrides applied)
  KinematicDesign estimator;
  AccelDobDesign accel_dob;          // Exp A
  PositionDobDesign position_dob;    // Exp B
  ImpDesign imp;
  ServoCoeffs<double> coeffs;
};

/// Exp A: acceleration DOB, RKSE with b = 1 (ResetMode::reset). Exp B: position DOB, SSE with
/// b = k_f/M and u_c as input (ResetMode::none). Throws DesignError naming the offending value
/// (estimator_ratio >= 1; parts as above) by its ServoSpec field: "step_s", "u_limit_v",
/// "plant.mass_kg", "estimator.bandwidth_hz", "imp.poles", "accel_dob.bandwidth_hz" ...
ServoDesign design_servo(const ServoSpec& spec);

AccelDobCoeffs<float> to_float(const AccelDobCoeffs<double>& c);
PositionDobCoeffs<float> to_float(const PositionDobCoeffs<double>& c);
ImpCoeffs<float> to_float(const ImpCoeffs<double>& c);
ServoCoeffs<float> to_float(const ServoCoeffs<double>& c);

}  // namespace rkse::design
