// Design-time linear algebra (Eigen 3). Each function validates its input and throws DesignError.
#pragma once
#include <Eigen/Dense>
#include <complex>
#include <string>
#include <vector>

#include "rkse/design/errors.hpp"

namespace rkse::design {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using Complex = std::complex<double>;

/// Throws unless every entry of m is finite and m has the given shape (-1 = any).
void require_matrix(const std::string& name, const MatrixXd& m, Eigen::Index rows = -1, Eigen::Index cols = -1);

std::vector<Complex> eigenvalues(const MatrixXd& a);

/// All eigenvalues with real part < -margin.
bool is_hurwitz(const MatrixXd& a, double margin = 0.0);

/// Continuous Lyapunov equation A^T P + P A + Q = 0 for n states (eq. (18) with Q = I).
/// Solved as the Kronecker system (I (x) A^T + A^T (x) I) vec(P) = -vec(Q) with a full-pivot LU
/// after a diagonal similarity balancing of A (the estimator's A_e spans 12 decades in the
/// paper's units); unique when no two eigenvalues sum to zero, which holds for a Hurwitz A. A must
/// be Hurwitz (then P > 0 for Q > 0); otherwise DesignError naming "A". The result is
/// symmetrised; the relative residual is checked against 1e-9.
MatrixXd lyapunov(const MatrixXd& a, const MatrixXd& q);

/// ||A^T P + P A + Q||_F / (2 ||A||_F ||P||_F + ||Q||_F).
double lyapunov_residual(const MatrixXd& a, const MatrixXd& p, const MatrixXd& q);

/// All eigenvalues with modulus < 1 - margin.
bool is_schur(const MatrixXd& a, double margin = 0.0);

/// Discrete Lyapunov equation A^T P A - P + Q = 0 (the analogue of eq. (18) for the error dynamics
/// of a discrete-time estimator), solved like lyapunov() as the balanced Kronecker system
/// (A^T (x) A^T - I) vec(P) = -vec(Q); unique when no two eigenvalues multiply to 1, which holds
/// for a Schur-stable A (then P > 0 for Q > 0); otherwise DesignError naming "A". Symmetrised;
/// the relative residual is checked against 1e-9.
MatrixXd dlyapunov(const MatrixXd& a, const MatrixXd& q);

/// ||A^T P A - P + Q||_F / (||A||_F^2 ||P||_F + ||P||_F + ||Q||_F).
double dlyapunov_residual(const MatrixXd& a, const MatrixXd& p, const MatrixXd& q);

/// Matrix exponential (Eigen's scaling and squaring Pade, unsupported/MatrixFunctions).
MatrixXd expm(const MatrixXd& a);

struct Zoh {
  MatrixXd phi;    // expm(A h)
  MatrixXd gamma;  // int_0^h expm(A s) ds B
};
/// Zero-order-hold discretisation over h > 0, from expm of the augmented [[A, B], [0, 0]] h.
Zoh zoh(const MatrixXd& a, const MatrixXd& b, double h);

/// Single-input pole placement by Ackermann's formula: K such that eig(A - B K) = poles.
/// poles must be closed under conjugation; (A, B) must be controllable (condition of the
/// controllability matrix below 1e12). The achieved eigenvalues are checked against the request.
MatrixXd place(const MatrixXd& a, const MatrixXd& b, const std::vector<Complex>& poles);

/// Discrete algebraic Riccati equation P = A^T P A - A^T P B (R + B^T P B)^-1 B^T P A + Q
/// (control form; pass A^T, C^T for the filter form), by iterating the Riccati difference
/// equation with a doubling algorithm until it converges. Requires Q >= 0 symmetric, R > 0.
MatrixXd dare(const MatrixXd& a, const MatrixXd& b, const MatrixXd& q, const MatrixXd& r);
double dare_residual(const MatrixXd& a, const MatrixXd& b, const MatrixXd& q, const MatrixXd& r, const MatrixXd& p);

namespace detail {
/// Diagonal similarity T (powers of two) that balances the row and column norms of A (shared by
/// lyapunov, zoh and place, which solve in balanced coordinates).
VectorXd balance_diagonal(const MatrixXd& a);
}  // namespace detail

}  // namespace rkse::design
