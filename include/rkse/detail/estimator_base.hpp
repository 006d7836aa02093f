// What every real-time estimator shares, written once (the part of mherb/kalman's
// KalmanFilterBase that is not the filter, without its virtual hooks): the coefficients, the
// anchor count, the state x (x[0] the position offset from count * Delta in um, x[1] the
// velocity), the valid and initialised flags and their accessors, the opening of every step
// (refuse when invalid, initialise on the first sample), the opening of an off-nominal period
// (refuse a bad h, take the nominal path within the period tolerance) and the NaN/overflow
// fallback (Status::state_fallback). Each estimator keeps its own propagation, resets and input.
//
// EstimatorBase<Derived, S, Coeffs, N, V, P> is a CRTP base: Derived::init(count, u) is called by
// the step opening. No virtual function, no heap: a derived estimator stays trivially copyable and
// destructible (the C API keeps it in caller memory).
#pragma once
#include <cmath>
#include <cstdint>
#include <type_traits>

#include "rkse/detail/count_delta.hpp"
#include "rkse/detail/period.hpp"
#include "rkse/quantizer.hpp"
#include "rkse/status.hpp"

namespace rkse::detail {

/// How an estimator stores its velocity x[1]: in m/s, or balanced as w = k_y v in um/s.
enum class VelocityUnit : std::uint8_t { mps, balanced };
/// Whether x[0] is the estimator's position offset from count * Delta (offset), or the position
/// is the count itself (count: the differentiator; x[0] stays 0 and is not part of the state).
enum class Position : std::uint8_t { offset, count };

template <class Derived, class S, class Coeffs, int N, VelocityUnit V = VelocityUnit::mps, Position P = Position::offset>
class EstimatorBase {
  static_assert(std::is_floating_point<S>::value, "Scalar must be float or double");
  static_assert(N >= 2 && N <= 3, "the state is [y; v] or [y; v; b]");

 public:
  using Scalar = S;
  using CoeffsType = Coeffs;
  static constexpr int kStates = N;

  /// Moves the anchor count by dc, the rest of the state untouched: the estimate shifts by
  /// dc * Delta (a miscount recognised by the caller, e.g. the sensor guard's re-anchor);
  /// step_rejected (and nothing moves) if the count would overflow.
  Status shift_count(Count dc) noexcept { return shift_anchor(count_, dc); }
  /// The latest encoder count (the anchor of the position).
  Count count() const noexcept { return count_; }
  /// y_hat - count * Delta, um: the part of the estimate inside (or near) the current cell.
  S y_offset_um() const noexcept {
    if constexpr (P == Position::count) return S(0);
    else return x_[0];
  }
  /// Estimated position y_hat in um (double, so that the count's bits are kept).
  double y_um() const noexcept {
    if constexpr (P == Position::count) return count_to_position(count_, static_cast<double>(c_.delta_um));
    else return absolute_position(count_, x_[0], static_cast<double>(c_.delta_um));
  }
  /// Estimated velocity, m/s.
  S v_mps() const noexcept {
    if constexpr (V == VelocityUnit::balanced) return x_[1] / c_.ky;
    else return x_[1];
  }
  bool initialized() const noexcept { return initialized_; }
  bool valid() const noexcept { return valid_; }
  const Coeffs& coeffs() const noexcept { return c_; }

 protected:
  EstimatorBase() noexcept = default;

  /// The opening of configure(): the coefficients installed, not initialised, valid if `ok`.
  Status install(const Coeffs& c, bool ok) noexcept {
    c_ = c;
    initialized_ = false;
    valid_ = ok;
    return ok ? Status::ok : Status::invalid_config;
  }

  /// The state part of init(): the anchor count and x = `x0` (m/s or balanced as x is stored);
  /// a non-finite entry starts at 0 and reports input_rejected. The object is then initialised.
  Status start_state(Count count, const S (&x0)[N]) noexcept {
    Status st = Status::ok;
    count_ = count;
    for (int i = 0; i < N; ++i) {
      x_[i] = std::isfinite(x0[i]) ? x0[i] : S(0);
      if (!std::isfinite(x0[i])) st |= Status::input_rejected;
    }
    initialized_ = true;
    return st;
  }

  /// An input held over the next period: `held` = value if `checked` (the value or the product
  /// the step forms from it, e.g. k_y a_m, which may overflow in float) is finite; otherwise
  /// `held` keeps the last valid value and `st` gets input_rejected.
  static void hold(S& held, S value, S checked, Status& st) noexcept {
    if (std::isfinite(checked)) held = value;
    else st |= Status::input_rejected;
  }

  /// The opening of every step, `if (Status s{}; opening(count, u, s)) return s;`: true (and `out`
  /// the step's status) when the step ends here, as it does on an invalid object (invalid_config)
  /// and on the first sample, which initialises the state at its count and input (not_initialized).
  bool opening(Count count, S u, Status& out) noexcept {
    if (!valid_) {
      out = Status::invalid_config;
      return true;
    }
    if (initialized_) return false;
    out = static_cast<Derived*>(this)->init(count, u) | Status::not_initialized;
    return true;
  }

  /// The opening of a step after a measured period h: step_rejected unless h is finite and
  /// positive; nominal() within the period tolerance of the nominal h (detail/period.hpp), the
  /// design-time matrices; otherwise other(), which recomputes them for h.
  template <class Nominal, class Other>
  Status at_period(S h_s, Nominal&& nominal, Other&& other) noexcept {
    if (!(std::isfinite(h_s) && h_s > 0)) return Status::step_rejected;
    if (is_nominal_period(h_s, c_.step_s)) return nominal();
    return other();
  }

  /// Never NaN or Inf out: a state that is not finite (x, and `rest_finite` for what else the
  /// estimator keeps, such as a covariance) can only come from overflow of absurd inputs. Then
  /// x restarts at the encoder reading at rest (0), rest() puts the rest back to its prior, and
  /// the step reports state_fallback.
  template <class Rest>
  Status keep_finite(Status st, bool rest_finite, Rest&& rest) noexcept {
    if (state_finite() && rest_finite) return st;
    for (int i = kFirstState; i < N; ++i) x_[i] = 0;
    rest();
    return st | Status::state_fallback;
  }
  Status keep_finite(Status st) noexcept {
    return keep_finite(st, true, [] {});
  }

  Coeffs c_{};
  Count count_ = 0;
  S x_[N] = {};
  bool valid_ = false;
  bool initialized_ = false;

 private:
  // x[0] is not state when the position is the count.
  static constexpr int kFirstState = P == Position::count ? 1 : 0;
  // Every state entry from I on finite (unrolled: a loop here kept GCC from hoisting the step's
  // other tests out of a caller's loop, 19 -> 25 instructions per diff step).
  template <int I = kFirstState>
  bool state_finite() const noexcept {
    if constexpr (I == N) return true;
    else return std::isfinite(x_[I]) && state_finite<I + 1>();
  }
};

}  // namespace rkse::detail
