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
#include "rkse/detail/estimator_base.hpp"
#include "rkse/detail/field_list.hpp"
#include "rkse/detail/period.hpp"
#include "rkse/estimator_fields.h"
#include "rkse/quantizer.hpp"
#include "rkse/status.hpp"

namespace rkse {

/// Coefficients from rkse::design::design_pll; the fields are the one list RKSE_PLL_COEFF_FIELDS
/// of rkse/estimator_fields.h.
template <class S>
struct PllCoeffs {
  RKSE_DETAIL_FIELD_MEMBERS(RKSE_PLL_COEFF_FIELDS)
};

/// visit_fields(c, v) and copy_pll_fields<To, From, ToScalar>(to, from), over this list.
RKSE_DETAIL_FIELD_FUNCTIONS(RKSE_PLL_COEFF_FIELDS, PllCoeffs, copy_pll_fields)

/// The shared block is detail::EstimatorBase; x = [y_off um; v m/s].
template <class S>
class PllEstimator : public detail::EstimatorBase<PllEstimator<S>, S, PllCoeffs<S>, 2> {
  using Base = detail::EstimatorBase<PllEstimator<S>, S, PllCoeffs<S>, 2>;

 public:
  PllEstimator() noexcept = default;
  explicit PllEstimator(const PllCoeffs<S>& c) noexcept { configure(c); }

  /// invalid_config unless every coefficient is finite, h, Delta, k_y, k_p, k_i > 0 and the
  /// discrete loop is stable at the nominal h (k_p h < 2 and 0 < k_i h^2 < 4 - 2 k_p h; Jury).
  Status configure(const PllCoeffs<S>& c) noexcept {
    kp_h_ = c.kp_per_s * c.step_s;
    ki_h_ = c.ki_per_s2 * c.step_s / c.ky;
    h_ky_ = c.step_s * c.ky;
    return this->install(c, detail::fields_finite(c) && c.ky > 0 && c.delta_um > 0 && c.step_s > 0 &&
                                c.kp_per_s > 0 && c.ki_per_s2 > 0 && stable(c, c.step_s));
  }

  /// State at t_0; a_m0 is ignored (encoder-only).
  Status init(Count count, S /*a_m0*/, S y_offset_um = 0, S v_mps = 0) noexcept {
    if (!this->valid_) return Status::invalid_config;
    return this->start_state(count, {y_offset_um, v_mps});
  }

  Status step(Count count, S a_m) noexcept { return advance(count, a_m, h_ky_, kp_h_, ki_h_, Status::ok); }

  /// Arbitrary period h (rediscretized): the gains are scaled by h. A period longer than the
  /// firmware's rule allows (k_p h >= 1, e.g. a gap of missed samples) is propagated as 2^m equal
  /// sub-steps of h / 2^m with k_p h / 2^m < 1, the reading of sample k held over the whole gap
  /// (the count in between is unknown): the loop stays stable for any h, and m <= 1100 for any
  /// finite h (the sub-steps are applied by repeated squaring of the loop's 2x2 matrix).
  Status step(Count count, S a_m, S h_s) noexcept {
    return this->at_period(h_s, [&] { return step(count, a_m); }, [&] { return gap(count, a_m, h_s); });
  }

 private:
  using Base::c_;
  using Base::count_;
  using Base::x_;

  // Characteristic polynomial of the discrete loop: z^2 - (2 - a - b) z + (1 - a), a = k_p h,
  // b = k_i h^2; Jury: 0 < a < 2 and 0 < b < 4 - 2 a.
  static bool stable(const PllCoeffs<S>& c, S h) noexcept {
    const S a = c.kp_per_s * h, b = c.ki_per_s2 * h * h;
    return a > 0 && a < 2 && b > 0 && b < 4 - 2 * a;
  }

  Status gap(Count count, S a_m, S h_s) noexcept {
    if (!this->valid_) return Status::invalid_config;
    if (c_.kp_per_s * h_s < 1)
      return advance(count, a_m, h_s * c_.ky, c_.kp_per_s * h_s, c_.ki_per_s2 * h_s / c_.ky, Status::rediscretized);
    if (Status s{}; this->opening(count, S(0), s)) return s;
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
    S y = x_[0];
    if (count != count_) {
      y -= detail::count_delta<S>(count, count_) * c_.delta_um;
      count_ = count;
    }
    const S v = x_[1];
    x_[0] = m00 * y + m01 * v;
    x_[1] = m10 * y + m11 * v;
    return this->keep_finite(Status::rediscretized);
  }

  Status advance(Count count, S /*a_m*/, S h_ky, S kp_h, S ki_h, Status st) noexcept {
    if (Status s{}; this->opening(count, S(0), s)) return s;
    S y = x_[0] + h_ky * x_[1];  // propagation with v held
    if (count != count_) {
      y -= detail::count_delta<S>(count, count_) * c_.delta_um;
      count_ = count;
    }
    const S e = -y;  // phase detector: y_q(k) - y_hat, y_q(k) = count * Delta
    x_[0] = y + kp_h * e;
    x_[1] += ki_h * e;
    return this->keep_finite(st);
  }

  S kp_h_ = 0, ki_h_ = 0, h_ky_ = 0;
};

}  // namespace rkse
