// The RKSE with an accelerometer-bias state (rkse_bias, docs/estimators.md "Accelerometer bias as
// a state"). State x = [y; v; b_a] in um, m/s, m/s^2, the accelerometer read as a_m = a + b_a:
//   dy/dt = k_y v,  dv/dt = a_m - b_a,  db_a/dt = 0;  C = [1, 0, 0].
// The current form of the 2-state RKSE (kinematic_estimator.hpp), one step per sample:
//   x-(k) = Phi_r x(k-1) + Gamma_r a_m(k-1)   Phi_r = [[1, k_y h, -k_y h^2/2], [0, 1, -h], [0, 0, 1]],
//                                             Gamma_r = [k_y h^2/2; h; 0] (exact for a held a_m),
//   x(k)  = x-(k) + K (y_q(k) - y-(k)),       K placing the eigenvalues of (I - K C) Phi_r at
//                                             exp(lambda_i h), lambda_i the designed poles,
// then the resets of the 2-state RKSE on the position offset, the state moving along the 3-state
// H of eq. (17): the transition reset (26) (TransitionRule) when the count changes, the saturation
// reset (27) every T. Anchored like the 2-state estimator: y is the offset from count*Delta and a
// count jump j enters as y -= (1 - k1) j Delta, v += k2 j Delta, b_a += k3 j Delta.
// A period other than the nominal predicts exactly over that period (Phi_r(h), Gamma_r(h)) and
// corrects with the nominal K (status rediscretized).
#pragma once
#include <cmath>
#include <type_traits>

#include "rkse/detail/count_delta.hpp"
#include "rkse/detail/estimator_base.hpp"
#include "rkse/detail/field_list.hpp"
#include "rkse/detail/period.hpp"
#include "rkse/estimator_fields.h"
#include "rkse/kinematic_estimator.hpp"
#include "rkse/quantizer.hpp"
#include "rkse/status.hpp"

namespace rkse {

/// Plain coefficients computed by rkse::design::design_bias; the fields are the one list
/// RKSE_BIAS_COEFF_FIELDS of rkse/estimator_fields.h. Units: um, m/s, m/s^2, s.
template <class S>
struct BiasCoeffs {
  RKSE_DETAIL_FIELD_MEMBERS(RKSE_BIAS_COEFF_FIELDS)
};

/// visit_fields(c, v) and copy_bias_coeff_fields<To, From, ToScalar>(to, from), over this list.
RKSE_DETAIL_FIELD_FUNCTIONS(RKSE_BIAS_COEFF_FIELDS, BiasCoeffs, copy_bias_coeff_fields)

namespace detail {

/// One period's transition of the bias estimator relative to the previous count: x(k) = phi x(k-1)
/// + gamma a_m(k-1), and what a count jump of one level does to the state: -jump[0] on y,
/// +jump[1] on v, +jump[2] on b_a.
template <class S>
struct BiasTransition {
  S phi[3][3];
  S gamma[3];
  S jump[3];
};

/// (I - K C) Phi_r(h) and (I - K C) Gamma_r(h) for the period h and the gain k.
template <class S>
inline BiasTransition<S> bias_transition(const S k[3], S ky, S delta, S h) noexcept {
  const S pr[3][3] = {{1, ky * h, -ky * h * h / 2}, {0, 1, -h}, {0, 0, 1}};
  const S gr[3] = {ky * h * h / 2, h, 0};
  BiasTransition<S> t;
  for (int i = 0; i < 3; ++i) {  // row i of (I - K C) M is row_i(M) - k_i row_0(M)
    for (int j = 0; j < 3; ++j) t.phi[i][j] = pr[i][j] - k[i] * pr[0][j];
    t.gamma[i] = gr[i] - k[i] * gr[0];
  }
  t.jump[0] = (S(1) - k[0]) * delta;
  t.jump[1] = k[1] * delta;
  t.jump[2] = k[2] * delta;
  return t;
}

template <class S>
inline bool bias_coeffs_valid(const BiasCoeffs<S>& c) noexcept {
  bool ok = fields_finite(c);
  ok = ok && (c.transition == TransitionRule::boundary || c.transition == TransitionRule::if_outside);
  return ok && c.step_s > 0 && c.delta_um > 0 && c.ky > 0 && c.reset_interval_s >= 0 && c.h[0] == S(1);
}

}  // namespace detail

/// The shared block is detail::EstimatorBase; x = [y_off um; v m/s; b_a m/s^2].
template <class S>
class BiasEstimator : public detail::EstimatorBase<BiasEstimator<S>, S, BiasCoeffs<S>, 3> {
  using Base = detail::EstimatorBase<BiasEstimator<S>, S, BiasCoeffs<S>, 3>;

 public:
  BiasEstimator() noexcept = default;
  explicit BiasEstimator(const BiasCoeffs<S>& c) noexcept { configure(c); }

  /// Install coefficients; invalid_config (and refuses to run) if any is non-finite, h <= 0,
  /// Delta <= 0, k_y <= 0, T < 0, h[0] != 1 or the transition rule is out of range.
  Status configure(const BiasCoeffs<S>& c) noexcept {
    half_ = S(0.5) * c.delta_um;
    to_boundary_ = c.transition == TransitionRule::boundary;
    reset_due_s_ = detail::saturation_due_s(c.reset_interval_s);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) nominal_.phi[i][j] = c.phi[3 * i + j];
      nominal_.gamma[i] = c.gamma_u[i];
    }
    nominal_.jump[0] = (S(1) - c.k[0]) * c.delta_um;
    nominal_.jump[1] = c.k[1] * c.delta_um;
    nominal_.jump[2] = c.k[2] * c.delta_um;
    return this->install(c, detail::bias_coeffs_valid(c));
  }

  /// State at t_0: offset (um, relative to count*Delta), v (m/s), bias (m/s^2); a_m0 the first input.
  Status init(Count count, S a_m0, S y_offset_um = 0, S v_mps = 0, S bias_mps2 = 0) noexcept {
    if (!this->valid_) return Status::invalid_config;
    u_held_ = 0;
    since_sat_s_ = 0;
    Status st = this->start_state(count, {y_offset_um, v_mps, bias_mps2});
    this->hold(u_held_, a_m0, a_m0, st);
    return st;
  }

  /// One sample at the nominal period.
  Status step(Count count, S a_m) noexcept { return advance(count, a_m, c_.step_s, nominal_, Status::ok); }

  /// One sample after an arbitrary period h (s): predicted exactly over h, corrected with the nominal K.
  Status step(Count count, S a_m, S h_s) noexcept {
    return this->at_period(
        h_s, [&] { return advance(count, a_m, c_.step_s, nominal_, Status::ok); },
        [&] {
          const detail::BiasTransition<S> t = detail::bias_transition(c_.k, c_.ky, c_.delta_um, h_s);
          return advance(count, a_m, h_s, t, Status::rediscretized);
        });
  }

  /// The saturation reset (27) now, whatever the reset clock says (the clock is not moved).
  Status saturate_now() noexcept {
    if (!this->valid_) return Status::invalid_config;
    if (!this->initialized_) return Status::ok;
    return clamp_to_cell() ? Status::saturation_reset : Status::ok;
  }

  /// Accelerometer bias estimate b_a (m/s^2).
  S bias_mps2() const noexcept { return x_[2]; }

 private:
  using Base::c_;
  using Base::count_;
  using Base::x_;

  Status advance(Count count, S a_m, S h, const detail::BiasTransition<S>& t, Status st) noexcept {
    if (Status s{}; this->opening(count, a_m, s)) return s;
    S x[3];
    for (int i = 0; i < 3; ++i) x[i] = t.phi[i][0] * x_[0] + t.phi[i][1] * x_[1] + t.phi[i][2] * x_[2] + t.gamma[i] * u_held_;
    for (int i = 0; i < 3; ++i) x_[i] = x[i];
    this->hold(u_held_, a_m, a_m, st);
    const Count prev = count_;
    if (count != prev) {
      const S jump = detail::count_delta<S>(count, prev);
      x_[0] -= jump * t.jump[0];
      x_[1] += jump * t.jump[1];
      x_[2] += jump * t.jump[2];
      count_ = count;
      // eq. (26) on the offset, the state moved along H.
      const detail::CellReset<S> rs = detail::transition_reset(x_[0], count > prev, half_, to_boundary_);
      if (rs.act) {
        move_along_h(rs);
        st |= Status::transition_reset;
      }
      if (std::fabs(jump) > S(1.5)) st |= Status::multi_level_jump;
    }
    // eq. (27) with (24): every reset interval T.
    const bool due = detail::saturation_clock(since_sat_s_, h, c_.reset_interval_s, reset_due_s_);
    if (due && clamp_to_cell()) st |= Status::saturation_reset;
    return this->keep_finite(st);
  }

  void move_along_h(const detail::CellReset<S>& rs) noexcept {
    x_[0] = rs.target;  // h[0] = 1: exactly on the target
    x_[1] -= c_.h[1] * rs.r;
    x_[2] -= c_.h[2] * rs.r;
  }

  bool clamp_to_cell() noexcept {
    const detail::CellReset<S> s = detail::saturation_reset(x_[0], half_);
    if (!s.act) return false;
    move_along_h(s);
    return true;
  }

  bool to_boundary_ = false;
  detail::BiasTransition<S> nominal_{};
  S u_held_ = 0;
  S half_ = 5;
  S since_sat_s_ = 0, reset_due_s_ = 0;
};

}  // namespace rkse
