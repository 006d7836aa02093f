// Matrix exponential and exact ZOH discretisation. Split from linalg.cpp: Eigen's MatrixFunctions is among the most
// expensive code of the project to compile, so it gets a translation unit of its own that builds
// in parallel with the others (docs/performance.md, "Test suite").
#include "rkse/design/linalg.hpp"

#include <unsupported/Eigen/MatrixFunctions>

#include <cmath>

namespace rkse::design {

MatrixXd expm(const MatrixXd& a) {
  require_matrix("A", a, a.rows(), a.rows());
  return a.exp();
}

Zoh zoh(const MatrixXd& a, const MatrixXd& b, double h) {
  require_matrix("A", a, a.rows(), a.rows());
  require_matrix("B", b, a.rows(), -1);
  require_positive("h", h);
  const Eigen::Index n = a.rows(), m = b.cols();
  // Balance A so that the augmented exponential is well scaled (see expm_zoh.hpp for why).
  const VectorXd t = detail::balance_diagonal(a);
  MatrixXd aug = MatrixXd::Zero(n + m, n + m);
  aug.topLeftCorner(n, n) = t.cwiseInverse().asDiagonal() * a * t.asDiagonal() * h;
  aug.topRightCorner(n, m) = t.cwiseInverse().asDiagonal() * b * h;
  const MatrixXd e = aug.exp();
  Zoh z;
  z.phi = t.asDiagonal() * e.topLeftCorner(n, n) * t.cwiseInverse().asDiagonal();
  z.gamma = t.asDiagonal() * e.topRightCorner(n, m);
  return z;
}

}  // namespace rkse::design
