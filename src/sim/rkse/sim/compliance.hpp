// Compliance between the encoder's body and the accelerometer's body (docs/simulator.md
// "Compliance"): a two-mass model. Body 1 (motor/slide: the force, the friction, the encoder) is
// the Plant; body 2 (where the accelerometer is mounted) hangs on it by a spring-damper. In the
// coordinate z = x2 - x1 (base excitation, exact for any motion of body 1):
//
//   z'' = -2 zeta w z' - w^2 z - a1,   a2 = a1 + z'',   w = 2 pi frequency_hz
//
// so a2 / a1 = (w^2 + 2 zeta w s) / (s^2 + 2 zeta w s + w^2). With mass_ratio mu = m2 / m1 > 0 the
// spring's reaction F_s = m2 (w^2 z + 2 zeta w z') acts on body 1, m1 = (M + m_p) / (1 + mu): the
// force then sees an anti-resonance at w and a resonance at w sqrt(1 + mu).
//
// Integration at the plant step h: body 1 is the Plant's RK4 with F_s held at its value at the
// middle of the step (predicted by an explicit half step), then z, z' advance by the exact ZOH
// solution with a1 held at body 1's step-mean acceleration (as the sensor filter takes its input);
// the accelerometer's input is body 2's step-mean acceleration a1 + (z'(t+h) - z'(t)) / h. Second
// order in h for the coupling (tests/sim/test_compliance.cpp: against the exact solution of the
// linear two-mass system, the error falls 4x when h halves).
#pragma once
#include <cstdint>

#include "rkse/sim/params.hpp"
#include "rkse/sim/plant.hpp"
#include "rkse/sim/sensors.hpp"

namespace rkse::sim {

class Compliance {
 public:
  /// total_mass_kg = M + m_p (split into m1 + m2 by the mass ratio); h_s = the plant step.
  Compliance(const ComplianceParams& p, double total_mass_kg, double h_s) noexcept;

  /// Body 1's parameters: the plant with its mass m1 = (M + m_p) / (1 + mu) (all of it at mu = 0).
  static PlantParams body1(const PlantParams& plant, const ComplianceParams& p) noexcept;

  /// compliance.enabled: body 2 exists (otherwise the accelerometer rides on body 1).
  bool enabled() const noexcept { return enabled_; }
  /// Whether the spring's reaction acts on body 1 (enabled, mass_ratio > 0).
  bool reacts() const noexcept { return reacts_; }
  /// The spring-damper's force on body 1 now, N.
  double reaction_n() const noexcept { return m2_ * (w2_ * z_ + c_ * r_); }
  /// The same predicted at the middle of the next step by an explicit half step from now, with
  /// body 1's acceleration a1 (its last step mean: an O(h) error there is O(h^2) here).
  double reaction_mid_n(double a1_mps2) const noexcept {
    const double zm = z_ + hh_ * r_;
    const double rm = r_ + hh_ * (-(c_ * r_) - w2_ * z_ - a1_mps2);
    return m2_ * (w2_ * zm + c_ * rm);
  }
  /// One step with body 1's step-mean acceleration a1 held; returns body 2's step-mean acceleration.
  double step(double a1_mps2) noexcept {
    const double z1 = p00_ * z_ + p01_ * r_ + g0_ * a1_mps2;
    const double r1 = p10_ * z_ + p11_ * r_ + g1_ * a1_mps2;
    const double a2 = a1_mps2 + (r1 - r_) / h_;  // v2 = v1 + z': its change over the step
    z_ = z1;
    r_ = r1;
    return a2;
  }
  double z_m() const noexcept { return z_; }       // x2 - x1
  double dz_mps() const noexcept { return r_; }    // v2 - v1

 private:
  bool enabled_, reacts_;
  double w2_, c_, m2_, h_, hh_;  // w^2, 2 zeta w, m2, h, h / 2
  double p00_ = 1, p01_ = 0, p10_ = 0, p11_ = 1, g0_ = 0, g1_ = 0;
  double z_ = 0, r_ = 0;
};

/// One plant step under the external force f_ext_n (k_f sat(u) - d) on body 1: body 1 with the
/// spring's reaction (when it reacts), then body 2 (when enabled). Returns the accelerometer's
/// input: body 2's step-mean acceleration, or body 1's without compliance. Out of line (in its own
/// translation unit), so that the simulator's plain loop keeps the one inlined Plant::step.
double step_bodies(Plant& plant, Compliance& c, double f_ext_n, double h) noexcept;

/// The simulator's plant step with compliance or an accelerometer output register: step_bodies,
/// the accelerometer on its input, and the register's conversion of it after the step (n: the
/// steps taken then). Out of line for the same reason.
void step_bodies_and_sensor(Plant& plant, Compliance& c, Accelerometer& accel, OutputRegister& reg, double f_ext_n,
                            double h, std::int64_t n) noexcept;

}  // namespace rkse::sim
