#include "rkse/sim/faults.hpp"

#include <cmath>
#include <limits>

namespace rkse::sim {

FaultInjector::FaultInjector(const Scenario& s)
    : h_(s.loop.step_s),
      T_(s.loop.estimator_period_s),
      eps_(0.25 * s.loop.step_s),
      n_est_(steps_per(s.loop.estimator_period_s, s.loop.step_s, "loop.estimator_period_s")),
      rng_(s.seed, static_cast<std::uint32_t>(Stream::fault_timing)),
      jitter_on_(s.loop.estimator_jitter_s > 0),
      jitter_dist_(s.loop.estimator_jitter_distribution),
      jitter_steps_(std::llround(s.loop.estimator_jitter_s / s.loop.step_s)),
      jitter_sigma_steps_(s.loop.estimator_jitter_s / s.loop.step_s),
      // Jumped to its stream only when used (the jumps cost 1024 draws).
      jitter_gen_(jitter_on_ ? make_normal(s.seed, Stream::estimator_jitter) : common::NormalGenerator(s.seed)) {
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

std::int64_t uniform_offset(common::Xoshiro256ss& rng, std::int64_t j) noexcept {
  const auto span = static_cast<std::uint64_t>(2 * j + 1);
  const auto k = static_cast<std::int64_t>(static_cast<std::uint64_t>(rng.uniform() * static_cast<double>(span)));
  return (k > 2 * j ? 2 * j : k) - j;
}

std::int64_t FaultInjector::clock_jitter() noexcept {
  if (jitter_dist_ == JitterDistribution::uniform) return uniform_offset(jitter_gen_.engine(), jitter_steps_);
  double z = jitter_gen_.next();
  while (z > 4 || z < -4) z = jitter_gen_.next();  // truncated at +-4 sigma: validate() keeps 8 sigma below T
  return std::llround(z * jitter_sigma_steps_);
}

std::int64_t FaultInjector::estimator_tick(std::int64_t m, std::uint32_t& bits) noexcept {
  const std::int64_t nominal = m * n_est_;
  const double t = static_cast<double>(nominal) * h_;
  // The clock's jitter first and for every sample (also a dropped one), so that a fault never
  // changes which draw a sample gets; sample 0 starts the clock at t = 0.
  std::int64_t offset = jitter_on_ && m > 0 ? clock_jitter() : 0;
  for (Active& f : faults_) {
    if (!in_window(f, t)) continue;
    switch (f.p.kind) {
      case FaultKind::late_sample:
        offset += static_cast<std::int64_t>(std::llround(f.p.delay_s / h_));
        bits |= fault_bit(f.p.kind);
        break;
      case FaultKind::missing_samples: bits |= fault_bit(f.p.kind); return -1;
      case FaultKind::jitter:
        offset += uniform_offset(rng_, static_cast<std::int64_t>(std::llround(f.p.jitter_s / h_)));
        bits |= fault_bit(f.p.kind);
        break;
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
