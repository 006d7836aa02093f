// Particle filter (pf) for the kinematic model with the quantizer used exactly: the reference for
// how low RMS(e_y) can go on given data (docs/baselines.md). NOT real-time: configure() allocates
// the particle arrays and one step costs O(N). Same step interface and discrete-time semantics as
// rkse::KinematicEstimator: propagate every particle with a_m(k-1) held over [t_{k-1}, t_k], then
// weight with the reading of sample k.
//
// Model (balanced units y um, w = k_y v um/s, as kalman_estimator.hpp):
//   [y; w](k) = Phi [y; w](k-1) + Gamma k_y a_m(k-1) + n(k),  n ~ N(0, Q),
// Phi, Gamma, Q exactly those of the kinematic Kalman filter (rkse::detail::kalman_discretize),
// the accelerometer noise being the process noise. Likelihood of reading count c:
//   p(c | y) = 1 for y in [(c - 1/2) Delta, (c + 1/2) Delta), else exp(-d^2 / (2 s^2)),
// d the distance to the cell. The filter is exact for s -> 0. The roll-off s (soft_um) is the
// only softening and matters only when no particle lies in the cell (a hard 0/1 likelihood would
// then zero every weight and the filter would be lost): the particles nearest the cell survive and
// the process noise spreads them again. Weights are kept as logarithms, so no s underflows.
// Systematic resampling when the effective sample size falls below resample_fraction * N.
// Deterministic for a seed (rkse/sim/random.hpp).
#pragma once
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "rkse/detail/count_delta.hpp"
#include "rkse/kalman_estimator.hpp"
#include "rkse/quantizer.hpp"
#include "rkse/status.hpp"
#include "rkse/common/random.hpp"  // the project's one portable generator

namespace rkse::estimators {

template <class S>
struct PfCoeffs {
  S ky = S(1e6);
  S delta_um = 10;
  S step_s = S(50e-6);
  S q_w = 0;                 // k_y^2 q_a, um^2/s^3, as KalmanCoeffs
  S noise_held = 1;          // 1: a_m noise held per sample; 0: continuous white
  std::int64_t particles = 1000;
  std::uint64_t seed = 1;
  S soft_um = S(0.1);        // likelihood roll-off s outside the cell
  S resample_fraction = S(0.5);
  S initial_v_std_mps = S(0.01);  // particle spread in v at init (y: uniform over the cell)
};

template <class S>
class ParticleFilter {
  static_assert(std::is_floating_point<S>::value, "Scalar must be float or double");

 public:
  ParticleFilter() = default;
  explicit ParticleFilter(const PfCoeffs<S>& c) { configure(c); }

  /// Allocates N particles. invalid_config unless every number is finite, h, Delta, k_y, s > 0,
  /// q_w >= 0, N >= 1 and 0 <= resample_fraction <= 1.
  Status configure(const PfCoeffs<S>& c) {
    c_ = c;
    initialized_ = false;
    valid_ = std::isfinite(c.ky) && std::isfinite(c.delta_um) && std::isfinite(c.step_s) && std::isfinite(c.q_w) &&
             std::isfinite(c.soft_um) && std::isfinite(c.resample_fraction) && std::isfinite(c.initial_v_std_mps) &&
             c.ky > 0 && c.delta_um > 0 && c.step_s > 0 && c.q_w >= 0 && c.soft_um > 0 && c.particles >= 1 &&
             c.resample_fraction >= 0 && c.resample_fraction <= 1 && c.initial_v_std_mps >= 0;
    if (!valid_) return Status::invalid_config;
    const auto n = static_cast<std::size_t>(c.particles);
    y_.assign(n, 0);
    w_.assign(n, 0);
    lw_.assign(n, 0);
    wt_.assign(n, 1);
    ry_.assign(n, 0);
    rw_.assign(n, 0);
    discretize(c.step_s, nominal_);
    return Status::ok;
  }

  Status init(Count count, S a_m0, S y_offset_um = 0, S v_mps = 0) {
    if (!valid_) return Status::invalid_config;
    Status st = Status::ok;
    if (!std::isfinite(y_offset_um) || !std::isfinite(v_mps)) st |= Status::input_rejected;
    const double y0 = std::isfinite(y_offset_um) ? static_cast<double>(y_offset_um) : 0.0;
    const double w0 = std::isfinite(v_mps) ? static_cast<double>(v_mps) * c_.ky : 0.0;
    rng_ = common::NormalGenerator(c_.seed);
    count_ = count;
    const double d = c_.delta_um, sw = static_cast<double>(c_.initial_v_std_mps) * c_.ky;
    for (std::size_t i = 0; i < y_.size(); ++i) {
      y_[i] = y0 + (rng_.engine().uniform() - 0.5) * d;  // uniform over the cell around y0
      w_[i] = w0 + sw * rng_.next();
      lw_[i] = 0;
    }
    u_held_ = 0;
    if (std::isfinite(static_cast<double>(a_m0) * c_.ky)) u_held_ = static_cast<double>(a_m0) * c_.ky;
    else st |= Status::input_rejected;
    estimate();
    initialized_ = true;
    return st;
  }

  Status step(Count count, S a_m) { return advance(count, a_m, nominal_, Status::ok); }

  Status step(Count count, S a_m, S h_s) {
    if (!(std::isfinite(h_s) && h_s > 0)) return Status::step_rejected;
    if (std::fabs(h_s - c_.step_s) <= S(1e-6) * c_.step_s) return step(count, a_m);
    Model m;
    discretize(h_s, m);
    return advance(count, a_m, m, Status::rediscretized);
  }

  /// Moves the anchor count by dc, the rest of the state untouched: the estimate shifts by
  /// dc * Delta (a miscount recognised by the caller, e.g. the sensor guard's re-anchor).
  Status shift_count(Count dc) noexcept { return detail::shift_anchor(count_, dc); }
  Count count() const noexcept { return count_; }
  S y_offset_um() const noexcept { return static_cast<S>(y_est_); }
  double y_um() const noexcept { return absolute_position(count_, y_est_, static_cast<double>(c_.delta_um)); }
  S v_mps() const noexcept { return static_cast<S>(w_est_ / c_.ky); }
  /// Effective sample size after the last weighting (before any resampling).
  double effective_sample_size() const noexcept { return ess_; }
  std::int64_t resamplings() const noexcept { return resamplings_; }
  bool initialized() const noexcept { return initialized_; }
  bool valid() const noexcept { return valid_; }
  const PfCoeffs<S>& coeffs() const noexcept { return c_; }

 private:
  struct Model {
    double phi01 = 0, g0 = 0, g1 = 0;  // Phi = [[1, h], [0, 1]], Gamma
    double l00 = 0, l10 = 0, l11 = 0;  // Cholesky factor of Q
  };

  void discretize(S h_s, Model& m) const noexcept {
    double phi[3][3], gamma[3], q[3][3];
    rkse::detail::kalman_discretize<double>(h_s, c_.q_w, 0.0, c_.noise_held > S(0.5), phi, gamma, q);
    m.phi01 = phi[0][1];
    m.g0 = gamma[0];
    m.g1 = gamma[1];
    m.l00 = std::sqrt(q[0][0]);
    m.l10 = m.l00 > 0 ? q[1][0] / m.l00 : 0.0;
    const double r = q[1][1] - m.l10 * m.l10;
    m.l11 = r > 0 ? std::sqrt(r) : 0.0;  // held-per-sample Q has rank one
  }

  Status advance(Count count, S a_m, const Model& m, Status st) {
    if (!valid_) return Status::invalid_config;
    if (!initialized_) return init(count, a_m) | Status::not_initialized;
    const double shift = rkse::detail::count_delta<double>(count, count_) * c_.delta_um;
    count_ = count;
    const double half = 0.5 * c_.delta_um;
    const double inv2s2 = 1.0 / (2.0 * static_cast<double>(c_.soft_um) * c_.soft_um);
    double lmax = -INFINITY;
    bool reweighted = false;  // a likelihood below 1 (a particle outside the cell): new weights
    const bool rank1 = m.l11 == 0;  // held-per-sample noise: Q = sigma^2 Gamma Gamma^T, one draw
    for (std::size_t i = 0; i < y_.size(); ++i) {
      const double n0 = rng_.next(), n1 = rank1 ? 0.0 : rng_.next();
      // Propagation with a_m(k-1) held, then re-anchoring to the new count.
      const double y = y_[i] + m.phi01 * w_[i] + m.g0 * u_held_ + m.l00 * n0 - shift;
      const double w = w_[i] + m.g1 * u_held_ + m.l10 * n0 + m.l11 * n1;
      y_[i] = y;
      w_[i] = w;
      // eq. (3): the cell of the reading is [-Delta/2, Delta/2) relative to the count.
      const double d = y < -half ? -half - y : (y >= half ? y - half : 0.0);
      if (d != 0) {
        lw_[i] -= d * d * inv2s2;
        reweighted = true;
      }
      lmax = lw_[i] > lmax ? lw_[i] : lmax;
    }
    if (std::isfinite(static_cast<double>(a_m) * c_.ky)) u_held_ = static_cast<double>(a_m) * c_.ky;
    else st |= Status::input_rejected;
    if (lmax != 0) {  // log weights relative to the best particle: max weight 1
      for (double& l : lw_) l -= lmax;
      reweighted = true;
    }
    // With the weights unchanged (every particle inside the cell: the usual sample) the cached
    // exp(lw) and their sums stand and only the weighted means are formed again.
    estimate(!reweighted);
    if (ess_ < static_cast<double>(c_.resample_fraction) * static_cast<double>(y_.size())) resample();
    if (!std::isfinite(y_est_) || !std::isfinite(w_est_)) {
      y_est_ = 0;
      w_est_ = 0;
      st |= Status::state_fallback;
    }
    return st;
  }

  // The weighted means and the effective sample size; weights_unchanged: wt_ = exp(lw_) and the
  // sums sw_, sw2_ of the last call still hold.
  void estimate(bool weights_unchanged = false) {
    double sy = 0, sv = 0;
    if (weights_unchanged) {
      for (std::size_t i = 0; i < y_.size(); ++i) {
        sy += wt_[i] * y_[i];
        sv += wt_[i] * w_[i];
      }
    } else {
      double sw = 0, sw2 = 0;
      for (std::size_t i = 0; i < y_.size(); ++i) {
        const double wt = std::exp(lw_[i]);
        wt_[i] = wt;
        sw += wt;
        sw2 += wt * wt;
        sy += wt * y_[i];
        sv += wt * w_[i];
      }
      sw_ = sw;
      sw2_ = sw2;
    }
    y_est_ = sy / sw_;
    w_est_ = sv / sw_;
    ess_ = sw_ * sw_ / sw2_;
  }

  // Systematic resampling: one uniform offset, N evenly spaced pointers into the weight CDF.
  void resample() {
    const std::size_t n = y_.size();
    double total = 0;
    for (double wt : wt_) total += wt;
    const double step = total / static_cast<double>(n);
    double pointer = rng_.engine().uniform() * step;
    double cdf = wt_[0];
    std::size_t j = 0;
    for (std::size_t i = 0; i < n; ++i) {
      while (pointer > cdf && j + 1 < n) {
        ++j;
        cdf += wt_[j];
      }
      ry_[i] = y_[j];
      rw_[i] = w_[j];
      pointer += step;
    }
    y_.swap(ry_);
    w_.swap(rw_);
    for (double& l : lw_) l = 0;
    for (double& wt : wt_) wt = 1;  // exp(0): the cache holds after resampling
    sw_ = sw2_ = static_cast<double>(n);
    ++resamplings_;
  }

  PfCoeffs<S> c_{};
  bool valid_ = false;
  bool initialized_ = false;
  Count count_ = 0;
  Model nominal_{};
  std::vector<double> y_, w_, lw_, wt_, ry_, rw_;  // wt_ = exp(lw_), cached with sw_, sw2_
  double sw_ = 0, sw2_ = 0;
  double u_held_ = 0;
  double y_est_ = 0, w_est_ = 0, ess_ = 0;
  std::int64_t resamplings_ = 0;
  common::NormalGenerator rng_{1};
};

}  // namespace rkse::estimators
