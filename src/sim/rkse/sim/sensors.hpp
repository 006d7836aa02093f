// Sensors and noise sources, stepped at the plant rate h_sim (docs/simulator.md).
//  - Encoder: eq. (3) through rkse::quantize_count (the project's one quantizer).
//  - Accelerometer (Section II.B): a_m = sat((1 + s) H(a) + b - n_a) with ADC quantisation;
//    H = sensor bandwidth (off, 1st order, 2nd-order Butterworth) discretised exactly (ZOH) at
//    h_sim, n_a = held white samples + optional coloured (first-order Gauss-Markov) component;
//    the bias b may wander as a random walk (bias instability).
#pragma once
#include <cmath>
#include <cstdint>
#include <vector>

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
    if (walk_on_) walk();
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
  /// Bias now (bias_mps2 plus the random walk so far).
  double bias_mps2() const noexcept { return bias_; }

 private:
  void walk() noexcept;  // out of line: keeps the common step's loop free of a third normal draw
  double unclipped() const noexcept {
    return gain_ * filter_.output() + bias_ - (through_ ? 0.0 : n_white_ + n_colored_);
  }

  SensorFilter filter_;
  HeldWhiteNoise white_;
  GaussMarkov colored_;
  common::NormalGenerator walk_;
  bool colored_on_, through_, walk_on_;
  double gain_, bias_, range_, adc_;  // gain_ = 1 + scale_factor_error
  double walk_step_;                  // K sqrt(h_sim)
  double n_white_ = 0, n_colored_ = 0;
};

/// The output register of a digital accelerometer (accelerometer.output_rate_hz, latency_s):
/// conversion j of the output is taken at step n_j = ceil(j q) (q = 1 / (ODR h) steps, 1 when
/// ODR = 0) and becomes readable at n_j + L (L = latency / h); a read returns the latest readable
/// conversion, so the loop sees each value until the next one (sample-and-hold), and 0 (the
/// register's reset value) before the first.
class OutputRegister {
 public:
  struct Reading {
    double a_mps2 = 0;
    bool saturated = false;
  };
  /// `p` must have passed validate() with loop.step_s = step_s.
  OutputRegister(const AccelerometerParams& p, double step_s);
  /// An output rate or a latency: the loop reads through the register (else the sensor directly).
  static bool used(const AccelerometerParams& p) noexcept { return p.output_rate_hz > 0 || p.latency_s > 0; }
  bool active() const noexcept { return active_; }
  /// The sensor after n plant steps: converted if conversion j falls due at step n.
  void sample(std::int64_t n, const Accelerometer& a) noexcept {
    if (n >= next_) convert(n, a);
  }
  /// The register after n plant steps.
  const Reading& read(std::int64_t n) noexcept {
    advance(n);
    return now_;
  }

 private:
  struct Pending {
    std::int64_t ready;
    Reading r;
  };
  void convert(std::int64_t n, const Accelerometer& a) noexcept;  // out of line: once per conversion
  void advance(std::int64_t n) noexcept {
    for (; size_ > 0 && ring_[head_].ready <= n; --size_) {
      now_ = ring_[head_].r;
      head_ = (head_ + 1) % ring_.size();
    }
  }
  // ceil(j q), with q an integer when it is one to 1e-9 and a margin of 1e-6 steps below an integer
  // against the rounding of j q.
  std::int64_t conversion_step(std::int64_t j) const noexcept {
    return static_cast<std::int64_t>(std::ceil(static_cast<double>(j) * q_ - (integral_ ? 0.0 : 1e-6)));
  }

  bool active_, integral_;
  double q_;
  std::int64_t latency_;
  std::vector<Pending> ring_;
  std::size_t head_ = 0, size_ = 0;
  std::int64_t j_ = 0, next_ = 0;
  Reading now_;
};

}  // namespace rkse::sim
