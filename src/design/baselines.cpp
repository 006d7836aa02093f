#include "rkse/design/baselines.hpp"
#include "rkse/constants.hpp"
#include "float_fields.hpp"

#include <cmath>

namespace rkse::design {

namespace {
}  // namespace

double accel_psd_from_sample_std(double sigma_mps2, double step_s) {
  require_nonnegative("sigma_mps2", sigma_mps2);
  require_positive("step_s", step_s);
  return sigma_mps2 * sigma_mps2 * step_s;
}

KalmanDesign design_kalman(const KalmanSpec& spec) {
  require_positive("accel_noise_psd_m2ps3", spec.accel_noise_psd_m2ps3);
  require_positive("resolution_um", spec.resolution_um);
  require_positive("step_s", spec.step_s);
  require_positive("ky", spec.ky);
  require_nonnegative("initial_v_std_mps", spec.initial_v_std_mps);
  require_nonnegative("initial_bias_std_mps2", spec.initial_bias_std_mps2);
  if (spec.bias_state) require_positive("bias_walk_psd_m2ps5", spec.bias_walk_psd_m2ps5);
  if (spec.mode != KalmanGainMode::steady_state && spec.mode != KalmanGainMode::time_varying)
    throw DesignError("mode", "must be steady_state or time_varying");
  if (spec.noise_model != AccelNoiseModel::white && spec.noise_model != AccelNoiseModel::held_per_sample)
    throw DesignError("noise_model", "must be white or held_per_sample");

  KalmanDesign d;
  d.spec = spec;
  const int n = spec.bias_state ? 3 : 2;
  d.states = n;
  const double h = spec.step_s;
  const double q_w = spec.ky * spec.ky * spec.accel_noise_psd_m2ps3;                         // um^2/s^3
  const double q_beta = spec.bias_state ? spec.ky * spec.ky * spec.bias_walk_psd_m2ps5 : 0.0;  // um^2/s^5

  d.a = MatrixXd::Zero(n, n);
  d.a(0, 1) = 1;
  if (n == 3) d.a(1, 2) = -1;
  MatrixXd b = MatrixXd::Zero(n, 1);
  b(1, 0) = 1;
  const Zoh z = zoh(d.a, b, h);
  d.phi = z.phi;
  d.gamma = z.gamma.col(0);

  // Van Loan: expm([[-A, W], [0, A^T]] h) = [[., Phi^-1 Q], [0, Phi^T]], W = G Q_c G^T.
  auto van_loan = [&](const MatrixXd& w) {
    MatrixXd m = MatrixXd::Zero(2 * n, 2 * n);
    m.topLeftCorner(n, n) = -d.a;
    m.topRightCorner(n, n) = w;
    m.bottomRightCorner(n, n) = d.a.transpose();
    const MatrixXd e = expm(m * h);
    const MatrixXd phi = e.bottomRightCorner(n, n).transpose();
    return MatrixXd(phi * e.topRightCorner(n, n));
  };
  MatrixXd w_beta = MatrixXd::Zero(n, n);
  if (n == 3) w_beta(2, 2) = q_beta;
  if (spec.noise_model == AccelNoiseModel::white) {
    MatrixXd w = w_beta;
    w(1, 1) = q_w;
    d.q = van_loan(w);
  } else {
    d.q = (q_w / h) * d.gamma * d.gamma.transpose();
    if (n == 3) d.q += van_loan(w_beta);
  }
  d.q = (0.5 * (d.q + d.q.transpose())).eval();  // eval: the transpose aliases d.q
  d.r_um2 = spec.resolution_um * spec.resolution_um / 12;

  MatrixXd c = MatrixXd::Zero(1, n);
  c(0, 0) = 1;
  const MatrixXd r = MatrixXd::Constant(1, 1, d.r_um2);
  d.p_prior = dare(d.phi.transpose(), c.transpose(), d.q, r);  // filter form
  const double s = d.p_prior(0, 0) + d.r_um2;
  d.k = d.p_prior.col(0) / s;
  const MatrixXd ikc = MatrixXd::Identity(n, n) - d.k * c;
  d.p_post = ikc * d.p_prior * ikc.transpose() + d.r_um2 * d.k * d.k.transpose();
  d.p_post = (0.5 * (d.p_post + d.p_post.transpose())).eval();
  d.eigenvalues = eigenvalues(ikc * d.phi);

  KalmanCoeffs<double>& k = d.coeffs;
  k.ky = spec.ky;
  k.delta_um = spec.resolution_um;
  k.step_s = h;
  k.q_w = q_w;
  k.q_beta = q_beta;
  k.noise_held = spec.noise_model == AccelNoiseModel::held_per_sample ? 1.0 : 0.0;
  k.r_um2 = d.r_um2;
  k.mode = spec.mode;
  for (int i = 0; i < 3; ++i) {
    k.gamma[i] = i < n ? d.gamma(i) : 0.0;
    k.k[i] = i < n ? d.k(i) : 0.0;
    for (int j = 0; j < 3; ++j) {
      k.phi[i][j] = (i < n && j < n) ? d.phi(i, j) : (i == j ? 1.0 : 0.0);
      k.q[i][j] = (i < n && j < n) ? d.q(i, j) : 0.0;
      k.p0[i][j] = 0;
    }
  }
  const double sv = spec.ky * spec.initial_v_std_mps, sb = spec.ky * spec.initial_bias_std_mps2;
  k.p0[0][0] = d.r_um2;
  k.p0[1][1] = sv * sv;
  if (n == 3) k.p0[2][2] = sb * sb;
  return d;
}

KalmanCoeffs<float> to_float(const KalmanCoeffs<double>& c) { return detail::float_fields(c); }

double pll_minus3db_ratio() { return std::sqrt(3 + std::sqrt(10.0)); }

PllDesign design_pll(const PllSpec& spec) {
  require_positive("bandwidth_hz", spec.bandwidth_hz);
  require_positive("resolution_um", spec.resolution_um);
  require_positive("step_s", spec.step_s);
  require_positive("ky", spec.ky);
  PllDesign d;
  d.spec = spec;
  d.w_rad_s = 2 * kPi * spec.bandwidth_hz;
  d.kp_per_s = 2 * d.w_rad_s;
  d.ki_per_s2 = d.kp_per_s * d.kp_per_s / 4;
  if (!(d.kp_per_s * spec.step_s < 1))
    throw DesignError("bandwidth_hz", "= " + format_value(spec.bandwidth_hz) + ": k_p h = 4 pi f h = " +
                                          format_value(d.kp_per_s * spec.step_s) + " must be < 1 (step_s = " +
                                          format_value(spec.step_s) + ")");
  d.minus3db_hz = pll_minus3db_ratio() * spec.bandwidth_hz;
  const double a = d.kp_per_s * spec.step_s, bb = d.ki_per_s2 * spec.step_s * spec.step_s;
  Eigen::Matrix2d m;  // homogeneous loop in (y, w = k_y v): see pll_estimator.hpp
  m << 1 - a, (1 - a) * spec.step_s, -bb / spec.step_s, 1 - bb;
  d.eigenvalues = eigenvalues(m);
  d.coeffs.ky = spec.ky;
  d.coeffs.delta_um = spec.resolution_um;
  d.coeffs.step_s = spec.step_s;
  d.coeffs.kp_per_s = d.kp_per_s;
  d.coeffs.ki_per_s2 = d.ki_per_s2;
  return d;
}

PllCoeffs<float> to_float(const PllCoeffs<double>& c) { return detail::float_fields(c); }

DiffDesign design_diff(const DiffSpec& spec) {
  require_positive("cutoff_hz", spec.cutoff_hz);
  require_positive("resolution_um", spec.resolution_um);
  require_positive("step_s", spec.step_s);
  require_positive("ky", spec.ky);
  if (!(spec.cutoff_hz < 0.5 / spec.step_s))
    throw DesignError("cutoff_hz", "= " + format_value(spec.cutoff_hz) + ": must be below the Nyquist frequency " +
                                       format_value(0.5 / spec.step_s) + " Hz");
  DiffDesign d;
  d.spec = spec;
  d.cutoff_rad_s = 2 * kPi * spec.cutoff_hz;
  d.alpha = std::exp(-d.cutoff_rad_s * spec.step_s);
  d.coeffs.ky = spec.ky;
  d.coeffs.delta_um = spec.resolution_um;
  d.coeffs.step_s = spec.step_s;
  d.coeffs.cutoff_rad_s = d.cutoff_rad_s;
  d.coeffs.alpha = d.alpha;
  return d;
}

DiffCoeffs<float> to_float(const DiffCoeffs<double>& c) { return detail::float_fields(c); }

}  // namespace rkse::design
