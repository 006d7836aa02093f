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
#include "rkse/detail/estimator_base.hpp"
#include "rkse/detail/field_list.hpp"
#include "rkse/detail/period.hpp"
#include "rkse/estimator_fields.h"
#include "rkse/quantizer.hpp"
#include "rkse/status.hpp"

namespace rkse {

/// Coefficients from rkse::design::design_diff; the fields are the one list
/// RKSE_DIFF_COEFF_FIELDS of rkse/estimator_fields.h.
template <class S>
struct DiffCoeffs {
  RKSE_DETAIL_FIELD_MEMBERS(RKSE_DIFF_COEFF_FIELDS)
};

/// visit_fields(c, v) and copy_diff_fields<To, From, ToScalar>(to, from), over this list.
RKSE_DETAIL_FIELD_FUNCTIONS(RKSE_DIFF_COEFF_FIELDS, DiffCoeffs, copy_diff_fields)

/// The shared block is detail::EstimatorBase; x = [-; v m/s]: the position is the count itself.
template <class S>
class DiffEstimator : public detail::EstimatorBase<DiffEstimator<S>, S, DiffCoeffs<S>, 2, detail::VelocityUnit::mps,
                                                   detail::Position::count> {
  using Base = detail::EstimatorBase<DiffEstimator<S>, S, DiffCoeffs<S>, 2, detail::VelocityUnit::mps, detail::Position::count>;

 public:
  DiffEstimator() noexcept = default;
  explicit DiffEstimator(const DiffCoeffs<S>& c) noexcept { configure(c); }

  /// invalid_config unless every coefficient is finite, h, Delta, k_y, w_c > 0 and 0 <= alpha < 1.
  Status configure(const DiffCoeffs<S>& c) noexcept {
    // (1 - alpha) Delta / (k_y h): the low-pass gain times one count of finite difference, m/s.
    gain_ = (1 - c.alpha) * c.delta_um / (c.ky * c.step_s);
    return this->install(c, detail::fields_finite(c) && c.ky > 0 && c.delta_um > 0 && c.step_s > 0 &&
                                c.cutoff_rad_s > 0 && c.alpha >= 0 && c.alpha < 1);
  }

  /// State at t_0: y_hat = count * Delta; v (m/s) initialises the filter. a_m0 and the offset are
  /// ignored.
  Status init(Count count, S /*a_m0*/, S /*y_offset_um*/ = 0, S v_mps = 0) noexcept {
    if (!this->valid_) return Status::invalid_config;
    return this->start_state(count, {S(0), v_mps});
  }

  Status step(Count count, S a_m) noexcept { return advance(count, a_m, c_.alpha, gain_, Status::ok); }

  /// Arbitrary period h: alpha = exp(-w_c h) recomputed.
  Status step(Count count, S a_m, S h_s) noexcept {
    return this->at_period(
        h_s, [&] { return step(count, a_m); },
        [&] {
          const S alpha = std::exp(-c_.cutoff_rad_s * h_s);
          return advance(count, a_m, alpha, (1 - alpha) * c_.delta_um / (c_.ky * h_s), Status::rediscretized);
        });
  }

 private:
  using Base::c_;
  using Base::count_;
  using Base::x_;

  Status advance(Count count, S /*a_m*/, S alpha, S gain, Status st) noexcept {
    if (Status s{}; this->opening(count, S(0), s)) return s;
    // Exact int64 difference; converting to S rounds only beyond 2^24 (float) counts per sample.
    const S dq = detail::count_delta<S>(count, count_);
    count_ = count;
    x_[1] = alpha * x_[1] + gain * dq;
    return this->keep_finite(st);
  }

  S gain_ = 0;
};

}  // namespace rkse
