#include "rkse/design/control.hpp"
#include "rkse/constants.hpp"
#include "float_fields.hpp"

#include <algorithm>
#include <cmath>

namespace rkse::design {

namespace {

std::string pole_text(std::complex<double> p) {
  return format_value(p.real()) + (p.imag() < 0 ? "" : "+") + format_value(p.imag()) + "i";
}

void require_plant(const PlantNominal& p) {
  require_positive("kf_n_per_v", p.kf_n_per_v);
  require_positive("mass_kg", p.mass_kg);
  require_positive("ky", p.ky);
}

// A part's design error under the ServoSpec field it comes from: what design_servo copies into
// the part from the servo's own fields (the period, the drive limit, the plant, the resolution)
// keeps the servo's name, the rest gets the part's ("imp.poles", "accel_dob.bandwidth_hz").
template <class F>
auto servo_part(const std::string& part, F&& design) {
  try {
    return design();
  } catch (const DesignError& e) {
    const std::string& p = e.parameter();
    std::string name = part + "." + p;
    if (p == "step_s" || p == "u_limit_v") name = p;
    else if (p == "kf_n_per_v" || p == "mass_kg" || p == "ky") name = "plant." + p;
    else if (p == "resolution_um") name = "estimator.resolution_um";
    throw DesignError(name, std::string(e.what()).substr(p.size() + 2));
  }
}

void require_below_nyquist(const std::string& name, double value, double freq_hz, double step_s) {
  const double nyquist = 0.5 / step_s;
  if (!(freq_hz < nyquist))
    throw DesignError(name, "= " + format_value(value) + ": bandwidth " + format_value(freq_hz) +
                                " Hz is not below the Nyquist frequency 1/(2 step_s) = " + format_value(nyquist) +
                                " Hz (step_s = " + format_value(step_s) + " s)");
}
}  // namespace

// ---- acceleration DOB ---------------------------------------------------------------------

AccelDobDesign design_accel_dob(const AccelDobSpec& spec) {
  require_plant(spec.plant);
  require_positive("step_s", spec.step_s);
  require_positive("bandwidth_hz", spec.bandwidth_hz);
  require_below_nyquist("bandwidth_hz", spec.bandwidth_hz, spec.bandwidth_hz, spec.step_s);
  AccelDobDesign d;
  d.spec = spec;
  const double kf = spec.plant.kf_n_per_v;
  const double wb = 2 * kPi * spec.bandwidth_hz;  // k_f / tau, rad/s
  d.tau = kf / wb;                                // eq. (8)
  double gamma = 0;
  switch (spec.method) {
    case AccelDobDiscretisation::integrator_zoh:
      gamma = spec.step_s / d.tau;
      break;
    case AccelDobDiscretisation::pole_matched:
      gamma = -std::expm1(-wb * spec.step_s) / kf;
      break;
  }
  d.loop_pole = 1 - gamma * kf;
  if (!(std::fabs(d.loop_pole) < 1))
    throw DesignError("bandwidth_hz", "= " + format_value(spec.bandwidth_hz) + ": the sampled DOB loop pole 1 - 2 pi bandwidth_hz step_s = " +
                                          format_value(d.loop_pole) + " is not inside the unit circle (needs bandwidth_hz < 1/(pi step_s) = " +
                                          format_value(1 / (kPi * spec.step_s)) + " Hz)");
  d.coeffs.kf_n_per_v = kf;
  d.coeffs.mass_kg = spec.plant.mass_kg;
  d.coeffs.tau = d.tau;
  d.coeffs.gamma = gamma;
  d.coeffs.step_s = spec.step_s;
  return d;
}

DobResponse accel_dob_response(double tau, double kf, double mass, double delta_m, std::complex<double> s) {
  // eq. (9)
  const double g = 1 - delta_m;
  const std::complex<double> den = tau * s + kf * g;
  DobResponse r;
  r.uc_to_a = g / den * (tau * s + kf) * (kf / mass);
  r.na_to_a = g / den * kf;
  r.w_to_a = -g / den * (tau * s) / mass;
  return r;
}

// ---- position DOB -------------------------------------------------------------------------

std::complex<double> position_dob_fd(double tau_s, std::complex<double> s) {
  const std::complex<double> ts = tau_s * s;
  return (3.0 * ts + 1.0) / (ts * ts * ts + 3.0 * ts * ts + 3.0 * ts + 1.0);  // eq. (51)
}

std::complex<double> nominal_plant(const PlantNominal& p, std::complex<double> s) {
  return p.kf_n_per_v * p.ky / p.mass_kg / (s * s);  // eq. (11)
}

PositionDobDesign design_position_dob(const PositionDobSpec& spec) {
  require_plant(spec.plant);
  require_positive("step_s", spec.step_s);
  require_positive("resolution_um", spec.resolution_um);
  require_positive("tau_s", spec.tau_s);
  PositionDobDesign d;
  d.spec = spec;
  d.bandwidth_hz = 1 / (2 * kPi * spec.tau_s);
  require_below_nyquist("tau_s", spec.tau_s, d.bandwidth_hz, spec.step_s);
  const double tau = spec.tau_s;
  const double cp = spec.plant.mass_kg / (spec.plant.kf_n_per_v * spec.plant.ky);  // P_n^{-1} = cp s^2, V/um s^2
  // In sigma = tau s: denominator (sigma + 1)^3 = sigma^3 + 3 sigma^2 + 3 sigma + 1, observable
  // canonical form; a strictly proper numerator n2 sigma^2 + n1 sigma + n0 is the input column [n0, n1, n2].
  Eigen::Matrix3d ao;
  ao << 0, 0, -1, 1, 0, -3, 0, 1, -3;
  // F_d = (3 sigma + 1)/(sigma + 1)^3.
  const Eigen::Vector3d bu(1, 3, 0);
  // -F_d P_n^{-1} = -(cp/tau^2) (3 sigma^3 + sigma^2)/(sigma+1)^3
  //              = -(3 cp/tau^2) + (cp/tau^2) (8 sigma^2 + 9 sigma + 3)/(sigma+1)^3.
  const double k = cp / (tau * tau);
  const Eigen::Vector3d by = k * Eigen::Vector3d(3, 9, 8);
  // Back to real time: C (sigma I - A_o)^{-1} B = C (s I - A_o/tau)^{-1} B/tau.
  d.a = ao / tau;
  d.b_u = bu / tau;
  d.b_y = by / tau;
  d.c = Eigen::RowVector3d(0, 0, 1);
  d.d_y = -3 * k;
  d.s_y = d.a.partialPivLu().solve(d.b_y);
  const Zoh z = zoh(d.a, d.b_u, spec.step_s);
  d.phi = z.phi;
  d.gamma_u = z.gamma.col(0);
  auto& c = d.coeffs;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) c.phi[i][j] = d.phi(i, j);
    c.gamma_u[i] = d.gamma_u(i);
    c.s_y[i] = d.s_y(i);
    c.c[i] = d.c(i);
  }
  c.delta_um = spec.resolution_um;
  c.step_s = spec.step_s;
  return d;
}

// ---- IMP ----------------------------------------------------------------------------------

Eigen::Matrix4d imp_error_f(double w0_rad_s, const PlantNominal& p) {
  Eigen::Matrix4d f = Eigen::Matrix4d::Zero();  // eq. (43)
  f(0, 1) = 1;
  f(1, 0) = -w0_rad_s * w0_rad_s;
  f(1, 2) = -1;     // -C, C = [1 0]
  f(2, 3) = p.ky;   // A of eq. (37)
  return f;
}

Eigen::Vector4d imp_error_g(const PlantNominal& p) { return {0, 0, 0, p.kf_n_per_v / p.mass_kg}; }

ImpDesign design_imp(const ImpSpec& spec) {
  require_plant(spec.plant);
  require_positive("step_s", spec.step_s);
  require_positive("w0_rad_s", spec.w0_rad_s);
  require_positive("u_limit_v", spec.u_limit_v);
  const double ts = spec.step_s;
  if (!(spec.w0_rad_s * ts < kPi))
    throw DesignError("w0_rad_s", "= " + format_value(spec.w0_rad_s) + ": w0 step_s = " + format_value(spec.w0_rad_s * ts) +
                                      " >= pi, the internal model aliases at step_s = " + format_value(ts) + " s");
  if (spec.poles.size() != 4)
    throw DesignError("poles", "has " + std::to_string(spec.poles.size()) + " entries: the error system (43) needs 4");
  for (const auto& p : spec.poles) {
    require_finite("poles", p.real());
    require_finite("poles", p.imag());
    if (!(p.real() < 0))
      throw DesignError("poles", "pole " + pole_text(p) + " rad/s is not stable (Re >= 0)");
    if (!(std::fabs(p.imag()) * ts < kPi))
      throw DesignError("poles", "pole " + pole_text(p) + " rad/s: |Im| step_s = " + format_value(std::fabs(p.imag()) * ts) +
                                     " >= pi, not reachable at step_s = " + format_value(ts) + " s (aliasing)");
    const bool has_conj = std::any_of(spec.poles.begin(), spec.poles.end(), [&](const std::complex<double>& q) {
      return std::abs(q - std::conj(p)) <= 1e-9 * std::max(1.0, std::abs(p));
    });
    if (!has_conj) throw DesignError("poles", "pole " + pole_text(p) + " rad/s has no conjugate in the set");
  }
  ImpDesign d;
  d.spec = spec;
  d.f = imp_error_f(spec.w0_rad_s, spec.plant);
  d.g = imp_error_g(spec.plant);
  d.k = place(d.f, d.g, spec.poles);  // eq. (45)-(46)

  // ZOH of the internal model dq/dt = [[0, 1], [-w0^2, 0]] q + [0; 1] eps, in closed form.
  const double w0 = spec.w0_rad_s, th = w0 * ts;
  const double cs = std::cos(th), sn = std::sin(th);
  d.phi_im << cs, sn / w0, -w0 * sn, cs;
  const double cm1 = -2 * std::sin(0.5 * th) * std::sin(0.5 * th);  // cos(th) - 1 without cancellation
  d.gamma_im << -cm1 / (w0 * w0), sn / w0;

  // Sampled plant: ZOH of eq. (37).
  const double b = spec.plant.kf_n_per_v / spec.plant.mass_kg, ky = spec.plant.ky;
  Eigen::Matrix2d phi_p;
  phi_p << 1, ky * ts, 0, 1;
  const Eigen::Vector2d gamma_p(b * ky * ts * ts / 2, b * ts);
  // Augmented sampled loop on [y, v, q1, q2]: q(k+1) = Phi_im q + Gamma_im (y - y_r).
  Eigen::Matrix4d phi_a = Eigen::Matrix4d::Zero();
  phi_a.topLeftCorner<2, 2>() = phi_p;
  phi_a.bottomRightCorner<2, 2>() = d.phi_im;
  phi_a.block<2, 1>(2, 0) = d.gamma_im;
  Eigen::Vector4d gamma_a = Eigen::Vector4d::Zero();
  gamma_a.head<2>() = gamma_p;

  d.target_poles.clear();
  for (const auto& p : spec.poles) d.target_poles.push_back(std::exp(p * ts));
  switch (spec.method) {
    case ImpDiscretisation::exact_poles: {
      const Eigen::MatrixXd ka = place(phi_a, gamma_a, d.target_poles);  // u_c = -ka [x; q]
      d.kx << ka(0, 0), ka(0, 1);
      d.kq << -ka(0, 2), -ka(0, 3);
      break;
    }
    case ImpDiscretisation::emulation:
      d.kq << d.k(0), d.k(1);
      d.kx << d.k(2), d.k(3);
      break;
  }
  Eigen::RowVector4d kcl;
  kcl << d.kx(0), d.kx(1), -d.kq(0), -d.kq(1);
  d.closed_loop = phi_a - gamma_a * kcl;
  d.achieved_poles = eigenvalues(d.closed_loop);
  for (const auto& z : d.achieved_poles)
    if (!(std::abs(z) < 1))
      throw DesignError("step_s", "= " + format_value(ts) + ": the sampled IMP loop has pole " + pole_text(z) +
                                      " (|z| = " + format_value(std::abs(z)) + " >= 1); the poles are not reachable by emulation at this period");

  auto& c = d.coeffs;
  c.e_im[0][0] = cm1;
  c.e_im[0][1] = sn / w0;
  c.e_im[1][0] = -w0 * sn;
  c.e_im[1][1] = cm1;
  c.gamma_im[0] = d.gamma_im(0);
  c.gamma_im[1] = d.gamma_im(1);
  c.kq[0] = d.kq(0);
  c.kq[1] = d.kq(1);
  c.kx[0] = d.kx(0);
  c.kx[1] = d.kx(1);
  c.u_limit_v = spec.u_limit_v;
  c.w0_rad_s = w0;
  c.step_s = ts;
  return d;
}

// ---- servo --------------------------------------------------------------------------------

ServoDesign design_servo(const ServoSpec& spec) {
  servo_part("plant", [&] {
    require_plant(spec.plant);
    return 0;
  });
  require_positive("step_s", spec.step_s);
  if (spec.estimator_ratio < 1)
    throw DesignError("estimator_ratio", "= " + std::to_string(spec.estimator_ratio) + ": must be >= 1 (estimator period = step_s / estimator_ratio)");
  ServoDesign d;
  d.spec = spec;
  ServoSpec& s = d.spec;
  s.imp.step_s = s.accel_dob.step_s = s.position_dob.step_s = spec.step_s;
  s.imp.plant = s.accel_dob.plant = s.position_dob.plant = spec.plant;
  s.imp.u_limit_v = spec.u_limit_v;
  s.position_dob.resolution_um = spec.estimator.resolution_um;
  s.estimator.ky = spec.plant.ky;
  s.estimator.step_s = spec.step_s / spec.estimator_ratio;
  s.estimator.b = spec.experiment == Experiment::a ? 1.0 : spec.plant.kf_n_per_v / spec.plant.mass_kg;  // eq. (14) / (37)

  d.estimator = servo_part("estimator", [&] { return design_kinematic(s.estimator); });
  d.imp = servo_part("imp", [&] { return design_imp(s.imp); });
  auto& c = d.coeffs;
  c.estimator = d.estimator.coeffs;
  c.imp = d.imp.coeffs;
  c.step_s = spec.step_s;
  c.estimator_ratio = spec.estimator_ratio;
  require_finite("encoder_offset_um", spec.encoder_offset_um);
  c.encoder_offset_um = spec.encoder_offset_um;
  if (spec.experiment == Experiment::a) {
    d.accel_dob = servo_part("accel_dob", [&] { return design_accel_dob(s.accel_dob); });
    c.dob = DobKind::acceleration;
    c.accel_dob = d.accel_dob.coeffs;
    c.reset_mode = ResetMode::reset;
    c.estimator_input = EstimatorInput::acceleration;
  } else {
    d.position_dob = servo_part("position_dob", [&] { return design_position_dob(s.position_dob); });
    c.dob = DobKind::position;
    c.position_dob = d.position_dob.coeffs;
    c.reset_mode = ResetMode::none;
    c.estimator_input = EstimatorInput::control;
  }
  return d;
}

// ---- float copies -------------------------------------------------------------------------

AccelDobCoeffs<float> to_float(const AccelDobCoeffs<double>& c) { return detail::float_fields(c); }

PositionDobCoeffs<float> to_float(const PositionDobCoeffs<double>& c) { return detail::float_fields(c); }

ImpCoeffs<float> to_float(const ImpCoeffs<double>& c) { return detail::float_fields(c); }

ServoCoeffs<float> to_float(const ServoCoeffs<double>& c) {
  ServoCoeffs<float> f;
  f.dob = c.dob;
  f.accel_dob = to_float(c.accel_dob);
  f.position_dob = to_float(c.position_dob);
  f.estimator = to_float(c.estimator);
  f.reset_mode = c.reset_mode;
  f.estimator_input = c.estimator_input;
  f.imp = to_float(c.imp);
  f.step_s = static_cast<float>(c.step_s);
  f.estimator_ratio = c.estimator_ratio;
  f.encoder_offset_um = static_cast<float>(c.encoder_offset_um);
  return f;
}

}  // namespace rkse::design
