// Crossing-time estimator (rkse_ct): an RKSE whose two resets are driven by the state's
// covariance instead of the fixed direction H of eq. (17). docs/estimators.md, "The crossing-time
// estimator", derives it; in short, one step per sample k (count c_k, accelerometer a_m(k)):
//
//   predict   x = [y; w] (y um relative to the anchor count, w = k_y v um/s) over [t_{k-1}, t_k]
//             with the accelerometer as input: y += h w + g_p0 a(k-1) + g_n0 a(k),
//             w += g_p1 a(k-1) + g_n1 a(k) (input_hold foh: a_m linear between the two samples;
//             zoh: a_m(k-1) held, g_n = 0); P = Phi P Phi^T + Q, Phi = [[1, h], [0, 1]].
//   crossing  (the count changed: the transition reset) the last boundary crossed, b, was
//             reached at an unknown instant of the period. With the speed w over it, the stage
//             is now m = min(|w| h, Delta) or less past b, uniformly: a measurement of y,
//             z = b + sgn m / 2 with variance R = m^2 / 12 + r_min. Kalman update with
//             H = [1, 0]: K = P H^T / (P_yy + R), x += K (z - y), P = (I - K H) P. At a high
//             rate (|w| h << Delta) this is eq. (26)'s reset to the boundary with the velocity
//             moved by P_yw / P_yy instead of h2; at a drive's rate the estimate lands where the
//             stage most likely is, not on the boundary.
//   outside   (the estimate left the cell without a count change: the saturation reset) the
//             estimate is projected onto the cell with the metric P^-1: y to the bound, w moved
//             by P_yw / P_yy times the same amount (the estimate-projection of constrained
//             Kalman filtering); P is kept.
//
//   in cell (P_yy above p_yy_max = Delta^2 / 12, the largest variance a density inside the cell can
//             have) the cell is applied as a measurement of its centre, with the R that brings
//             P_yy back to Delta^2 / 12: a stage resting in a cell is estimated near the cell's
//             middle instead of where its integrated accelerometer noise pushes it.
//
// Bounded covariance: between crossings P grows (the accelerometer's noise integrated); P_yy is
// held at Delta^2 / 12 by the cell, P_ww capped at p_ww_max (P_yw scaled to keep the
// correlation), so a stage at rest for hours neither overflows nor loses the filter. Anchoring as
// kinematic_estimator.hpp.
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

/// How the accelerometer enters over one period.
enum class CrossingInput : std::uint8_t {
  /// a_m(k-1) held over [t_{k-1}, t_k] (the paper's and the Kalman filter's input model).
  zoh = RKSE_INPUT_HOLD_ZOH,
  /// a_m linear from a_m(k-1) to a_m(k): second-order accurate for a smooth acceleration, where
  /// the held input lags by h / 2.
  foh = RKSE_INPUT_HOLD_FOH,
  /// a_m(k) held over [t_{k-1}, t_k]: the acceleration of a force the drive holds over each period
  /// (a current loop commanded at the sample rate), which the accelerometer reads at the period's
  /// end. Exact for a staircase force on the sample grid, where the held input lags by a period.
  newest = RKSE_INPUT_HOLD_NEWEST,
};

/// Coefficients from rkse::design::design_crossing; fields, defaults and meanings in the one list
/// of rkse/estimator_fields.h (RKSE_CROSSING_COEFF_FIELDS).
template <class S>
struct CrossingCoeffs {
  RKSE_DETAIL_FIELD_MEMBERS(RKSE_CROSSING_COEFF_FIELDS)
};

/// visit_fields(c, v) and copy_crossing_fields<To, From, ToScalar>(to, from): as for the
/// kinematic estimator's coefficients, over this list.
RKSE_DETAIL_FIELD_FUNCTIONS(RKSE_CROSSING_COEFF_FIELDS, CrossingCoeffs, copy_crossing_fields)

namespace detail {

/// Input columns and process noise of one period h (balanced units, k_y a_m as the input):
/// zoh: g_prev = [h^2/2; h], g_new = 0; foh: g_prev = [h^2/3; h/2], g_new = [h^2/6; h/2];
/// newest: g_prev = 0, g_new = [h^2/2; h].
/// Q is the held-noise or white-noise Q of the kinematic Kalman filter (kalman_estimator.hpp).
template <class S>
struct CrossingPeriod {
  S h;
  S g_prev[2], g_new[2];
  S q[3];  // [Q_yy, Q_yw, Q_ww]
};

template <class S>
inline CrossingPeriod<S> crossing_period(S h, S ky, S q_w, bool held, CrossingInput input) noexcept {
  CrossingPeriod<S> p;
  const S h2 = h * h;
  p.h = h;
  if (input == CrossingInput::foh) {
    p.g_prev[0] = ky * h2 / 3;
    p.g_prev[1] = ky * h / 2;
    p.g_new[0] = ky * h2 / 6;
    p.g_new[1] = ky * h / 2;
  } else if (input == CrossingInput::newest) {
    p.g_prev[0] = 0;
    p.g_prev[1] = 0;
    p.g_new[0] = ky * h2 / 2;
    p.g_new[1] = ky * h;
  } else {
    p.g_prev[0] = ky * h2 / 2;
    p.g_prev[1] = ky * h;
    p.g_new[0] = 0;
    p.g_new[1] = 0;
  }
  p.q[0] = q_w * h2 * h / (held ? S(4) : S(3));
  p.q[1] = q_w * h2 / 2;
  p.q[2] = q_w * h;
  return p;
}

/// A 2 x 2 covariance [a, b, c] = [[a, b], [b, c]] that is positive semidefinite (to rounding).
template <class S>
constexpr bool psd3(const S (&p)[3]) noexcept {
  return p[0] >= 0 && p[2] >= 0 && p[1] * p[1] <= p[0] * p[2] * S(1 + 1e-6);
}

/// Whether h is one of the CrossingInput values (the core's check and the design's).
constexpr bool known_input_hold(CrossingInput h) noexcept {
  return h == CrossingInput::zoh || h == CrossingInput::foh || h == CrossingInput::newest;
}

/// The coefficients CrossingEstimator::configure accepts: all finite, h, Delta, k_y, r_min and
/// the caps > 0, q_w >= 0, Q and P0 positive semidefinite, a known input hold.
template <class S>
inline bool crossing_coeffs_valid(const CrossingCoeffs<S>& c) noexcept {
  bool ok = fields_finite(c);
  ok = ok && known_input_hold(c.input_hold);
  ok = ok && c.ky > 0 && c.delta_um > 0 && c.step_s > 0 && c.q_w >= 0 && c.r_min_um2 > 0 && c.p_yy_max > 0 &&
       c.p_ww_max > 0 && (c.noise_held == 0 || c.noise_held == 1);
  return ok && c.edge_std_s >= 0 && psd3(c.q) && psd3(c.p0);
}

}  // namespace detail

/// The shared block is detail::EstimatorBase; x = [y_off um; w = k_y v um/s], with its covariance P.
template <class S>
class CrossingEstimator
    : public detail::EstimatorBase<CrossingEstimator<S>, S, CrossingCoeffs<S>, 2, detail::VelocityUnit::balanced> {
  using Base = detail::EstimatorBase<CrossingEstimator<S>, S, CrossingCoeffs<S>, 2, detail::VelocityUnit::balanced>;

 public:
  CrossingEstimator() noexcept = default;
  explicit CrossingEstimator(const CrossingCoeffs<S>& c) noexcept { configure(c); }

  /// Install coefficients; invalid_config (and the object refuses to run) for non-finite values,
  /// h, Delta, k_y, r_min or a cap <= 0, q_w < 0, Q or P0 not positive semidefinite.
  Status configure(const CrossingCoeffs<S>& c) noexcept {
    half_ = S(0.5) * c.delta_um;
    nominal_.h = c.step_s;
    for (int i = 0; i < 2; ++i) {
      nominal_.g_prev[i] = c.gamma_prev[i];
      nominal_.g_new[i] = c.gamma_new[i];
    }
    for (int i = 0; i < 3; ++i) nominal_.q[i] = c.q[i];
    return this->install(c, detail::crossing_coeffs_valid(c));
  }

  /// State at t_0: offset (um, relative to count*Delta), v (m/s), first input a_m(0); P = P0.
  Status init(Count count, S a_m0, S y_offset_um = 0, S v_mps = 0) noexcept {
    if (!this->valid_) return Status::invalid_config;
    a_held_ = 0;
    reset_covariance();
    Status st = this->start_state(count, {y_offset_um, v_mps * c_.ky});
    this->hold(a_held_, a_m0, a_m0 * c_.ky, st);
    return st;
  }

  /// One sample at the nominal period.
  Status step(Count count, S a_m) noexcept { return advance(count, a_m, nominal_, kNoEdge, Status::ok); }

  /// One sample after an arbitrary period h (s): input columns and Q recomputed in closed form.
  Status step(Count count, S a_m, S h_s) noexcept { return step_edge(count, a_m, kNoEdge, h_s); }

  /// One sample with the time of the latest count change, edge_age_s = t_k - t_edge (non-finite,
  /// negative or beyond the period: no edge time, see detail::edge_in_period). A count change is
  /// then the measurement
  /// y(t_edge) = b: y_k - tau w_k + k_y a tau^2 / 2 = b, H = [1, -tau], with the variance
  /// (w edge_std)^2 + r_min of the capture's timing error, instead of the crossing's uniform
  /// uncertainty over the period.
  Status step_edge(Count count, S a_m, S edge_age_s) noexcept {
    return advance(count, a_m, nominal_, edge_age_s, Status::ok);
  }
  Status step_edge(Count count, S a_m, S edge_age_s, S h_s) noexcept {
    return this->at_period(
        h_s, [&] { return advance(count, a_m, nominal_, edge_age_s, Status::ok); },
        [&] {
          const Period p = detail::crossing_period(h_s, c_.ky, c_.q_w, c_.noise_held > S(0.5), c_.input_hold);
          return advance(count, a_m, p, edge_age_s, Status::rediscretized);
        });
  }

  /// Covariance [P_yy, P_yw, P_ww] after the last step (balanced units um, um/s).
  S p(int i) const noexcept { return p_[i]; }

 private:
  using Period = detail::CrossingPeriod<S>;
  using Base::c_;
  using Base::count_;
  using Base::x_;
  static constexpr S kNoEdge = S(-1);

  void reset_covariance() noexcept {
    for (int i = 0; i < 3; ++i) p_[i] = c_.p0[i];
  }

  Status advance(Count count, S a_m, const Period& p, S edge_age_s, Status st) noexcept {
    if (Status s{}; this->opening(count, a_m, s)) return s;
    S& y_ = x_[0];  // offset from count_ * Delta, um
    S& w_ = x_[1];  // k_y v, um/s
    S a_new = a_held_;  // a non-finite a_m(k): a_m(k-1) continues
    this->hold(a_new, a_m, a_m * c_.ky, st);
    const S h = p.h;
    y_ += h * w_ + p.g_prev[0] * a_held_ + p.g_new[0] * a_new;
    w_ += p.g_prev[1] * a_held_ + p.g_new[1] * a_new;
    a_held_ = a_new;
    // P = Phi P Phi^T + Q, Phi = [[1, h], [0, 1]]; then the caps (P_yw scaled to keep the
    // correlation coefficient, so P stays positive semidefinite).
    p_[0] += h * (2 * p_[1] + h * p_[2]) + p.q[0];
    p_[1] += h * p_[2] + p.q[1];
    p_[2] += p.q[2];
    if (p_[2] > c_.p_ww_max) {
      p_[1] *= std::sqrt(c_.p_ww_max / p_[2]);
      p_[2] = c_.p_ww_max;
    }
    if (count != count_) {
      const S jump = detail::count_delta<S>(count, count_);
      y_ -= jump * c_.delta_um;
      count_ = count;
      const bool up = jump > 0;
      const S b = up ? -half_ : half_;
      S tau = 0;
      if (detail::edge_in_period(edge_age_s, h, tau)) {
        // y(t_edge) = b, propagated: H = [1, -tau], z = b - k_y a tau^2 / 2.
        const S z = b - S(0.5) * c_.ky * a_new * tau * tau;
        const S ew = w_ * c_.edge_std_s;
        const S r = ew * ew + c_.r_min_um2;
        const S ph0 = p_[0] - tau * p_[1], ph1 = p_[1] - tau * p_[2];  // P H^T
        const S s = ph0 - tau * ph1 + r;  // H P H^T + R > 0
        const S k0 = ph0 / s, k1 = ph1 / s;
        const S nu = z - (y_ - tau * w_);
        y_ += k0 * nu;
        w_ += k1 * nu;
        p_[0] -= k0 * ph0;  // P = P - K H P (H P = (P H^T)^T)
        p_[1] -= k0 * ph1;
        p_[2] -= k1 * ph1;
        if (!(p_[0] >= 0)) p_[0] = 0;  // rounding: keep P positive semidefinite
        if (!(p_[2] >= 0)) p_[2] = 0;
        if (p_[1] * p_[1] > p_[0] * p_[2]) p_[1] = p_[1] > 0 ? std::sqrt(p_[0] * p_[2]) : -std::sqrt(p_[0] * p_[2]);
      } else {
        // The crossing as a measurement of y: the stage is 0 .. m past the boundary crossed last.
        const S m = std::fmin(std::fabs(w_) * h, c_.delta_um);
        const S z = up ? b + m / 2 : b - m / 2;
        const S r = m * m / 12 + c_.r_min_um2;
        const S s = p_[0] + r;  // > 0: r_min > 0, P_yy >= 0
        const S k0 = p_[0] / s, k1 = p_[1] / s;
        const S nu = z - y_;
        y_ += k0 * nu;
        w_ += k1 * nu;
        // P = (I - K H) P in the form without cancellation: P_yy R / S, P_yw R / S.
        p_[2] -= k1 * p_[1];
        p_[0] *= r / s;
        p_[1] *= r / s;
      }
      st |= Status::transition_reset;
      if (std::fabs(jump) > S(1.5)) st |= Status::multi_level_jump;
    }
    if (y_ > half_ || y_ < -half_) {
      // Outside the cell without a count change: the P^-1-weighted projection onto the cell.
      const S bound = y_ > half_ ? half_ : -half_;
      const S g = p_[0] > 0 ? p_[1] / p_[0] : S(0);
      w_ += g * (bound - y_);
      y_ = bound;
      st |= Status::saturation_reset;
    }
    if (p_[0] > c_.p_yy_max) {
      // The cell as a measurement: a density inside the cell has a variance of at most
      // Delta^2 / 12 (p_yy_max); past it, the centre y = 0 is applied as a measurement with the R
      // that brings P_yy back to p_yy_max, R = P_yy p_yy_max / (P_yy - p_yy_max).
      const S r = p_[0] * c_.p_yy_max / (p_[0] - c_.p_yy_max);
      const S s = p_[0] + r;
      const S k1 = p_[1] / s;
      const S nu = -y_;
      y_ += (p_[0] / s) * nu;
      w_ += k1 * nu;
      p_[2] -= k1 * p_[1];
      p_[1] *= r / s;
      p_[0] = c_.p_yy_max;
    }
    // Only reachable through overflow of absurd inputs: the cell centre at rest, P = P0.
    const bool p_finite = std::isfinite(p_[0]) && std::isfinite(p_[1]) && std::isfinite(p_[2]);
    return this->keep_finite(st, p_finite, [this] { reset_covariance(); });
  }

  S a_held_ = 0;  // a_m(k-1), m/s^2
  S p_[3] = {0, 0, 0};
  S half_ = 5;
  Period nominal_{};
};

}  // namespace rkse
