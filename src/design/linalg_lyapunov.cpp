// Lyapunov equation. Split from linalg.cpp: Eigen's Kronecker-product solve is among the most
// expensive code of the project to compile, so it gets a translation unit of its own that builds
// in parallel with the others (docs/performance.md, "Test suite").
#include "rkse/design/linalg.hpp"

#include <unsupported/Eigen/KroneckerProduct>

#include <cmath>

namespace rkse::design {

double lyapunov_residual(const MatrixXd& a, const MatrixXd& p, const MatrixXd& q) {
  const MatrixXd r = a.transpose() * p + p * a + q;
  return r.norm() / (2 * a.norm() * p.norm() + q.norm());
}

namespace {

// Solves the balanced Kronecker system k x = rhs for vec(P_b) with iterative refinement in
// extended precision (small entries of P, such as p12 = -1/(2 k_y) of the paper's estimator, come
// out to full relative precision); returns the symmetrised P_b.
MatrixXd solve_kronecker(const MatrixXd& k, const MatrixXd& qb) {
  const Eigen::Index n = qb.rows();
  const VectorXd rhs = -Eigen::Map<const VectorXd>(qb.data(), n * n);
  const Eigen::FullPivLU<MatrixXd> lu(k);
  VectorXd x = lu.solve(rhs);
  using MatrixXld = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
  using VectorXld = Eigen::Matrix<long double, Eigen::Dynamic, 1>;
  const MatrixXld kl = k.cast<long double>();
  const VectorXld rl = rhs.cast<long double>();
  for (int it = 0; it < 3; ++it) {
    const VectorXld r = rl - kl * x.cast<long double>();
    x += lu.solve(r.cast<double>());
  }
  MatrixXd pb = Eigen::Map<const MatrixXd>(x.data(), n, n);
  pb = (0.5 * (pb + pb.transpose())).eval();  // eval: the transpose must not read half-written entries
  return pb;
}

MatrixXd unbalance(const MatrixXd& pb, const VectorXd& t) {
  MatrixXd p = t.cwiseInverse().asDiagonal() * pb * t.cwiseInverse().asDiagonal();
  return 0.5 * (p + p.transpose());
}

}  // namespace

MatrixXd lyapunov(const MatrixXd& a, const MatrixXd& q) {
  require_matrix("A", a, a.rows(), a.rows());
  const Eigen::Index n = a.rows();
  require_matrix("Q", q, n, n);
  if (!is_hurwitz(a))
    throw DesignError("A", "is not Hurwitz (an eigenvalue has real part >= 0): the Lyapunov equation has no positive definite solution");
  // Balance: A = T A_b T^-1, P = T^-T P_b T^-1 with A_b^T P_b + P_b A_b + T^T Q T = 0.
  const VectorXd t = detail::balance_diagonal(a);
  const MatrixXd ab = t.cwiseInverse().asDiagonal() * a * t.asDiagonal();
  const MatrixXd qb = t.asDiagonal() * q * t.asDiagonal();
  const MatrixXd id = MatrixXd::Identity(n, n);
  const MatrixXd k = Eigen::kroneckerProduct(id, ab.transpose()) + Eigen::kroneckerProduct(ab.transpose(), id);
  const MatrixXd pb = solve_kronecker(k, qb);
  const double res = lyapunov_residual(ab, pb, qb);
  if (!(res < 1e-9)) throw DesignError("A", "Lyapunov solve is inaccurate (relative residual " + format_value(res) + ")");
  return unbalance(pb, t);
}

double dlyapunov_residual(const MatrixXd& a, const MatrixXd& p, const MatrixXd& q) {
  const MatrixXd r = a.transpose() * p * a - p + q;
  return r.norm() / (a.norm() * a.norm() * p.norm() + p.norm() + q.norm());
}

MatrixXd dlyapunov(const MatrixXd& a, const MatrixXd& q) {
  require_matrix("A", a, a.rows(), a.rows());
  const Eigen::Index n = a.rows();
  require_matrix("Q", q, n, n);
  if (!is_schur(a))
    throw DesignError("A", "is not Schur stable (an eigenvalue has modulus >= 1): the discrete Lyapunov equation has no positive definite solution");
  // Balance as in lyapunov(): A_b^T P_b A_b - P_b + T^T Q T = 0 with P_b = T^T P T; in Kronecker
  // form (A_b^T (x) A_b^T - I) vec(P_b) = -vec(T^T Q T), unique when no two eigenvalues multiply
  // to 1, which holds for a Schur-stable A.
  const VectorXd t = detail::balance_diagonal(a);
  const MatrixXd ab = t.cwiseInverse().asDiagonal() * a * t.asDiagonal();
  const MatrixXd qb = t.asDiagonal() * q * t.asDiagonal();
  const MatrixXd k = Eigen::kroneckerProduct(ab.transpose(), ab.transpose()) - MatrixXd::Identity(n * n, n * n);
  const MatrixXd pb = solve_kronecker(k, qb);
  const double res = dlyapunov_residual(ab, pb, qb);
  if (!(res < 1e-9)) throw DesignError("A", "discrete Lyapunov solve is inaccurate (relative residual " + format_value(res) + ")");
  return unbalance(pb, t);
}

}  // namespace rkse::design
