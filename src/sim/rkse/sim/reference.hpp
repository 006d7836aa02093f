// References y_r (um) with their derivatives: sinusoid of eq. (35), step, and a rest-to-rest
// point-to-point move with limited velocity, acceleration and jerk (7-segment S-curve).
#pragma once
#include "rkse/sim/params.hpp"

namespace rkse::sim {

struct ReferenceSample {
  double y_um = 0;    // y_r
  double v_mps = 0;   // dy_r/dt / k_y
  double a_mps2 = 0;  // d2y_r/dt2 / k_y
};

/// Rest-to-rest jerk-limited move over `distance_m` (either sign): segments of jerk
/// +j, 0, -j, 0 (cruise), -j, 0, +j. Where v_max cannot be reached the peak velocity is lowered
/// (found by bisection) and where a_max cannot be reached the constant-acceleration segments vanish.
class SCurve {
 public:
  struct State {
    double p_m = 0, v_mps = 0, a_mps2 = 0, j_mps3 = 0;
  };
  SCurve() = default;
  SCurve(double distance_m, double max_velocity_mps, double max_acceleration_mps2, double max_jerk_mps3);
  State at(double t_s) const noexcept;
  double duration_s() const noexcept { return t_[7]; }
  double peak_velocity_mps() const noexcept { return peak_v_; }

 private:
  double t_[8] = {0, 0, 0, 0, 0, 0, 0, 0};  // segment boundaries, s
  double jerk_[7] = {0, 0, 0, 0, 0, 0, 0};
  State s_[8];                               // state at each boundary
  double distance_m_ = 0, peak_v_ = 0;
};

class Reference {
 public:
  explicit Reference(const ReferenceParams& p);
  ReferenceSample at(double t_s) const noexcept;
  const SCurve& move() const noexcept { return move_; }

 private:
  ReferenceParams p_;
  SCurve move_;
};

}  // namespace rkse::sim
