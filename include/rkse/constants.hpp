// Constants every layer shares, defined once.
#pragma once

namespace rkse {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kTwoPi = 2 * kPi;

}  // namespace rkse
