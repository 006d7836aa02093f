// Linear-motor stage of Fig. 2 with the friction of eq. (1) and a Karnopp stick-slip model,
// integrated by classical RK4 at a fixed step (docs/simulator.md).
//
//   dy/dt = v,   (M + m_p) dv/dt = F_ext - Delta_f(y) - g(v),   F_ext = k_f sat(u) - d
//   g(v)  = k_vf v + sgn(v) (k_cf + k_sf exp(-|v|/sigma))                       eq. (1)
//
// sgn(0) follows Karnopp: with |v| < stick_band the stage is at rest; it stays at rest (v = 0,
// friction balancing the applied force exactly) while |F_ext - Delta_f| <= k_cf + k_sf, and breaks
// away in the direction of the applied force otherwise. Within one step the friction branch
// (the sign) is fixed; if the velocity changes sign inside a step, the step is cut at the zero
// crossing (found by interpolation and integrated to by RK4), v is set to 0 exactly and the rest
// of the step starts from rest: the integrator never integrates across a stick event.
#pragma once
#include <cmath>

#include "rkse/sim/params.hpp"

namespace rkse::sim {

class Plant {
 public:
  Plant(const PlantParams& plant, const FrictionParams& friction) noexcept
      : friction_on_(friction.enabled),
        ripple_on_(friction.enabled && friction.ripple_amplitude_n != 0),
        inv_mass_(1.0 / plant.effective_mass_kg()),
        k_f_(plant.force_constant_n_per_v),
        u_max_(plant.amplifier_limit_v),
        k_vf_(friction.viscous_n_s_per_m),
        k_cf_(friction.coulomb_n),
        k_sf_(friction.static_n),
        inv_sigma_(1.0 / friction.stribeck_velocity_mps),
        band_(friction.stick_band_mps),
        breakaway_(friction.breakaway_n()),
        ripple_a_(friction.ripple_amplitude_n),
        ripple_k_(kTwoPi / friction.ripple_period_m),
        ripple_phase_(friction.ripple_phase_rad),
        kv_(k_vf_ * inv_mass_),
        csf_(k_sf_ * inv_mass_) {
    reset(plant.initial_position_um * 1e-6, plant.initial_velocity_mps);
  }

  void reset(double y_m, double v_mps) noexcept {
    y_ = y_m;
    v_ = v_mps;
    mean_a_ = 0;
    e_sgn_ = 0;
    stuck_ = friction_on_ && std::fabs(v_) < band_;
    if (stuck_) v_ = 0;
  }

  /// Amplifier output force k_f sat(u), N, and whether u was clipped.
  double amplifier_force_n(double u_v, bool* saturated = nullptr) const noexcept {
    double u = u_v;
    bool sat = false;
    if (u > u_max_) u = u_max_, sat = true;
    else if (u < -u_max_) u = -u_max_, sat = true;
    if (saturated) *saturated = sat;
    return k_f_ * u;
  }

  /// Advance by h (s) with the external force F_ext = k_f sat(u) - d held over the step.
  void step(double f_ext_n, double h) noexcept {
    const double v0 = v_;
    if (!friction_on_) {
      double y1;
      const double v1 = rk4(y_, v_, f_ext_n, 0, h, 1.0, y1).v1;
      y_ = y1;
      v_ = v1;
      mean_a_ = (v1 - v0) / h;
      return;
    }
    int sgn;
    if (std::fabs(v_) < band_) {
      const double fa = f_ext_n - ripple(y_);
      if (std::fabs(fa) <= breakaway_) {  // stick: static friction balances the applied force
        v_ = 0;
        e_sgn_ = 0;
        stuck_ = true;
        mean_a_ = 0;
        return;
      }
      sgn = fa > 0 ? 1 : -1;  // breakaway in the direction of the applied force
    } else {
      sgn = v_ > 0 ? 1 : -1;
    }
    stuck_ = false;
    // exp(-sgn v / sigma) is carried from step to step (updated by the same Taylor factor the
    // stages use) and recomputed with std::exp on a branch change and every 64 steps, which keeps
    // std::exp's latency off the step-to-step dependency chain; drift < 64 ulp between refreshes.
    double e0;
    if (e_sgn_ == sgn && e_age_ < 64) {
      e0 = e_cache_;
      ++e_age_;
    } else {
      e0 = std::exp(-sgn * v_ * inv_sigma_);
      e_sgn_ = sgn;
      e_age_ = 0;
    }
    double y1;
    const Rk4 r = rk4(y_, v_, f_ext_n, sgn, h, e0, y1);
    double v1 = r.v1;
    e_cache_ = r.e1;
    if (v1 * sgn < 0) {
      e_sgn_ = 0;
      // Velocity reversal inside the step: land on v = 0 at the crossing, then decide stick/slip.
      double theta = (v0 * sgn > 0) ? v0 / (v0 - v1) : 0.0;
      theta = theta < 0 ? 0 : (theta > 1 ? 1 : theta);
      double ym = y_;
      if (theta > 0) rk4(y_, v_, f_ext_n, sgn, theta * h, e0, ym);  // to the crossing: y only, v = 0 there
      y_ = ym;
      v_ = 0;
      const double rest = h - theta * h;
      const double fa = f_ext_n - ripple(y_);
      if (std::fabs(fa) <= breakaway_ || rest <= 0) {
        stuck_ = std::fabs(fa) <= breakaway_;
        mean_a_ = -v0 / h;
        return;
      }
      const int sgn2 = fa > 0 ? 1 : -1;
      v1 = rk4(y_, 0.0, f_ext_n, sgn2, rest, 1.0, y1).v1;
      if (v1 * sgn2 < 0) v1 = 0;  // cannot reverse twice within one step; guard against roundoff
    }
    y_ = y1;
    v_ = v1;
    mean_a_ = (v1 - v0) / h;
  }

  /// Friction force g(v) of eq. (1) on the branch sgn (+1/-1), without Delta_f. sgn = 0: none.
  double friction_n(double v, int sgn) const noexcept {
    if (sgn == 0) return 0;
    return k_vf_ * v + sgn * (k_cf_ + k_sf_ * std::exp(-sgn * v * inv_sigma_));
  }

  /// Instantaneous acceleration (m/s^2) at the current state under F_ext.
  double acceleration_mps2(double f_ext_n) const noexcept {
    if (!friction_on_) return f_ext_n * inv_mass_;
    const double fa = f_ext_n - ripple(y_);
    int sgn;
    if (std::fabs(v_) < band_) {
      if (std::fabs(fa) <= breakaway_) return 0;
      sgn = fa > 0 ? 1 : -1;
    } else {
      sgn = v_ > 0 ? 1 : -1;
    }
    return (fa - friction_n(v_, sgn)) * inv_mass_;
  }

  double y_m() const noexcept { return y_; }
  double y_um() const noexcept { return y_ * 1e6; }
  double v_mps() const noexcept { return v_; }
  /// Mean acceleration over the last step, (v(t+h) - v(t)) / h: the input the accelerometer's
  /// filter sees held over that step.
  double mean_a_mps2() const noexcept { return mean_a_; }
  bool stuck() const noexcept { return stuck_; }

 private:
  double ripple(double y) const noexcept {
    return ripple_on_ ? ripple_a_ * std::sin(ripple_k_ * y + ripple_phase_) : 0.0;
  }

  // RK4 over h on the friction branch sgn (0 = frictionless). The Stribeck term is evaluated as
  // c exp(-x), c = s k_sf exp(-s v0 / sigma) (one std::exp per step), x = s (v - v0) / sigma, with
  // exp(-x) by its Taylor polynomial in Estrin form: degree 2 when |x| < 2e-5 over the step
  // (truncation < x^3/6 < 1.4e-15 of the k_sf term), degree 3 when |x| < 1e-3
  // (< x^4/24 < 4.2e-14 of the k_sf term, i.e. < 1.4e-13 N), degree 6 when
  // |x| < 1e-2 (< x^7/5040 < 2e-18), std::exp beyond. The bound on |x| comes from the first
  // stage: every stage's velocity lies within h |k_i| of v0 and the k_i differ from k1 by a
  // relative O(h (k_vf + k_sf/sigma) / M) < 1e-3 for h <= 1e-5 s, so 1.5 |k1| h / sigma bounds |x|.
  // e0 = exp(-sgn v0 / sigma); returns v1 and exp(-sgn v1 / sigma), y1 through the reference.
  // v1 and e1 are on the step-to-step dependency chain: returned in registers, not through memory.
  struct Rk4 {
    double v1, e1;
  };
  Rk4 rk4(double y0, double v0, double f_ext, int sgn, double h, double e0, double& y1) const noexcept {
    return ripple_on_ ? rk4<true>(y0, v0, f_ext, sgn, h, e0, y1) : rk4<false>(y0, v0, f_ext, sgn, h, e0, y1);
  }
  // One copy with the ripple Delta_f(y) and one without, so that the common case carries no test
  // of it and no stage positions for it.
  template <bool Ripple>
  Rk4 rk4(double y0, double v0, double f_ext, int sgn, double h, double e0, double& y1) const noexcept {
    if (sgn == 0) {  // frictionless (Delta_f belongs to friction and is off too): exact
      const double a = f_ext * inv_mass_;
      y1 = y0 + h * v0 + 0.5 * h * h * a;
      return {v0 + h * a, 1.0};
    }
    const double s = static_cast<double>(sgn);
    const double ks = s * inv_sigma_;
    const double base = (f_ext - s * k_cf_) * inv_mass_;  // constant part of the acceleration
    const double kv = kv_;
    const double c = s * csf_ * e0;  // = s k_sf / M e0: s csf_ is s * k_sf_ * inv_mass_ to the bit
    const double k1v = (Ripple ? base - ripple(y0) * inv_mass_ : base) - kv * v0 - c;
    const double xmax = 1.5 * std::fabs(k1v) * h * inv_sigma_;
    const double hh = 0.5 * h;
    const double k1y = v0;
    const double b0 = base - kv * v0;
    double k2y, k3y, k4y, k2v, k3v, k4v, v1, e1;
    // Stages in terms of the velocity change dv = v - v0 (x = dv s / sigma), which keeps the
    // step-to-step dependency chain short.
    // expneg(dv) = exp(-x) for x = dv ks, by the polynomial chosen below.
    auto stages = [&](auto expneg) {
      auto acc = [&](double y, double dv) {
        const double b = Ripple ? b0 - ripple(y) * inv_mass_ : b0;
        return (b - kv * dv) - c * expneg(dv);
      };
      const double dv2 = hh * k1v;
      k2y = v0 + dv2;
      k2v = acc(y0 + hh * k1y, dv2);
      const double dv3 = hh * k2v;
      k3y = v0 + dv3;
      k3v = acc(y0 + hh * k2y, dv3);
      const double dv4 = h * k3v;
      k4y = v0 + dv4;
      k4v = acc(y0 + h * k3y, dv4);
      const double dv = h * (1.0 / 6) * ((k1v + k4v) + 2 * (k2v + k3v));
      v1 = v0 + dv;
      e1 = e0 * expneg(dv);
    };
    if (xmax < 2e-5) {
      // (1 - x) + (0.5 x) x with 0.5 x formed as dv (0.5 ks), beside x = dv ks instead of after
      // it: one multiplication less on the step-to-step dependency chain, and the same number,
      // since halving is exact and commutes with rounding unless dv ks is subnormal (|dv| below
      // 2^-1022 sigma, not a velocity change of a step; 0 gives 0 both ways).
      const double hks = 0.5 * ks;
      stages([ks, hks](double dv) {
        const double x = dv * ks, half_x = dv * hks;
        return (1 - x) + half_x * x;
      });
    } else if (xmax < 1e-3) {
      stages([ks](double dv) {
        const double x = dv * ks;
        const double x2 = x * x;
        return (1 - x) + x2 * (0.5 - x * (1.0 / 6));
      });
    } else if (xmax < 1e-2) {
      stages([ks](double dv) {
        const double x = dv * ks;
        const double x2 = x * x;
        const double x4 = x2 * x2;
        return ((1 - x) + x2 * (0.5 - x * (1.0 / 6))) + x4 * ((1.0 / 24 - x * (1.0 / 120)) + x2 * (1.0 / 720));
      });
    } else {
      stages([ks](double dv) { return std::exp(-(dv * ks)); });
      e1 = std::exp(-ks * v1);
    }
    y1 = y0 + h * (1.0 / 6) * (k1y + 2 * k2y + 2 * k3y + k4y);
    return {v1, e1};
  }

  bool friction_on_, ripple_on_;
  double inv_mass_, k_f_, u_max_;
  double k_vf_, k_cf_, k_sf_, inv_sigma_, band_, breakaway_;
  double ripple_a_, ripple_k_, ripple_phase_;
  double kv_, csf_;  // k_vf / M and k_sf / M (as k_vf_ * inv_mass_, k_sf_ * inv_mass_)
  double y_ = 0, v_ = 0, mean_a_ = 0;
  bool stuck_ = false;
  int e_sgn_ = 0, e_age_ = 0;  // branch and age of e_cache_ = exp(-e_sgn_ v_ / sigma)
  double e_cache_ = 1;
};

}  // namespace rkse::sim
