// Encoder quantizer, eq. (3): Q(y) = i*Delta for y in [(i - 0.5)Delta, (i + 0.5)Delta).
//
// Tie rule: the cell is closed below and open above, so a position exactly on a boundary
// (i + 0.5)*Delta belongs to the upper cell i + 1 (round half up, towards +inf, for either sign).
// Readings travel as int64 counts with Delta beside them; positions far from the origin keep
// their precision because the count is exact and only the offset inside a cell is a float.
#pragma once
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

namespace rkse {

using Count = std::int64_t;

/// Count of the cell holding y (both in the same unit, e.g. um). Non-finite y or a count out of
/// int64 range saturates to the int64 limits (0 for NaN); callers validate before this.
template <class Scalar>
inline Count quantize_count(Scalar y, Scalar delta) noexcept {
  static_assert(std::is_floating_point<Scalar>::value, "Scalar must be float or double");
  const Scalar q = std::floor(y / delta + Scalar(0.5));  // eq. (3), half-up at ties
  if (!(q == q)) return 0;
  constexpr Scalar lim = Scalar(9.2e18);
  if (q >= lim) return std::numeric_limits<Count>::max();
  if (q <= -lim) return std::numeric_limits<Count>::min();
  Count c = static_cast<Count>(q);
  // y/delta may round onto the boundary from just below (or just above); fix with exact tests.
  const Scalar lo = (static_cast<Scalar>(c) - Scalar(0.5)) * delta;
  if (y < lo) --c;
  else if (y >= (static_cast<Scalar>(c) + Scalar(0.5)) * delta) ++c;
  return c;
}

/// Position of the centre of cell `count`: y_q = count * Delta.
template <class Scalar>
constexpr Scalar count_to_position(Count count, Scalar delta) noexcept {
  return static_cast<Scalar>(count) * delta;
}

/// Position with the count split off: returns count*Delta + offset computed in double, so an
/// estimator that stores (count, offset) can report an absolute position without losing bits
/// of the offset to a large count.
template <class Scalar>
constexpr double absolute_position(Count count, Scalar offset, double delta) noexcept {
  return static_cast<double>(count) * delta + static_cast<double>(offset);
}

/// Q(y) of eq. (3) as a position.
template <class Scalar>
inline Scalar quantize(Scalar y, Scalar delta) noexcept {
  return count_to_position(quantize_count(y, delta), delta);
}

/// Whether a position y_q (same unit as delta) is a whole number of steps within `rel_tol`
/// of a step; used to check that a log's resolution matches the data.
inline bool is_on_grid(double y_q, double delta, double rel_tol = 1e-6) noexcept {
  const double c = std::round(y_q / delta);
  return std::fabs(y_q - c * delta) <= rel_tol * delta;
}

}  // namespace rkse
