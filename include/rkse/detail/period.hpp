// Whether a sample period h is the nominal one (relative 1e-6): then an estimator uses its
// design-time matrices instead of recomputing them for h. Whether an edge timestamp belongs to
// the period just ended.
#pragma once
#include <cmath>

namespace rkse::detail {

/// The one relative tolerance for sample times: the rounding of a clock's sum of periods.
inline constexpr double kPeriodRelTol = 1e-6;

template <class S>
inline bool is_nominal_period(S h_s, S nominal_s) noexcept {
  return std::fabs(h_s - nominal_s) <= S(kPeriodRelTol) * nominal_s;
}

/// The age tau = t_k - t_edge of this period's encoder edge, if edge_age_s is one: within
/// [0, h] (a relative 1e-6 allowance for the rounding of the two clocks; tau clamped to h). NaN,
/// a negative value (no edge time) and an age beyond the period are not: the capture missed the
/// edge of this count change (or it is not readable yet) and holds an older one.
template <class S>
inline bool edge_in_period(S edge_age_s, S h_s, S& tau) noexcept {
  if (!(edge_age_s >= 0 && edge_age_s <= h_s * S(1 + kPeriodRelTol))) return false;  // false for NaN
  tau = edge_age_s < h_s ? edge_age_s : h_s;
  return true;
}

}  // namespace rkse::detail
