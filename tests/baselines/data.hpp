// Test trajectories: true position and velocity, encoder counts (eq. (3)) and a held-per-sample
// noisy accelerometer reading. Noise from a fixed-seed generator of the test itself.
#pragma once
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "rkse/quantizer.hpp"

namespace rkse::test {

struct Trajectory {
  double step_s = 50e-6;
  double delta_um = 10;
  std::vector<double> y_um, v_mps, a_m_mps2;
  std::vector<Count> count;
  std::size_t size() const { return y_um.size(); }
};

/// y = y0 + v0 t + 1e6 * amp sin(2 pi f t) (amp in m), a_m = true a + N(0, sigma^2) per sample.
inline Trajectory make_trajectory(std::size_t n, double step_s, double delta_um, double y0_um, double v0_mps,
                                  double amp_m, double freq_hz, double sigma_mps2, std::uint64_t seed) {
  Trajectory t;
  t.step_s = step_s;
  t.delta_um = delta_um;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  const double w = 2 * 3.14159265358979323846 * freq_hz;
  for (std::size_t k = 0; k < n; ++k) {
    const double time = static_cast<double>(k) * step_s;
    const double y = y0_um + 1e6 * (v0_mps * time + amp_m * std::sin(w * time));
    const double v = v0_mps + amp_m * w * std::cos(w * time);
    const double a = -amp_m * w * w * std::sin(w * time);
    t.y_um.push_back(y);
    t.v_mps.push_back(v);
    t.a_m_mps2.push_back(a + sigma_mps2 * noise(rng));
    t.count.push_back(quantize_count(y, delta_um));
  }
  return t;
}

}  // namespace rkse::test
