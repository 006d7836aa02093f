// Kinematic state estimators of Zheng & Fu (2009): the standard state estimator (SSE), eq. (15)-(16),
// and the reset kinematic state estimator (RKSE), eq. (17)-(28). One step per sample.
//
// State x = [y; v] with y in um and v in m/s (k_y = 1e6 um/m converts, eq. (12)-(14)):
//   dx/dt = A_r x + B_r u + L (y_q - C_r x),  A_r = [[0, k_y], [0, 0]], B_r = [0; b], C_r = [1, 0].
// For the kinematic model u = a_m (m/s^2) and b = 1. The same object serves the model-based SSE of
// Exp B (u = u_c in V, b = k_f/M), which is why the input scale b is a coefficient.
//
// Two discrete-time forms (docs/estimators.md, "Discrete-time forms"), one step: sample k at t_k
//   x(k) = Phi x(k-1) + Gamma u(k-1) + (correction by the newest count y_q(k)), then the resets.
//   paper:   Phi = expm(A_e h), A_e = A_r - L C_r, Gamma the ZOH of B_r: the continuous estimator
//            (15) integrated exactly with y_q(k-1) and u(k-1) held; y_q(k) is not used until the
//            next period (K = 0).
//   current: x-(k) = Phi_r x(k-1) + Gamma_r u(k-1) (the kinematic model, exact for a held u),
//            x(k) = x-(k) + K (y_q(k) - y-(k)); Phi = (I - K C) Phi_r, Gamma = (I - K C) Gamma_r,
//            K such that the eigenvalues of (I - K C) Phi_r are exp(lambda_i h), lambda_i those of A_e.
// The RKSE's resets of sample k follow (transition first, then saturation); the result is the
// estimate at t_k.
//
// Anchoring: the position is stored as an int64 count c plus an offset y_off = y - c*Delta, with c
// the latest count. Because A_e [c Delta; 0] = -L c Delta (paper form) and (I - K C) Phi_r [c Delta;
// 0] = [c Delta; 0] - K c Delta (current form), the offset obeys the same dynamics with y_q replaced
// by (q - c) Delta: zero for the previous count, and the jump j = c' - c of a new count enters as
// y_off -= (1 - k1) j Delta, v += k2 j Delta (k = 0 in paper form). A stage far from the origin
// loses no precision, even in float.
#pragma once
#include <cmath>
#include <cstdint>
#include <type_traits>

#include "rkse/detail/count_delta.hpp"
#include "rkse/detail/current_form.hpp"
#include "rkse/detail/estimator_base.hpp"
#include "rkse/detail/expm_zoh.hpp"
#include "rkse/detail/field_list.hpp"
#include "rkse/detail/period.hpp"
#include "rkse/estimator_fields.h"
#include "rkse/quantizer.hpp"
#include "rkse/status.hpp"

namespace rkse {

/// How the estimator is discretised (docs/estimators.md, "Discrete-time forms").
enum class DiscreteForm : std::uint8_t {
  /// The paper's continuous estimator (15) integrated exactly over each period with y_q(k-1) and
  /// u(k-1) held: Phi = expm(A_e h). The newest count enters only over the next period, so at a
  /// drive's sample rate the estimate lags the encoder by about h/2.
  paper = RKSE_FORM_PAPER,
  /// Predict with the kinematic model (exact ZOH of u), correct with the newest count:
  /// x-(k) = Phi_r x(k-1) + Gamma_r u(k-1), x(k) = x-(k) + K (y_q(k) - y-(k)), K placing the poles
  /// of (I - K C) Phi_r at exp(lambda_i h) of the continuous design.
  current = RKSE_FORM_CURRENT,
};

/// What the RKSE's transition reset (26) does when the count changes.
enum class TransitionRule : std::uint8_t {
  /// eq. (26): set y_hat to the boundary crossed (exact when the crossing is at the sample instant).
  boundary = RKSE_TRANSITION_BOUNDARY,
  /// Move y_hat to the crossed boundary only if it still lies on the old side of it; an estimate
  /// already inside the new cell is kept (the crossing happened somewhere in the last period).
  if_outside = RKSE_TRANSITION_IF_OUTSIDE,
};

/// Plain coefficients computed at design time (rkse::design::design_kinematic) or read from a
/// header emitted for a target. The fields, their defaults and meanings are the one list of
/// rkse/estimator_fields.h. Units: um, m/s, s.
template <class S>
struct EstimatorCoeffs {
  RKSE_DETAIL_FIELD_MEMBERS(RKSE_ESTIMATOR_COEFF_FIELDS)
  static_assert(sizeof(phi) == 4 * sizeof(S), "the MATRIX default of detail/field_list.hpp is written for 2 x 2");
};

/// visit_fields(c, v): every field of c in the order of the field list (detail/field_list.hpp).
/// copy_coeff_fields<To, From, ToScalar>(to, from): every field of `from` into `to` (any two
/// structs with the field list's names, e.g. the C and C++ coefficients, or double and float).
RKSE_DETAIL_FIELD_FUNCTIONS(RKSE_ESTIMATOR_COEFF_FIELDS, EstimatorCoeffs, copy_coeff_fields)

/// Which estimator: SSE (no resets) or RKSE (resets (26) and (27)).
enum class ResetMode : std::uint8_t { none = 0, reset = 1 };

namespace detail {

/// One period's transition of the kinematic estimator: x(k) = phi x(k-1) + gamma u(k-1) relative
/// to the previous count, and what a count jump of one level does to the offset
/// (jump_y = (1 - k1) Delta) and to the velocity (jump_v = k2 Delta).
template <class S>
struct KinematicTransition {
  S phi[2][2];
  S gamma[2];
  S jump_y, jump_v;
};

/// The coefficients KinematicEstimator::configure accepts: all finite, enumerations in range,
/// h > 0, Delta > 0, k_y > 0, T >= 0, h1 = 1, and K = 0 in the paper form.
template <class S>
inline bool kinematic_coeffs_valid(const EstimatorCoeffs<S>& c) noexcept {
  bool ok = fields_finite(c);
  ok = ok && (c.form == DiscreteForm::paper || c.form == DiscreteForm::current);
  ok = ok && (c.transition == TransitionRule::boundary || c.transition == TransitionRule::if_outside);
  ok = ok && c.step_s > 0 && c.delta_um > 0 && c.ky > 0 && c.reset_interval_s >= 0 && c.h1 == S(1);
  return ok && (c.form == DiscreteForm::current || (c.k1 == 0 && c.k2 == 0));
}

/// The transition over the nominal period, from the design-time coefficients.
template <class S>
inline KinematicTransition<S> nominal_transition(const EstimatorCoeffs<S>& c) noexcept {
  return {{{c.phi[0][0], c.phi[0][1]}, {c.phi[1][0], c.phi[1][1]}},
          {c.gamma_u[0], c.gamma_u[1]},
          (S(1) - c.k1) * c.delta_um,
          c.k2 * c.delta_um};
}

/// The transition over an arbitrary period h (s), recomputed exactly for the coefficients' form.
template <class S>
inline KinematicTransition<S> transition_over(const EstimatorCoeffs<S>& c, S h_s) noexcept {
  KinematicTransition<S> t;
  if (c.form == DiscreteForm::current) {
    S k[2];
    current_form_kinematic(c.l1, c.l2, c.ky, c.b, h_s, t.phi, t.gamma, k);
    t.jump_y = (S(1) - k[0]) * c.delta_um;
    t.jump_v = k[1] * c.delta_um;
  } else {
    zoh_kinematic(c.l1, c.l2, c.ky, c.b, h_s, t.phi, t.gamma);
    t.jump_y = c.delta_um;
    t.jump_v = 0;
  }
  return t;
}

/// What one of the RKSE's resets does to the position offset y (relative to the current count):
/// move it to `target` if `act`, the state moving along H by the residual r = y - target.
template <class S>
struct CellReset {
  S target, r;
  bool act;
};

/// eq. (26) relative to the new count: the boundary crossed last is -Delta/2 going up and
/// +Delta/2 going down (for a one-level change the midpoint (y_q(t) + y_q(t-))/2 of eq. (20)-(21);
/// for a jump of several levels the boundary next to the new level). TransitionRule::boundary
/// always moves the estimate there; if_outside only an estimate still on the old side of it.
template <class S>
constexpr CellReset<S> transition_reset(S y, bool up, S half, bool to_boundary) noexcept {
  const S boundary = up ? -half : half;
  const S r = y - boundary;
  return {boundary, r, to_boundary || (up ? r < 0 : r > 0)};
}

/// eq. (27) with (24): y clamped to within Delta/2 of y_q; acts only when y lies outside.
template <class S>
constexpr CellReset<S> saturation_reset(S y, S half) noexcept {
  const S sat = y > half ? half : (y < -half ? -half : y);
  return {sat, y - sat, y != sat};
}

/// When the saturation reset (27) is due: the clock since the last one has reached T, with a
/// relative 1e-6 allowance for the rounding of the clock's sum of periods.
template <class S>
constexpr S saturation_due_s(S reset_interval_s) noexcept {
  return reset_interval_s * S(1 - kPeriodRelTol);
}

/// The saturation reset's clock: advances `since_s` by the period h and returns whether the reset
/// (27) is due in this sample (always for T = 0: every sample). due_s = saturation_due_s(T).
template <class S>
inline bool saturation_clock(S& since_s, S h_s, S interval_s, S due_s) noexcept {
  if (!(interval_s > 0)) return true;
  since_s += h_s;
  if (!(since_s >= due_s)) return false;
  since_s -= interval_s;
  if (!(since_s >= 0 && since_s < due_s)) since_s = 0;  // h > T: restart the clock
  return true;
}

}  // namespace detail

/// SSE or RKSE: the shared block (count, state, flags, accessors, openings, fallback) is
/// detail::EstimatorBase (detail/estimator_base.hpp); x = [y_off um; v m/s].
template <class S>
class KinematicEstimator : public detail::EstimatorBase<KinematicEstimator<S>, S, EstimatorCoeffs<S>, 2> {
  using Base = detail::EstimatorBase<KinematicEstimator<S>, S, EstimatorCoeffs<S>, 2>;

 public:
  KinematicEstimator() noexcept = default;
  KinematicEstimator(const EstimatorCoeffs<S>& c, ResetMode mode) noexcept { configure(c, mode); }

  /// Install coefficients; returns invalid_config (and refuses to run) if any is non-finite,
  /// h <= 0, Delta <= 0, k_y <= 0, h1 != 1, or an enumeration is out of range.
  Status configure(const EstimatorCoeffs<S>& c, ResetMode mode) noexcept {
    mode_ = mode;
    half_ = S(0.5) * c.delta_um;
    to_boundary_ = c.transition == TransitionRule::boundary;
    reset_due_s_ = detail::saturation_due_s(c.reset_interval_s);
    nominal_ = detail::nominal_transition(c);
    return this->install(c, detail::kinematic_coeffs_valid(c));
  }

  /// State at t_0: offset y_off (um, relative to count*Delta) and v (m/s); u0 is the first input.
  Status init(Count count, S u0, S y_offset_um = 0, S v_mps = 0) noexcept {
    if (!this->valid_) return Status::invalid_config;
    u_held_ = 0;
    since_sat_s_ = 0;
    Status st = this->start_state(count, {y_offset_um, v_mps});
    this->hold(u_held_, u0, u0, st);
    return st;
  }

  /// One sample at the nominal period.
  Status step(Count count, S u) noexcept { return advance(count, u, c_.step_s, nominal_, kNoEdge, Status::ok); }

  /// One sample after an arbitrary period h (s); Phi, Gamma (and K) are recomputed when h differs.
  Status step(Count count, S u, S h_s) noexcept { return step_edge(count, u, kNoEdge, h_s); }

  /// One sample with the time of the latest count change (rkse_edge, docs/estimators.md "Edge
  /// timestamps"): edge_age_s = t_k - t_edge, the capture unit's time of the edge before this
  /// sample. When the count changed in this sample, the transition reset (26) puts y_hat on the
  /// boundary propagated from the edge to t_k, b + k_y (v_hat tau - a tau^2 / 2) with
  /// tau = edge_age_s and a = b u(k-1), instead of on the boundary itself; whatever the
  /// transition rule. A non-finite or negative age, or one beyond the period (a capture that
  /// missed this edge and still holds an older one), is no edge time: the plain step.
  Status step_edge(Count count, S u, S edge_age_s) noexcept {
    return advance(count, u, c_.step_s, nominal_, edge_age_s, Status::ok);
  }
  Status step_edge(Count count, S u, S edge_age_s, S h_s) noexcept {
    return this->at_period(
        h_s, [&] { return advance(count, u, c_.step_s, nominal_, edge_age_s, Status::ok); },
        [&] {
          const Transition t = detail::transition_over(c_, h_s);
          return advance(count, u, h_s, t, edge_age_s, Status::rediscretized);
        });
  }

  /// Replace the held input u(k) of the current sample (for an input known only after the step,
  /// such as the control u_c(k) of the model-based SSE, which is computed from this estimate).
  /// A non-finite u is ignored (the previous value stays held).
  Status hold_input(S u) noexcept {
    Status st = Status::ok;
    this->hold(u_held_, u, u, st);
    return st;
  }

  /// The saturation reset (27) now, at the current sample, whatever the reset clock says: with it
  /// right after init() the first reset falls at t = 0 (k = 0 in eq. (22)) instead of at T.
  /// RKSE only (an SSE returns ok and does nothing); the reset clock is not moved.
  Status saturate_now() noexcept {
    if (!this->valid_) return Status::invalid_config;
    if (mode_ != ResetMode::reset || !this->initialized_) return Status::ok;
    return clamp_to_cell() ? Status::saturation_reset : Status::ok;
  }

  ResetMode mode() const noexcept { return mode_; }

 private:
  using Transition = detail::KinematicTransition<S>;
  using Base::c_;
  using Base::count_;
  using Base::x_;

  static constexpr S kNoEdge = S(-1);

  Status advance(Count count, S u, S h, const Transition& t, S edge_age_s, Status st) noexcept {
    if (Status s{}; this->opening(count, u, s)) return s;
    S& y_ = x_[0];  // offset from count_ * Delta, um
    S& v_ = x_[1];  // m/s
    // Propagation over [t_{k-1}, t_k] with u(k-1) held and y_q relative to the previous count
    // (zero by the anchoring); in the current form this includes the correction by that count.
    const S y = t.phi[0][0] * y_ + t.phi[0][1] * v_ + t.gamma[0] * u_held_;
    const S v = t.phi[1][0] * y_ + t.phi[1][1] * v_ + t.gamma[1] * u_held_;
    y_ = y;
    v_ = v;
    const S u_prev = u_held_;
    this->hold(u_held_, u, u, st);
    const Count prev = count_;
    if (count != prev) {
      // Re-anchor: y_off relative to the new count (the difference is exact in int64 and rounded
      // once; count_delta avoids signed overflow for corrupt readings across the int64 range).
      // Current form: the correction's share of the jump (k1 j Delta, k2 j Delta) comes with it.
      const S jump = detail::count_delta<S>(count, prev);
      y_ -= jump * t.jump_y;
      // (jump_v = 0 in the paper form; the test keeps the compiler from making the whole re-anchor
      // branch-free, which computes count_delta on every sample: 61 instead of 50 per SSE step.)
      if (c_.form == DiscreteForm::current) v_ += jump * t.jump_v;
      count_ = count;
      if (mode_ == ResetMode::reset) {
        // eq. (26): y_hat set to the boundary crossed exactly (h1 = 1), v moved along H. With an
        // edge time inside the period the boundary is where the estimate stood at the edge,
        // propagated to now, and the reset always acts.
        detail::CellReset<S> rs = detail::transition_reset(y_, count > prev, half_, to_boundary_);
        S tau = 0;
        if (detail::edge_in_period(edge_age_s, h, tau)) {
          rs.target += c_.ky * tau * (v_ - S(0.5) * c_.b * u_prev * tau);
          rs.r = y_ - rs.target;
          rs.act = true;
        }
        if (rs.act) {
          v_ -= c_.h2 * rs.r;
          y_ = rs.target;
          st |= Status::transition_reset;
        }
        if (std::fabs(jump) > S(1.5)) st |= Status::multi_level_jump;
      }
    }
    if (mode_ == ResetMode::reset) {
      // eq. (27) with (24): every reset interval T, clamp y_hat to within Delta/2 of y_q.
      const bool due = detail::saturation_clock(since_sat_s_, h, c_.reset_interval_s, reset_due_s_);
      if (due && clamp_to_cell()) st |= Status::saturation_reset;
    }
    return this->keep_finite(st);
  }

  // eq. (27) with (24): y_hat clamped to within Delta/2 of y_q, v moved along H; true if it acted.
  bool clamp_to_cell() noexcept {
    const detail::CellReset<S> s = detail::saturation_reset(x_[0], half_);
    if (!s.act) return false;
    x_[0] = s.target;
    x_[1] -= c_.h2 * s.r;
    return true;
  }

  ResetMode mode_ = ResetMode::none;
  bool to_boundary_ = true;  // TransitionRule::boundary, from configure()
  Transition nominal_{};     // the nominal period's, from configure()
  S u_held_ = 0;
  S since_sat_s_ = 0;
  S half_ = 5, reset_due_s_ = 0;  // Delta/2 and T (1 - 1e-6), from configure()
};

template <class S>
using Sse = KinematicEstimator<S>;  // construct with ResetMode::none
template <class S>
using Rkse = KinematicEstimator<S>; // construct with ResetMode::reset

}  // namespace rkse
