// The project's one error metric (eq. (32)): RMS and max|e| of an error over a time window,
// streamed (ErrorAccumulator) or for many errors sampled together (ErrorBank). Used by the
// simulator's outputs, the replay, the studies.
#pragma once
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace rkse::common {

/// Samples with begin_s <= t < end_s count.
struct TimeWindow {
  double begin_s = 0;
  double end_s = std::numeric_limits<double>::infinity();
  bool contains(double t_s) const noexcept { return t_s >= begin_s && t_s < end_s; }
};

struct ErrorStats {
  std::size_t count = 0;        // samples in the window
  double rms = 0;               // sqrt(sum e^2 / N), eq. (32); NaN if any e was not finite
  double max_abs = 0;           // max |e|
  double t_max_s = std::numeric_limits<double>::quiet_NaN();  // time of max |e|
  std::size_t nonfinite = 0;    // non-finite errors seen in the window
};

namespace detail {
/// The metric's sum of squares, Kahan-compensated (long windows keep full precision): one place
/// for ErrorAccumulator and ErrorBank.
inline void kahan_add_square(double& sum_sq, double& comp, double e) noexcept {
  const double y = e * e - comp;
  const double t = sum_sq + y;
  comp = (t - sum_sq) - y;
  sum_sq = t;
}
/// ErrorBank's lane loop: for each i < n, the Kahan step of e[i]^2 into (ss[i], comp[i]) and
/// mx[i] = max(mx[i], |e[i]|). Compiled for the widest vector unit the CPU has (AVX-512, AVX2 or
/// the baseline; output.cpp): each lane's arithmetic is the same IEEE operations in the same order
/// at any width (no FMA contraction, no sum across lanes), so the results are bit for bit equal.
void error_bank_add(double* ss, double* comp, double* mx, const double* e, std::size_t n) noexcept;
}  // namespace detail

/// Streaming form of the metric: add (t, e) in any order, read stats() at any time.
class ErrorAccumulator {
 public:
  explicit ErrorAccumulator(TimeWindow w = {}) noexcept : w_(w) {}
  void add(double t_s, double e) noexcept;
  ErrorStats stats() const noexcept;
  const TimeWindow& window() const noexcept { return w_; }

 private:
  TimeWindow w_;
  std::size_t n_ = 0, bad_ = 0;
  double sum_sq_ = 0, comp_ = 0, max_ = 0, t_max_ = std::numeric_limits<double>::quiet_NaN();
};

/// The same metric for many errors sampled together (one per lane: the estimators of a bank on
/// one run), over one window; add() is one loop over the lanes. stats(i) equals what an
/// ErrorAccumulator fed lane i's errors gives (t_max_s excepted: not tracked, NaN).
class ErrorBank {
 public:
  ErrorBank(TimeWindow w, std::size_t lanes) : w_(w), ss_(lanes, 0.0), comp_(lanes, 0.0), max_(lanes, 0.0) {}
  /// e[0 .. lanes) at time t. Branch-free over the lanes (vectorised): a non-finite e makes its
  /// lane's sum non-finite, which stats() reports as ErrorAccumulator does (rms NaN).
  void add(double t_s, const double* e) noexcept {
    if (!w_.contains(t_s)) return;
    ++n_;
    detail::error_bank_add(ss_.data(), comp_.data(), max_.data(), e, ss_.size());
  }
  ErrorStats stats(std::size_t i) const noexcept {
    ErrorStats s;
    s.count = n_;
    s.max_abs = max_[i];
    if (!std::isfinite(ss_[i]) || !std::isfinite(comp_[i])) {
      s.nonfinite = 1;  // at least one
      s.rms = std::numeric_limits<double>::quiet_NaN();
    } else {
      s.rms = n_ > 0 ? std::sqrt(ss_[i] / static_cast<double>(n_)) : 0.0;
    }
    return s;
  }
  std::size_t lanes() const noexcept { return ss_.size(); }

 private:
  TimeWindow w_;
  std::size_t n_ = 0;
  std::vector<double> ss_, comp_, max_;
};

/// RMS and max|e| of e over the samples whose t lies in w (t and e of equal length, else
/// std::invalid_argument).
ErrorStats error_stats(const std::vector<double>& t_s, const std::vector<double>& e, TimeWindow w = {});

}  // namespace rkse::common
