// Disturbance observers of Zheng & Fu (2009), discrete at the controller period T_s.
//
// AccelDob: the acceleration-based DOB of Fig. 7, eq. (7)-(10):
//   u = u_c + u_d,  u_d = F_d(s) (k_f u - M a_m),  F_d(s) = 1/(tau s + k_f)            eq. (8)
// d_hat = k_f u - M a_m is the force the stage did not turn into acceleration (d + F_f for the
// nominal mass). Inside the loop u = u_c + u_d the filter collapses to an integrator,
//   tau du_d/dt = k_f u_c - M a_m,
// realised as u_d(k) = u_d(k-1) + gamma (k_f [u(k-1) - u_d(k-1)] - M a_m(k)), where u(k-1) is the
// voltage actually applied over [t_{k-1}, t_k) and a_m(k) the acceleration measured over that
// interval. Using the applied u (not u_c) keeps the DOB honest when the output saturates: it then
// acts as F_d on d_hat and cannot wind up. gamma = T_s/tau is the exact ZOH of the integrator;
// gamma = (1 - exp(-k_f T_s/tau))/k_f places the sampled loop pole at exp(-k_f T_s/tau) instead
// (docs/control.md, "Acceleration DOB").
//
// PositionDob: the classic DOB of Exp B, eq. (51):
//   d_hat = F_d(s) u - F_d(s) P_n^{-1}(s) y_q,  u = u_c + d_hat,  P_n = k_f k_y/(M s^2)  eq. (11)
// F_d P_n^{-1} = (M/(k_f k_y)) s^2 (3 tau s + 1)/(tau s + 1)^3 is proper; both channels share one
// third-order state x (dx/dt = A x + B_u u + B_y y_q, d_hat = C x + D_y y_q), discretised exactly
// (ZOH, u and y_q held). The y_q channel has a double zero at s = 0, so the state is kept as
// e = x + A^{-1} B_y y_q: e obeys de/dt = A e + B_u u, jumps by s_y = A^{-1} B_y times the change
// of y_q, and d_hat = C e. Only count increments enter, never the absolute position, and nothing
// is differentiated numerically.
#pragma once
#include <cmath>
#include <cstdint>
#include <type_traits>

#include "rkse/control_fields.h"
#include "rkse/detail/field_list.hpp"
#include "rkse/quantizer.hpp"
#include "rkse/status.hpp"

namespace rkse {

/// Coefficients of the acceleration DOB (rkse::design::design_accel_dob); the fields are the one
/// list RKSE_ACCEL_DOB_COEFF_FIELDS of rkse/control_fields.h.
template <class S>
struct AccelDobCoeffs {
  RKSE_DETAIL_FIELD_MEMBERS(RKSE_ACCEL_DOB_COEFF_FIELDS)
};

/// visit_fields(c, v) and copy_accel_dob_fields<To, From, ToScalar>(to, from), over this list.
RKSE_DETAIL_FIELD_FUNCTIONS(RKSE_ACCEL_DOB_COEFF_FIELDS, AccelDobCoeffs, copy_accel_dob_fields)

template <class S>
class AccelDob {
  static_assert(std::is_floating_point<S>::value, "Scalar must be float or double");

 public:
  AccelDob() noexcept = default;
  explicit AccelDob(const AccelDobCoeffs<S>& c) noexcept { configure(c); }

  /// Installs coefficients; invalid_config if any is non-finite or k_f, M, tau, gamma, T_s <= 0,
  /// or the sampled loop pole 1 - gamma k_f is outside (-1, 1).
  Status configure(const AccelDobCoeffs<S>& c) noexcept {
    c_ = c;
    valid_ = detail::fields_finite(c) && c.kf_n_per_v > 0 && c.mass_kg > 0 && c.tau > 0 && c.gamma > 0 && c.step_s > 0;
    const S pole = S(1) - c.gamma * c.kf_n_per_v;
    valid_ = valid_ && pole > S(-1) && pole < S(1);
    reset();
    return valid_ ? Status::ok : Status::invalid_config;
  }
  void reset() noexcept { u_d_ = 0; }

  /// Sample k: a_m(k) (m/s^2) measured over [t_{k-1}, t_k), u(k-1) (V) applied over it.
  /// Returns the status; u_d() is the compensation to add to u_c(k).
  Status step(S a_m_mps2, S u_prev_v) noexcept {
    if (!valid_) return Status::invalid_config;
    if (!std::isfinite(a_m_mps2) || !std::isfinite(u_prev_v)) return Status::input_rejected;  // hold u_d
    // tau du_d/dt = k_f u_c - M a_m with u_c = u - u_d (eq. (8) inside the loop of Fig. 7).
    const S u_d = u_d_ + c_.gamma * (c_.kf_n_per_v * (u_prev_v - u_d_) - c_.mass_kg * a_m_mps2);
    if (!std::isfinite(u_d)) return Status::input_rejected;
    u_d_ = u_d;
    return Status::ok;
  }

  /// Compensation u_d(k), V.
  S u_d() const noexcept { return u_d_; }
  /// Disturbance estimate in force units, N: k_f u_d approximates d + F_f below the bandwidth.
  S force_estimate_n() const noexcept { return c_.kf_n_per_v * u_d_; }
  bool valid() const noexcept { return valid_; }
  const AccelDobCoeffs<S>& coeffs() const noexcept { return c_; }

 private:
  AccelDobCoeffs<S> c_{};
  bool valid_ = false;
  S u_d_ = 0;
};

/// Coefficients of the position DOB (rkse::design::design_position_dob), row major; the fields
/// are the one list RKSE_POSITION_DOB_COEFF_FIELDS of rkse/control_fields.h.
template <class S>
struct PositionDobCoeffs {
  RKSE_DETAIL_FIELD_MEMBERS(RKSE_POSITION_DOB_COEFF_FIELDS)
};

/// visit_fields(c, v) and copy_position_dob_fields<To, From, ToScalar>(to, from), over this list.
RKSE_DETAIL_FIELD_FUNCTIONS(RKSE_POSITION_DOB_COEFF_FIELDS, PositionDobCoeffs, copy_position_dob_fields)

template <class S>
class PositionDob {
  static_assert(std::is_floating_point<S>::value, "Scalar must be float or double");

 public:
  PositionDob() noexcept = default;
  explicit PositionDob(const PositionDobCoeffs<S>& c) noexcept { configure(c); }

  Status configure(const PositionDobCoeffs<S>& c) noexcept {
    c_ = c;
    valid_ = detail::fields_finite(c) && c.delta_um > 0 && c.step_s > 0;
    initialized_ = false;
    e_[0] = e_[1] = e_[2] = 0;
    d_hat_ = 0;
    return valid_ ? Status::ok : Status::invalid_config;
  }

  /// State at rest at `count` (d_hat = 0).
  Status init(Count count) noexcept {
    if (!valid_) return Status::invalid_config;
    count_ = count;
    e_[0] = e_[1] = e_[2] = 0;
    d_hat_ = 0;
    initialized_ = true;
    return Status::ok;
  }

  /// Sample k: propagate over [t_{k-1}, t_k) with the applied u(k-1) held, then take the count
  /// of sample k (eq. (51) with y_q = count * Delta). d_hat() is the compensation for u(k).
  Status step(Count count, S u_prev_v) noexcept {
    if (!valid_) return Status::invalid_config;
    if (!initialized_) return init(count) | Status::not_initialized;
    Status st = Status::ok;
    S u = u_prev_v;
    if (!std::isfinite(u)) {
      u = 0;
      st |= Status::input_rejected;
    }
    S e[3];
    for (int i = 0; i < 3; ++i) e[i] = c_.phi[i][0] * e_[0] + c_.phi[i][1] * e_[1] + c_.phi[i][2] * e_[2] + c_.gamma_u[i] * u;
    if (count != count_) {
      // The difference of two int64 counts is exact; only its product with Delta rounds.
      const S dy = static_cast<S>(count - count_) * c_.delta_um;
      for (int i = 0; i < 3; ++i) e[i] += c_.s_y[i] * dy;
      count_ = count;
    }
    const S d = c_.c[0] * e[0] + c_.c[1] * e[1] + c_.c[2] * e[2];
    if (!std::isfinite(d) || !std::isfinite(e[0]) || !std::isfinite(e[1]) || !std::isfinite(e[2])) {
      e_[0] = e_[1] = e_[2] = 0;  // an absurd count jump overflowed: restart at rest
      d_hat_ = 0;
      return st | Status::input_rejected;
    }
    e_[0] = e[0];
    e_[1] = e[1];
    e_[2] = e[2];
    d_hat_ = d;
    return st;
  }

  /// Compensation d_hat(k), V (eq. (51)).
  S d_hat() const noexcept { return d_hat_; }
  Count count() const noexcept { return count_; }
  bool initialized() const noexcept { return initialized_; }
  bool valid() const noexcept { return valid_; }
  const PositionDobCoeffs<S>& coeffs() const noexcept { return c_; }

 private:
  PositionDobCoeffs<S> c_{};
  bool valid_ = false;
  bool initialized_ = false;
  Count count_ = 0;
  S e_[3] = {0, 0, 0};
  S d_hat_ = 0;
};

}  // namespace rkse
