#include "rkse/sim/compliance.hpp"

#include <cmath>

#include "rkse/detail/expm_zoh.hpp"

namespace rkse::sim {

Compliance::Compliance(const ComplianceParams& p, double total_mass_kg, double h_s) noexcept
    : enabled_(p.enabled),
      reacts_(p.enabled && p.mass_ratio > 0),
      w2_(0),
      c_(0),
      m2_(p.mass_ratio * total_mass_kg / (1 + p.mass_ratio)),
      h_(h_s),
      hh_(0.5 * h_s) {
  const double w = kTwoPi * p.frequency_hz;
  w2_ = w * w;
  c_ = 2 * p.damping_ratio * w;
  // Balanced coordinates (w z, z') and input a1 / w: A = w [[0, 1], [-1, -2 zeta]], B = [0; -w].
  // The core's 3x3 augmented expm (ZOH), as the sensor filter.
  const double wh = w * h_s;
  const detail::Mat3<double> a{{{0, wh, 0}, {-wh, -2 * p.damping_ratio * wh, -wh}, {0, 0, 0}}};
  const detail::Mat3<double> e = detail::expm3(a);
  p00_ = e.m[0][0];
  p01_ = e.m[0][1] / w;
  g0_ = e.m[0][2] / w2_;
  p10_ = e.m[1][0] * w;
  p11_ = e.m[1][1];
  g1_ = e.m[1][2] / w;
}

double step_bodies(Plant& plant, Compliance& c, double f_ext_n, double h) noexcept {
  plant.step(c.reacts() ? f_ext_n + c.reaction_mid_n(plant.mean_a_mps2()) : f_ext_n, h);
  return c.enabled() ? c.step(plant.mean_a_mps2()) : plant.mean_a_mps2();
}

void step_bodies_and_sensor(Plant& plant, Compliance& c, Accelerometer& accel, OutputRegister& reg, double f_ext_n,
                            double h, std::int64_t n) noexcept {
  accel.step(step_bodies(plant, c, f_ext_n, h));
  if (reg.active()) reg.sample(n, accel);
}

PlantParams Compliance::body1(const PlantParams& plant, const ComplianceParams& p) noexcept {
  PlantParams b = plant;
  b.mass_kg = plant.effective_mass_kg() / (1 + p.mass_ratio);
  b.payload_kg = 0;
  return b;
}

}  // namespace rkse::sim
