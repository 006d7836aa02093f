// Kinematic state estimators of Zheng & Fu (2009): the standard state estimator (SSE), eq. (15)-(16),
// and the reset kinematic state estimator (RKSE), eq. (17)-(28). One step per sample.
//
// State x = [y; v] with y in um and v in m/s (k_y = 1e6 um/m converts, eq. (12)-(14)):
//   dx/dt = A_r x + B_r u + L (y_q - C_r x),  A_r = [[0, k_y], [0, 0]], B_r = [0; b], C_r = [1, 0].
// For the kinematic model u = a_m (m/s^2) and b = 1. The same object serves the model-based SSE of
// Exp B (u = u_c in V, b = k_f/M), which is why the input scale b is a coefficient.
//
// Discrete-time semantics (docs/estimators.md): between t_{k-1} and t_k the continuous estimator is
// propagated exactly with u(k-1) and y_q(k-1) held (zero-order hold):
//   x(t_k-) = Phi x(t_{k-1}) + Gamma [u(k-1); y_q(k-1)],  Phi = expm(A_e h), A_e = A_r - L C_r,
// then the resets of sample k are applied (transition first, then saturation), and the result is
// the estimate at t_k.
//
// Anchoring: the position is stored as an int64 count c plus an offset y_off = y - c*Delta, with c
// the latest count. Because A_e [c Delta; 0] = -L c Delta, the offset obeys the same dynamics with
// y_q replaced by (q - c) Delta, which is zero over each hold interval: the y_q column of Gamma is
// never needed and a stage far from the origin loses no precision, even in float.
#pragma once
#include <cmath>
#include <cstdint>
#include <type_traits>

#include "rkse/detail/count_delta.hpp"
#include "rkse/detail/expm_zoh.hpp"
#include "rkse/quantizer.hpp"
#include "rkse/status.hpp"

namespace rkse {

/// Plain coefficients computed at design time (rkse::design::design_kinematic) or read from a
/// header emitted for a target. Units: um, m/s, s.
template <class S>
struct EstimatorCoeffs {
  S ky = S(1e6);         // position scale k_y, um per m, eq. (12)
  S b = S(1);            // input scale of B_r = [0; b]: 1 for a_m, k_f/M for u_c
  S l1 = 0, l2 = 0;      // L = [l1; l2], eq. (15), (33)
  S h1 = 1, h2 = 0;      // H = [h1; h2] of eq. (17); C_r H = h1 = 1
  S delta_um = 10;       // encoder resolution Delta, eq. (3)
  S step_s = S(50e-6);   // nominal sample period h
  S phi[2][2] = {{1, 0}, {0, 1}};  // expm(A_e h) for the nominal h
  S gamma_u[2] = {0, 0};           // ZOH input column for u over the nominal h
  S reset_interval_s = 0;          // saturation reset interval T of eq. (22); 0 = every sample
};

/// Which estimator: SSE (no resets) or RKSE (resets (26) and (27)).
enum class ResetMode : std::uint8_t { none = 0, reset = 1 };

template <class S>
class KinematicEstimator {
  static_assert(std::is_floating_point<S>::value, "Scalar must be float or double");

 public:
  KinematicEstimator() noexcept = default;
  KinematicEstimator(const EstimatorCoeffs<S>& c, ResetMode mode) noexcept { configure(c, mode); }

  /// Install coefficients; returns invalid_config (and refuses to run) if any is non-finite,
  /// h <= 0, Delta <= 0, k_y <= 0 or h1 != 1.
  Status configure(const EstimatorCoeffs<S>& c, ResetMode mode) noexcept {
    c_ = c;
    mode_ = mode;
    initialized_ = false;
    const S all[] = {c.ky, c.b, c.l1, c.l2, c.h1, c.h2, c.delta_um, c.step_s, c.phi[0][0], c.phi[0][1],
                     c.phi[1][0], c.phi[1][1], c.gamma_u[0], c.gamma_u[1], c.reset_interval_s};
    valid_ = true;
    for (S x : all) valid_ = valid_ && std::isfinite(x);
    valid_ = valid_ && c.step_s > 0 && c.delta_um > 0 && c.ky > 0 && c.reset_interval_s >= 0 && c.h1 == S(1);
    half_ = S(0.5) * c.delta_um;
    reset_due_s_ = c.reset_interval_s * S(1 - 1e-6);
    return valid_ ? Status::ok : Status::invalid_config;
  }

  /// State at t_0: offset y_off (um, relative to count*Delta) and v (m/s); u0 is the first input.
  Status init(Count count, S u0, S y_offset_um = 0, S v_mps = 0) noexcept {
    if (!valid_) return Status::invalid_config;
    Status st = Status::ok;
    count_ = count;
    y_ = std::isfinite(y_offset_um) ? y_offset_um : S(0);
    v_ = std::isfinite(v_mps) ? v_mps : S(0);
    if (!std::isfinite(y_offset_um) || !std::isfinite(v_mps)) st |= Status::input_rejected;
    u_held_ = 0;
    if (std::isfinite(u0)) u_held_ = u0;
    else st |= Status::input_rejected;
    since_sat_s_ = 0;
    initialized_ = true;
    return st;
  }

  /// One sample at the nominal period.
  Status step(Count count, S u) noexcept { return advance(count, u, c_.step_s, c_.phi, c_.gamma_u, Status::ok); }

  /// One sample after an arbitrary period h (s); Phi and Gamma are recomputed when h differs.
  Status step(Count count, S u, S h_s) noexcept {
    if (!(std::isfinite(h_s) && h_s > 0)) return Status::step_rejected;
    if (std::fabs(h_s - c_.step_s) <= S(1e-6) * c_.step_s) return step(count, u);
    S phi[2][2], gamma[2];
    detail::zoh_kinematic(c_.l1, c_.l2, c_.ky, c_.b, h_s, phi, gamma);
    return advance(count, u, h_s, phi, gamma, Status::rediscretized);
  }

  /// Replace the held input u(k) of the current sample (for an input known only after the step,
  /// such as the control u_c(k) of the model-based SSE, which is computed from this estimate).
  /// A non-finite u is ignored (the previous value stays held).
  Status hold_input(S u) noexcept {
    if (!std::isfinite(u)) return Status::input_rejected;
    u_held_ = u;
    return Status::ok;
  }

  /// Moves the anchor count by dc, the rest of the state untouched: the estimate shifts by
  /// dc * Delta (a miscount recognised by the caller, e.g. the sensor guard's re-anchor).
  Status shift_count(Count dc) noexcept { return detail::shift_anchor(count_, dc); }
  Count count() const noexcept { return count_; }
  /// y_hat - count*Delta, um: the part of the estimate inside (or near) the current cell.
  S y_offset_um() const noexcept { return y_; }
  /// Estimated position y_hat in um (double, so that the count's bits are kept).
  double y_um() const noexcept { return absolute_position(count_, y_, static_cast<double>(c_.delta_um)); }
  S v_mps() const noexcept { return v_; }
  bool initialized() const noexcept { return initialized_; }
  bool valid() const noexcept { return valid_; }
  const EstimatorCoeffs<S>& coeffs() const noexcept { return c_; }
  ResetMode mode() const noexcept { return mode_; }

 private:
  Status advance(Count count, S u, S h, const S (&phi)[2][2], const S (&gamma)[2], Status st) noexcept {
    if (!valid_) return Status::invalid_config;
    if (!initialized_) return init(count, u) | Status::not_initialized;
    // Propagation over [t_{k-1}, t_k] with u(k-1), y_q(k-1) held; y_q(k-1) - c*Delta = 0 (anchoring).
    const S y = phi[0][0] * y_ + phi[0][1] * v_ + gamma[0] * u_held_;
    const S v = phi[1][0] * y_ + phi[1][1] * v_ + gamma[1] * u_held_;
    y_ = y;
    v_ = v;
    if (std::isfinite(u)) u_held_ = u;
    else st |= Status::input_rejected;
    const Count prev = count_;
    if (count != prev) {
      // Re-anchor: y_off relative to the new count (the difference is exact in int64 and rounded
      // once; count_delta avoids signed overflow for corrupt readings across the int64 range).
      const S jump = detail::count_delta<S>(count, prev);
      y_ -= jump * c_.delta_um;
      count_ = count;
      if (mode_ == ResetMode::reset) {
        // eq. (26): reset to the boundary crossed last. For a one-level change this is the
        // midpoint (y_q(t) + y_q(t-))/2 of eq. (20)-(21); for a jump of several levels the
        // boundary next to the new level. Relative to the new count it is -Delta/2 going up and
        // +Delta/2 going down. y_hat is set to the boundary exactly (h1 = 1), v moves along H.
        const S boundary = count > prev ? -half_ : half_;
        v_ -= c_.h2 * (y_ - boundary);
        y_ = boundary;
        st |= Status::transition_reset;
        if (jump > S(1.5) || jump < S(-1.5)) st |= Status::multi_level_jump;
      }
    }
    if (mode_ == ResetMode::reset) {
      // eq. (27) with (24): every reset interval T, clamp y_hat to within Delta/2 of y_q.
      bool due = true;
      if (c_.reset_interval_s > 0) {
        since_sat_s_ += h;
        due = since_sat_s_ >= reset_due_s_;
        if (due) {
          since_sat_s_ -= c_.reset_interval_s;
          if (!(since_sat_s_ >= 0 && since_sat_s_ < reset_due_s_)) since_sat_s_ = 0;  // h > T: restart the clock
        }
      }
      if (due) {
        const S sat = y_ > half_ ? half_ : (y_ < -half_ ? -half_ : y_);
        const S r = y_ - sat;
        if (r != 0) {
          y_ = sat;
          v_ -= c_.h2 * r;
          st |= Status::saturation_reset;
        }
      }
    }
    // Never emit NaN/Inf: a non-finite state can only come from overflow of absurd inputs; fall
    // back to the encoder reading at rest and say so.
    if (!std::isfinite(y_) || !std::isfinite(v_)) {
      y_ = 0;
      v_ = 0;
      st |= Status::input_rejected;
    }
    return st;
  }

  EstimatorCoeffs<S> c_{};
  ResetMode mode_ = ResetMode::none;
  bool valid_ = false;
  bool initialized_ = false;
  Count count_ = 0;
  S y_ = 0, v_ = 0, u_held_ = 0;
  S since_sat_s_ = 0;
  S half_ = 5, reset_due_s_ = 0;  // Delta/2 and T (1 - 1e-6), from configure()
};

template <class S>
using Sse = KinematicEstimator<S>;  // construct with ResetMode::none
template <class S>
using Rkse = KinematicEstimator<S>; // construct with ResetMode::reset

}  // namespace rkse
