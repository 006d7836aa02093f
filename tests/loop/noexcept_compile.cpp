// Compiled with -fno-exceptions -fno-rtti (see CMakeLists.txt): instantiates the closed-loop core
// classes for float and double and checks that their steps are noexcept.
#include "rkse/disturbance_observer.hpp"
#include "rkse/imp_controller.hpp"
#include "rkse/bias_estimator.hpp"
#include "rkse/crossing_estimator.hpp"
#include "rkse/diff_estimator.hpp"
#include "rkse/kalman_estimator.hpp"
#include "rkse/pll_estimator.hpp"
#include "rkse/servo.hpp"

template class rkse::AccelDob<float>;
template class rkse::AccelDob<double>;
template class rkse::PositionDob<float>;
template class rkse::PositionDob<double>;
template class rkse::ImpController<float>;
template class rkse::ImpController<double>;
template class rkse::Servo<float>;
template class rkse::Servo<double>;
template class rkse::Servo<float, rkse::CrossingEstimator<float>>;
template class rkse::Servo<double, rkse::BiasEstimator<double>>;
template class rkse::Servo<float, rkse::Kkf<float>>;
template class rkse::Servo<double, rkse::KkfBias<double>>;
template class rkse::Servo<float, rkse::PllEstimator<float>>;
template class rkse::Servo<double, rkse::DiffEstimator<double>>;

static_assert(noexcept(rkse::AccelDob<float>{}.step(0.0f, 0.0f)), "DOB step must be noexcept");
static_assert(noexcept(rkse::PositionDob<double>{}.step(rkse::Count{0}, 0.0)), "DOB step must be noexcept");
static_assert(noexcept(rkse::ImpController<float>{}.step(0.0f, 0.0f, 0.0f, 0.0f)), "IMP step must be noexcept");
static_assert(noexcept(rkse::Servo<float>{}.step(rkse::Count{0}, 0.0f, 0.0f)), "servo step must be noexcept");
static_assert(noexcept(rkse::Servo<double>{}.estimator_step(rkse::Count{0}, 0.0)), "servo step must be noexcept");
static_assert(noexcept(rkse::Servo<double>{}.configure(rkse::ServoCoeffs<double>{})), "configure must be noexcept");
static_assert(noexcept(rkse::Servo<float>{}.step_edge(rkse::Count{0}, 0.0f, 0.0f, 0.0f)), "servo step must be noexcept");
static_assert(noexcept(rkse::Servo<double, rkse::CrossingEstimator<double>>{}.estimator_step_edge(rkse::Count{0}, 0.0, 0.0)),
              "servo step must be noexcept");
static_assert(noexcept(rkse::Servo<float, rkse::PllEstimator<float>>{}.step(rkse::Count{0}, 0.0f, 0.0f)),
              "servo step must be noexcept");
static_assert(noexcept(rkse::Servo<double, rkse::KkfBias<double>>{}.estimator_step(rkse::Count{0}, 0.0)),
              "servo step must be noexcept");

extern "C" int rkse_loop_noexcept_anchor() { return 0; }
