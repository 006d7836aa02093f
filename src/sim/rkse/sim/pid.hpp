// The simulator's reference controller: a PID on the true position (Section V.C: "a simple PID
// controller with the actual position as feedback"), discrete at T_s.
//
// Gains by pole placement on the nominal plant k_f / (M s^2) (metres): a triple closed-loop pole
// at -w, w = 2 pi bandwidth_hz: (s + w)^3 = s^3 + (k_f/M)(K_d s^2 + K_p s + K_i) gives
// K_p = 3 M w^2 / k_f, K_i = M w^3 / k_f, K_d = 3 M w / k_f. The derivative is filtered,
// K_d w_d s / (s + w_d), backward Euler; the integral is forward rectangular; optional
// acceleration feed-forward M a_r / k_f.
#pragma once
#include "rkse/sim/params.hpp"

namespace rkse::sim {

class Pid {
 public:
  Pid(const ControllerParams& c, const PlantParams& nominal, double period_s) noexcept
      : T_(period_s), ff_(c.acceleration_feedforward), m_over_kf_(nominal.mass_kg / nominal.force_constant_n_per_v) {
    const double w = kTwoPi * c.bandwidth_hz;
    kp_ = 3 * m_over_kf_ * w * w;
    ki_ = m_over_kf_ * w * w * w;
    kd_ = 3 * m_over_kf_ * w;
    wd_ = kTwoPi * c.derivative_filter_hz;
  }
  void reset() noexcept {
    integral_ = 0;
    deriv_ = 0;
    first_ = true;
  }
  /// u (V) from the reference and the measured position (um) and the reference acceleration.
  double update(double y_ref_um, double y_um, double a_ref_mps2) noexcept {
    const double e = (y_ref_um - y_um) * 1e-6;
    if (first_) {
      e_prev_ = e;
      first_ = false;
    }
    integral_ += ki_ * T_ * e;
    deriv_ = (deriv_ + kd_ * wd_ * (e - e_prev_)) / (1 + wd_ * T_);
    e_prev_ = e;
    return kp_ * e + integral_ + deriv_ + (ff_ ? m_over_kf_ * a_ref_mps2 : 0.0);
  }
  double kp() const noexcept { return kp_; }
  double ki() const noexcept { return ki_; }
  double kd() const noexcept { return kd_; }

 private:
  double T_;
  bool ff_;
  double m_over_kf_;
  double kp_ = 0, ki_ = 0, kd_ = 0, wd_ = 0;
  double integral_ = 0, deriv_ = 0, e_prev_ = 0;
  bool first_ = true;
};

}  // namespace rkse::sim
