// One type for every step-by-step estimator of the registry, so that a study, `rkse replay` or the
// Python module drives any of them through the same step interface; made by the registry's one
// factory (registry.hpp, make()), and it carries its registry row. Not part of the real-time core:
// a std::variant over the core step objects (which stay allocation-free inside) and the particle
// filter (which is not real-time).
#pragma once
#include <optional>
#include <string_view>
#include <type_traits>
#include <variant>

#include "rkse/bias_estimator.hpp"
#include "rkse/crossing_estimator.hpp"
#include "rkse/diff_estimator.hpp"
#include "rkse/kalman_estimator.hpp"
#include "rkse/kinematic_estimator.hpp"
#include "rkse/estimators/kind.hpp"
#include "rkse/estimators/particle_filter.hpp"
#include "rkse/pll_estimator.hpp"

namespace rkse::estimators {

template <class S>
class AnyEstimator {
 public:
  using Variant = std::variant<KinematicEstimator<S>, Kkf<S>, KkfBias<S>, PllEstimator<S>, DiffEstimator<S>,
                               ParticleFilter<S>, CrossingEstimator<S>, BiasEstimator<S>>;

  /// The estimator of row `kind` (registry.hpp) as the core object `v`; make() builds both.
  AnyEstimator(const Kind& kind, Variant v) : kind_(&kind), v_(std::move(v)) {}

  const Kind& kind() const noexcept { return *kind_; }
  std::string_view name() const noexcept { return kind_->name; }
  bool valid() const noexcept {
    return std::visit([](const auto& e) { return e.valid(); }, v_);
  }

  Status init(Count count, S a_m) {
    return std::visit([&](auto& e) { return e.init(count, a_m); }, v_);
  }
  /// Initial state: position offset from count*Delta (um) and velocity (m/s).
  Status init(Count count, S a_m, S y_offset_um, S v_mps) {
    return std::visit([&](auto& e) { return e.init(count, a_m, y_offset_um, v_mps); }, v_);
  }
  Status step(Count count, S a_m) {
    return std::visit([&](auto& e) { return e.step(count, a_m); }, v_);
  }
  Status step(Count count, S a_m, S h_s) {
    return std::visit([&](auto& e) { return e.step(count, a_m, h_s); }, v_);
  }
  /// With the age of the latest encoder edge (t_k - t_edge; NaN: none) for the kinds that use it
  /// (kind().edge); the others ignore it.
  Status step(Count count, S a_m, S h_s, S edge_age_s) {
    return std::visit(
        [&](auto& e) {
          using E = std::decay_t<decltype(e)>;
          if constexpr (std::is_same<E, KinematicEstimator<S>>::value || std::is_same<E, CrossingEstimator<S>>::value)
            if (kind_->edge) return e.step_edge(count, a_m, edge_age_s, h_s);
          return e.step(count, a_m, h_s);
        },
        v_);
  }
  Status shift_count(Count dc) noexcept {
    return std::visit([&](auto& e) { return e.shift_count(dc); }, v_);
  }
  double y_um() const noexcept {
    return std::visit([](const auto& e) { return e.y_um(); }, v_);
  }
  S v_mps() const noexcept {
    return std::visit([](const auto& e) { return e.v_mps(); }, v_);
  }
  /// The scales every estimator shares (k_y, Delta, the nominal period), as coeffs() of the core
  /// estimators has them: what the sensor guard reads from the estimator it guards.
  struct Scales {
    S ky, delta_um, step_s;
  };
  Scales coeffs() const noexcept {
    return std::visit([](const auto& e) { return Scales{e.coeffs().ky, e.coeffs().delta_um, e.coeffs().step_s}; }, v_);
  }
  Variant& variant() noexcept { return v_; }
  const Variant& variant() const noexcept { return v_; }

 private:
  const Kind* kind_;
  Variant v_;
};

}  // namespace rkse::estimators
