#include "rkse/quantizer.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

template <class S>
class QuantizerTest : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(QuantizerTest, Scalars);

TYPED_TEST(QuantizerTest, CellsAreClosedBelowOpenAbove) {
  using S = TypeParam;
  const S d = 10;
  // eq. (3): [(i - 0.5) Delta, (i + 0.5) Delta) -> i. Boundaries go to the upper cell.
  for (int i = -50; i <= 50; ++i) {
    const S lo = (S(i) - S(0.5)) * d;
    const S hi = (S(i) + S(0.5)) * d;
    EXPECT_EQ(rkse::quantize_count(lo, d), i) << "lower boundary of cell " << i;
    EXPECT_EQ(rkse::quantize_count(std::nextafter(lo, S(-1e30)), d), i - 1);
    EXPECT_EQ(rkse::quantize_count(std::nextafter(hi, S(-1e30)), d), i) << "just below the upper boundary";
    EXPECT_EQ(rkse::quantize_count(hi, d), i + 1);
    EXPECT_EQ(rkse::quantize_count(S(i) * d, d), i);
    EXPECT_EQ(rkse::quantize(S(i) * d + S(0.3) * d, d), S(i) * d);
  }
}

TYPED_TEST(QuantizerTest, ErrorIsBoundedByHalfStep) {
  using S = TypeParam;
  const S d = S(2.5);
  for (int k = 0; k < 20000; ++k) {
    const S y = S(-1000) + S(k) * S(0.1003);
    const S e = y - rkse::quantize(y, d);  // eq. (4)
    EXPECT_LE(e, S(0.5) * d * (1 + 1e-5f));  // eq. (5)
    EXPECT_GE(e, S(-0.5) * d * (1 + 1e-5f));
  }
}

TEST(Quantizer, FarFromOriginCountsStayExact) {
  // 0.5 m travel is only 5e4 counts at 10 um; a count of 2^40 still converts exactly in double.
  const rkse::Count c = (rkse::Count{1} << 40) + 3;
  EXPECT_EQ(rkse::quantize_count(rkse::count_to_position(c, 1.0), 1.0), c);
  EXPECT_DOUBLE_EQ(rkse::absolute_position(c, 0.25f, 1.0), static_cast<double>(c) + 0.25);
}

TEST(Quantizer, NonFiniteSaturates) {
  EXPECT_EQ(rkse::quantize_count(std::nan(""), 1.0), 0);
  EXPECT_EQ(rkse::quantize_count(HUGE_VAL, 1.0), std::numeric_limits<rkse::Count>::max());
  EXPECT_EQ(rkse::quantize_count(-HUGE_VAL, 1.0), std::numeric_limits<rkse::Count>::min());
}

TEST(Quantizer, GridCheck) {
  EXPECT_TRUE(rkse::is_on_grid(30.0, 10.0));
  EXPECT_TRUE(rkse::is_on_grid(-30.0000000001, 10.0));
  EXPECT_FALSE(rkse::is_on_grid(35.0, 10.0));
}

}  // namespace
