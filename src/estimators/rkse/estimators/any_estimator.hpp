// One type for every estimator of the comparison (issue 6), so that a study or `rkse replay`
// can select one by name and drive it through the same step interface. Not part of the real-time
// core: a std::variant over the core step objects (which stay allocation-free inside) and the
// particle filter (which is not real-time).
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
#include "rkse/estimators/particle_filter.hpp"
#include "rkse/pll_estimator.hpp"

namespace rkse::estimators {

/// Estimator names of the comparison: sse, rkse, kkf, pll, diff, pf (kkf with the bias state is
/// "kkf" with a tuning flag; kind kkf_bias here), the crossing-time estimator rkse_ct and the two
/// that take the encoder's edge times, rkse_edge and rkse_ct_edge (docs/estimators.md "Beyond
/// the paper"), and rkse_bias, the RKSE with an accelerometer-bias state.
enum class EstimatorKind { sse, rkse, kkf, kkf_bias, pll, diff, pf, rkse_ct, rkse_edge, rkse_ct_edge, rkse_bias };

constexpr std::string_view estimator_name(EstimatorKind k) noexcept {
  switch (k) {
    case EstimatorKind::sse: return "sse";
    case EstimatorKind::rkse: return "rkse";
    case EstimatorKind::kkf: return "kkf";
    case EstimatorKind::kkf_bias: return "kkf";
    case EstimatorKind::pll: return "pll";
    case EstimatorKind::diff: return "diff";
    case EstimatorKind::pf: return "pf";
    case EstimatorKind::rkse_ct: return "rkse_ct";
    case EstimatorKind::rkse_edge: return "rkse_edge";
    case EstimatorKind::rkse_ct_edge: return "rkse_ct_edge";
    case EstimatorKind::rkse_bias: return "rkse_bias";
  }
  return "";
}

/// The kinds a user picks by name (rkse replay, rkse.replay), in this order.
inline constexpr EstimatorKind kNamedKinds[] = {EstimatorKind::sse,     EstimatorKind::rkse,      EstimatorKind::kkf,
                                                EstimatorKind::pll,     EstimatorKind::diff,      EstimatorKind::pf,
                                                EstimatorKind::rkse_ct, EstimatorKind::rkse_edge, EstimatorKind::rkse_ct_edge,
                                                EstimatorKind::rkse_bias};

/// The kinds that take the time of the latest encoder edge (step_edge).
constexpr bool uses_edge(EstimatorKind k) noexcept {
  return k == EstimatorKind::rkse_edge || k == EstimatorKind::rkse_ct_edge;
}

/// A name of kNamedKinds -> kind; nullopt for anything else.
inline std::optional<EstimatorKind> parse_estimator(std::string_view name) noexcept {
  for (EstimatorKind k : kNamedKinds)
    if (estimator_name(k) == name) return k;
  return std::nullopt;
}

template <class S>
class AnyEstimator {
 public:
  using Variant = std::variant<KinematicEstimator<S>, Kkf<S>, KkfBias<S>, PllEstimator<S>, DiffEstimator<S>,
                               ParticleFilter<S>, CrossingEstimator<S>, BiasEstimator<S>>;

  static AnyEstimator sse(const EstimatorCoeffs<S>& c) {
    return AnyEstimator(EstimatorKind::sse, Variant(std::in_place_index<0>, c, ResetMode::none));
  }
  static AnyEstimator rkse(const EstimatorCoeffs<S>& c) {
    return AnyEstimator(EstimatorKind::rkse, Variant(std::in_place_index<0>, c, ResetMode::reset));
  }
  /// kkf with 2 states, or 3 (bias) when `bias_state` (coefficients from design_kalman with the
  /// same choice).
  static AnyEstimator kkf(const KalmanCoeffs<S>& c, bool bias_state) {
    if (bias_state) return AnyEstimator(EstimatorKind::kkf_bias, Variant(std::in_place_index<2>, c));
    return AnyEstimator(EstimatorKind::kkf, Variant(std::in_place_index<1>, c));
  }
  static AnyEstimator pll(const PllCoeffs<S>& c) {
    return AnyEstimator(EstimatorKind::pll, Variant(std::in_place_index<3>, c));
  }
  static AnyEstimator diff(const DiffCoeffs<S>& c) {
    return AnyEstimator(EstimatorKind::diff, Variant(std::in_place_index<4>, c));
  }
  static AnyEstimator pf(const PfCoeffs<S>& c) {
    return AnyEstimator(EstimatorKind::pf, Variant(std::in_place_index<5>, c));
  }

  /// rkse_edge: the RKSE whose transition reset uses the edge time (step_edge).
  static AnyEstimator rkse_edge(const EstimatorCoeffs<S>& c) {
    return AnyEstimator(EstimatorKind::rkse_edge, Variant(std::in_place_index<0>, c, ResetMode::reset));
  }
  /// rkse_ct, or rkse_ct_edge when `edge`.
  static AnyEstimator crossing(const CrossingCoeffs<S>& c, bool edge = false) {
    return AnyEstimator(edge ? EstimatorKind::rkse_ct_edge : EstimatorKind::rkse_ct, Variant(std::in_place_index<6>, c));
  }
  static AnyEstimator rkse_bias(const BiasCoeffs<S>& c) {
    return AnyEstimator(EstimatorKind::rkse_bias, Variant(std::in_place_index<7>, c));
  }

  EstimatorKind kind() const noexcept { return kind_; }
  std::string_view name() const noexcept { return estimator_name(kind_); }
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
  /// (uses_edge(kind())); the others ignore it.
  Status step(Count count, S a_m, S h_s, S edge_age_s) {
    return std::visit(
        [&](auto& e) {
          using E = std::decay_t<decltype(e)>;
          if constexpr (std::is_same<E, KinematicEstimator<S>>::value || std::is_same<E, CrossingEstimator<S>>::value)
            if (uses_edge(kind_)) return e.step_edge(count, a_m, edge_age_s, h_s);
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
  AnyEstimator(EstimatorKind k, Variant v) : kind_(k), v_(std::move(v)) {}
  EstimatorKind kind_;
  Variant v_;
};

}  // namespace rkse::estimators
