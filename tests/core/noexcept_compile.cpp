// Compiled with -fno-exceptions -fno-rtti (see CMakeLists.txt): instantiates every core class
// for float and double, and checks that the step functions are noexcept.
#include "rkse/bias_estimator.hpp"
#include "rkse/crossing_estimator.hpp"
#include "rkse/estimator_bank.hpp"
#include "rkse/kinematic_estimator.hpp"
#include "rkse/quantizer.hpp"
#include "rkse/sensor_guard.hpp"
#include "rkse/status.hpp"

template class rkse::KinematicEstimator<float>;
template class rkse::KinematicEstimator<double>;
template class rkse::BiasEstimator<float>;
template class rkse::BiasEstimator<double>;
template class rkse::CrossingEstimator<float>;
template class rkse::CrossingEstimator<double>;
template class rkse::KinematicBank<float, 16>;
template class rkse::KinematicBank<double, 16>;
template class rkse::KalmanBank<float, 16>;
template class rkse::KalmanBank<double, 16>;
template class rkse::SensorGuard<rkse::KinematicEstimator<float>, float>;
template class rkse::SensorGuard<rkse::KinematicEstimator<double>, double>;

static_assert(noexcept(rkse::KinematicEstimator<float>{}.step(rkse::Count{0}, 0.0f)), "step must be noexcept");
static_assert(noexcept(rkse::KinematicEstimator<double>{}.step(rkse::Count{0}, 0.0, 1e-3)), "step must be noexcept");
static_assert(noexcept(rkse::KinematicBank<double, 4>{}.step(rkse::Count{0}, 0.0, 1e-3)), "step must be noexcept");
static_assert(noexcept(rkse::KalmanBank<float, 4>{}.step(rkse::Count{0}, 0.0f)), "step must be noexcept");
static_assert(noexcept(rkse::CrossingEstimator<float>{}.step(rkse::Count{0}, 0.0f)), "step must be noexcept");
static_assert(noexcept(rkse::CrossingEstimator<double>{}.step(rkse::Count{0}, 0.0, 1e-3)), "step must be noexcept");
static_assert(noexcept(rkse::BiasEstimator<float>{}.step(rkse::Count{0}, 0.0f)), "step must be noexcept");
static_assert(noexcept(rkse::BiasEstimator<double>{}.step(rkse::Count{0}, 0.0, 1e-3)), "step must be noexcept");
static_assert(noexcept(rkse::quantize_count(1.0f, 1.0f)), "quantizer must be noexcept");

extern "C" int rkse_core_noexcept_anchor() { return 0; }
