#include "rkse/design/linalg.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using namespace rkse::design;

MatrixXd random_hurwitz(int n, unsigned seed) {
  // A = -(M M^T + n I) + S with S skew: eigenvalues have real part <= -n... stable, non-normal.
  std::srand(seed);
  MatrixXd m = MatrixXd::Random(n, n), s = MatrixXd::Random(n, n);
  return -(m * m.transpose() + n * MatrixXd::Identity(n, n)) + (s - s.transpose()) * 3.0;
}

TEST(Lyapunov, ResidualIsTinyForNStates) {
  for (int n : {1, 2, 3, 4, 6, 8}) {
    const MatrixXd a = random_hurwitz(n, 10u + static_cast<unsigned>(n));
    const MatrixXd q = MatrixXd::Identity(n, n);
    const MatrixXd p = lyapunov(a, q);
    EXPECT_LT(lyapunov_residual(a, p, q), 1e-12) << n;
    Eigen::SelfAdjointEigenSolver<MatrixXd> es(p);
    EXPECT_GT(es.eigenvalues().minCoeff(), 0) << "P must be positive definite";
  }
}

TEST(Lyapunov, MatchesTheClosedForm2x2OfThePaper) {
  // A_e = [[-a, k], [-b, 0]]: q = -1/(2k), p = (1 + b/k)/(2a), r = (k p + a/(2k))/b.
  const double k = 1e6, a = 266.5, b = 0.0355;
  MatrixXd ae(2, 2);
  ae << -a, k, -b, 0;
  const MatrixXd p = lyapunov(ae, MatrixXd::Identity(2, 2));
  const double q12 = -1 / (2 * k), p11 = (1 + b / k) / (2 * a), p22 = (k * p11 + a / (2 * k)) / b;
  EXPECT_NEAR(p(0, 0), p11, 1e-12 * p11);
  EXPECT_NEAR(p(0, 1), q12, 1e-9 * std::fabs(q12));
  EXPECT_NEAR(p(1, 1), p22, 1e-12 * p22);
  EXPECT_LT(lyapunov_residual(ae, p, MatrixXd::Identity(2, 2)), 1e-12);
}

TEST(Lyapunov, RejectsUnstableAndNonFinite) {
  MatrixXd a(2, 2);
  a << 0, 1, 1, 0;
  EXPECT_THROW(lyapunov(a, MatrixXd::Identity(2, 2)), DesignError);
  a << -1, std::nan(""), 0, -1;
  try {
    lyapunov(a, MatrixXd::Identity(2, 2));
    FAIL();
  } catch (const DesignError& e) {
    EXPECT_EQ(e.parameter(), "A(0,1)");
  }
}

TEST(Zoh, MatchesTheAnalyticDoubleIntegrator) {
  MatrixXd a(2, 2), b(2, 1);
  a << 0, 1, 0, 0;
  b << 0, 1;
  const Zoh z = zoh(a, b, 0.3);
  EXPECT_NEAR(z.phi(0, 1), 0.3, 1e-15);
  EXPECT_NEAR(z.gamma(0, 0), 0.045, 1e-15);
  EXPECT_NEAR(z.gamma(1, 0), 0.3, 1e-15);
  EXPECT_THROW(zoh(a, b, 0.0), DesignError);
}

TEST(Zoh, ScalarFirstOrderSystem) {
  MatrixXd a(1, 1), b(1, 1);
  a << -7.0;
  b << 2.0;
  const Zoh z = zoh(a, b, 0.01);
  EXPECT_NEAR(z.phi(0, 0), std::exp(-0.07), 1e-15);
  EXPECT_NEAR(z.gamma(0, 0), 2.0 / 7.0 * (1 - std::exp(-0.07)), 1e-15);
}

TEST(Place, AchievesTheRequestedPoles) {
  // IMP error system of eq. (43) with the paper's numbers and poles.
  const double w0 = 2 * M_PI * 10, ky = 1e6, kf_m = 50 / 3.31;
  MatrixXd f = MatrixXd::Zero(4, 4), g = MatrixXd::Zero(4, 1);
  f(0, 1) = 1;
  f(1, 0) = -w0 * w0;
  f(1, 2) = -1;
  f(2, 3) = ky;
  g(3, 0) = kf_m;
  const std::vector<Complex> poles{{-88.8, 88.9}, {-88.8, -88.9}, {-107, 107}, {-107, -107}};
  const MatrixXd k = place(f, g, poles);
  const auto ev = eigenvalues(f - g * k);
  for (const Complex& p : poles) {
    double best = 1e9;
    for (const Complex& e : ev) best = std::min(best, std::abs(e - p));
    EXPECT_LT(best, 1e-6 * std::abs(p));
  }
  // Characteristic polynomial check, independent of the eigen solver: det(sI - F + G K) at a pole.
  for (const Complex& p : poles) {
    const Eigen::MatrixXcd m = p * Eigen::MatrixXcd::Identity(4, 4) - (f - g * k).cast<Complex>();
    EXPECT_LT(std::abs(m.determinant()), 1e-6 * std::pow(std::abs(p), 4));
  }
}

TEST(Place, RejectsBadRequests) {
  MatrixXd a(2, 2), b(2, 1);
  a << -1, 0, 0, -2;
  b << 1, 0;  // second mode uncontrollable
  EXPECT_THROW(place(a, b, {{-3, 0}, {-4, 0}}), DesignError);
  b << 1, 1;
  EXPECT_THROW(place(a, b, {{-3, 1}, {-4, 0}}), DesignError);  // not conjugate-closed
  EXPECT_THROW(place(a, b, {{-3, 0}}), DesignError);           // wrong count
}

TEST(Dare, ResidualAndStabilisingGain) {
  MatrixXd a(2, 2), b(2, 1), q(2, 2), r(1, 1);
  a << 1, 0.01, 0, 1;
  b << 0.00005, 0.01;
  q << 1, 0, 0, 0.1;
  r << 0.01;
  const MatrixXd p = dare(a, b, q, r);
  EXPECT_LT(dare_residual(a, b, q, r, p), 1e-12);
  const MatrixXd k = (r + b.transpose() * p * b).ldlt().solve(b.transpose() * p * a);
  for (const Complex& l : eigenvalues(a - b * k)) EXPECT_LT(std::abs(l), 1.0);
}

TEST(Dare, ScalarClosedForm) {
  // x+ = a x + b u, P = a^2 P - a^2 b^2 P^2 / (r + b^2 P) + q has a closed-form root.
  const double a = 1.2, b = 0.5, q = 2, r = 3;
  MatrixXd A(1, 1), B(1, 1), Q(1, 1), R(1, 1);
  A << a; B << b; Q << q; R << r;
  const double bb = b * b;
  // b^2 P^2 + (r - a^2 r - q b^2) P - q r = 0
  const double c1 = r - a * a * r - q * bb;
  const double p_exact = (-c1 + std::sqrt(c1 * c1 + 4 * bb * q * r)) / (2 * bb);
  EXPECT_NEAR(dare(A, B, Q, R)(0, 0), p_exact, 1e-10 * p_exact);
}

}  // namespace
