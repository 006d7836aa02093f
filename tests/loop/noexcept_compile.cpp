// Compiled with -fno-exceptions -fno-rtti (see CMakeLists.txt): instantiates the closed-loop core
// classes for float and double and checks that their steps are noexcept.
#include "rkse/disturbance_observer.hpp"
#include "rkse/imp_controller.hpp"
#include "rkse/servo.hpp"

template class rkse::AccelDob<float>;
template class rkse::AccelDob<double>;
template class rkse::PositionDob<float>;
template class rkse::PositionDob<double>;
template class rkse::ImpController<float>;
template class rkse::ImpController<double>;
template class rkse::Servo<float>;
template class rkse::Servo<double>;

static_assert(noexcept(rkse::AccelDob<float>{}.step(0.0f, 0.0f)), "DOB step must be noexcept");
static_assert(noexcept(rkse::PositionDob<double>{}.step(rkse::Count{0}, 0.0)), "DOB step must be noexcept");
static_assert(noexcept(rkse::ImpController<float>{}.step(0.0f, 0.0f, 0.0f, 0.0f)), "IMP step must be noexcept");
static_assert(noexcept(rkse::Servo<float>{}.step(rkse::Count{0}, 0.0f, 0.0f)), "servo step must be noexcept");
static_assert(noexcept(rkse::Servo<double>{}.estimator_step(rkse::Count{0}, 0.0)), "servo step must be noexcept");
static_assert(noexcept(rkse::Servo<double>{}.configure(rkse::ServoCoeffs<double>{})), "configure must be noexcept");

extern "C" int rkse_loop_noexcept_anchor() { return 0; }
