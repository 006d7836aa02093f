// Portable random numbers (the simulator's noise, the particle filters): one seed decides every draw, and the same seed gives
// the same bits with any IEEE-754 compiler and standard library.
//
//  - SplitMix64 (Steele, Lea, Flood 2014; Vigna's reference splitmix64.c) expands the seed.
//  - xoshiro256** 1.0 (Blackman & Vigna 2018, reference xoshiro256starstar.c) is the generator.
//    Independent streams per noise source are the seeded generator advanced by jump() (2^128
//    draws) `stream` times, so streams never overlap.
//  - Normal deviates by Marsaglia's polar method with a logarithm written here (portable_log):
//    std::log, like the standard library's distributions, may differ by an ulp between libraries; +, *, / and
//    sqrt are correctly rounded by IEEE-754 and so identical everywhere. rkse_common compiles its
//    users with -ffp-contract=off so that no compiler fuses a*b+c into an FMA.
#pragma once
#include <cmath>
#include <cstdint>
#include <cstring>

namespace rkse::common {

/// SplitMix64: a 64-bit counter passed through a bijective mixer.
class SplitMix64 {
 public:
  explicit constexpr SplitMix64(std::uint64_t seed) noexcept : state_(seed) {}
  constexpr std::uint64_t next() noexcept {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }

 private:
  std::uint64_t state_;
};

/// xoshiro256** 1.0. State from four SplitMix64 outputs of the seed (never all zero).
class Xoshiro256ss {
 public:
  /// Generator for `seed`, advanced by `stream` jumps of 2^128 draws.
  explicit Xoshiro256ss(std::uint64_t seed, std::uint32_t stream = 0) noexcept {
    SplitMix64 sm(seed);
    for (auto& w : s_) w = sm.next();
    for (std::uint32_t i = 0; i < stream; ++i) jump();
  }
  /// Generator with an explicit state (for reference vectors); an all-zero state is replaced by 1.
  static Xoshiro256ss from_state(std::uint64_t s0, std::uint64_t s1, std::uint64_t s2,
                                 std::uint64_t s3) noexcept {
    Xoshiro256ss g(0);
    g.s_[0] = s0;
    g.s_[1] = s1;
    g.s_[2] = s2;
    g.s_[3] = s3;
    if ((s0 | s1 | s2 | s3) == 0) g.s_[0] = 1;
    return g;
  }

  std::uint64_t next() noexcept {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  /// Uniform on [0, 1) with 53 random bits.
  double uniform() noexcept { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

  /// Equivalent to 2^128 calls of next() (constants of the reference implementation).
  void jump() noexcept {
    static constexpr std::uint64_t kJump[4] = {0x180ec6d33cfd0abaull, 0xd5a61266f0c9392cull,
                                               0xa9582618e03fc9aaull, 0x39abdc4529b1661cull};
    std::uint64_t t[4] = {0, 0, 0, 0};
    for (std::uint64_t word : kJump)
      for (int b = 0; b < 64; ++b) {
        if (word & (std::uint64_t{1} << b))
          for (int i = 0; i < 4; ++i) t[i] ^= s_[i];
        next();
      }
    for (int i = 0; i < 4; ++i) s_[i] = t[i];
  }

 private:
  static constexpr std::uint64_t rotl(std::uint64_t x, int k) noexcept { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4];
};

/// portable_log for a finite x > 0, without the checks (NormalGenerator's s is in (0, 1)).
inline double portable_log_positive(double x) noexcept {
  // m, e of frexp (m in [1/2, 1)), from the bits for a normal x (exact, no call), by frexp for
  // a subnormal one.
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  const int biased = static_cast<int>(bits >> 52);  // sign bit 0: x > 0
  int e = biased - 1022;
  bits = (bits & 0x000fffffffffffffull) | 0x3fe0000000000000ull;
  double m;
  std::memcpy(&m, &bits, sizeof m);
  if (biased == 0) m = std::frexp(x, &e);
  // Into [sqrt(1/2), sqrt(2)) without a branch (this one is taken at random): m * 2 and m * 1
  // are exact.
  const bool low = m < 0.70710678118654752440;
  m *= low ? 2.0 : 1.0;
  e -= low ? 1 : 0;
  const double s = (m - 1) / (m + 1);
  const double s2 = s * s;
  double p = 1.0 / 25;
  p = p * s2 + 1.0 / 23;
  p = p * s2 + 1.0 / 21;
  p = p * s2 + 1.0 / 19;
  p = p * s2 + 1.0 / 17;
  p = p * s2 + 1.0 / 15;
  p = p * s2 + 1.0 / 13;
  p = p * s2 + 1.0 / 11;
  p = p * s2 + 1.0 / 9;
  p = p * s2 + 1.0 / 7;
  p = p * s2 + 1.0 / 5;
  p = p * s2 + 1.0 / 3;
  const double log_m = 2 * s + 2 * s * s2 * p;
  constexpr double ln2_hi = 6.93147180369123816490e-01;  // 0x3fe62e42fee00000
  constexpr double ln2_lo = 1.90821492927058770002e-10;  // ln 2 - ln2_hi
  const double de = static_cast<double>(e);
  return de * ln2_hi + (log_m + de * ln2_lo);
}

/// Natural logarithm of a finite x > 0 using only frexp (exact), +, * and /:
/// x = m 2^e with m in [sqrt(1/2), sqrt(2)), log m = 2 atanh(s), s = (m-1)/(m+1), |s| <= 0.1716,
/// atanh by its series to s^25 (truncation < 1e-20 relative); ln 2 split in a high part exact in
/// 32 bits and a low part. Accurate to a few ulp; returns -inf for 0 and NaN for x < 0.
inline double portable_log(double x) noexcept {
  if (!(x > 0)) return x == 0 ? -HUGE_VAL : NAN;
  if (x == HUGE_VAL) return x;
  return portable_log_positive(x);
}

/// Standard normal deviates N(0, 1): Marsaglia's polar method, two deviates per accepted pair.
class NormalGenerator {
 public:
  explicit NormalGenerator(std::uint64_t seed, std::uint32_t stream = 0) noexcept : rng_(seed, stream) {}
  double next() noexcept {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u, v, s;
    do {
      u = 2 * rng_.uniform() - 1;
      v = 2 * rng_.uniform() - 1;
      s = u * u + v * v;
    } while (s >= 1 || s == 0);
    const double f = std::sqrt(-2 * portable_log_positive(s) / s);  // portable_log(s), s in (0, 1)
    spare_ = v * f;
    has_spare_ = true;
    return u * f;
  }
  Xoshiro256ss& engine() noexcept { return rng_; }

 private:
  Xoshiro256ss rng_;
  double spare_ = 0;
  bool has_spare_ = false;
};

}  // namespace rkse::common
