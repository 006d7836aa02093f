#include "rkse/estimators/particle_filter.hpp"

#include "rkse/estimators/any_estimator.hpp"
#include "rkse/estimators/pf_design.hpp"

namespace rkse::estimators {

template class ParticleFilter<float>;
template class ParticleFilter<double>;
template class AnyEstimator<float>;
template class AnyEstimator<double>;

PfCoeffs<double> pf_coeffs(const design::KalmanDesign& kalman, std::int64_t particles, std::uint64_t seed,
                           double soft_fraction) {
  if (kalman.states != 2)
    throw design::DesignError("bias_state", "the particle filter models 2 states (y, v); design the kkf without bias");
  if (particles < 1)
    throw design::DesignError("particles", "= " + std::to_string(particles) + ": must be >= 1");
  design::require_positive("soft_fraction", soft_fraction);
  PfCoeffs<double> c;
  c.ky = kalman.coeffs.ky;
  c.delta_um = kalman.coeffs.delta_um;
  c.step_s = kalman.coeffs.step_s;
  c.q_w = kalman.coeffs.q_w;
  c.noise_held = kalman.coeffs.noise_held;
  c.particles = particles;
  c.seed = seed;
  c.soft_um = soft_fraction * kalman.coeffs.delta_um;
  c.initial_v_std_mps = kalman.spec.initial_v_std_mps;
  return c;
}

}  // namespace rkse::estimators
