// The current (predict-correct) form of the kinematic estimator over a period h, in closed form,
// computed at design time (rkse::design::design_kinematic) and in the real-time core for an
// off-nominal period (no heap, no exceptions). docs/estimators.md, "Discrete-time forms", derives it.
//
// Kinematic model over h with u held: Phi_r = [[1, ky h], [0, 1]], Gamma_r = b [ky h^2 / 2; h].
// Correction x = x- + K (y_q - C x-), C = [1, 0]. The error dynamics (I - K C) Phi_r have
//   det(zI - (I - K C) Phi_r) = z^2 - (2 - k1 - ky h k2) z + (1 - k1),
// and the poles are placed at z_i = exp(lambda_i h), lambda_i the roots of s^2 + l1 s + ky l2
// (the eigenvalues of A_e of the continuous design, eq. (33)):
//   1 - k1 = z1 z2 = exp(-l1 h),   ky h k2 = 1 - (z1 + z2) + z1 z2 = (1 - z1)(1 - z2).
// (1 - z1)(1 - z2) is formed from expm1 so that it keeps its relative precision when h is small
// (it is ~ (omega h)^2; 1 - (z1 + z2) + z1 z2 in float would be all rounding error).
#pragma once
#include <cmath>

namespace rkse::detail {

/// d_i = expm1(lambda_i h) for the two roots lambda_i of s^2 + p s + q: their product d1 d2 and
/// their sum d1 + d2, each to its full relative precision however small h is.
template <class S>
struct PairExpm1 {
  S prod, sum;
};

template <class S>
inline PairExpm1<S> pair_expm1(S p, S q, S h) noexcept {
  // lambda h = a +- r (real poles) or a +- j w (complex pair), a = -p h / 2.
  const S a = -p * h / 2;
  const S disc = p * p - 4 * q;
  if (disc < 0) {
    // d = expm1(a + j w) = (e^a cos w - 1) + j e^a sin w, e^a cos w - 1 = expm1(a) cos w - 2 sin^2(w / 2);
    // d1 d2 = |d|^2, d1 + d2 = 2 Re d.
    const S w = std::sqrt(-disc) * h / 2;
    const S s = std::sin(w / 2);
    const S re = std::expm1(a) * std::cos(w) - 2 * s * s;
    const S im = std::exp(a) * std::sin(w);
    return {re * re + im * im, 2 * re};
  }
  const S r = std::sqrt(disc) * h / 2;
  const S d1 = std::expm1(a + r), d2 = std::expm1(a - r);
  return {d1 * d2, d1 + d2};
}

/// phi = (I - K C) Phi_r (row major), gamma = (I - K C) Gamma_r, k = K, for A_e = [[-l1, ky], [-l2, 0]].
template <class S>
inline void current_form_kinematic(S l1, S l2, S ky, S b, S h, S phi[2][2], S gamma[2], S k[2]) noexcept {
  const S one_minus_prod = pair_expm1(l1, ky * l2, h).prod;  // (1 - z1)(1 - z2)
  const S z1z2 = std::exp(-l1 * h);  // 1 - k1
  k[0] = -std::expm1(-l1 * h);
  k[1] = one_minus_prod / (ky * h);
  const S kyh = ky * h;
  phi[0][0] = z1z2;
  phi[0][1] = z1z2 * kyh;
  phi[1][0] = -k[1];
  phi[1][1] = 1 - k[1] * kyh;
  gamma[0] = z1z2 * kyh * h / 2 * b;
  gamma[1] = (h - k[1] * kyh * h / 2) * b;
}

}  // namespace rkse::detail
