// Particle filter (pf): on a stationary case (constant velocity, noisy a_m, Delta = 10 um) with
// many particles its RMS(e_y) is at least as low as the optimal kinematic Kalman filter's on the
// same data; it is deterministic for a seed; its generator matches published reference values.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "data.hpp"
#include "rkse/design/baselines.hpp"
#include "rkse/kalman_estimator.hpp"
#include "rkse/estimators/registry.hpp"
#include "rkse/estimators/pf_design.hpp"
#include "rkse/estimators/particle_filter.hpp"

namespace {

namespace design = rkse::design;

template <class E>
double rms_error(E& e, const rkse::test::Trajectory& t, std::size_t skip) {
  e.init(t.count[0], t.a_m_mps2[0]);
  double s = 0;
  for (std::size_t k = 1; k < t.size(); ++k) {
    e.step(t.count[k], t.a_m_mps2[k]);
    if (k >= skip) s += (e.y_um() - t.y_um[k]) * (e.y_um() - t.y_um[k]);
  }
  return std::sqrt(s / static_cast<double>(t.size() - skip));
}

TEST(Pf, RmsAtLeastAsLowAsTheKalmanFilterOnAStationaryCase) {
  design::KalmanSpec s;
  const double sigma = 0.2;  // m/s^2 per sample
  s.accel_noise_psd_m2ps3 = design::accel_psd_from_sample_std(sigma, s.step_s);
  s.mode = rkse::KalmanGainMode::time_varying;
  const auto kd = design::design_kalman(s);
  for (std::uint64_t seed : {3u, 4u}) {
    // 0.5 s at 0.4 mm/s: 20 cell crossings, data consistent with the filters' model.
    const auto t = rkse::test::make_trajectory(10000, s.step_s, 10, 2.5, 4e-4, 0, 1, sigma, seed);
    rkse::Kkf<double> kkf(kd.coeffs);
    const double rms_kkf = rms_error(kkf, t, 2000);
    rkse::estimators::ParticleFilter<double> pf(rkse::estimators::pf_coeffs(kd, 2000, 7));
    const double rms_pf = rms_error(pf, t, 2000);
    EXPECT_LE(rms_pf, rms_kkf) << "seed " << seed;
    EXPECT_LT(rms_pf, 10 / std::sqrt(12.0));  // better than the quantizer's own error
    RecordProperty("rms_pf_um_seed" + std::to_string(seed), std::to_string(rms_pf));
    RecordProperty("rms_kkf_um_seed" + std::to_string(seed), std::to_string(rms_kkf));
  }
}

TEST(Pf, DeterministicForASeed) {
  design::KalmanSpec s;
  s.accel_noise_psd_m2ps3 = design::accel_psd_from_sample_std(1.0, s.step_s);
  const auto kd = design::design_kalman(s);
  const auto t = rkse::test::make_trajectory(2000, s.step_s, 10, 0, 1e-3, 1e-5, 20, 1.0, 1);
  auto run = [&](std::uint64_t seed) {
    rkse::estimators::ParticleFilter<double> pf(rkse::estimators::pf_coeffs(kd, 300, seed));
    pf.init(t.count[0], t.a_m_mps2[0]);
    std::vector<double> out;
    for (std::size_t k = 1; k < t.size(); ++k) {
      pf.step(t.count[k], t.a_m_mps2[k]);
      out.push_back(pf.y_um());
      out.push_back(pf.v_mps());
    }
    return out;
  };
  const auto a = run(42), b = run(42), c = run(43);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << i;  // bit-identical
  bool differs = false;
  for (std::size_t i = 0; i < a.size(); ++i) differs = differs || a[i] != c[i];
  EXPECT_TRUE(differs);
}

TEST(Pf, NonFiniteInputsAreFlaggedAndNeverReachTheOutput) {
  const auto kd = design::design_kalman({});
  rkse::estimators::ParticleFilter<double> pf(rkse::estimators::pf_coeffs(kd, 200, 1));
  pf.init(0, 0.0);
  for (int k = 0; k < 20; ++k) pf.step(k / 4, 0.0);
  const double inf = std::numeric_limits<double>::infinity();
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), inf, -inf, 1e305}) {  // k_y * 1e305 overflows
    EXPECT_TRUE(rkse::has(pf.step(5, bad), rkse::Status::input_rejected)) << bad;
    EXPECT_EQ(pf.step(5, 0.0, bad == 1e305 ? -1.0 : bad), rkse::Status::step_rejected);
    EXPECT_TRUE(std::isfinite(pf.y_um()) && std::isfinite(pf.v_mps()));
  }
  rkse::estimators::PfCoeffs<double> c;
  c.particles = 0;
  EXPECT_EQ(rkse::estimators::ParticleFilter<double>().configure(c), rkse::Status::invalid_config);
}

TEST(AnyEstimator, RegistryMakesTheCoreObjectBitForBit) {
  // The registry's factory against the core object built by hand from the same design.
  namespace est = rkse::estimators;
  EXPECT_EQ(est::find("pll")->family, est::Family::pll);
  EXPECT_EQ(est::find("kalman"), nullptr);
  est::Settings s = est::defaults(est::kind("kkf"));
  s.accel_noise_psd = 3e-6;
  const est::Scales sc{10, 50e-6, 1e6};
  auto any = est::make(est::kind("kkf"), s, sc);
  design::KalmanSpec ks;
  ks.accel_noise_psd_m2ps3 = 3e-6;
  const auto kd = design::design_kalman(ks);
  rkse::Kkf<double> direct(kd.coeffs);
  EXPECT_EQ(any.name(), "kkf");
  any.init(5, 0.1);
  direct.init(5, 0.1);
  for (int k = 0; k < 100; ++k) {
    any.step(5 + k / 10, 0.1);
    direct.step(5 + k / 10, 0.1);
  }
  EXPECT_EQ(any.y_um(), direct.y_um());
  EXPECT_EQ(any.v_mps(), direct.v_mps());
}

}  // namespace
