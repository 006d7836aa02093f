#include "rkse/sim/reference.hpp"

#include <cmath>

namespace rkse::sim {
namespace {

struct AccelPhase {
  double tj, ta;  // jerk segment and constant-acceleration segment durations
};

// Reaching velocity V from rest with limits a, j.
AccelPhase accel_phase(double V, double a, double j) {
  if (V * j >= a * a) return {a / j, V / a - a / j};
  return {std::sqrt(V / j), 0.0};
}
// Distance covered while accelerating to V (symmetric profile: mean velocity V/2).
double accel_distance(double V, double a, double j) {
  const AccelPhase ph = accel_phase(V, a, j);
  return V * (2 * ph.tj + ph.ta) / 2;
}

}  // namespace

SCurve::SCurve(double distance_m, double vmax, double amax, double jmax) : distance_m_(distance_m) {
  const double D = std::fabs(distance_m);
  if (!(D > 0)) return;
  double V = vmax;
  if (2 * accel_distance(V, amax, jmax) > D) {
    double lo = 0, hi = vmax;
    for (int i = 0; i < 200 && hi - lo > 1e-15 * vmax; ++i) {
      const double mid = 0.5 * (lo + hi);
      (2 * accel_distance(mid, amax, jmax) > D ? hi : lo) = mid;
    }
    V = lo;
  }
  peak_v_ = V;
  const AccelPhase ph = accel_phase(V, amax, jmax);
  double tc = (D - 2 * accel_distance(V, amax, jmax)) / V;
  if (tc < 0) tc = 0;
  const double dur[7] = {ph.tj, ph.ta, ph.tj, tc, ph.tj, ph.ta, ph.tj};
  const double sgn = distance_m > 0 ? 1.0 : -1.0;
  const double jk[7] = {jmax, 0, -jmax, 0, -jmax, 0, jmax};
  t_[0] = 0;
  s_[0] = State{};
  for (int i = 0; i < 7; ++i) {
    jerk_[i] = sgn * jk[i];
    t_[i + 1] = t_[i] + dur[i];
    const double h = dur[i];
    const State& a = s_[i];
    State& b = s_[i + 1];
    b.p_m = a.p_m + a.v_mps * h + a.a_mps2 * h * h / 2 + jerk_[i] * h * h * h / 6;
    b.v_mps = a.v_mps + a.a_mps2 * h + jerk_[i] * h * h / 2;
    b.a_mps2 = a.a_mps2 + jerk_[i] * h;
  }
}

SCurve::State SCurve::at(double t) const noexcept {
  if (!(t > 0)) return State{};
  if (t >= t_[7]) return State{distance_m_, 0, 0, 0};  // at rest on the target, exactly
  int i = 0;
  while (i < 6 && t >= t_[i + 1]) ++i;
  const double h = t - t_[i];
  const State& a = s_[i];
  const double j = jerk_[i];
  return State{a.p_m + a.v_mps * h + a.a_mps2 * h * h / 2 + j * h * h * h / 6,
               a.v_mps + a.a_mps2 * h + j * h * h / 2, a.a_mps2 + j * h, j};
}

Reference::Reference(const ReferenceParams& p) : p_(p) {
  if (p.kind == ReferenceKind::point_to_point)
    move_ = SCurve((p.target_um - p.offset_um) * 1e-6, p.max_velocity_mps, p.max_acceleration_mps2, p.max_jerk_mps3);
}

ReferenceSample Reference::at(double t) const noexcept {
  ReferenceSample r;
  r.y_um = p_.offset_um;
  switch (p_.kind) {
    case ReferenceKind::sinusoid: {  // eq. (35): y_r = r sin(2 pi f0 t)
      const double w = kTwoPi * p_.frequency_hz;
      const double ph = w * t + p_.phase_rad;
      const double s = std::sin(ph), c = std::cos(ph);
      r.y_um += p_.amplitude_um * s;
      r.v_mps = p_.amplitude_um * 1e-6 * w * c;
      r.a_mps2 = -p_.amplitude_um * 1e-6 * w * w * s;
      if (p_.amplitude2_um != 0) {
        const double w2 = kTwoPi * p_.frequency2_hz;
        const double ph2 = w2 * t + p_.phase2_rad;
        const double s2 = std::sin(ph2);
        r.y_um += p_.amplitude2_um * s2;
        r.v_mps += p_.amplitude2_um * 1e-6 * w2 * std::cos(ph2);
        r.a_mps2 -= p_.amplitude2_um * 1e-6 * w2 * w2 * s2;
      }
      break;
    }
    case ReferenceKind::step:
      if (t >= p_.start_time_s) r.y_um += p_.step_um;
      break;
    case ReferenceKind::point_to_point: {
      double tau = t - p_.start_time_s;
      double sign = 1, base_m = 0;
      if (p_.reciprocate && tau > 0) {
        // Legs of duration + dwell: even legs go out, odd legs come back from the target.
        const double leg = move_.duration_s() + p_.dwell_s;
        const double n = std::floor(tau / leg);
        tau -= n * leg;
        if (std::fmod(n, 2.0) != 0) {
          sign = -1;
          base_m = (p_.target_um - p_.offset_um) * 1e-6;
        }
      }
      const SCurve::State s = move_.at(tau);
      r.y_um += (base_m + sign * s.p_m) * 1e6;
      r.v_mps = sign * s.v_mps;
      r.a_mps2 = sign * s.a_mps2;
      break;
    }
    case ReferenceKind::none: break;
  }
  return r;
}

}  // namespace rkse::sim
