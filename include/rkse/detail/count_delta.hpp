// Difference of two encoder counts as a Scalar, without signed overflow: exact in int64 whenever
// representable (then rounded once to S), otherwise computed in S (a jump across more than half
// the int64 range, only possible with corrupt readings).
#pragma once
#include <limits>

#include "rkse/quantizer.hpp"
#include "rkse/status.hpp"

namespace rkse::detail {

template <class S>
constexpr S count_delta(Count a, Count b) noexcept {
  const bool overflow = b < 0 ? a > std::numeric_limits<Count>::max() + b : a < std::numeric_limits<Count>::min() + b;
  return overflow ? static_cast<S>(a) - static_cast<S>(b) : static_cast<S>(a - b);
}

/// count += dc unless that overflows (then step_rejected and count unchanged): the estimators'
/// shift_count, which moves their anchor count and with it the estimate by dc * Delta.
constexpr Status shift_anchor(Count& count, Count dc) noexcept {
  Count out = 0;
  if (__builtin_add_overflow(count, dc, &out)) return Status::step_rejected;
  count = out;
  return Status::ok;
}

}  // namespace rkse::detail
