#include "rkse/sim/faults.hpp"

#include <cmath>
#include <limits>

namespace rkse::sim {

FaultInjector::FaultInjector(const Scenario& s)
    : h_(s.loop.step_s),
      T_(s.loop.estimator_period_s),
      eps_(0.25 * s.loop.step_s),
      n_est_(steps_per(s.loop.estimator_period_s, s.loop.step_s, "loop.estimator_period_s")),
      rng_(s.seed, static_cast<std::uint32_t>(Stream::fault_timing)) {
  const double inf = std::numeric_limits<double>::infinity();
  for (const FaultParams& p : s.faults) {
    Active a;
    a.p = p;
    double d = p.duration_s;
    if (d == 0) {
      const bool one_sample = p.kind == FaultKind::encoder_glitch || p.kind == FaultKind::late_sample;  // else: to the end
      d = one_sample ? T_ : inf;
    }
    a.end_s = p.start_s + d;
    faults_.push_back(a);
  }
}

std::uint32_t FaultInjector::apply_sensors(double t, Count& count, double& a_m) noexcept {
  std::uint32_t bits = 0;
  for (Active& f : faults_) {
    if (!in_window(f, t)) continue;
    bool acted = true;
    switch (f.p.kind) {
      case FaultKind::encoder_glitch:
      case FaultKind::encoder_lost_counts: count += f.p.counts; break;
      case FaultKind::encoder_stuck:
        if (!f.captured) f.count = count;
        count = f.count;
        break;
      case FaultKind::accel_saturation:
        if (a_m > f.p.range_mps2) a_m = f.p.range_mps2;
        else if (a_m < -f.p.range_mps2) a_m = -f.p.range_mps2;
        break;
      case FaultKind::accel_stuck:
        if (!f.captured) f.a = a_m;
        a_m = f.a;
        break;
      case FaultKind::accel_zero: a_m = 0; break;
      case FaultKind::accel_nonfinite: {
        const double inf = std::numeric_limits<double>::infinity();
        const std::uint64_t k = f.n % 3;
        a_m = k == 0 ? std::numeric_limits<double>::quiet_NaN() : (k == 1 ? inf : -inf);
        break;
      }
      case FaultKind::accel_bias_step: a_m += f.p.bias_mps2; break;
      case FaultKind::accel_bias_drift: a_m += f.p.drift_mps2_per_s * (t - f.p.start_s); break;
      default: acted = false; break;
    }
    if (acted) {
      f.captured = true;
      ++f.n;
      bits |= fault_bit(f.p.kind);
    }
  }
  return bits;
}

std::int64_t FaultInjector::estimator_tick(std::int64_t m, std::uint32_t& bits) noexcept {
  const std::int64_t nominal = m * n_est_;
  const double t = static_cast<double>(nominal) * h_;
  std::int64_t offset = 0;
  for (Active& f : faults_) {
    if (!in_window(f, t)) continue;
    switch (f.p.kind) {
      case FaultKind::late_sample:
        offset += static_cast<std::int64_t>(std::llround(f.p.delay_s / h_));
        bits |= fault_bit(f.p.kind);
        break;
      case FaultKind::missing_samples: bits |= fault_bit(f.p.kind); return -1;
      case FaultKind::jitter: {
        const std::int64_t j = static_cast<std::int64_t>(std::llround(f.p.jitter_s / h_));
        // A uniform whole number in [-j, j]: the top 53 bits scaled, exact for any j < 2^52.
        const auto span = static_cast<std::uint64_t>(2 * j + 1);
        const auto k = static_cast<std::int64_t>(static_cast<std::uint64_t>(rng_.uniform() * static_cast<double>(span)));
        offset += (k > 2 * j ? 2 * j : k) - j;
        bits |= fault_bit(f.p.kind);
        break;
      }
      default: break;
    }
  }
  const std::int64_t tick = nominal + offset;
  return tick < 0 ? 0 : tick;
}

bool FaultInjector::capture_missed(double t) const noexcept {
  for (const Active& f : faults_)
    if (f.p.kind == FaultKind::edge_missed && in_window(f, t)) return true;
  return false;
}

}  // namespace rkse::sim
