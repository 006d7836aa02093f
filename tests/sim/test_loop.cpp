// Multi-rate loop: rate checks, tick schedule and ZOH, DAC, saturation, travel limits,
// reproducibility, the closed-loop step response against its closed form, and driving the core's
// estimator step objects.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "rkse/detail/expm_zoh.hpp"
#include "rkse/kinematic_estimator.hpp"
#include "rkse/sim/simulator.hpp"

using namespace rkse::sim;

namespace {

Scenario short_paper(double duration_s = 0.02) {
  Scenario s;
  s.plant.initial_position_um = 23;
  s.loop.duration_s = duration_s;
  return s;
}

}  // namespace

TEST(Loop, RejectsPeriodsThatAreNotMultiplesOfTheStep) {
  Scenario s = short_paper();
  s.loop.estimator_period_s = 50.5e-6;
  try {
    Simulator sim(s);
    FAIL() << "accepted 50.5 us";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.parameter(), "loop.estimator_period_s");
    EXPECT_NE(std::string(e.what()).find("5.05e-05"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("integer multiple"), std::string::npos) << e.what();
  }
  s = short_paper();
  s.loop.controller_period_s = 0.5e-6;
  EXPECT_THROW(Simulator{s}, ConfigError);
  s = short_paper();
  s.accelerometer.noise_period_s = 1.5e-6;
  EXPECT_THROW(Simulator{s}, ConfigError);
  s = short_paper();
  s.loop.step_s = 2e-6;  // 50 us and 0.2 ms are still multiples, the 1 us noise period is not
  EXPECT_THROW(Simulator{s}, ConfigError);
  s.accelerometer.noise_period_s = 2e-6;
  EXPECT_NO_THROW(Simulator{s});
}

TEST(Loop, TickScheduleAndZeroOrderHold) {
  Scenario s = short_paper(0.01);
  Simulator sim(s);
  std::vector<double> est_t, ctl_t;
  std::vector<double> u_seen;
  int calls = 0;
  const RunResult r = sim.run([&](const Sample& smp) {
        est_t.push_back(smp.t_s);
        u_seen.push_back(smp.u_v);
      },
      [&](const Sample& smp) {
        ctl_t.push_back(smp.t_s);
        return 0.01 * ++calls;  // distinct value per update
      });
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.steps, 10000);
  ASSERT_EQ(est_t.size(), 200u);  // 10 ms / 50 us, t in [0, 10 ms)
  ASSERT_EQ(ctl_t.size(), 50u);   // 10 ms / 0.2 ms
  for (std::size_t i = 0; i < est_t.size(); ++i) EXPECT_DOUBLE_EQ(est_t[i], i * 50e-6);
  for (std::size_t i = 0; i < ctl_t.size(); ++i) EXPECT_DOUBLE_EQ(ctl_t[i], i * 2e-4);
  // The estimator sees the u held since the last controller update: constant over 4 samples.
  for (std::size_t i = 1; i < u_seen.size(); ++i) {
    const double expected = 0.01 * static_cast<double>((i - 1) / 4 + 1);
    EXPECT_NEAR(u_seen[i], expected, 1e-15) << i;
  }
  EXPECT_EQ(u_seen[0], 0.0);
}

TEST(Loop, DacQuantisationAndAmplifierSaturation) {
  Scenario s = short_paper(0.001);
  s.loop.dac_resolution_v = 0.01;
  Simulator sim(s);
  std::vector<double> u;
  sim.run([&](const Sample& smp) { u.push_back(smp.u_v); }, [](const Sample&) { return 0.123456; });
  EXPECT_NEAR(u.back(), 0.12, 1e-15);
  Scenario s2 = short_paper(0.001);
  Simulator sim2(s2);
  u.clear();
  const RunResult r = sim2.run([&](const Sample& smp) { u.push_back(smp.u_v); }, [](const Sample&) { return 25.0; });
  EXPECT_EQ(u.back(), 10.0);
  EXPECT_EQ(r.amplifier_saturations, r.controller_updates);
}

TEST(Loop, LeavingTheTravelIsAnErrorNotAClamp) {
  Scenario s = short_paper(1.0);
  s.friction.enabled = false;
  s.plant.travel_max_m = 0.001;  // 1 mm
  Simulator sim(s);
  double last_y = 0;
  const RunResult r = sim.run([&](const Sample& smp) { last_y = smp.y_um; }, [](const Sample&) { return 1.0; });
  EXPECT_TRUE(r.travel_limit_exceeded);
  EXPECT_FALSE(r.completed);
  EXPECT_FALSE(r.ok());
  // Frictionless: y = y0 + k_f u t^2 / (2 M) reaches 1 mm at t = sqrt(2 M (1e-3 - 23e-6) / 50).
  const double t_cross = std::sqrt(2 * 3.31 * (1e-3 - 23e-6) / 50.0);
  EXPECT_NEAR(r.travel_limit_time_s, t_cross, 2e-6);
  EXPECT_LE(last_y, 1000.0);
}

TEST(Loop, SameSeedSameBitsDifferentSeedDifferentTrace) {
  auto trace = [](std::uint64_t seed) {
    Scenario s = short_paper(0.02);
    s.seed = seed;
    Simulator sim(s);
    std::vector<double> v;
    sim.run([&](const Sample& smp) {
      v.push_back(smp.a_m_mps2);
      v.push_back(smp.y_um);
      v.push_back(smp.u_v);
    });
    return v;
  };
  const auto a = trace(1), b = trace(1), c = trace(2);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << i;  // identical bits
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i) differ += a[i] != c[i];
  EXPECT_GT(differ, a.size() / 4);
}

// Closed-loop step response: the scenario's PID on a frictionless plant, triple pole at -w, has
// the error e(t) = exp(-w t) (1 - 2 w t + (w t)^2 / 2) for a unit step in continuous time
// (Y/R = (3w s^2 + 3w^2 s + w^3) / (s + w)^3). At T_s = 0.2 ms and w = 2 pi 20 rad/s the discrete
// loop follows it to a few % of the step: the derivative kick, an impulse in continuous time, is
// one T_s-long pulse here. The step is small (10 um) so that the kick (1.2 V) stays below the
// amplifier's limit.
TEST(Loop, PidStepResponseMatchesClosedForm) {
  Scenario s;
  s.plant.initial_position_um = 0;
  s.friction.enabled = false;
  s.accelerometer.noise_variance_mps2sq = 0;
  s.reference.kind = ReferenceKind::step;
  s.reference.step_um = 10;
  s.reference.start_time_s = 0.01;  // the PID starts at rest, then sees the step (and its kick)
  s.controller.bandwidth_hz = 20;
  s.controller.derivative_filter_hz = 20000;
  s.loop.duration_s = 0.16;
  Simulator sim(s);
  const double w = kTwoPi * 20;
  double worst = 0;
  sim.run([&](const Sample& smp) {
    const double t = smp.t_s - 0.01;
    if (t < 0) return;
    const double e_ref = std::exp(-w * t) * (1 - 2 * w * t + 0.5 * w * t * w * t);
    worst = std::fmax(worst, std::fabs((10 - smp.y_um) / 10 - e_ref));
  });
  EXPECT_LT(worst, 0.04);
}

// The loop drives the core's RKSE step object as firmware would. A property independent of the
// gains: with the saturation reset every sample, |y_hat - y_q| <= Delta/2 after each sample, hence
// |y_hat - y| <= Delta at every sample (eq. (5), (24)).
TEST(Loop, DrivesCoreEstimatorStepObjects) {
  Scenario s = short_paper(0.1);
  Simulator sim(s);
  const double fn = 30, zeta = 0.707, ky = 1e6;
  rkse::EstimatorCoeffs<double> c;
  c.l1 = 4 * kPi * zeta * fn;           // eq. (33)
  c.l2 = 4 * kPi * kPi * fn * fn / ky;
  c.delta_um = s.encoder.resolution_um;
  c.step_s = s.loop.estimator_period_s;
  c.reset_interval_s = s.loop.estimator_period_s;
  // H of eq. (17) needs P of eq. (18); any H with h1 = 1 keeps the bound tested here.
  c.h1 = 1;
  c.h2 = 0;
  rkse::detail::zoh_kinematic(c.l1, c.l2, c.ky, c.b, c.step_s, c.phi, c.gamma_u);
  rkse::KinematicEstimator<double> rkse_est(c, rkse::ResetMode::reset);
  double worst = 0;
  int transitions = 0;
  bool first = true;
  sim.run([&](const Sample& smp) {
    if (first) {
      rkse_est.init(smp.count, smp.a_m_mps2);
      first = false;
      return;
    }
    const rkse::Status st = rkse_est.step(smp.count, smp.a_m_mps2);
    if (rkse::has(st, rkse::Status::transition_reset)) ++transitions;
    worst = std::fmax(worst, std::fabs(rkse_est.y_um() - smp.y_um));
  });
  EXPECT_LE(worst, s.encoder.resolution_um + 1e-9);
  EXPECT_GT(transitions, 10);  // 50 um at 10 Hz crosses many 10 um cells
}

// Disturbance on a free mass (no friction, 0 V): a step d = 2 N from t0 gives
// y(t) = y0 - d (t - t0)^2 / (2 (M + m_p)); band-limited noise has the configured standard deviation.
TEST(Loop, StepDisturbanceAcceleratesTheFreeMass) {
  Scenario s = short_paper(0.05);
  s.friction.enabled = false;
  s.controller.kind = ControllerKind::none;
  s.plant.payload_kg = 1.0;
  s.disturbance.kind = DisturbanceKind::step;
  s.disturbance.amplitude_n = 2.0;
  s.disturbance.start_time_s = 0.01;
  Simulator sim(s);
  double worst = 0;
  sim.run([&](const Sample& smp) {
    const double t = std::fmax(smp.t_s - 0.01, 0.0);
    const double y = 23.0 - 1e6 * 2.0 * t * t / (2 * 4.31);
    worst = std::fmax(worst, std::fabs(smp.y_um - y));
  });
  EXPECT_LT(worst, 1e-6);
}

TEST(Loop, NoiseDisturbanceHasConfiguredStd) {
  DisturbanceParams p;
  p.kind = DisturbanceKind::noise;
  p.amplitude_n = 0.5;
  p.bandwidth_hz = 1000;
  Disturbance d(p, 1e-6, 4);
  double s2 = 0;
  const int n = 4000000;  // 25000 correlation times
  for (int k = 0; k < n; ++k) {
    const double x = d.next(k * 1e-6);
    s2 += x * x;
  }
  EXPECT_NEAR(std::sqrt(s2 / n) / 0.5, 1.0, 0.03);
}

TEST(Loop, EncoderOffsetShiftsTheGridNotThePlant) {
  // encoder.offset_um = phi: the encoder counts y + phi and every Sample position is in that
  // frame; the plant, the PID (on the plant's position) and the reference are not moved.
  Scenario s;
  s.loop.duration_s = 0.05;
  Scenario o = s;
  o.encoder.offset_um = 3.7;
  std::vector<double> y0, y1;
  Simulator(s).run([&](const Sample& smp) { y0.push_back(smp.y_um); });
  bool all_in_cell = true;
  Simulator(o).run([&](const Sample& smp) {
    y1.push_back(smp.y_um);
    all_in_cell = all_in_cell && std::fabs(smp.y_um - smp.y_q_um) <= 5.0 && smp.count == rkse::quantize_count(smp.y_um, 10.0);
  });
  ASSERT_EQ(y0.size(), y1.size());
  for (std::size_t i = 0; i < y0.size(); ++i) ASSERT_NEAR(y1[i] - 3.7, y0[i], 1e-9) << i;
  EXPECT_TRUE(all_in_cell);
}
