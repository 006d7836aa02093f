// Sensors and noise sources, stepped at the plant rate h_sim (docs/simulator.md).
//  - Encoder: eq. (3) through rkse::quantize_count (the project's one quantizer).
//  - Accelerometer (Section II.B): a_m = sat((1 + s) H(a) + b - n_a) with ADC quantisation;
//    H = sensor bandwidth (off, 1st order, 2nd-order Butterworth) discretised exactly (ZOH) at
//    h_sim, n_a = held white samples + optional coloured (first-order Gauss-Markov) component.
#pragma once
#include <cmath>
#include <cstdint>

#include "rkse/quantizer.hpp"
#include "rkse/sim/params.hpp"
#include "rkse/sim/random.hpp"

namespace rkse::sim {

class Encoder {
 public:
  explicit Encoder(const EncoderParams& p) noexcept : delta_um_(p.resolution_um) { remember(0); }
  /// eq. (3): quantize_count(y_um, Delta). The cell of the last reading is remembered, with its
  /// bounds computed as quantize_count computes them; while y stays inside it (nearly every
  /// 1 us step) the count is that cell's, without the division and floor. quantize_count returns
  /// the cell whose bounds hold y whenever its first guess is within one cell, which it is for
  /// |y / Delta| < 2^50, so the answer is the same; larger counts are not remembered.
  Count count(double y_um) noexcept {
    if (y_um >= lo_ && y_um < hi_) return cell_;
    const Count c = quantize_count(y_um, delta_um_);
    remember(c);
    return c;
  }
  double position_um(Count c) const noexcept { return count_to_position(c, delta_um_); }
  double resolution_um() const noexcept { return delta_um_; }

 private:
  void remember(Count c) noexcept {
    constexpr Count kExact = Count{1} << 50;  // c +- 0.5 exact, quantize_count's guess within one cell
    cell_ = c;
    lo_ = HUGE_VAL;  // an empty cell: every reading goes to quantize_count
    hi_ = -HUGE_VAL;
    if (c > -kExact && c < kExact) {
      lo_ = (static_cast<double>(c) - 0.5) * delta_um_;
      hi_ = (static_cast<double>(c) + 0.5) * delta_um_;
    }
  }

  double delta_um_;
  Count cell_ = 0;
  double lo_ = 0, hi_ = 0;  // [lo_, hi_): the readings of cell_
};

/// Independent N(0, sigma^2) samples drawn every `period_steps` plant steps and held between
/// draws. One-sided PSD below 1/(2 T_n): 2 sigma^2 T_n (exactly sigma^2 T_n (sinc f T_n)^2 * 2).
class HeldWhiteNoise {
 public:
  HeldWhiteNoise(double sigma, std::int64_t period_steps, common::NormalGenerator gen) noexcept
      : sigma_(sigma), period_(period_steps), gen_(gen) {}
  /// Value over the next plant step.
  double step() noexcept {
    if (countdown_ == 0) {
      value_ = sigma_ * gen_.next();
      countdown_ = period_;
    }
    --countdown_;
    return value_;
  }
  double value() const noexcept { return value_; }

 private:
  double sigma_;
  std::int64_t period_;
  std::int64_t countdown_ = 0;
  double value_ = 0;
  common::NormalGenerator gen_;
};

/// First-order Gauss-Markov process: white noise through 1/(1 + s/w_c), sampled exactly:
/// x(k+1) = alpha x(k) + sqrt(1 - alpha^2) std w(k), alpha = exp(-w_c h), stationary from t = 0.
/// Stationary std `std`; one-sided PSD 2 std^2 / (pi f_c) / (1 + (f/f_c)^2) (= S0 / (1 + (f/f_c)^2)
/// with S0 the input's one-sided PSD, std^2 = S0 pi f_c / 2).
class GaussMarkov {
 public:
  GaussMarkov(double std, double corner_hz, double h_s, common::NormalGenerator gen) noexcept
      : alpha_(std::exp(-kTwoPi * corner_hz * h_s)), drive_(std * std::sqrt(1 - alpha_ * alpha_)), gen_(gen) {
    x_ = std * gen_.next();
  }
  double step() noexcept {
    const double x = x_;
    x_ = alpha_ * x_ + drive_ * gen_.next();
    return x;
  }
  static double std_from_psd(double psd_one_sided, double corner_hz) noexcept {
    return std::sqrt(psd_one_sided * kPi * corner_hz / 2);
  }

 private:
  double alpha_, drive_;
  double x_ = 0;
  common::NormalGenerator gen_;
};

/// Sensor bandwidth H(s): order 0 (off, H = 1), 1: w_c / (s + w_c), 2: Butterworth
/// w_c^2 / (s^2 + sqrt(2) w_c s + w_c^2). Exact ZOH discretisation at h (input held per step).
class SensorFilter {
 public:
  SensorFilter() noexcept = default;
  SensorFilter(int order, double bandwidth_hz, double h_s) noexcept;
  /// Advance by one step with input u held over it; returns the output at the end of the step.
  double step(double u) noexcept {
    switch (order_) {
      case 1: x1_ = p00_ * x1_ + g0_ * u; return x1_;
      case 2: {
        const double x1 = p00_ * x1_ + p01_ * x2_ + g0_ * u;
        const double x2 = p10_ * x1_ + p11_ * x2_ + g1_ * u;
        x1_ = x1;
        x2_ = x2;
        return x1_;
      }
      default: x1_ = u; return u;
    }
  }
  double output() const noexcept { return x1_; }
  int order() const noexcept { return order_; }

 private:
  int order_ = 0;
  double p00_ = 1, p01_ = 0, p10_ = 0, p11_ = 1, g0_ = 0, g1_ = 0;
  double x1_ = 0, x2_ = 0;
};

class Accelerometer {
 public:
  /// step_s = h_sim; seed decides the noise (streams accel_white and accel_colored).
  Accelerometer(const AccelerometerParams& p, double step_s, std::uint64_t seed);

  /// Advance one plant step with the true (step-mean) acceleration a (m/s^2).
  void step(double a_mps2) noexcept {
    n_white_ = white_.step();
    if (colored_on_) n_colored_ = colored_.step();
    filter_.step(through_ ? a_mps2 - (n_white_ + n_colored_) : a_mps2);
  }
  /// Measured acceleration now: a_m = a - n_a through scale, bias, range and ADC.
  double output() const noexcept {
    double a = unclipped();
    if (a > range_) a = range_;
    else if (a < -range_) a = -range_;
    if (adc_ > 0) a = std::floor(a / adc_ + 0.5) * adc_;
    return a;
  }
  bool saturated() const noexcept {
    const double a = unclipped();
    return a > range_ || a < -range_;
  }
  /// Current noise n_a (m/s^2), white + coloured; a_m = ... - n_a (before the filter when
  /// noise_through_filter is set).
  double noise_mps2() const noexcept { return n_white_ + n_colored_; }
  double filtered_mps2() const noexcept { return filter_.output(); }

 private:
  double unclipped() const noexcept {
    return gain_ * filter_.output() + bias_ - (through_ ? 0.0 : n_white_ + n_colored_);
  }

  SensorFilter filter_;
  HeldWhiteNoise white_;
  GaussMarkov colored_;
  bool colored_on_, through_;
  double gain_, bias_, range_, adc_;  // gain_ = 1 + scale_factor_error
  double n_white_ = 0, n_colored_ = 0;
};

}  // namespace rkse::sim
