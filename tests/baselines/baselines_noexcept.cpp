// Compiled with -fno-exceptions -fno-rtti: instantiates every baseline core class for float and
// double and checks that the step functions are noexcept.
#include "rkse/diff_estimator.hpp"
#include "rkse/kalman_estimator.hpp"
#include "rkse/pll_estimator.hpp"

template class rkse::KalmanEstimator<float, 2>;
template class rkse::KalmanEstimator<double, 2>;
template class rkse::KalmanEstimator<float, 3>;
template class rkse::KalmanEstimator<double, 3>;
template class rkse::PllEstimator<float>;
template class rkse::PllEstimator<double>;
template class rkse::DiffEstimator<float>;
template class rkse::DiffEstimator<double>;

static_assert(noexcept(rkse::Kkf<float>{}.step(rkse::Count{0}, 0.0f)), "step must be noexcept");
static_assert(noexcept(rkse::KkfBias<double>{}.step(rkse::Count{0}, 0.0, 1e-3)), "step must be noexcept");
static_assert(noexcept(rkse::PllEstimator<float>{}.step(rkse::Count{0}, 0.0f, 1e-3f)), "step must be noexcept");
static_assert(noexcept(rkse::DiffEstimator<double>{}.step(rkse::Count{0}, 0.0)), "step must be noexcept");

extern "C" int rkse_baselines_noexcept_anchor() { return 0; }
