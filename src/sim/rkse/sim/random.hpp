// The simulator's noise streams: one id per noise source of the common generator
// (rkse/common/random.hpp), so adding a source never shifts the draws of another.
#pragma once
#include <cstdint>

#include "rkse/common/random.hpp"

namespace rkse::sim {

/// Stream ids: one per noise source, so adding a source never shifts the draws of another.
enum class Stream : std::uint32_t {
  accel_white = 0,
  accel_colored = 1,
  disturbance = 2,
  fault_timing = 3,  // [[fault]] kind = "jitter"
  estimator_jitter = 4,  // loop.estimator_jitter_s
  accel_bias_walk = 5,  // accelerometer.bias_walk_mps2_per_sqrt_s
  user0 = 8,  // first id free for callers (studies)
};

inline common::NormalGenerator make_normal(std::uint64_t seed, Stream s) noexcept {
  return common::NormalGenerator(seed, static_cast<std::uint32_t>(s));
}

}  // namespace rkse::sim
