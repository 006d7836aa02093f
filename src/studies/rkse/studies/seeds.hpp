// Pooling a metric over noise seeds, written once for every study: the pooled RMS (root of the
// mean of the seeds' mean squares, the RMS of all their samples when the seeds have as many), the
// largest value over the seeds, and the mean and spread of the per-seed values.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "rkse/sim/output.hpp"
#include "rkse/common/random.hpp"

namespace rkse::studies {

/// The encoder offset of a seed: uniform in [0, Delta), from the seed alone (its own stream), so
/// that every study's seeds give the grid a random alignment against the motion (a reversal falls
/// anywhere in its cell, not where the paper's round numbers put it).
inline double alignment_offset_um(std::uint64_t seed, double resolution_um) {
  common::Xoshiro256ss rng(seed ^ 0xa11917e5ull);
  return resolution_um * rng.uniform();
}

/// Mean, sample standard deviation (n - 1), min and max of per-seed values.
struct SeedSpread {
  double mean = 0, std = 0, min = 0, max = 0;
  int n = 0;
  /// Standard error of the mean, std / sqrt(n).
  double sem() const { return n > 0 ? std / std::sqrt(static_cast<double>(n)) : 0.0; }
};

inline SeedSpread spread_of(const std::vector<double>& v) {
  SeedSpread s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  s.min = *std::min_element(v.begin(), v.end());
  s.max = *std::max_element(v.begin(), v.end());
  for (double x : v) s.mean += x;
  s.mean /= static_cast<double>(v.size());
  double q = 0;
  for (double x : v) q += (x - s.mean) * (x - s.mean);
  s.std = v.size() > 1 ? std::sqrt(q / static_cast<double>(v.size() - 1)) : 0.0;
  return s;
}

/// One metric (an error's RMS and max |.|) over seeds.
struct Pooled {
  double rms = 0;          // sqrt(mean over seeds of the mean square)
  double max = 0;          // largest max |.| over the seeds
  SeedSpread rms_seeds;    // of the per-seed RMS
  SeedSpread max_seeds;    // of the per-seed max |.|
};

inline Pooled pool_stats(const std::vector<common::ErrorStats>& per_seed) {
  Pooled p;
  std::vector<double> rms, mx;
  double ms = 0;
  for (const common::ErrorStats& s : per_seed) {
    ms += s.rms * s.rms;
    p.max = std::max(p.max, s.max_abs);
    rms.push_back(s.rms);
    mx.push_back(s.max_abs);
  }
  p.rms = per_seed.empty() ? 0.0 : std::sqrt(ms / static_cast<double>(per_seed.size()));
  p.rms_seeds = spread_of(rms);
  p.max_seeds = spread_of(mx);
  return p;
}

}  // namespace rkse::studies
