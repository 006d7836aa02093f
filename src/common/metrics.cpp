#include "rkse/common/metrics.hpp"

#include <stdexcept>
#include <string>

namespace rkse::common {

namespace detail {
// One loop, three builds chosen at load time (GCC's function multi-versioning; x86-64 only).
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
__attribute__((target_clones("avx512f", "avx2", "default")))
#endif
void error_bank_add(double* __restrict ss, double* __restrict comp, double* __restrict mx, const double* __restrict e,
                    std::size_t n) noexcept {
  for (std::size_t i = 0; i < n; ++i) {
    kahan_add_square(ss[i], comp[i], e[i]);
    const double a = std::fabs(e[i]);
    mx[i] = a > mx[i] ? a : mx[i];
  }
}
}  // namespace detail

void ErrorAccumulator::add(double t_s, double e) noexcept {
  if (!w_.contains(t_s)) return;
  ++n_;
  if (!std::isfinite(e)) {
    ++bad_;
    return;
  }
  detail::kahan_add_square(sum_sq_, comp_, e);
  const double a = std::fabs(e);
  if (a > max_ || std::isnan(t_max_)) {
    max_ = a;
    t_max_ = t_s;
  }
}

ErrorStats ErrorAccumulator::stats() const noexcept {
  ErrorStats s;
  s.count = n_;
  s.nonfinite = bad_;
  s.max_abs = max_;
  s.t_max_s = t_max_;
  if (bad_ > 0) s.rms = std::numeric_limits<double>::quiet_NaN();
  else s.rms = n_ > 0 ? std::sqrt(sum_sq_ / static_cast<double>(n_)) : 0.0;
  return s;
}

ErrorStats error_stats(const std::vector<double>& t_s, const std::vector<double>& e, TimeWindow w) {
  if (t_s.size() != e.size())
    throw std::invalid_argument("error_stats: " + std::to_string(t_s.size()) + " times but " +
                                std::to_string(e.size()) + " errors");
  ErrorAccumulator acc(w);
  for (std::size_t i = 0; i < e.size(); ++i) acc.add(t_s[i], e[i]);
  return acc.stats();
}

}  // namespace rkse::common
