// Kinematic Kalman filter (kkf): the design-time steady-state gain against the Riccati equation's
// residual and against the limit of the time-varying filter; the core's closed-form Phi, Gamma, Q
// against Van Loan / quadrature; the filter against a brute-force Eigen Kalman filter.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>
#include <cmath>

#include "data.hpp"
#include "rkse/design/baselines.hpp"
#include "rkse/kalman_estimator.hpp"

namespace {

namespace design = rkse::design;
using rkse::Count;
using rkse::KalmanGainMode;

design::KalmanSpec spec(bool bias, KalmanGainMode mode, design::AccelNoiseModel model) {
  design::KalmanSpec s;
  s.accel_noise_psd_m2ps3 = design::accel_psd_from_sample_std(0.5, s.step_s);
  s.bias_state = bias;
  s.bias_walk_psd_m2ps5 = 1e-4;
  s.mode = mode;
  s.noise_model = model;
  return s;
}

struct Case {
  bool bias;
  design::AccelNoiseModel model;
};
class KalmanDesignTest : public ::testing::TestWithParam<Case> {};

// P = Phi (P - P C^T (C P C^T + R)^-1 C P) Phi^T + Q, written out here in the filter form.
TEST_P(KalmanDesignTest, SteadyStateCovarianceSolvesTheRiccatiEquation) {
  const auto d = design::design_kalman(spec(GetParam().bias, KalmanGainMode::steady_state, GetParam().model));
  const int n = d.states;
  const Eigen::MatrixXd& p = d.p_prior;
  const Eigen::VectorXd pc = p.col(0);
  const Eigen::MatrixXd next = d.phi * (p - pc * pc.transpose() / (p(0, 0) + d.r_um2)) * d.phi.transpose() + d.q;
  EXPECT_LT((next - p).norm() / p.norm(), 1e-9);
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(1, n);
  c(0, 0) = 1;
  EXPECT_LT(design::dare_residual(d.phi.transpose(), c.transpose(), d.q, Eigen::MatrixXd::Constant(1, 1, d.r_um2), p),
            1e-9);
  for (const auto& z : d.eigenvalues) EXPECT_LT(std::abs(z), 1.0);
  EXPECT_NEAR(d.r_um2, 100.0 / 12, 1e-12);
}

// The time-varying filter's gain after many samples equals the design-time steady-state gain.
TEST_P(KalmanDesignTest, TimeVaryingGainConvergesToTheSteadyStateGain) {
  const auto d = design::design_kalman(spec(GetParam().bias, KalmanGainMode::time_varying, GetParam().model));
  rkse::KalmanEstimator<double, 3> e3(d.coeffs);
  rkse::KalmanEstimator<double, 2> e2(d.coeffs);
  e2.init(0, 0.0);
  e3.init(0, 0.0);
  // The covariance does not depend on the data; 4 s is many time constants of the slowest pole.
  for (int k = 0; k < 80000; ++k) {
    if (d.states == 3) e3.step(0, 0.0);
    else e2.step(0, 0.0);
  }
  for (int i = 0; i < d.states; ++i) {
    const double g = d.states == 3 ? e3.gain(i) : e2.gain(i);
    EXPECT_NEAR(g, d.k(i), 1e-6 * std::abs(d.k(i))) << "gain " << i;
    for (int j = 0; j < d.states; ++j) {
      const double pij = d.states == 3 ? e3.p(i, j) : e2.p(i, j);
      EXPECT_NEAR(pij, d.p_post(i, j), 1e-6 * std::sqrt(d.p_post(i, i) * d.p_post(j, j))) << i << "," << j;
      EXPECT_EQ(pij, d.states == 3 ? e3.p(j, i) : e2.p(j, i));  // kept exactly symmetric
    }
  }
}

// The core's closed-form Phi, Gamma, Q equal the design's expm / Van Loan results, and Q equals a
// Simpson quadrature of Phi(s) G Q_c G^T Phi(s)^T written here.
TEST_P(KalmanDesignTest, ClosedFormDiscretisationMatchesVanLoanAndQuadrature) {
  const auto d = design::design_kalman(spec(GetParam().bias, KalmanGainMode::steady_state, GetParam().model));
  const int n = d.states;
  double phi[3][3], gamma[3], q[3][3];
  rkse::detail::kalman_discretize(d.spec.step_s, d.coeffs.q_w, d.coeffs.q_beta, d.coeffs.noise_held > 0.5, phi, gamma, q);
  for (int i = 0; i < n; ++i) {
    EXPECT_NEAR(gamma[i], d.gamma(i), 1e-12 * std::abs(d.gamma(0)) + 1e-18);
    for (int j = 0; j < n; ++j) {
      EXPECT_NEAR(phi[i][j], d.phi(i, j), 1e-12);
      EXPECT_NEAR(q[i][j], d.q(i, j), 1e-9 * std::sqrt(d.q(i, i) * d.q(j, j)));
    }
  }
  if (GetParam().model == design::AccelNoiseModel::white) {
    const double h = d.spec.step_s;
    const int m = 200;  // Simpson, exact for the polynomial integrand (degree <= 4)
    Eigen::MatrixXd acc = Eigen::MatrixXd::Zero(n, n);
    Eigen::MatrixXd w = Eigen::MatrixXd::Zero(n, n);
    w(1, 1) = d.coeffs.q_w;
    if (n == 3) w(2, 2) = d.coeffs.q_beta;
    for (int k = 0; k <= m; ++k) {
      const double s = h * k / m;
      const Eigen::MatrixXd ph = (d.a * s).exp();
      const double wt = (k == 0 || k == m) ? 1 : (k % 2 ? 4 : 2);
      acc += wt * ph * w * ph.transpose();
    }
    acc *= h / (3.0 * m);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) EXPECT_NEAR(q[i][j], acc(i, j), 1e-9 * std::sqrt(acc(i, i) * acc(j, j)));
  }
}

INSTANTIATE_TEST_SUITE_P(Models, KalmanDesignTest,
                         ::testing::Values(Case{false, design::AccelNoiseModel::held_per_sample},
                                           Case{false, design::AccelNoiseModel::white},
                                           Case{true, design::AccelNoiseModel::held_per_sample},
                                           Case{true, design::AccelNoiseModel::white}));

// A Kalman filter written with Eigen in absolute coordinates (no anchoring), the textbook update
// P = (I - K C) P-, against the core (anchored offsets, Joseph form), including off-nominal steps.
template <int N>
void check_against_brute_force(design::AccelNoiseModel model) {
  const auto d = design::design_kalman(spec(N == 3, KalmanGainMode::time_varying, model));
  const auto traj = rkse::test::make_trajectory(3000, d.spec.step_s, 10, 123456.7, 0.02, 2e-4, 7.0, 0.5, 11);
  rkse::KalmanEstimator<double, N> e(d.coeffs);
  const double ky = d.spec.ky;
  Eigen::Matrix<double, N, 1> x = Eigen::Matrix<double, N, 1>::Zero();
  Eigen::Matrix<double, N, N> p;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) p(i, j) = d.coeffs.p0[i][j];
  x(0) = static_cast<double>(traj.count[0]) * 10;
  e.init(traj.count[0], traj.a_m_mps2[0]);
  double u = traj.a_m_mps2[0];
  for (std::size_t k = 1; k < traj.size(); ++k) {
    const double h = (k % 7 == 3) ? 1.7 * d.spec.step_s : d.spec.step_s;  // some off-nominal periods
    Eigen::Matrix<double, N, N> a = Eigen::Matrix<double, N, N>::Zero();
    a(0, 1) = 1;
    if (N == 3) a(1, 2) = -1;
    const auto zz = design::zoh(a, Eigen::VectorXd::Unit(N, 1), h);
    Eigen::Matrix<double, N, N> phi = zz.phi;
    Eigen::Matrix<double, N, 1> gam = zz.gamma;
    Eigen::Matrix<double, N, N> q = Eigen::Matrix<double, N, N>::Zero();
    if (model == design::AccelNoiseModel::held_per_sample) {
      q = (d.coeffs.q_w / h) * gam * gam.transpose();
    } else {
      q(0, 0) = d.coeffs.q_w * h * h * h / 3;
      q(0, 1) = q(1, 0) = d.coeffs.q_w * h * h / 2;
      q(1, 1) = d.coeffs.q_w * h;
    }
    if (N == 3) {  // bias walk: Phi(s) e3 = [-s^2/2, -s, 1], integrated
      const double qb = d.coeffs.q_beta;
      Eigen::Matrix<double, 3, 3> qq;
      qq << std::pow(h, 5) / 20, std::pow(h, 4) / 8, -std::pow(h, 3) / 6, std::pow(h, 4) / 8, std::pow(h, 3) / 3,
          -h * h / 2, -std::pow(h, 3) / 6, -h * h / 2, h;
      q += qb * qq.topLeftCorner<N, N>();
    }
    x = phi * x + gam * (ky * u);
    p = phi * p * phi.transpose() + q;
    const double yq = static_cast<double>(traj.count[k]) * 10;
    const Eigen::Matrix<double, N, 1> kg = p.col(0) / (p(0, 0) + d.r_um2);
    x += kg * (yq - x(0));
    p = p - kg * p.row(0);
    u = traj.a_m_mps2[k];
    const auto st = (h == d.spec.step_s) ? e.step(traj.count[k], u) : e.step(traj.count[k], u, h);
    ASSERT_FALSE(rkse::is_error(st));
    ASSERT_NEAR(e.y_um(), x(0), 1e-7) << k;
    ASSERT_NEAR(e.v_mps() * ky, x(1), 1e-6 * (1 + std::abs(x(1)))) << k;
    if (N == 3) {
      ASSERT_NEAR(e.bias_mps2() * ky, x(N - 1), 1e-6 * (1 + std::abs(x(N - 1)))) << k;
    }
    for (int i = 0; i < N; ++i)
      for (int j = 0; j < N; ++j) ASSERT_NEAR(e.p(i, j), p(i, j), 1e-7 * std::sqrt(p(i, i) * p(j, j))) << k;
  }
}

TEST(Kkf, MatchesBruteForceKalmanFilterTwoStates) {
  check_against_brute_force<2>(design::AccelNoiseModel::held_per_sample);
  check_against_brute_force<2>(design::AccelNoiseModel::white);
}
TEST(Kkf, MatchesBruteForceKalmanFilterWithBiasState) {
  check_against_brute_force<3>(design::AccelNoiseModel::white);
}

// At rest with a constant accelerometer bias the 3-state filter finds the bias; the 2-state
// filter cannot and drifts by the bias' effect on its velocity.
TEST(Kkf, BiasStateEstimatesAConstantAccelerometerBias) {
  for (auto mode : {KalmanGainMode::steady_state, KalmanGainMode::time_varying}) {
    auto s = spec(true, mode, design::AccelNoiseModel::held_per_sample);
    s.accel_noise_psd_m2ps3 = design::accel_psd_from_sample_std(0.05, s.step_s);
    s.bias_walk_psd_m2ps5 = 1e-3;
    const auto d = design::design_kalman(s);
    const auto traj = rkse::test::make_trajectory(60000, s.step_s, 10, 3.0, 0, 0, 1, 0.05, 5);
    rkse::KkfBias<double> e(d.coeffs);
    const double bias = 0.2;
    e.init(traj.count[0], traj.a_m_mps2[0] + bias);
    for (std::size_t k = 1; k < traj.size(); ++k) e.step(traj.count[k], traj.a_m_mps2[k] + bias);
    EXPECT_NEAR(e.bias_mps2(), bias, 0.02);
    EXPECT_NEAR(e.v_mps(), 0, 2e-5);
    EXPECT_NEAR(e.y_um(), 0, 5.0);
  }
}

TEST(KkfDesign, ValidationNamesTheParameter) {
  auto expect_param = [](design::KalmanSpec s, const char* name) {
    try {
      design::design_kalman(s);
      ADD_FAILURE() << "no throw for " << name;
    } catch (const design::DesignError& e) {
      EXPECT_EQ(e.parameter(), name);
    }
  };
  design::KalmanSpec s;
  s.accel_noise_psd_m2ps3 = 0;
  expect_param(s, "accel_noise_psd_m2ps3");
  s = {};
  s.resolution_um = -1;
  expect_param(s, "resolution_um");
  s = {};
  s.step_s = NAN;
  expect_param(s, "step_s");
  s = {};
  s.bias_state = true;
  s.bias_walk_psd_m2ps5 = 0;
  expect_param(s, "bias_walk_psd_m2ps5");
  s = {};
  s.initial_v_std_mps = -1;
  expect_param(s, "initial_v_std_mps");
}

}  // namespace
