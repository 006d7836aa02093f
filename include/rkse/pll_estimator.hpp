// Encoder-only tracking loop (pll), as in open motor-control firmware (e.g. ODrive's encoder
// estimator): a position and a velocity estimate, a phase detector on the count error and a PI
// loop filter with gains from one bandwidth w (rkse::design::design_pll):
//   k_p = 2 w,  k_i = k_p^2 / 4 = w^2,
// so the continuous loop y_hat / y = (k_p s + k_i) / (s^2 + k_p s + k_i) = (2 w s + w^2) / (s + w)^2
// has a critically damped double pole at -w. Its -3 dB bandwidth is (3 + sqrt(10))^(1/2) w
// = 2.48 w, not w (|H(j omega)|^2 = 1/2 at (omega/w)^2 = 3 + sqrt(10)).
//
// Discrete-time semantics (as kinematic_estimator.hpp): over [t_{k-1}, t_k] the position is
// propagated with the velocity held (y_hat += h k_y v_hat, exact for a held v_hat); then the
// measurement of sample k: e = y_q(k) - y_hat, y_hat += h k_p e, v_hat += h k_i e / k_y. This is
// the firmware's update. The accelerometer input a_m is not used (an encoder-only loop); it is
// accepted so that every estimator has the same step signature, and ignored even if non-finite.
//
// Anchoring: position stored as int64 count + offset; after re-anchoring, e = -y_off.
#pragma once
#include <cmath>
#include <type_traits>

#include "rkse/detail/count_delta.hpp"
#include "rkse/detail/period.hpp"
#include "rkse/quantizer.hpp"
#include "rkse/status.hpp"

namespace rkse {

template <class S>
struct PllCoeffs {
  S ky = S(1e6);        // um per m
  S delta_um = 10;      // Delta
  S step_s = S(50e-6);  // nominal h
  S kp_per_s = 0;       // k_p = 2 w, 1/s
  S ki_per_s2 = 0;      // k_i = w^2, 1/s^2
};

template <class S>
class PllEstimator {
  static_assert(std::is_floating_point<S>::value, "Scalar must be float or double");

 public:
  PllEstimator() noexcept = default;
  explicit PllEstimator(const PllCoeffs<S>& c) noexcept { configure(c); }

  /// invalid_config unless every coefficient is finite, h, Delta, k_y, k_p, k_i > 0 and the
  /// discrete loop is stable at the nominal h (k_p h < 2 and 0 < k_i h^2 < 4 - 2 k_p h; Jury).
  Status configure(const PllCoeffs<S>& c) noexcept {
    c_ = c;
    initialized_ = false;
    valid_ = std::isfinite(c.ky) && std::isfinite(c.delta_um) && std::isfinite(c.step_s) &&
             std::isfinite(c.kp_per_s) && std::isfinite(c.ki_per_s2) && c.ky > 0 && c.delta_um > 0 &&
             c.step_s > 0 && c.kp_per_s > 0 && c.ki_per_s2 > 0 && stable(c.step_s);
    kp_h_ = c.kp_per_s * c.step_s;
    ki_h_ = c.ki_per_s2 * c.step_s / c.ky;
    h_ky_ = c.step_s * c.ky;
    return valid_ ? Status::ok : Status::invalid_config;
  }

  /// State at t_0; a_m0 is ignored (encoder-only).
  Status init(Count count, S /*a_m0*/, S y_offset_um = 0, S v_mps = 0) noexcept {
    if (!valid_) return Status::invalid_config;
    Status st = Status::ok;
    count_ = count;
    y_ = std::isfinite(y_offset_um) ? y_offset_um : S(0);
    v_ = std::isfinite(v_mps) ? v_mps : S(0);
    if (!std::isfinite(y_offset_um) || !std::isfinite(v_mps)) st |= Status::input_rejected;
    initialized_ = true;
    return st;
  }

  Status step(Count count, S a_m) noexcept { return advance(count, a_m, h_ky_, kp_h_, ki_h_, Status::ok); }

  /// Arbitrary period h (rediscretized): the gains are scaled by h. A period longer than the
  /// firmware's rule allows (k_p h >= 1, e.g. a gap of missed samples) is propagated as 2^m equal
  /// sub-steps of h / 2^m with k_p h / 2^m < 1, the reading of sample k held over the whole gap
  /// (the count in between is unknown): the loop stays stable for any h, and m <= 1100 for any
  /// finite h (the sub-steps are applied by repeated squaring of the loop's 2x2 matrix).
  Status step(Count count, S a_m, S h_s) noexcept {
    if (!(std::isfinite(h_s) && h_s > 0)) return Status::step_rejected;
    if (detail::is_nominal_period(h_s, c_.step_s)) return step(count, a_m);
    if (!valid_) return Status::invalid_config;
    if (c_.kp_per_s * h_s < 1)
      return advance(count, a_m, h_s * c_.ky, c_.kp_per_s * h_s, c_.ki_per_s2 * h_s / c_.ky, Status::rediscretized);
    if (!initialized_) return init(count, S(0)) | Status::not_initialized;
    S hs = h_s;
    int m = 0;
    while (!(c_.kp_per_s * hs < 1) && m < 2048) {
      hs *= S(0.5);
      ++m;
    }
    // One sub-step with the count held (offset y relative to the new count, velocity v):
    //   y' = y + h k_y v, e = -y', y'' = (1 - k_p h) y', v'' = v - (k_i h / k_y) y'.
    const S hk = hs * c_.ky, a = c_.kp_per_s * hs, b = c_.ki_per_s2 * hs / c_.ky;
    S m00 = 1 - a, m01 = (1 - a) * hk, m10 = -b, m11 = 1 - b * hk;
    for (int i = 0; i < m; ++i) {  // M <- M^2
      const S n00 = m00 * m00 + m01 * m10, n01 = m00 * m01 + m01 * m11;
      const S n10 = m10 * m00 + m11 * m10, n11 = m10 * m01 + m11 * m11;
      m00 = n00;
      m01 = n01;
      m10 = n10;
      m11 = n11;
    }
    S y = y_;
    if (count != count_) {
      y -= detail::count_delta<S>(count, count_) * c_.delta_um;
      count_ = count;
    }
    const S v = v_;
    y_ = m00 * y + m01 * v;
    v_ = m10 * y + m11 * v;
    Status st = Status::rediscretized;
    if (!std::isfinite(y_) || !std::isfinite(v_)) {
      y_ = 0;
      v_ = 0;
      st |= Status::state_fallback;
    }
    return st;
  }

  /// Moves the anchor count by dc, the rest of the state untouched: the estimate shifts by
  /// dc * Delta (a miscount recognised by the caller, e.g. the sensor guard's re-anchor).
  Status shift_count(Count dc) noexcept { return detail::shift_anchor(count_, dc); }
  Count count() const noexcept { return count_; }
  S y_offset_um() const noexcept { return y_; }
  double y_um() const noexcept { return absolute_position(count_, y_, static_cast<double>(c_.delta_um)); }
  S v_mps() const noexcept { return v_; }
  bool initialized() const noexcept { return initialized_; }
  bool valid() const noexcept { return valid_; }
  const PllCoeffs<S>& coeffs() const noexcept { return c_; }

 private:
  // Characteristic polynomial of the discrete loop: z^2 - (2 - a - b) z + (1 - a), a = k_p h,
  // b = k_i h^2; Jury: 0 < a < 2 and 0 < b < 4 - 2 a.
  bool stable(S h) const noexcept {
    const S a = c_.kp_per_s * h, b = c_.ki_per_s2 * h * h;
    return a > 0 && a < 2 && b > 0 && b < 4 - 2 * a;
  }

  Status advance(Count count, S /*a_m*/, S h_ky, S kp_h, S ki_h, Status st) noexcept {
    if (!valid_) return Status::invalid_config;
    if (!initialized_) return init(count, S(0)) | Status::not_initialized;
    S y = y_ + h_ky * v_;  // propagation with v held
    if (count != count_) {
      y -= detail::count_delta<S>(count, count_) * c_.delta_um;
      count_ = count;
    }
    const S e = -y;  // phase detector: y_q(k) - y_hat, y_q(k) = count * Delta
    y_ = y + kp_h * e;
    v_ += ki_h * e;
    if (!std::isfinite(y_) || !std::isfinite(v_)) {
      y_ = 0;
      v_ = 0;
      st |= Status::state_fallback;
    }
    return st;
  }

  PllCoeffs<S> c_{};
  bool valid_ = false;
  bool initialized_ = false;
  Count count_ = 0;
  S y_ = 0, v_ = 0;
  S kp_h_ = 0, ki_h_ = 0, h_ky_ = 0;
};

}  // namespace rkse
