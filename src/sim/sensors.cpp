#include "rkse/sim/sensors.hpp"

#include "rkse/detail/expm_zoh.hpp"

namespace rkse::sim {

SensorFilter::SensorFilter(int order, double bandwidth_hz, double h_s) noexcept : order_(order) {
  const double w = kTwoPi * bandwidth_hz;
  if (order_ == 1) {
    p00_ = std::exp(-w * h_s);  // exact ZOH of dx/dt = w (u - x)
    g0_ = 1 - p00_;
  } else if (order_ == 2) {
    // Balanced coordinates z = (x1, x2 / w): A_z = w [[0, 1], [-1, -sqrt 2]], B_z = [0; w].
    // One discretisation routine for the project: the core's 3x3 augmented expm (ZOH).
    const double wh = w * h_s;
    const detail::Mat3<double> a{{{0, wh, 0}, {-wh, -std::sqrt(2.0) * wh, wh}, {0, 0, 0}}};
    const detail::Mat3<double> e = detail::expm3(a);
    p00_ = e.m[0][0];
    p01_ = e.m[0][1] / w;
    p10_ = e.m[1][0] * w;
    p11_ = e.m[1][1];
    g0_ = e.m[0][2];
    g1_ = e.m[1][2] * w;
  } else {
    order_ = 0;
  }
}

Accelerometer::Accelerometer(const AccelerometerParams& p, double step_s, std::uint64_t seed)
    : filter_(p.filter_order, p.bandwidth_hz, step_s),
      white_(std::sqrt(p.white_variance_mps2sq()),
             steps_per(p.noise_period_s, step_s, "accelerometer.noise_period_s"),
             make_normal(seed, Stream::accel_white)),
      colored_(GaussMarkov::std_from_psd(p.colored_psd_mps2sq_per_hz, p.colored_corner_hz), p.colored_corner_hz,
               step_s, make_normal(seed, Stream::accel_colored)),
      // The walk's stream is only jumped to when it is used (the jumps cost 1280 draws).
      walk_(p.bias_walk_mps2_per_sqrt_s > 0 ? make_normal(seed, Stream::accel_bias_walk) : common::NormalGenerator(seed)),
      colored_on_(p.colored_psd_mps2sq_per_hz > 0),
      through_(p.noise_through_filter && p.filter_order > 0),
      walk_on_(p.bias_walk_mps2_per_sqrt_s > 0),
      gain_(1 + p.scale_factor_error),
      bias_(p.bias_mps2),
      range_(p.range_mps2),
      adc_(p.adc_resolution_mps2),
      walk_step_(p.bias_walk_mps2_per_sqrt_s * std::sqrt(step_s)) {}

void Accelerometer::walk() noexcept {
  bias_ += walk_step_ * walk_.next();  // N(0, K^2 h) a step: Var b(t) = K^2 t exactly
}

void OutputRegister::convert(std::int64_t n, const Accelerometer& a) noexcept {
  advance(n);  // what is readable now supersedes what came before it: at most L / q + 1 wait
  ring_[(head_ + size_) % ring_.size()] = {n + latency_, {a.output(), a.saturated()}};
  ++size_;
  next_ = conversion_step(++j_);
}

OutputRegister::OutputRegister(const AccelerometerParams& p, double step_s)
    : active_(used(p)),
      integral_(true),
      q_(p.output_rate_hz > 0 ? 1 / (p.output_rate_hz * step_s) : 1.0),
      latency_(std::llround(p.latency_s / step_s)) {
  const double r = std::round(q_);
  if (std::fabs(q_ - r) <= 1e-9 * q_) q_ = r;  // 20 kHz at 1 us: 50 steps, not 49.999...
  else integral_ = false;
  // Conversions waiting for their latency are at least floor(q) >= 1 steps apart.
  const auto spacing = static_cast<std::int64_t>(std::floor(q_));
  ring_.resize(static_cast<std::size_t>(latency_ / (spacing > 1 ? spacing : 1) + 2));
}

}  // namespace rkse::sim
