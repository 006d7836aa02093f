// Particle-filter coefficients from the same noise model as the kinematic Kalman filter.
#pragma once
#include <cstdint>

#include "rkse/design/baselines.hpp"
#include "rkse/estimators/particle_filter.hpp"

namespace rkse::estimators {

/// Same Phi, Gamma, Q (process noise = accelerometer noise) as `kalman` (2 states), N particles,
/// seed, likelihood roll-off s = soft_fraction * Delta. Throws DesignError naming the parameter.
PfCoeffs<double> pf_coeffs(const design::KalmanDesign& kalman, std::int64_t particles, std::uint64_t seed,
                           double soft_fraction = 0.01);

}  // namespace rkse::estimators
