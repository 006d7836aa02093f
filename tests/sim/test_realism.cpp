// Sensor imperfections that are properties of the hardware, not faults (docs/simulator.md), in the
// loop: the accelerometer's bias random walk, its output data rate and latency, and the permanent
// jitter of the estimator's samples. Each checked against its distribution or against a second
// run that exposes the continuous signal. Their statistics alone: test_accelerometer.cpp; their
// keys: test_scenario.cpp; the defaults against the recorded traces: test_trace.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "rkse/sim/scenario.hpp"
#include "rkse/sim/sensors.hpp"
#include "rkse/sim/simulator.hpp"
#include "sim_helpers.hpp"

using namespace rkse::sim;
using rkse::common::NormalGenerator;
using rkse::common::Xoshiro256ss;

namespace {

constexpr double kH = 1e-6;
const auto run = test_util::estimator_samples;

}  // namespace

// In the loop the walk adds to a_m and nothing else: the plant, the encoder and the other noise
// sources are the same to the bit (the walk has its own stream, accel_bias_walk = 5), and a_m
// moves by K sqrt(h) times the sum of that stream's normal draws, one a plant step.
TEST(BiasWalk, InTheLoopItIsTheWalkOfItsOwnStream) {
  Scenario s;
  s.seed = 5;
  s.loop.duration_s = 0.02;
  Scenario w = s;
  w.accelerometer.bias_walk_mps2_per_sqrt_s = 0.5;
  const auto clean = run(s), walked = run(w), again = run(w);
  ASSERT_EQ(clean.size(), walked.size());
  NormalGenerator z = make_normal(5, Stream::accel_bias_walk);
  double sum = 0;
  std::int64_t drawn = 0;
  double largest = 0;
  for (std::size_t i = 0; i < clean.size(); ++i) {
    const Sample &c = clean[i], &x = walked[i];
    ASSERT_EQ(c.step, x.step);
    ASSERT_EQ(c.y_um, x.y_um);
    ASSERT_EQ(c.count, x.count);
    ASSERT_EQ(x.a_m_mps2, again[i].a_m_mps2);  // deterministic for the seed
    for (; drawn < c.step; ++drawn) sum += z.next();
    const double walk = 0.5 * std::sqrt(kH) * sum;
    ASSERT_NEAR(x.a_m_mps2 - c.a_m_mps2, walk, 1e-12) << c.t_s;
    largest = std::fmax(largest, std::fabs(walk));
  }
  EXPECT_GT(largest, 0.01);  // it wandered (std at 20 ms: 0.5 sqrt(0.02) = 0.07 m/s^2)
}


namespace {

constexpr std::int64_t kN = 50;  // T / h_sim

Scenario jittered(JitterDistribution d, double jitter_s, double duration_s) {
  Scenario s;
  s.seed = 21;
  s.loop.duration_s = duration_s;
  s.loop.estimator_jitter_s = jitter_s;
  s.loop.estimator_jitter_distribution = d;
  return s;
}

// Offsets of the samples from their nominal steps m T; checks h_s against the steps.
std::vector<std::int64_t> offsets(const std::vector<Sample>& v) {
  std::vector<std::int64_t> off;
  for (std::size_t m = 0; m < v.size(); ++m) {
    off.push_back(v[m].step - static_cast<std::int64_t>(m) * kN);
    if (m > 0) {
      EXPECT_EQ(v[m].h_s, static_cast<double>(v[m].step - v[m - 1].step) * kH) << m;
    }
    EXPECT_EQ(v[m].faults, 0u);  // a property of the clock, not a fault
  }
  return off;
}

// Pearson's chi-square of integer draws against probabilities p[k - lo], bins with an expected
// count below 5 pooled with their neighbour towards the centre; returns {chi2, degrees of freedom}.
std::pair<double, int> chi_square(const std::vector<std::int64_t>& x, std::int64_t lo, const std::vector<double>& p) {
  std::vector<double> seen(p.size(), 0.0);
  for (std::int64_t k : x) seen.at(static_cast<std::size_t>(k - lo)) += 1;
  const double n = static_cast<double>(x.size());
  double chi2 = 0, e = 0, o = 0;
  int bins = 0;
  const std::size_t mid = p.size() / 2;
  auto close = [&]() {
    chi2 += (o - e) * (o - e) / e;
    ++bins;
    e = o = 0;
  };
  for (std::size_t i = 0; i <= mid; ++i) {  // lower half, pooling from the tail inwards
    e += n * p[i];
    o += seen[i];
    if (e >= 5 || i == mid) close();
  }
  for (std::size_t i = p.size(); i-- > mid + 1;) {  // upper half, likewise
    e += n * p[i];
    o += seen[i];
    if (e >= 5 || i == mid + 1) close();
  }
  return {chi2, bins - 1};
}

// The 0.999 quantile of chi-square with `dof` degrees of freedom (Wilson-Hilferty, within 0.5 %
// for dof >= 10).
double chi_square_999(int dof) {
  const double k = dof, z = 3.0902;  // the standard normal's 0.999 quantile
  return k * std::pow(1 - 2 / (9 * k) + z * std::sqrt(2 / (9 * k)), 3);
}

}  // namespace

// Uniform clock jitter of +-10 us: sample m >= 1 at m T + j_m with j_m = floor(21 u) - 10, u the
// uniform draws of stream estimator_jitter = 4 (the formula of docs/simulator.md, written here
// again); the 3999 offsets are uniform on [-10, 10] (chi-square, 20 degrees of freedom, below its
// 0.999 quantile), with mean 0 and variance j (j + 1) / 3 = 36.67 steps^2 within 4 standard errors.
TEST(EstimatorJitter, UniformIsTheStreamsDrawsAndUniform) {
  const auto v = run(jittered(JitterDistribution::uniform, 10e-6, 0.2));
  ASSERT_EQ(v.size(), 4000u);
  const auto off = offsets(v);
  Xoshiro256ss u(21, static_cast<std::uint32_t>(Stream::estimator_jitter));
  EXPECT_EQ(off[0], 0);  // the clock starts at t = 0
  for (std::size_t m = 1; m < off.size(); ++m)
    ASSERT_EQ(off[m], static_cast<std::int64_t>(std::floor(u.uniform() * 21)) - 10) << m;
  const std::vector<std::int64_t> x(off.begin() + 1, off.end());
  const auto [chi2, dof] = chi_square(x, -10, std::vector<double>(21, 1.0 / 21));
  EXPECT_EQ(dof, 20);
  EXPECT_NEAR(chi_square_999(20), 45.31, 0.2);  // the tables' value
  EXPECT_LT(chi2, chi_square_999(dof));
  double sum = 0, sum2 = 0;
  for (std::int64_t k : x) sum += static_cast<double>(k), sum2 += static_cast<double>(k * k);
  const double n = static_cast<double>(x.size()), var = 10.0 * 11 / 3;
  const double mu4 = [] {  // fourth moment of the discrete uniform on [-10, 10]
    double s = 0;
    for (int k = -10; k <= 10; ++k) s += std::pow(k, 4) / 21;
    return s;
  }();
  EXPECT_NEAR(sum / n, 0.0, 4 * std::sqrt(var / n));
  EXPECT_NEAR(sum2 / n, var, 4 * std::sqrt((mu4 - var * var) / n));
}

// Gaussian clock jitter, sigma = 4 us: j_m = round(sigma z / h), z the normals of stream 4 drawn
// again while |z| > 4. The 9999 offsets follow the normal truncated at 4 sigma and rounded to the
// step (probabilities from erfc; chi-square below its 0.999 quantile), variance within 4 standard
// errors of the distribution's.
TEST(EstimatorJitter, GaussianIsTheTruncatedRoundedNormal) {
  const auto v = run(jittered(JitterDistribution::gaussian, 4e-6, 0.5));
  ASSERT_EQ(v.size(), 10000u);
  const auto off = offsets(v);
  NormalGenerator z = make_normal(21, Stream::estimator_jitter);
  for (std::size_t m = 1; m < off.size(); ++m) {
    double d = z.next();
    while (std::fabs(d) > 4) d = z.next();
    ASSERT_EQ(off[m], std::llround(4 * d)) << m;
  }
  const auto Phi = [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); };
  std::vector<double> p;
  double var = 0, mu4 = 0;
  for (int k = -16; k <= 16; ++k) {
    const double lo = std::fmax((k - 0.5) / 4, -4.0), hi = std::fmin((k + 0.5) / 4, 4.0);
    p.push_back((Phi(hi) - Phi(lo)) / (Phi(4) - Phi(-4)));
    var += k * k * p.back();
    mu4 += std::pow(k, 4) * p.back();
  }
  const std::vector<std::int64_t> x(off.begin() + 1, off.end());
  const auto [chi2, dof] = chi_square(x, -16, p);
  EXPECT_GE(dof, 20);  // (33 values, the tails pooled)
  EXPECT_LT(chi2, chi_square_999(dof)) << dof;
  double sum2 = 0;
  for (std::int64_t k : x) sum2 += static_cast<double>(k * k);
  const double n = static_cast<double>(x.size());
  EXPECT_NEAR(var, 16 + 1.0 / 12, 0.05);  // sigma^2 + h^2 / 12, nearly
  EXPECT_NEAR(sum2 / n, var, 4 * std::sqrt((mu4 - var * var) / n));
}

// The clock's jitter and a jitter fault add, each from its own stream: with a fault in
// [50 ms, 100 ms) every sample is at m T + clock_m + fault_m (fault_m from stream fault_timing = 3
// for the samples whose nominal time is in the window), the clock's draws those of the run without
// the fault.
TEST(EstimatorJitter, AddsToTheJitterFaultStreamByStream) {
  Scenario s = jittered(JitterDistribution::uniform, 10e-6, 0.2);
  const auto clock_only = offsets(run(s));
  FaultParams f;
  f.kind = FaultKind::jitter;
  f.start_s = 0.05;
  f.duration_s = 0.05;
  f.jitter_s = 10e-6;
  s.faults.push_back(f);
  const auto v = run(s);
  ASSERT_EQ(v.size(), clock_only.size());
  Xoshiro256ss u(21, static_cast<std::uint32_t>(Stream::fault_timing));
  int in = 0;
  for (std::size_t m = 0; m < v.size(); ++m) {
    const bool w = m >= 1000 && m < 2000;
    in += w;
    const std::int64_t fault = w ? static_cast<std::int64_t>(std::floor(u.uniform() * 21)) - 10 : 0;
    ASSERT_EQ(v[m].step, static_cast<std::int64_t>(m) * kN + clock_only[m] + fault) << m;
    EXPECT_EQ(v[m].faults != 0, w);
  }
  EXPECT_EQ(in, 1000);
}

namespace {

// The continuous a_m at every plant step: a run sampled every step with the plant independent of
// the ticks (no controller: u = 0; a sinusoidal force moves the stage).
Scenario odr_base() {
  Scenario s;
  s.seed = 8;
  s.loop.duration_s = 0.02;
  s.controller.kind = ControllerKind::none;
  s.disturbance.kind = DisturbanceKind::sinusoid;
  s.disturbance.amplitude_n = 30;
  s.disturbance.frequency_hz = 20;
  s.accelerometer.range_mps2 = 4;  // the noise (std 2.7 m/s^2) saturates some conversions
  return s;
}

std::vector<double> continuous_a_m() {
  Scenario s = odr_base();
  s.loop.estimator_period_s = kH;
  std::vector<double> a;
  for (const Sample& smp : run(s)) a.push_back(smp.a_m_mps2);
  EXPECT_EQ(a.size(), 20000u);
  return a;
}

struct OdrCase {
  double odr_hz;
  std::int64_t num, den;  // conversion period q = num / den plant steps, exactly
  double latency_s;
};

}  // namespace

// Output data rate and latency: at every estimator tick k the loop reads the continuous output at
// the step n_j = ceil(j num / den) of the latest conversion j with n_j + L <= k (0 before any):
// integer arithmetic here, the register's float arithmetic there. Cases: 6.4 kHz (q = 156.25)
// with 300 us of latency; 3 kHz (q = 333.33...); the loop's own 20 kHz (then a_m is the continuous
// output's at the ticks); latency alone (ODR 0). Each conversion is read by floor(q / 50) or
// ceil(q / 50) ticks in a row, and the saturation count is that of the held readings.
TEST(OutputRate, HeldConversionsAreTheContinuousOutputAtTheirSteps) {
  const std::vector<double> cont = continuous_a_m();
  for (const OdrCase& c : {OdrCase{6400, 625, 4, 300e-6}, OdrCase{3000, 1000, 3, 0}, OdrCase{20000, 50, 1, 0},
                           OdrCase{0, 1, 1, 100e-6}}) {
    Scenario s = odr_base();
    s.accelerometer.output_rate_hz = c.odr_hz;
    s.accelerometer.latency_s = c.latency_s;
    std::vector<Sample> v;
    const RunResult r = Simulator(s).run([&](const Sample& smp) { v.push_back(smp); });
    ASSERT_TRUE(r.ok());
    ASSERT_EQ(v.size(), 400u);
    const std::int64_t L = std::llround(c.latency_s / kH);
    std::int64_t saturated = 0, last_j = -1, run_length = 0;
    std::vector<std::int64_t> runs;
    for (const Sample& smp : v) {
      // The latest j with ceil(j num / den) + L <= k, i.e. j num <= (k - L) den.
      const std::int64_t j = smp.step < L ? -1 : (smp.step - L) * c.den / c.num;
      const double want = j < 0 ? 0.0 : cont[static_cast<std::size_t>((j * c.num + c.den - 1) / c.den)];
      ASSERT_EQ(smp.a_m_mps2, want) << c.odr_hz << " Hz, t = " << smp.t_s;
      saturated += std::fabs(smp.a_m_mps2) == 4.0;
      if (j != last_j && run_length > 0) runs.push_back(run_length), run_length = 0;
      last_j = j;
      ++run_length;
    }
    EXPECT_EQ(r.accel_saturated_samples, saturated);
    EXPECT_GT(saturated, 20);
    const double per_tick = static_cast<double>(c.num) / static_cast<double>(c.den) / kN;
    for (std::size_t i = 1; i < runs.size(); ++i) {  // the first run may be cut by the latency
      EXPECT_GE(runs[i], static_cast<std::int64_t>(std::floor(per_tick))) << c.odr_hz;
      EXPECT_LE(runs[i], static_cast<std::int64_t>(std::ceil(per_tick))) << c.odr_hz;
    }
  }
}

// The shipped example with every imperfection on: the same seed gives the same run to the bit,
// another seed another one; the accelerometer is held (runs of 5 equal readings at 20 kHz after
// its 0.5 ms delay) and the samples jitter within +-2 us.
TEST(Realism, ExampleScenarioIsDeterministicForItsSeed) {
  const Scenario s = load_scenario_file(std::string(RKSE_SOURCE_DIR) + "/scenarios/realistic_sensors.toml");
  Scenario other = s;
  other.seed = 2;
  const auto a = run(s), b = run(s), c = run(other);
  ASSERT_EQ(a.size(), 4000u);
  ASSERT_EQ(a.size(), b.size());
  bool differs = false;
  std::size_t repeats = 0, moved = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].step, b[i].step);
    ASSERT_EQ(a[i].y_um, b[i].y_um);
    ASSERT_EQ(a[i].a_m_mps2, b[i].a_m_mps2);
    ASSERT_EQ(a[i].h_s, b[i].h_s);
    differs = differs || a[i].a_m_mps2 != c[i].a_m_mps2 || a[i].step != c[i].step;
    repeats += i > 0 && a[i].a_m_mps2 == a[i - 1].a_m_mps2;
    moved += a[i].step != static_cast<std::int64_t>(i) * kN;
    EXPECT_LE(std::llabs(a[i].step - static_cast<std::int64_t>(i) * kN), 2);
  }
  EXPECT_TRUE(differs);
  // Conversions every 250 us read at 20 kHz: 4 of 5 samples repeat the one before (a jittered
  // sample may straddle a conversion, hence a margin); the first 0.5 ms read the reset value 0.
  EXPECT_NEAR(static_cast<double>(repeats) / static_cast<double>(a.size()), 0.8, 0.02);
  EXPECT_GT(moved, 3000u);  // 4 of 5 offsets are not 0
}
