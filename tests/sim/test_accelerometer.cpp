// Accelerometer: measured noise PSD (Welch) against the configured density, the sensor filter
// against its transfer function, the output chain (sign convention, scale, bias, range, ADC), the
// bias random walk against its variance, and the encoder against quantize_count.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <vector>

#include "rkse/sim/sensors.hpp"

using namespace rkse::sim;

namespace {

constexpr double kH = 1e-6;

void fft(std::vector<std::complex<double>>& a) {
  const std::size_t n = a.size();
  for (std::size_t i = 1, j = 0; i < n; ++i) {
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(a[i], a[j]);
  }
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const double ang = -kTwoPi / static_cast<double>(len);
    const std::complex<double> wl(std::cos(ang), std::sin(ang));
    for (std::size_t i = 0; i < n; i += len) {
      std::complex<double> w(1);
      for (std::size_t k = 0; k < len / 2; ++k, w *= wl) {
        const auto u = a[i + k], v = a[i + k + len / 2] * w;
        a[i + k] = u + v;
        a[i + k + len / 2] = u - v;
      }
    }
  }
}

// One-sided PSD by Welch's method: Hann window, 50 % overlap, density scaling 2 |X|^2 / (fs sum w^2).
std::vector<double> welch(const std::vector<double>& x, double fs, std::size_t nseg) {
  std::vector<double> w(nseg), psd(nseg / 2 + 1, 0.0);
  double w2 = 0;
  for (std::size_t i = 0; i < nseg; ++i) {
    w[i] = 0.5 - 0.5 * std::cos(kTwoPi * static_cast<double>(i) / static_cast<double>(nseg));
    w2 += w[i] * w[i];
  }
  int segs = 0;
  std::vector<std::complex<double>> buf(nseg);
  for (std::size_t start = 0; start + nseg <= x.size(); start += nseg / 2, ++segs) {
    double mean = 0;
    for (std::size_t i = 0; i < nseg; ++i) mean += x[start + i];
    mean /= static_cast<double>(nseg);
    for (std::size_t i = 0; i < nseg; ++i) buf[i] = (x[start + i] - mean) * w[i];
    fft(buf);
    for (std::size_t k = 0; k <= nseg / 2; ++k) psd[k] += std::norm(buf[k]);
  }
  for (std::size_t k = 0; k <= nseg / 2; ++k) psd[k] *= (k == 0 || k == nseg / 2 ? 1.0 : 2.0) / (fs * w2 * segs);
  return psd;
}

AccelerometerParams quiet() {
  AccelerometerParams p;
  p.noise_variance_mps2sq = 0;
  p.filter_order = 0;
  p.range_mps2 = 1e9;
  return p;
}

// Runs the sensor at rest and samples a_m every `every` steps.
std::vector<double> record(const AccelerometerParams& p, std::size_t n, int every, std::uint64_t seed = 3) {
  Accelerometer acc(p, kH, seed);
  std::vector<double> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int j = 0; j < every; ++j) acc.step(0.0);
    out.push_back(acc.output());
  }
  return out;
}

void expect_flat_psd(const std::vector<double>& psd, double expected, double tol) {
  // Eight bands across the spectrum, each averaged, each within tol of the expected density.
  const std::size_t n = psd.size() - 1, band = n / 8;
  for (std::size_t b = 0; b < 8; ++b) {
    double s = 0;
    for (std::size_t k = 1 + b * band; k < 1 + (b + 1) * band && k < n; ++k) s += psd[k];
    const double mean = s / static_cast<double>(band - (b == 7 ? 1 : 0));
    EXPECT_NEAR(mean / expected, 1.0, tol) << "band " << b;
  }
}

}  // namespace

// The paper's form: variance 7.3 (m/s^2)^2 per independent sample drawn every 1 us.
// One-sided PSD = 2 sigma^2 T_n = 1.46e-5 (m/s^2)^2/Hz over [0, 500 kHz].
TEST(Accelerometer, WelchPsdOfPerStepVarianceMatchesDensity) {
  AccelerometerParams p = quiet();
  p.noise_variance_mps2sq = 7.3;
  p.noise_period_s = 1e-6;
  EXPECT_DOUBLE_EQ(p.white_psd_mps2sq_per_hz(), 2 * 7.3 * 1e-6);
  const auto x = record(p, 1 << 19, 1);
  expect_flat_psd(welch(x, 1 / kH, 1024), p.white_psd_mps2sq_per_hz(), 0.10);
  double var = 0;
  for (double v : x) var += v * v;
  EXPECT_NEAR(var / x.size() / 7.3, 1.0, 0.01);
}

// Held every 50 us and sampled every 50 us (as the estimator sees it): PSD 2 sigma^2 * 50e-6.
TEST(Accelerometer, WelchPsdOfHeldSamplesMatchesDensity) {
  AccelerometerParams p = quiet();
  p.noise_variance_mps2sq = 7.3;
  p.noise_period_s = 50e-6;
  const auto x = record(p, 1 << 16, 50);
  expect_flat_psd(welch(x, 1 / 50e-6, 512), 2 * 7.3 * 50e-6, 0.10);
}

// Density form: a one-sided amplitude density in um/s^2/sqrt(Hz) becomes variance S / (2 T_n).
TEST(Accelerometer, WelchPsdOfDensityFormMatches) {
  AccelerometerParams p = quiet();
  p.noise_form = NoiseForm::asd_um;
  p.noise_asd_umps2_per_rthz = 3000;  // 3 mm/s^2/sqrt(Hz): S = 9e-6 (m/s^2)^2/Hz
  p.noise_period_s = 10e-6;
  EXPECT_NEAR(p.white_variance_mps2sq(), 9e-6 / (2 * 10e-6), 1e-15);
  const auto x = record(p, 1 << 16, 10);
  expect_flat_psd(welch(x, 1e5, 512), 9e-6, 0.10);
}

// Coloured component: first-order Gauss-Markov with one-sided PSD S0 / (1 + (f/fc)^2).
TEST(Accelerometer, ColoredComponentMatchesLowPassSpectrum) {
  AccelerometerParams p = quiet();
  p.colored_psd_mps2sq_per_hz = 2e-6;
  p.colored_corner_hz = 1000;
  const double fs = 1e5;
  const auto x = record(p, 1 << 19, 10);
  const std::size_t nseg = 2048;  // 48.8 Hz bins, 511 segments
  const auto psd = welch(x, fs, nseg);
  for (double f : {300.0, 500.0, 1000.0, 2000.0, 5000.0}) {
    // Seven bins around f against the analytic density at each bin.
    const std::size_t k0 = static_cast<std::size_t>(std::lround(f * nseg / fs));
    double s = 0, expected = 0;
    for (std::size_t k = k0 - 3; k <= k0 + 3; ++k) {
      const double fk = static_cast<double>(k) * fs / nseg;
      s += psd[k];
      expected += 2e-6 / (1 + (fk / 1000) * (fk / 1000));
    }
    EXPECT_NEAR(s / expected, 1.0, 0.10) << f;
  }
  double var = 0;
  for (double v : x) var += v * v;
  EXPECT_NEAR(var / x.size() / (2e-6 * kPi * 1000 / 2), 1.0, 0.05);
}

// Noise at the sensing element (noise_through_filter): the output density is S |H(jw)|^2.
// A 5 kHz first-order bandwidth, sampled every 10 us, compared up to 10 kHz (aliasing from
// above the 50 kHz Nyquist adds < 2 % there).
TEST(Accelerometer, NoiseThroughFilterIsShapedByTheBandwidth) {
  AccelerometerParams p = quiet();
  p.noise_variance_mps2sq = 1.0;
  p.noise_period_s = 1e-6;  // S = 2e-6 (m/s^2)^2/Hz
  p.filter_order = 1;
  p.bandwidth_hz = 5000;
  p.noise_through_filter = true;
  const double fs = 1e5, S = 2e-6;
  const auto x = record(p, 1 << 19, 10);
  const std::size_t nseg = 2048;
  const auto psd = welch(x, fs, nseg);
  for (double f : {500.0, 1000.0, 2000.0, 5000.0, 10000.0}) {
    const std::size_t k0 = static_cast<std::size_t>(std::lround(f * nseg / fs));
    double s = 0, expected = 0;
    for (std::size_t k = k0 - 3; k <= k0 + 3; ++k) {
      const double fk = static_cast<double>(k) * fs / nseg;
      s += psd[k];
      expected += S / (1 + (fk / 5000) * (fk / 5000));
    }
    EXPECT_NEAR(s / expected, 1.0, 0.10) << f;
  }
}

// Gain and phase of a sinusoid through the discrete filter vs the analytic H(jw):
// 1st order 1 / (1 + j w/wc); 2nd order Butterworth 1 / (1 - (w/wc)^2 + j sqrt2 w/wc).
TEST(Accelerometer, FilterMatchesTransferFunction) {
  for (int order : {1, 2}) {
    for (double f : {10.0, 50.0, 100.0, 250.0, 500.0}) {
      SensorFilter filt(order, 100.0, kH);
      const double w = kTwoPi * f;
      const long per = std::lround(1 / (f * kH));  // samples per period (integer here)
      // Input: the mean of sin(w t) over each step (what the plant hands the sensor).
      auto mean_sin = [&](long k) { return (std::cos(w * k * kH) - std::cos(w * (k + 1) * kH)) / (w * kH); };
      long k = 0;
      const long settle = per * static_cast<long>(std::ceil(0.1 * f));  // >= 0.1 s: 60 time constants
      for (; k < settle; ++k) filt.step(mean_sin(k));
      double a = 0, b = 0;
      const long n = per * 4;
      for (long i = 0; i < n; ++i, ++k) {
        const double y = filt.step(mean_sin(k));
        const double t = (k + 1) * kH;  // output at the end of the step
        a += y * std::sin(w * t);
        b += y * std::cos(w * t);
      }
      const double gain = 2 * std::hypot(a, b) / n, phase = std::atan2(b, a);
      const double r = f / 100.0;
      const std::complex<double> H = order == 1 ? 1.0 / std::complex<double>(1, r)
                                                : 1.0 / std::complex<double>(1 - r * r, std::sqrt(2.0) * r);
      EXPECT_NEAR(gain / std::abs(H), 1.0, 1e-5) << "order " << order << " f " << f;
      EXPECT_NEAR(phase, std::arg(H), 1e-5) << "order " << order << " f " << f;
    }
  }
}

// Step response: the ZOH discretisation is exact for a step, so y(t_k) = 1 - exp(-wc t_k) for
// the first order and the Butterworth closed form for the second.
TEST(Accelerometer, FilterStepResponseIsExact) {
  const double wc = kTwoPi * 100;
  SensorFilter f1(1, 100.0, kH), f2(2, 100.0, kH);
  const double wd = wc / std::sqrt(2.0), sg = wc / std::sqrt(2.0);  // zeta = 1/sqrt2
  for (int k = 1; k <= 20000; ++k) {
    const double y1 = f1.step(1.0), y2 = f2.step(1.0), t = k * kH;
    ASSERT_NEAR(y1, 1 - std::exp(-wc * t), 1e-12);
    const double ref2 = 1 - std::exp(-sg * t) * (std::cos(wd * t) + sg / wd * std::sin(wd * t));
    ASSERT_NEAR(y2, ref2, 1e-12);
  }
}

TEST(Accelerometer, SignScaleBiasRangeAndAdc) {
  AccelerometerParams p = quiet();
  p.noise_variance_mps2sq = 0.5;
  Accelerometer acc(p, kH, 1);
  for (int i = 0; i < 100; ++i) {
    acc.step(2.0);
    EXPECT_DOUBLE_EQ(acc.output() + acc.noise_mps2(), 2.0);  // a_m = a - n_a
  }
  p = quiet();
  p.scale_factor_error = 0.01;
  p.bias_mps2 = -0.2;
  p.range_mps2 = 39.2;
  Accelerometer b(p, kH, 1);
  b.step(10.0);
  EXPECT_DOUBLE_EQ(b.output(), 1.01 * 10.0 - 0.2);
  b.step(50.0);
  EXPECT_DOUBLE_EQ(b.output(), 39.2);
  EXPECT_TRUE(b.saturated());
  b.step(-50.0);
  EXPECT_DOUBLE_EQ(b.output(), -39.2);
  p = quiet();
  p.adc_resolution_mps2 = 0.01;
  Accelerometer c(p, kH, 1);
  c.step(0.123456);
  EXPECT_NEAR(c.output(), 0.12, 1e-15);
  c.step(-0.126);
  EXPECT_NEAR(c.output(), -0.13, 1e-15);
}

// Bias random walk: the increments over tau are N(0, K^2 tau), independent. One run of 2^22 steps;
// for tau = 10 us, 100 us, 1 ms the sample variance of the disjoint increments is within 4 of its
// standard errors (sqrt(2/n) relative) of K^2 tau, their mean within 4 standard errors of 0, and
// adjacent increments uncorrelated (|r| < 4 / sqrt(n)). Variance linear in tau over two decades
// is the walk's sqrt(t) growth.
TEST(BiasWalk, IncrementsHaveVarianceKSquaredTau) {
  AccelerometerParams p = quiet();
  p.bias_mps2 = 0.3;
  p.bias_walk_mps2_per_sqrt_s = 0.02;
  const double K = 0.02;
  Accelerometer acc(p, kH, 11);
  const std::size_t n = std::size_t{1} << 22;
  std::vector<double> b(n + 1);
  b[0] = acc.output();
  EXPECT_EQ(b[0], 0.3);  // the walk starts at bias_mps2
  for (std::size_t i = 1; i <= n; ++i) {
    acc.step(0.0);
    b[i] = acc.output();
  }
  for (std::size_t lag : {10u, 100u, 1000u}) {
    const std::size_t m = n / lag;
    double sum = 0, sum2 = 0, cross = 0, prev = 0;
    for (std::size_t j = 0; j < m; ++j) {
      const double d = b[(j + 1) * lag] - b[j * lag];
      sum += d;
      sum2 += d * d;
      if (j > 0) cross += d * prev;
      prev = d;
    }
    const double var = K * K * static_cast<double>(lag) * kH, dm = static_cast<double>(m);
    EXPECT_NEAR(sum2 / dm / var, 1.0, 4 * std::sqrt(2 / dm)) << "lag " << lag;
    EXPECT_NEAR(sum / dm, 0.0, 4 * std::sqrt(var / dm)) << "lag " << lag;
    EXPECT_NEAR(cross / (dm - 1) / var, 0.0, 4 / std::sqrt(dm)) << "lag " << lag;
  }
}

TEST(Encoder, CountsAreEquationThree) {
  EncoderParams e;
  Encoder enc(e);
  EXPECT_EQ(enc.count(4.999), 0);
  EXPECT_EQ(enc.count(5.0), 1);  // boundary belongs to the upper cell (half-up)
  EXPECT_EQ(enc.count(-5.0), 0);
  EXPECT_EQ(enc.count(-5.001), -1);
  EXPECT_EQ(enc.count(23.0), 2);
  EXPECT_DOUBLE_EQ(enc.position_um(enc.count(23.0)), 20.0);
}

// The encoder remembers the cell of its last reading; its counts must be quantize_count's for
// any sequence of readings: slow and fast motion, readings on a bound and one ulp either side of
// it, far from the origin (cells not remembered beyond 2^50), NaN and infinities.
TEST(Encoder, RememberedCellGivesQuantizeCountsCounts) {
  for (double delta : {10.0, 0.1, 3.0e-3, 7.0}) {
    EncoderParams e;
    e.resolution_um = delta;
    Encoder enc(e);
    rkse::common::Xoshiro256ss rng(99);
    double y = 0;
    long checked = 0;
    for (int k = 0; k < 200000; ++k) {
      const double u = rng.uniform();
      if (k % 1000 < 900) y += (u - 0.5) * delta * 0.3;        // slow: mostly the same cell
      else y += (u - 0.5) * delta * 40;                           // fast: several cells a reading
      double reading = y;
      const rkse::Count c = rkse::quantize_count(y, delta);
      switch (k % 7) {                                            // a bound of the cell, and next to it
        case 0: reading = (static_cast<double>(c) + 0.5) * delta; break;
        case 1: reading = std::nextafter((static_cast<double>(c) + 0.5) * delta, -HUGE_VAL); break;
        case 2: reading = std::nextafter((static_cast<double>(c) - 0.5) * delta, HUGE_VAL); break;
        case 3: reading = (static_cast<double>(c) - 0.5) * delta; break;
        default: break;
      }
      ASSERT_EQ(enc.count(reading), rkse::quantize_count(reading, delta)) << "delta " << delta << " y " << reading;
      ++checked;
    }
    for (double far : {1e15 * delta, 0x1p50 * delta, 0x1p51 * delta + 0.25 * delta, -0x1p52 * delta, 1e300, -1e300,
                       HUGE_VAL, -HUGE_VAL, std::nan(""), 0.0, 4.9 * delta, 0x1p50 * delta}) {
      EXPECT_EQ(enc.count(far), rkse::quantize_count(far, delta)) << "delta " << delta << " y " << far;
      EXPECT_EQ(enc.count(far), rkse::quantize_count(far, delta)) << "again, delta " << delta << " y " << far;
    }
    EXPECT_EQ(checked, 200000);
  }
}
