#include "rkse/design/linalg.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace rkse::design {

void require_finite(const std::string& name, double value) {
  if (!std::isfinite(value)) throw DesignError(name, "= " + format_value(value) + ": must be finite");
}
void require_positive(const std::string& name, double value) {
  require_finite(name, value);
  if (!(value > 0)) throw DesignError(name, "= " + format_value(value) + ": must be > 0");
}
void require_nonnegative(const std::string& name, double value) {
  require_finite(name, value);
  if (value < 0) throw DesignError(name, "= " + format_value(value) + ": must be >= 0");
}
void require_in_range(const std::string& name, double value, double lo, double hi) {
  require_finite(name, value);
  if (!(value >= lo && value <= hi))
    throw DesignError(name, "= " + format_value(value) + ": must be in [" + format_value(lo) + ", " +
                                format_value(hi) + "]");
}

void require_matrix(const std::string& name, const MatrixXd& m, Eigen::Index rows, Eigen::Index cols) {
  if ((rows >= 0 && m.rows() != rows) || (cols >= 0 && m.cols() != cols)) {
    std::ostringstream s;
    s << "has shape " << m.rows() << "x" << m.cols() << ", expected " << (rows < 0 ? std::string("n") : std::to_string(rows))
      << "x" << (cols < 0 ? std::string("m") : std::to_string(cols));
    throw DesignError(name, s.str());
  }
  if (m.size() == 0) throw DesignError(name, "is empty");
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j)
      if (!std::isfinite(m(i, j)))
        throw DesignError(name + "(" + std::to_string(i) + "," + std::to_string(j) + ")",
                          "= " + format_value(m(i, j)) + ": must be finite");
}

std::vector<Complex> eigenvalues(const MatrixXd& a) {
  require_matrix("A", a, a.rows(), a.rows());
  Eigen::EigenSolver<MatrixXd> es(a, false);
  if (es.info() != Eigen::Success) throw DesignError("A", "eigenvalue iteration did not converge");
  std::vector<Complex> ev(es.eigenvalues().data(), es.eigenvalues().data() + es.eigenvalues().size());
  std::sort(ev.begin(), ev.end(), [](Complex x, Complex y) {
    return x.real() != y.real() ? x.real() < y.real() : x.imag() < y.imag();
  });
  return ev;
}

bool is_hurwitz(const MatrixXd& a, double margin) {
  for (const Complex& l : eigenvalues(a))
    if (!(l.real() < -margin)) return false;
  return true;
}

bool is_schur(const MatrixXd& a, double margin) {
  for (const Complex& l : eigenvalues(a))
    if (!(std::abs(l) < 1 - margin)) return false;
  return true;
}

namespace detail {

// Diagonal similarity T (powers of two) that balances row and column norms of A (Parlett and
// Reinsch 1969); returns the diagonal of T, A_b = T^-1 A T.
VectorXd balance_diagonal(const MatrixXd& a) {
  const Eigen::Index n = a.rows();
  VectorXd d = VectorXd::Ones(n);
  MatrixXd m = a;
  for (int sweep = 0; sweep < 100; ++sweep) {
    bool converged = true;
    for (Eigen::Index i = 0; i < n; ++i) {
      double c = 0, r = 0;
      for (Eigen::Index j = 0; j < n; ++j)
        if (j != i) {
          c += std::fabs(m(j, i));
          r += std::fabs(m(i, j));
        }
      if (c == 0 || r == 0) continue;
      double f = 1;
      const double s = c + r;
      while (c < r / 2) { c *= 2; r /= 2; f *= 2; }
      while (c >= r * 2) { c /= 2; r *= 2; f /= 2; }
      if ((c + r) < 0.95 * s) {
        converged = false;
        d(i) *= f;
        m.col(i) *= f;
        m.row(i) /= f;
      }
    }
    if (converged) break;
  }
  return d;
}

}  // namespace detail

namespace {
// Real coefficients c_0..c_n (c_n = 1) of prod (s - p_i); throws unless poles are conjugate-closed.
std::vector<double> real_poly(const std::vector<Complex>& poles) {
  std::vector<Complex> c{Complex(1, 0)};
  for (const Complex& p : poles) {
    std::vector<Complex> next(c.size() + 1, Complex(0, 0));
    for (size_t i = 0; i < c.size(); ++i) {
      next[i + 1] += c[i];
      next[i] -= p * c[i];
    }
    c = next;
  }
  std::vector<double> out(c.size());
  double scale = 1;
  for (const Complex& x : c) scale = std::max(scale, std::abs(x));
  for (size_t i = 0; i < c.size(); ++i) {
    if (std::fabs(c[i].imag()) > 1e-9 * scale)
      throw DesignError("poles", "are not closed under complex conjugation");
    out[i] = c[i].real();
  }
  return out;
}
}  // namespace

MatrixXd place(const MatrixXd& a, const MatrixXd& b, const std::vector<Complex>& poles) {
  require_matrix("A", a, a.rows(), a.rows());
  const Eigen::Index n = a.rows();
  require_matrix("B", b, n, 1);
  if (static_cast<Eigen::Index>(poles.size()) != n)
    throw DesignError("poles", "count " + std::to_string(poles.size()) + " differs from the state dimension " + std::to_string(n));
  for (size_t i = 0; i < poles.size(); ++i)
    if (!std::isfinite(poles[i].real()) || !std::isfinite(poles[i].imag()))
      throw DesignError("poles[" + std::to_string(i) + "]", "must be finite");
  const std::vector<double> phi_c = real_poly(poles);
  const VectorXd t = detail::balance_diagonal(a);
  const MatrixXd ab = t.cwiseInverse().asDiagonal() * a * t.asDiagonal();
  const MatrixXd bb = t.cwiseInverse().asDiagonal() * b;
  MatrixXd ctrb(n, n);
  ctrb.col(0) = bb;
  for (Eigen::Index i = 1; i < n; ++i) ctrb.col(i) = ab * ctrb.col(i - 1);
  Eigen::JacobiSVD<MatrixXd> svd(ctrb);
  const double cond = svd.singularValues()(0) / svd.singularValues()(n - 1);
  if (!(cond < 1e12)) throw DesignError("A, B", "(A, B) is not controllable (condition " + format_value(cond) + ")");
  // Ackermann: K = e_n^T ctrb^-1 phi(A), with a solve instead of an inverse.
  MatrixXd phi_a = MatrixXd::Zero(n, n), pow = MatrixXd::Identity(n, n);
  for (Eigen::Index i = 0; i <= n; ++i) {
    phi_a += phi_c[static_cast<size_t>(i)] * pow;
    pow = pow * ab;
  }
  VectorXd en = VectorXd::Zero(n);
  en(n - 1) = 1;
  const VectorXd w = ctrb.transpose().fullPivLu().solve(en);
  const MatrixXd kb = w.transpose() * phi_a;
  const MatrixXd k = kb * t.cwiseInverse().asDiagonal();
  // Verify the achieved poles (balanced coordinates: same eigenvalues, better conditioned).
  std::vector<Complex> got = eigenvalues(ab - bb * kb), want = poles;
  auto by = [](Complex x, Complex y) { return x.real() != y.real() ? x.real() < y.real() : x.imag() < y.imag(); };
  std::sort(want.begin(), want.end(), by);
  double scale = 1;
  for (const Complex& p : want) scale = std::max(scale, std::abs(p));
  for (size_t i = 0; i < want.size(); ++i) {
    double best = 1e300;
    for (const Complex& g : got) best = std::min(best, std::abs(g - want[i]));
    if (best > 1e-6 * scale)
      throw DesignError("poles", "placement is inaccurate: pole " + format_value(want[i].real()) + "+" +
                                     format_value(want[i].imag()) + "i missed by " + format_value(best));
  }
  return k;
}

double dare_residual(const MatrixXd& a, const MatrixXd& b, const MatrixXd& q, const MatrixXd& r, const MatrixXd& p) {
  const MatrixXd s = r + b.transpose() * p * b;
  const MatrixXd res = a.transpose() * p * a - a.transpose() * p * b * s.ldlt().solve(b.transpose() * p * a) + q - p;
  return res.norm() / std::max(1e-300, p.norm() + q.norm());
}

MatrixXd dare(const MatrixXd& a, const MatrixXd& b, const MatrixXd& q, const MatrixXd& r) {
  require_matrix("A", a, a.rows(), a.rows());
  const Eigen::Index n = a.rows();
  require_matrix("B", b, n, -1);
  require_matrix("Q", q, n, n);
  require_matrix("R", r, b.cols(), b.cols());
  if ((q - q.transpose()).norm() > 1e-12 * (1 + q.norm())) throw DesignError("Q", "must be symmetric");
  if ((r - r.transpose()).norm() > 1e-12 * (1 + r.norm())) throw DesignError("R", "must be symmetric");
  Eigen::SelfAdjointEigenSolver<MatrixXd> eq(q), er(r);
  if (eq.eigenvalues().minCoeff() < -1e-12 * (1 + q.norm())) throw DesignError("Q", "must be positive semidefinite");
  if (!(er.eigenvalues().minCoeff() > 0)) throw DesignError("R", "must be positive definite");
  // Structure-preserving doubling (Chu, Fan and Lin 2005) for X = A^T X (I + G X)^-1 A + Q.
  MatrixXd ak = a, gk = b * r.ldlt().solve(b.transpose()), hk = q;
  const MatrixXd id = MatrixXd::Identity(n, n);
  for (int it = 0; it < 200; ++it) {
    const Eigen::PartialPivLU<MatrixXd> w(id + gk * hk);
    const MatrixXd w_a = w.solve(ak), w_g = w.solve(gk);
    const MatrixXd h_next = hk + ak.transpose() * hk * w_a;
    const MatrixXd g_next = gk + ak * w_g * ak.transpose();
    const MatrixXd a_next = ak * w_a;
    const double change = (h_next - hk).norm() / std::max(1e-300, h_next.norm());
    hk = 0.5 * (h_next + h_next.transpose());
    gk = 0.5 * (g_next + g_next.transpose());
    ak = a_next;
    if (!hk.allFinite()) break;
    if (change < 1e-15) break;
  }
  if (!hk.allFinite()) throw DesignError("A, B", "Riccati iteration diverged: (A, B) not stabilisable or (A, Q) not detectable");
  const double res = dare_residual(a, b, q, r, hk);
  if (!(res < 1e-9)) throw DesignError("A, B, Q, R", "Riccati solution inaccurate (relative residual " + format_value(res) + ")");
  return hk;
}

}  // namespace rkse::design
