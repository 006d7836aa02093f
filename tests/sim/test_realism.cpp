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

