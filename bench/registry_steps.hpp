// The core step object of a registry row (src/estimators, registry.hpp) at float or double, for
// the benchmarks: rkse_bench registers BM_Step/<name>/<float|double> and rkse_callgrind_steps
// counts <name> for every row on Surface kBench, so a new row is measured without touching the
// benchmarks. The object is designed by the registry's one factory (make()) from the row's
// defaults, with the accelerometer noise the benchmarks' input carries (N(0, 0.5^2) m/s^2 per
// sample) for the rows that take accel_noise_psd, and then stepped directly as a firmware would
// (not through AnyEstimator's variant).
#pragma once
#include <type_traits>
#include <utility>
#include <variant>

#include "rkse/design/baselines.hpp"
#include "rkse/design/bias.hpp"
#include "rkse/design/crossing.hpp"
#include "rkse/design/kinematic.hpp"
#include "rkse/estimators/registry.hpp"

namespace rkse::bench {

/// The benchmarks' accelerometer noise, per sample (m/s^2).
inline constexpr double kInputSigma = 0.5;

/// The settings a benchmarked row is designed with at period step_s: its defaults, the input's
/// noise for the rows that take accel_noise_psd.
inline estimators::Settings bench_settings(const estimators::Kind& k, double step_s) {
  estimators::Settings s = estimators::defaults(k);
  if (k.takes("accel_noise_psd")) s.accel_noise_psd = design::accel_psd_from_sample_std(kInputSigma, step_s);
  return s;
}

namespace detail {
template <class E>
struct AsFloat;  // the float object of a core double one
template <>
struct AsFloat<KinematicEstimator<double>> {
  static KinematicEstimator<float> make(const KinematicEstimator<double>& e) {
    return {design::to_float(e.coeffs()), e.mode()};
  }
};
template <int N>
struct AsFloat<KalmanEstimator<double, N>> {
  static KalmanEstimator<float, N> make(const KalmanEstimator<double, N>& e) {
    return KalmanEstimator<float, N>(design::to_float(e.coeffs()));
  }
};
template <template <class> class T>
struct AsFloatSimple {
  static T<float> make(const T<double>& e) { return T<float>(design::to_float(e.coeffs())); }
};
template <>
struct AsFloat<PllEstimator<double>> : AsFloatSimple<PllEstimator> {};
template <>
struct AsFloat<DiffEstimator<double>> : AsFloatSimple<DiffEstimator> {};
template <>
struct AsFloat<CrossingEstimator<double>> : AsFloatSimple<CrossingEstimator> {};
template <>
struct AsFloat<BiasEstimator<double>> : AsFloatSimple<BiasEstimator> {};
}  // namespace detail

/// Whether core object E has step_edge (the kinematic and crossing estimators).
template <class E, class = void>
struct HasEdge : std::false_type {};
template <class E>
struct HasEdge<E, std::void_t<decltype(std::declval<E&>().step_edge(Count{}, 0.0f, 0.0f))>> : std::true_type {};

/// Calls f(e) with the core step object of row k (at type S, period step_s); false for a row
/// with no core step object at S (the particle filter at float, the offline rows).
template <class S, class F>
bool with_core(const estimators::Kind& k, double step_s, F&& f) {
  if (k.family == estimators::Family::bayes) return false;
  estimators::Scales sc;
  sc.step_s = step_s;
  auto any = estimators::make(k, bench_settings(k, step_s), sc);
  bool done = false;
  std::visit(
      [&](auto& e) {
        using E = std::decay_t<decltype(e)>;
        if constexpr (std::is_same<S, double>::value) {
          f(e);
          done = true;
        } else if constexpr (!std::is_same<E, estimators::ParticleFilter<double>>::value) {
          auto fe = detail::AsFloat<E>::make(e);
          f(fe);
          done = true;
        }
      },
      any.variant());
  return done;
}

}  // namespace rkse::bench
