// External force disturbance d(t), N, sampled at the plant step (held over each step).
#pragma once
#include <cmath>

#include "rkse/sim/params.hpp"
#include "rkse/sim/random.hpp"
#include "rkse/sim/sensors.hpp"

namespace rkse::sim {

class Disturbance {
 public:
  Disturbance(const DisturbanceParams& p, double step_s, std::uint64_t seed) noexcept
      : p_(p), noise_(p.amplitude_n, p.bandwidth_hz, step_s, make_normal(seed, Stream::disturbance)) {}
  /// d over the step starting at t_s; call once per plant step, in order.
  double next(double t_s) noexcept {
    switch (p_.kind) {
      case DisturbanceKind::none: return 0;
      case DisturbanceKind::step: return t_s >= p_.start_time_s ? p_.amplitude_n : 0;
      case DisturbanceKind::sinusoid:
        return t_s >= p_.start_time_s ? p_.amplitude_n * std::sin(kTwoPi * p_.frequency_hz * t_s + p_.phase_rad) : 0;
      case DisturbanceKind::noise: {
        const double x = noise_.step();  // band-limited: first-order Gauss-Markov, std = amplitude
        return t_s >= p_.start_time_s ? x : 0;
      }
    }
    return 0;
  }

 private:
  DisturbanceParams p_;
  GaussMarkov noise_;
};

}  // namespace rkse::sim
