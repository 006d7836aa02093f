// Kinematic Kalman filter (kkf) of Jeon & Tomizuka (2007), the paper's reference [21]: the
// accelerometer reading a_m is the input of the kinematic model, the encoder position the
// measurement. One step per sample, same discrete-time semantics as kinematic_estimator.hpp.
//
// Model (continuous, balanced units: y in um, w = k_y v in um/s, beta = k_y b_a in um/s^2):
//   dy/dt = w,  dw/dt = k_y a_m - beta - n_w,  dbeta/dt = n_b  (bias state optional, N = 3),
// with a_m = a + b_a + n_a, n_w = k_y n_a white with two-sided density q_w = k_y^2 q_a and n_b a
// bias random walk of density q_beta. Measurement y_q(k) = y(t_k) + e_q, e_q ~ (0, R = Delta^2/12).
//
// Discretisation over h (exact ZOH of the held a_m):
//   Phi = [[1, h, -h^2/2], [0, 1, -h], [0, 0, 1]],  Gamma = [h^2/2; h; 0] (times k_y a_m),
//   Q = int_0^h Phi(s) G Q_c G^T Phi(s)^T ds, G Q_c G^T = diag(0, q_w, q_beta):
//     q_w   * [[h^3/3, h^2/2, 0], [h^2/2, h, 0], [0, 0, 0]]
//   + q_beta * [[h^5/20, h^4/8, -h^3/6], [h^4/8, h^3/3, -h^2/2], [-h^3/6, -h^2/2, h]].
//   When the accelerometer noise is a sample held over each period (noise_held = 1) instead of
//   continuous white noise, its contribution is exact as (q_w / h) Gamma Gamma^T
//   = q_w [[h^3/4, h^2/2], [h^2/2, h]] (sample variance sigma^2 = q_a / h).
//
// Step k: x(t_k-) = Phi x(t_{k-1}) + Gamma k_y a_m(k-1), P- = Phi P Phi^T + Q; then the measurement
// of sample k: K = P- C^T / (C P- C^T + R), x = x- + K (y_q(k) - C x-), Joseph form
// P = (I - K C) P- (I - K C)^T + K R K^T, kept symmetric. In steady-state mode K is the design-time
// gain from the DARE (rkse::design::design_kalman) and P is not propagated.
//
// Anchoring as in kinematic_estimator.hpp: the position is an int64 count plus an offset; after
// re-anchoring to the new count the innovation y_q(k) - C x- is simply -y_off.
#pragma once
#include <cmath>
#include <cstdint>
#include <type_traits>

#include "rkse/detail/count_delta.hpp"
#include "rkse/detail/estimator_base.hpp"
#include "rkse/detail/field_list.hpp"
#include "rkse/detail/period.hpp"
#include "rkse/estimator_fields.h"
#include "rkse/quantizer.hpp"
#include "rkse/status.hpp"

namespace rkse {

/// Time-varying covariance (full Kalman filter) or the design-time steady-state gain.
enum class KalmanGainMode : std::uint8_t {
  steady_state = RKSE_GAIN_STEADY_STATE,
  time_varying = RKSE_GAIN_TIME_VARYING,
};

/// Coefficients from rkse::design::design_kalman; the fields are the one list
/// RKSE_KALMAN_COEFF_FIELDS of rkse/estimator_fields.h. All matrices in balanced units (um, um/s,
/// um/s^2); 3x3 storage, the 2-state filter uses the upper-left 2x2.
template <class S>
struct KalmanCoeffs {
  RKSE_DETAIL_FIELD_MEMBERS(RKSE_KALMAN_COEFF_FIELDS)
};

/// visit_fields(c, v) and copy_kalman_fields<To, From, ToScalar>(to, from), over this list.
RKSE_DETAIL_FIELD_FUNCTIONS(RKSE_KALMAN_COEFF_FIELDS, KalmanCoeffs, copy_kalman_fields)

namespace detail {
/// Phi, Gamma and Q of the balanced kinematic model over h (closed form, see the file comment).
template <class S>
inline void kalman_discretize(S h, S q_w, S q_beta, bool held, S phi[3][3], S gamma[3], S q[3][3]) noexcept {
  const S h2 = h * h, h3 = h2 * h, h4 = h3 * h, h5 = h4 * h;
  const S p[3][3] = {{1, h, -h2 / 2}, {0, 1, -h}, {0, 0, 1}};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) phi[i][j] = p[i][j];
  gamma[0] = h2 / 2;
  gamma[1] = h;
  gamma[2] = 0;
  const S qyy = held ? h3 / 4 : h3 / 3;
  q[0][0] = q_w * qyy + q_beta * h5 / 20;
  q[0][1] = q[1][0] = q_w * h2 / 2 + q_beta * h4 / 8;
  q[1][1] = q_w * h + q_beta * h3 / 3;
  q[0][2] = q[2][0] = -q_beta * h3 / 6;
  q[1][2] = q[2][1] = -q_beta * h2 / 2;
  q[2][2] = q_beta * h;
}

/// The coefficients KalmanEstimator::configure accepts: all finite, h, Delta, k_y and R > 0,
/// noise densities >= 0, Q and P0 symmetric, a known gain mode.
template <class S>
inline bool kalman_coeffs_valid(const KalmanCoeffs<S>& c) noexcept {
  bool ok = fields_finite(c);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) ok = ok && c.q[i][j] == c.q[j][i] && c.p0[i][j] == c.p0[j][i];
  ok = ok && c.ky > 0 && c.delta_um > 0 && c.step_s > 0 && c.r_um2 > 0 && c.q_w >= 0 && c.q_beta >= 0 &&
       (c.mode == KalmanGainMode::steady_state || c.mode == KalmanGainMode::time_varying);
  return ok;
}
}  // namespace detail

/// N = 2: x = [y; v]. N = 3: x = [y; v; b_a] with the accelerometer-bias state. The shared
/// block is detail::EstimatorBase; x in balanced units [y_off um; w um/s; beta um/s^2].
template <class S, int N = 2>
class KalmanEstimator
    : public detail::EstimatorBase<KalmanEstimator<S, N>, S, KalmanCoeffs<S>, N, detail::VelocityUnit::balanced> {
  static_assert(N == 2 || N == 3, "2 states (y, v) or 3 (y, v, accelerometer bias)");
  using Base = detail::EstimatorBase<KalmanEstimator<S, N>, S, KalmanCoeffs<S>, N, detail::VelocityUnit::balanced>;

 public:
  KalmanEstimator() noexcept = default;
  explicit KalmanEstimator(const KalmanCoeffs<S>& c) noexcept { configure(c); }

  /// Install coefficients; invalid_config if any is non-finite, h, Delta, k_y or R <= 0, a noise
  /// density < 0, or P0 / Q not symmetric.
  Status configure(const KalmanCoeffs<S>& c) noexcept { return this->install(c, detail::kalman_coeffs_valid(c)); }

  /// State at t_0: offset (um, relative to count*Delta), v (m/s), bias (m/s^2, N = 3); P = P0.
  Status init(Count count, S a_m0, S y_offset_um = 0, S v_mps = 0, S bias_mps2 = 0) noexcept {
    if (!this->valid_) return Status::invalid_config;
    u_held_ = 0;
    reset_covariance();
    const S w = v_mps * c_.ky;
    Status st;
    if constexpr (N == 3) st = this->start_state(count, {y_offset_um, w, bias_mps2 * c_.ky});
    else st = this->start_state(count, {y_offset_um, w});
    this->hold(u_held_, a_m0 * c_.ky, a_m0 * c_.ky, st);
    return st;
  }

  /// One sample at the nominal period.
  Status step(Count count, S a_m) noexcept { return advance(count, a_m, c_.phi, c_.gamma, c_.q, Status::ok); }

  /// One sample after an arbitrary period h (s): Phi, Gamma, Q recomputed in closed form. In
  /// steady-state mode the design-time gain is kept (it is the gain for the nominal h).
  Status step(Count count, S a_m, S h_s) noexcept {
    return this->at_period(
        h_s, [&] { return step(count, a_m); },
        [&] {
          S phi[3][3], gamma[3], q[3][3];
          detail::kalman_discretize(h_s, c_.q_w, c_.q_beta, c_.noise_held > S(0.5), phi, gamma, q);
          return advance(count, a_m, phi, gamma, q, Status::rediscretized);
        });
  }

  /// Accelerometer bias estimate b_a (m/s^2); 0 for the 2-state filter.
  S bias_mps2() const noexcept {
    if constexpr (N == 3) return x_[2] / c_.ky;
    else return S(0);
  }
  /// Covariance entry (balanced units um, um/s, um/s^2): the a posteriori P of the last step
  /// (time-varying mode); P0 in steady-state mode.
  S p(int i, int j) const noexcept { return p_[i][j]; }
  /// Gain used in the last step (balanced units).
  S gain(int i) const noexcept { return k_[i]; }

 private:
  using Base::c_;
  using Base::count_;
  using Base::x_;

  void reset_covariance() noexcept {
    for (int i = 0; i < 3; ++i) {
      k_[i] = c_.k[i];
      for (int j = 0; j < 3; ++j) p_[i][j] = c_.p0[i][j];
    }
  }

  Status advance(Count count, S a_m, const S (&phi)[3][3], const S (&gamma)[3], const S (&q)[3][3], Status st) noexcept {
    if (Status s{}; this->opening(count, a_m, s)) return s;
    // Propagation over [t_{k-1}, t_k] with a_m(k-1) held; y_q(k-1) - c Delta = 0 (anchoring).
    S xp[N];
    for (int i = 0; i < N; ++i) {
      S s = gamma[i] * u_held_;
      for (int j = 0; j < N; ++j) s += phi[i][j] * x_[j];
      xp[i] = s;
    }
    this->hold(u_held_, a_m * c_.ky, a_m * c_.ky, st);  // k_y a_m may overflow in float
    if (count != count_) {
      xp[0] -= detail::count_delta<S>(count, count_) * c_.delta_um;
      count_ = count;
    }
    const S innovation = -xp[0];  // y_q(k) - C x-, with y_q(k) = count * Delta
    if (c_.mode == KalmanGainMode::time_varying) {
      // P- = Phi P Phi^T + Q
      S t[N][N], pm[N][N];
      for (int i = 0; i < N; ++i)
        for (int j = 0; j < N; ++j) {
          S s = 0;
          for (int l = 0; l < N; ++l) s += phi[i][l] * p_[l][j];
          t[i][j] = s;
        }
      for (int i = 0; i < N; ++i)
        for (int j = i; j < N; ++j) {
          S s = q[i][j];
          for (int l = 0; l < N; ++l) s += t[i][l] * phi[j][l];
          pm[i][j] = s;
          pm[j][i] = s;
        }
      const S sv = pm[0][0] + c_.r_um2;  // C P- C^T + R > 0 (R > 0, P- >= 0)
      for (int i = 0; i < N; ++i) k_[i] = pm[i][0] / sv;
      // Joseph form: M = (I - K C) P-, P = M (I - K C)^T + R K K^T, upper triangle mirrored.
      S m[N][N];
      for (int i = 0; i < N; ++i)
        for (int j = 0; j < N; ++j) m[i][j] = pm[i][j] - k_[i] * pm[0][j];
      for (int i = 0; i < N; ++i)
        for (int j = i; j < N; ++j) {
          const S s = m[i][j] - m[i][0] * k_[j] + c_.r_um2 * k_[i] * k_[j];
          p_[i][j] = s;
          p_[j][i] = s;
        }
    }
    for (int i = 0; i < N; ++i) x_[i] = xp[i] + k_[i] * innovation;
    // Only reachable through overflow of absurd inputs: fall back to the reading at rest.
    bool p_finite = true;
    if (c_.mode == KalmanGainMode::time_varying)
      for (int i = 0; i < N; ++i)
        for (int j = i; j < N; ++j) p_finite = p_finite && std::isfinite(p_[i][j]);
    return this->keep_finite(st, p_finite, [this] { reset_covariance(); });
  }

  S u_held_ = 0;  // k_y a_m(k-1), um/s^2
  S p_[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  S k_[3] = {0, 0, 0};
};

template <class S>
using Kkf = KalmanEstimator<S, 2>;
template <class S>
using KkfBias = KalmanEstimator<S, 3>;

}  // namespace rkse
