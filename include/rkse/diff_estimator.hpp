// Encoder differentiator (diff), what a plain servo drive does: position = y_q, velocity = the
// finite difference of the encoder through a first-order low-pass of corner w_c
// (rkse::design::design_diff).
//
// Discrete-time semantics: the finite difference d(k) = (y_q(k) - y_q(k-1)) / (k_y h) is the mean
// velocity over [t_{k-1}, t_k]; it is held over that interval as the input of the continuous
// low-pass dv/dt = w_c (d - v), discretised exactly (ZOH):
//   v(k) = alpha v(k-1) + (1 - alpha) d(k),  alpha = exp(-w_c h).
// Unit DC gain, so a ramp whose count advances by a whole number of steps per sample gives the
// exact velocity once the filter has settled. a_m is not used (encoder-only) and is ignored.
// Position is the count itself: y_hat = y_q = count * Delta (offset 0).
#pragma once
#include <cmath>
#include <type_traits>

#include "rkse/detail/count_delta.hpp"
#include "rkse/detail/period.hpp"
#include "rkse/quantizer.hpp"
#include "rkse/status.hpp"

namespace rkse {

template <class S>
struct DiffCoeffs {
  S ky = S(1e6);         // um per m
  S delta_um = 10;       // Delta
  S step_s = S(50e-6);   // nominal h
  S cutoff_rad_s = 0;    // w_c = 2 pi f_c
  S alpha = 0;           // exp(-w_c h) for the nominal h
};

template <class S>
class DiffEstimator {
  static_assert(std::is_floating_point<S>::value, "Scalar must be float or double");

 public:
  DiffEstimator() noexcept = default;
  explicit DiffEstimator(const DiffCoeffs<S>& c) noexcept { configure(c); }

  /// invalid_config unless every coefficient is finite, h, Delta, k_y, w_c > 0 and 0 <= alpha < 1.
  Status configure(const DiffCoeffs<S>& c) noexcept {
    c_ = c;
    initialized_ = false;
    valid_ = std::isfinite(c.ky) && std::isfinite(c.delta_um) && std::isfinite(c.step_s) &&
             std::isfinite(c.cutoff_rad_s) && std::isfinite(c.alpha) && c.ky > 0 && c.delta_um > 0 &&
             c.step_s > 0 && c.cutoff_rad_s > 0 && c.alpha >= 0 && c.alpha < 1;
    // (1 - alpha) Delta / (k_y h): the low-pass gain times one count of finite difference, m/s.
    gain_ = (1 - c.alpha) * c.delta_um / (c.ky * c.step_s);
    return valid_ ? Status::ok : Status::invalid_config;
  }

  /// State at t_0: y_hat = count * Delta; v (m/s) initialises the filter. a_m0 is ignored.
  Status init(Count count, S /*a_m0*/, S /*y_offset_um*/ = 0, S v_mps = 0) noexcept {
    if (!valid_) return Status::invalid_config;
    count_ = count;
    initialized_ = true;
    v_ = std::isfinite(v_mps) ? v_mps : S(0);
    return std::isfinite(v_mps) ? Status::ok : Status::input_rejected;
  }

  Status step(Count count, S a_m) noexcept { return advance(count, a_m, c_.alpha, gain_, Status::ok); }

  /// Arbitrary period h: alpha = exp(-w_c h) recomputed.
  Status step(Count count, S a_m, S h_s) noexcept {
    if (!(std::isfinite(h_s) && h_s > 0)) return Status::step_rejected;
    if (detail::is_nominal_period(h_s, c_.step_s)) return step(count, a_m);
    const S alpha = std::exp(-c_.cutoff_rad_s * h_s);
    return advance(count, a_m, alpha, (1 - alpha) * c_.delta_um / (c_.ky * h_s), Status::rediscretized);
  }

  /// Moves the anchor count by dc, the rest of the state untouched: the estimate shifts by
  /// dc * Delta (a miscount recognised by the caller, e.g. the sensor guard's re-anchor).
  Status shift_count(Count dc) noexcept { return detail::shift_anchor(count_, dc); }
  Count count() const noexcept { return count_; }
  S y_offset_um() const noexcept { return S(0); }
  double y_um() const noexcept { return count_to_position(count_, static_cast<double>(c_.delta_um)); }
  S v_mps() const noexcept { return v_; }
  bool initialized() const noexcept { return initialized_; }
  bool valid() const noexcept { return valid_; }
  const DiffCoeffs<S>& coeffs() const noexcept { return c_; }

 private:
  Status advance(Count count, S /*a_m*/, S alpha, S gain, Status st) noexcept {
    if (!valid_) return Status::invalid_config;
    if (!initialized_) return init(count, S(0)) | Status::not_initialized;
    // Exact int64 difference; converting to S rounds only beyond 2^24 (float) counts per sample.
    const S dq = detail::count_delta<S>(count, count_);
    count_ = count;
    v_ = alpha * v_ + gain * dq;
    if (!std::isfinite(v_)) {
      v_ = 0;
      st |= Status::state_fallback;
    }
    return st;
  }

  DiffCoeffs<S> c_{};
  bool valid_ = false;
  bool initialized_ = false;
  Count count_ = 0;
  S v_ = 0;
  S gain_ = 0;
};

}  // namespace rkse
