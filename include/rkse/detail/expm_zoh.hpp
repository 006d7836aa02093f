// Exact zero-order-hold discretisation of the 2-state estimator error dynamics, computed in the
// real-time core when a sample period differs from the nominal one (no heap, no exceptions).
//
// The continuous estimator (15) with the anchoring of kinematic_estimator.hpp is
//   d/dt [y; v] = A_e [y; v] + [0; b] u,   A_e = [[-l1, ky], [-l2, 0]].
// A_e is badly scaled (ky = 1e6); in the balanced coordinates z = (y, ky*v) it becomes
// [[-l1, 1], [-ky*l2, 0]], whose entries are of the order of the estimator's bandwidth. The 3x3
// augmented matrix [[A_z, e2], [0, 0]] * h is exponentiated by scaling and squaring with a
// Taylor series, then mapped back: Phi = T^-1 Phi_z T, Gamma = T^-1 Gamma_z * ky * b.
#pragma once
#include <cmath>

namespace rkse::detail {

template <class S>
struct Mat3 {
  S m[3][3];
};

template <class S>
inline Mat3<S> mul3(const Mat3<S>& a, const Mat3<S>& b) noexcept {
  Mat3<S> r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      S s = 0;
      for (int k = 0; k < 3; ++k) s += a.m[i][k] * b.m[k][j];
      r.m[i][j] = s;
    }
  return r;
}

/// expm of a 3x3 matrix: scale to norm <= 1/4, Taylor to order 14, square back.
/// Truncation error < 0.25^15/15! ~ 1e-21 relative, far below double precision.
template <class S>
inline Mat3<S> expm3(Mat3<S> a) noexcept {
  S norm = 0;
  for (int i = 0; i < 3; ++i) {
    S row = 0;
    for (int j = 0; j < 3; ++j) row += std::fabs(a.m[i][j]);
    norm = row > norm ? row : norm;
  }
  int squarings = 0;
  while (norm > S(0.25) && squarings < 60) {
    norm *= S(0.5);
    ++squarings;
  }
  const S scale = std::ldexp(S(1), -squarings);
  for (auto& row : a.m)
    for (auto& x : row) x *= scale;
  Mat3<S> result{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  Mat3<S> term = result;
  for (int k = 1; k <= 14; ++k) {
    term = mul3(term, a);
    for (auto& row : term.m)
      for (auto& x : row) x /= S(k);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) result.m[i][j] += term.m[i][j];
  }
  for (int s = 0; s < squarings; ++s) result = mul3(result, result);
  return result;
}

/// Phi (2x2, row major) and Gamma (2) for A_e = [[-l1, ky], [-l2, 0]], input column [0; b], h.
template <class S>
inline void zoh_kinematic(S l1, S l2, S ky, S b, S h, S phi[2][2], S gamma[2]) noexcept {
  Mat3<S> a{{{-l1 * h, h, 0}, {-ky * l2 * h, 0, h}, {0, 0, 0}}};
  const Mat3<S> e = expm3(a);
  phi[0][0] = e.m[0][0];
  phi[0][1] = e.m[0][1] * ky;
  phi[1][0] = e.m[1][0] / ky;
  phi[1][1] = e.m[1][1];
  gamma[0] = e.m[0][2] * ky * b;
  gamma[1] = e.m[1][2] * b;
}

}  // namespace rkse::detail
