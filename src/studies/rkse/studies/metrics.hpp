// The one error metric of the project: RMS (eq. (32)) and max |e| of samples inside a window.
#pragma once
#include <cmath>
#include <cstdint>

namespace rkse::studies {

struct ErrorStats {
  double sum_sq = 0, max_abs = 0;
  std::int64_t n = 0;
  void add(double e) noexcept {
    sum_sq += e * e;
    const double a = std::fabs(e);
    max_abs = a > max_abs ? a : max_abs;
    ++n;
  }
  void merge(const ErrorStats& o) noexcept {
    sum_sq += o.sum_sq;
    max_abs = o.max_abs > max_abs ? o.max_abs : max_abs;
    n += o.n;
  }
  /// eq. (32): sqrt(1/N sum e_k^2); 0 for no samples.
  double rms() const noexcept { return n ? std::sqrt(sum_sq / static_cast<double>(n)) : 0.0; }
};

/// Samples with t in [start_s, end_s).
struct Window {
  double start_s = 0, end_s = 0;
  bool contains(double t) const noexcept { return t >= start_s - 1e-12 && t < end_s - 1e-12; }
};

}  // namespace rkse::studies
