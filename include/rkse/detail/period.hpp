// Whether a sample period h is the nominal one (relative 1e-6): then an estimator uses its
// design-time matrices instead of recomputing them for h.
#pragma once
#include <cmath>

namespace rkse::detail {

template <class S>
inline bool is_nominal_period(S h_s, S nominal_s) noexcept {
  return std::fabs(h_s - nominal_s) <= S(1e-6) * nominal_s;
}

}  // namespace rkse::detail
