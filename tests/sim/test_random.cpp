// The generator against the published algorithms' reference outputs, and the normal transform's
// moments. Reference values: SplitMix64 seeded 1234567 (the widely published vector of Vigna's
// splitmix64.c), xoshiro256** from state {1, 2, 3, 4}; the seeded / jumped / normal values were
// computed with an independent Python implementation of the same algorithms (IEEE doubles, same
// operation order), which is also what "identical bits on any compiler" means.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "rkse/sim/random.hpp"

using namespace rkse::common;
using rkse::sim::Stream;
using rkse::sim::make_normal;

TEST(Random, SplitMix64ReferenceVector) {
  SplitMix64 g(1234567);
  const std::uint64_t ref[] = {6457827717110365317ull, 3203168211198807973ull, 9817491932198370423ull,
                               4593380528125082431ull, 16408922859458223821ull};
  for (std::uint64_t r : ref) EXPECT_EQ(g.next(), r);
}

TEST(Random, Xoshiro256StarStarReferenceVector) {
  auto g = Xoshiro256ss::from_state(1, 2, 3, 4);
  const std::uint64_t ref[] = {11520ull, 0ull, 1509978240ull, 1215971899390074240ull, 1216172134540287360ull,
                               607988272756665600ull};
  for (std::uint64_t r : ref) EXPECT_EQ(g.next(), r);
}

TEST(Random, SeedingAndJumpMatchIndependentImplementation) {
  Xoshiro256ss g(42);
  const std::uint64_t ref[] = {1546998764402558742ull, 6990951692964543102ull, 12544586762248559009ull,
                               17057574109182124193ull};
  for (std::uint64_t r : ref) EXPECT_EQ(g.next(), r);
  Xoshiro256ss s1(42, 1);  // one jump of 2^128
  const std::uint64_t ref1[] = {5766981335298035530ull, 13414075677763163907ull, 6818771422820058410ull};
  for (std::uint64_t r : ref1) EXPECT_EQ(s1.next(), r);
}

TEST(Random, NormalBitsMatchIndependentImplementation) {
  NormalGenerator n(42, 0);
  const double ref[] = {-0x1.73d2feb0fb377p-1, -0x1.b088028693f9cp-3, 0x1.c5e21f7812a4cp-3, 0x1.0ba8bb0c5fa51p-1};
  for (double r : ref) EXPECT_EQ(n.next(), r);
  NormalGenerator n2(42, 2);
  EXPECT_EQ(n2.next(), 0x1.20af1fac42be1p-4);
  EXPECT_EQ(n2.next(), -0x1.0daef9cf1030ap+0);
}

TEST(Random, PortableLogAgreesWithLibm) {
  Xoshiro256ss g(3);
  for (int i = 0; i < 200000; ++i) {
    const double x = std::ldexp(g.uniform() + 1e-300, static_cast<int>(g.next() % 200) - 100);
    const double ref = std::log(x);
    EXPECT_NEAR(portable_log(x), ref, 4e-16 * std::fabs(ref) + 1e-300) << x;
  }
  // Subnormal arguments (their mantissa and exponent are not read from the bits).
  for (int i = 0; i < 2000; ++i) {
    const double x = std::ldexp(g.uniform() + 1e-3, -1023 - static_cast<int>(g.next() % 40));  // >= 2^-1072
    const double ref = std::log(x);
    EXPECT_NEAR(portable_log(x), ref, 4e-16 * std::fabs(ref)) << x;
  }
  EXPECT_NEAR(portable_log(0x1p-1074), -1074 * std::log(2.0), 1e-12);
  EXPECT_EQ(portable_log(HUGE_VAL), HUGE_VAL);
  EXPECT_EQ(portable_log(1.0), 0.0);
  EXPECT_TRUE(std::isinf(portable_log(0.0)));
  EXPECT_TRUE(std::isnan(portable_log(-1.0)));
}

TEST(Random, UniformRangeAndMean) {
  Xoshiro256ss g(11);
  double sum = 0;
  const int n = 1000000;
  for (int i = 0; i < n; ++i) {
    const double u = g.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  EXPECT_NEAR(sum / n, 0.5, 5 * std::sqrt(1.0 / 12 / n));
}

TEST(Random, NormalMoments) {
  NormalGenerator g(5);
  const int n = 2000000;
  double s1 = 0, s2 = 0, s3 = 0, s4 = 0;
  int tail2 = 0;
  for (int i = 0; i < n; ++i) {
    const double z = g.next();
    s1 += z;
    s2 += z * z;
    s3 += z * z * z;
    s4 += z * z * z * z;
    if (std::fabs(z) > 2) ++tail2;
  }
  const double mean = s1 / n, var = s2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.0, 5 / std::sqrt(n));
  EXPECT_NEAR(var, 1.0, 5 * std::sqrt(2.0 / n));
  EXPECT_NEAR(s3 / n, 0.0, 5 * std::sqrt(15.0 / n));
  EXPECT_NEAR(s4 / n, 3.0, 5 * std::sqrt(96.0 / n));
  const double p2 = 0.04550026389635842;  // P(|Z| > 2) = erfc(sqrt 2)
  EXPECT_NEAR(static_cast<double>(tail2) / n, p2, 5 * std::sqrt(p2 * (1 - p2) / n));
}

TEST(Random, StreamsAreDistinctAndUncorrelated) {
  NormalGenerator a(9, 0), b(9, 1), c(10, 0);
  const int n = 200000;
  double sab = 0, sac = 0;
  int same = 0;
  for (int i = 0; i < n; ++i) {
    const double x = a.next(), y = b.next(), z = c.next();
    sab += x * y;
    sac += x * z;
    same += (x == y) + (x == z);
  }
  EXPECT_EQ(same, 0);
  EXPECT_NEAR(sab / n, 0.0, 5 / std::sqrt(n));
  EXPECT_NEAR(sac / n, 0.0, 5 / std::sqrt(n));
}
