// libFuzzer target: arbitrary bytes as samples (count, a_m, h) into every real-time estimator and
// the sensor guard; the estimate must stay finite whatever arrives.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "rkse/bias_estimator.hpp"
#include "rkse/crossing_estimator.hpp"
#include "rkse/design/baselines.hpp"
#include "rkse/design/bias.hpp"
#include "rkse/design/crossing.hpp"
#include "rkse/design/kinematic.hpp"
#include "rkse/diff_estimator.hpp"
#include "rkse/kalman_estimator.hpp"
#include "rkse/kinematic_estimator.hpp"
#include "rkse/pll_estimator.hpp"
#include "rkse/design/guard.hpp"
#include "rkse/sensor_guard.hpp"

namespace {
// Each 24 bytes: a count, a_m and a double that is h (Edge: the edge age, with h from it).
template <bool Edge, class E>
void feed_as(E e, const std::uint8_t* data, std::size_t size) {
  e.init(0, 0.0);
  for (std::size_t i = 0; i + 24 <= size; i += 24) {
    rkse::Count c;
    double a, x;
    std::memcpy(&c, data + i, 8);
    std::memcpy(&a, data + i + 8, 8);
    std::memcpy(&x, data + i + 16, 8);
    if constexpr (Edge) {  // the steps with an edge age (rkse_edge, rkse_ct_edge)
      if (data[i] & 1) e.step_edge(c, a, x, 2 * std::fabs(x) + 1e-6);
      else e.step_edge(c, a, x);
    } else {
      if (data[i] & 1) e.step(c, a, x);
      else e.step(c, a);
    }
    if (!std::isfinite(e.y_um()) || !std::isfinite(static_cast<double>(e.v_mps()))) __builtin_trap();
  }
}
template <class E>
void feed(E e, const std::uint8_t* data, std::size_t size) { feed_as<false>(e, data, size); }
template <class E>
void feed_edge(E e, const std::uint8_t* data, std::size_t size) { feed_as<true>(e, data, size); }
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace d = rkse::design;
  static const auto kin = d::design_kinematic({}).coeffs;
  static const auto kal = d::design_kalman({}).coeffs;
  static const auto pll = d::design_pll({}).coeffs;
  static const auto dif = d::design_diff({}).coeffs;
  feed(rkse::KinematicEstimator<double>(kin, rkse::ResetMode::reset), data, size);
  feed(rkse::KinematicEstimator<double>(kin, rkse::ResetMode::none), data, size);
  feed(rkse::Kkf<double>(kal), data, size);
  feed(rkse::PllEstimator<double>(pll), data, size);
  feed(rkse::DiffEstimator<double>(dif), data, size);
  static const auto ct = d::design_crossing({}).coeffs;
  static const auto bias = d::design_bias({}).coeffs;
  feed(rkse::CrossingEstimator<double>(ct), data, size);
  feed(rkse::BiasEstimator<double>(bias), data, size);
  feed_edge(rkse::KinematicEstimator<double>(kin, rkse::ResetMode::reset), data, size);
  feed_edge(rkse::CrossingEstimator<double>(ct), data, size);
  d::GuardSpec gs;
  gs.accel_noise_mps2 = 0.05;
  gs.accel_stuck_samples = 5;
  static const auto g = d::design_guard(gs, kin).config;
  feed(rkse::SensorGuard<rkse::KinematicEstimator<double>, double>(rkse::KinematicEstimator<double>(kin, rkse::ResetMode::reset), g), data, size);
  gs.tracker_hz = 250;  // the encoder-only tracker and the bias estimate on the same bytes
  gs.bias_tau_s = 0.05;
  static const auto gt = d::design_guard(gs, kin).config;
  static const auto gk = d::design_guard(gs, kal).config;
  feed(rkse::SensorGuard<rkse::KinematicEstimator<double>, double>(rkse::KinematicEstimator<double>(kin, rkse::ResetMode::reset), gt), data, size);
  feed(rkse::SensorGuard<rkse::Kkf<double>, double>(rkse::Kkf<double>(kal), gk), data, size);
  return 0;
}
