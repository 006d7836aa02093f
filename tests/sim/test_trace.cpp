// The simulator's output, bit for bit: a hash of every sample of several runs (the scenario files,
// and one that switches on every model option: ripple, second-order sensor with noise through it,
// coloured noise, ADC, scale and bias, noise disturbance, payload, DAC, point-to-point reference,
// jitter and glitch faults; a frictionless plant), and of the plant and sensors stepped at every
// 1 us step as in BM_SimPlantSensors. The expected values were recorded from the simulator before
// its speed-up (issue 16, item 7, commit 31b45e1) on x86-64 Linux with glibc (the plant's std::exp
// and the references' std::sin come from the C library; everything else is IEEE arithmetic with
// -ffp-contract=off). A change to the simulator that changes any bit of any run fails here.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>

#include "rkse/sim/plant.hpp"
#include "rkse/sim/scenario.hpp"
#include "rkse/sim/sensors.hpp"
#include "rkse/sim/simulator.hpp"

using namespace rkse::sim;

namespace {

// FNV-1a over the bytes of each value.
struct Hash {
  std::uint64_t h = 0xcbf29ce484222325ull;
  void bytes(const void* p, std::size_t n) {
    const unsigned char* c = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ c[i]) * 0x100000001b3ull;
  }
  void add(double x) { bytes(&x, sizeof x); }
  void add(std::int64_t x) { bytes(&x, sizeof x); }
};

void add_sample(Hash& hs, const Sample& smp) {
  hs.add(smp.step);
  hs.add(smp.t_s);
  hs.add(smp.y_um);
  hs.add(smp.v_mps);
  hs.add(smp.a_mps2);
  hs.add(smp.count);
  hs.add(smp.y_q_um);
  hs.add(smp.a_m_mps2);
  hs.add(smp.u_v);
  hs.add(smp.d_n);
  hs.add(smp.h_s);
  hs.add(smp.ref.y_um);
  hs.add(static_cast<std::int64_t>(smp.faults));
  hs.add(static_cast<std::int64_t>(smp.stuck));
}

// Hash of every estimator and controller sample of a run with the built-in PID, and of its result.
std::uint64_t run_hash(const Scenario& s) {
  Hash hs;
  Simulator sim(s);
  const RunResult r = sim.run([&](const Sample& smp) { add_sample(hs, smp); });
  EXPECT_TRUE(r.ok()) << s.name;
  hs.add(r.steps);
  hs.add(static_cast<std::int64_t>(r.amplifier_saturations));
  hs.add(static_cast<std::int64_t>(r.accel_saturated_samples));
  return hs.h;
}

Scenario every_option() {
  Scenario s;
  s.seed = 77;
  s.plant.initial_position_um = -17;
  s.plant.payload_kg = 0.4;
  s.friction.ripple_amplitude_n = 0.8;
  s.friction.ripple_period_m = 1e-3;
  s.friction.ripple_phase_rad = 0.3;
  s.disturbance.kind = DisturbanceKind::noise;
  s.disturbance.amplitude_n = 1.5;
  s.disturbance.bandwidth_hz = 300;
  s.accelerometer.filter_order = 2;
  s.accelerometer.noise_through_filter = true;
  s.accelerometer.bandwidth_hz = 800;
  s.accelerometer.colored_psd_mps2sq_per_hz = 1e-4;
  s.accelerometer.colored_corner_hz = 3;
  s.accelerometer.adc_resolution_mps2 = 0.005;
  s.accelerometer.scale_factor_error = 0.01;
  s.accelerometer.bias_mps2 = 0.02;
  s.accelerometer.noise_period_s = 2e-6;
  s.loop.dac_resolution_v = 1e-3;
  s.loop.duration_s = 0.08;
  s.reference.kind = ReferenceKind::point_to_point;
  s.reference.start_time_s = 0.005;
  s.reference.target_um = 3000;
  FaultParams jitter;
  jitter.kind = FaultKind::jitter;
  jitter.start_s = 0.01;
  jitter.duration_s = 0.02;
  jitter.jitter_s = 10e-6;
  FaultParams glitch;
  glitch.kind = FaultKind::encoder_glitch;
  glitch.start_s = 0.04;
  glitch.counts = 5;
  s.faults = {jitter, glitch};
  return s;
}

// The loop of BM_SimPlantSensors: plant, accelerometer and encoder at every 1 us step.
std::uint64_t full_rate_hash(std::int64_t steps) {
  Scenario s;
  const double h = s.loop.step_s;
  Plant plant(s.plant, s.friction);
  Encoder encoder(s.encoder);
  Accelerometer accel(s.accelerometer, h, s.seed);
  const double w = kTwoPi * 10.0, r_m = 50e-6, m = s.plant.effective_mass_kg();
  Hash hs;
  double f = 0;
  for (std::int64_t k = 0; k < steps; ++k) {
    if (k % 200 == 0) {
      const double t = static_cast<double>(k) * h;
      f = m * (-r_m * w * w * std::sin(w * t)) + 14.8 * (std::cos(w * t) > 0 ? 1 : -1);
    }
    plant.step(f, h);
    accel.step(plant.mean_a_mps2());
    hs.add(plant.y_m());
    hs.add(plant.v_mps());
    hs.add(plant.mean_a_mps2());
    hs.add(encoder.count(plant.y_um()));
    hs.add(accel.output());
  }
  return hs.h;
}

std::string scenario_path(const char* name) { return std::string(RKSE_SOURCE_DIR) + "/scenarios/" + name; }

// Set RKSE_PRINT_TRACE_HASHES=1 to print the values (to record them again after a deliberate change).
void check(const char* what, std::uint64_t got, std::uint64_t want) {
  if (std::getenv("RKSE_PRINT_TRACE_HASHES")) std::printf("%s: 0x%016llxull\n", what, static_cast<unsigned long long>(got));
  EXPECT_EQ(got, want) << what;
}

}  // namespace

TEST(Trace, ScenarioFilesBitForBit) {
  check("paper.toml", run_hash(load_scenario_file(scenario_path("paper.toml"))), 0x58e9a3347b7f493bull);
  check("point_to_point.toml", run_hash(load_scenario_file(scenario_path("point_to_point.toml"))), 0xa65d8cb38ec8d727ull);
  check("step_payload.toml", run_hash(load_scenario_file(scenario_path("step_payload.toml"))), 0xf8abfc9806fe44cbull);
}

TEST(Trace, EveryModelOptionBitForBit) {
  check("every option", run_hash(every_option()), 0x1852a252de73ec59ull);
  Scenario s = every_option();
  s.friction.enabled = false;
  s.disturbance.kind = DisturbanceKind::sinusoid;
  s.disturbance.frequency_hz = 40;
  check("frictionless", run_hash(s), 0xcab019fe69c501f6ull);
}

TEST(Trace, PlantAndSensorsAtEveryStepBitForBit) { check("full rate", full_rate_hash(400000), 0x377572f5f95797c7ull); }

// The keys of the sensors' imperfections (compliance, output data rate, latency, permanent jitter,
// bias walk) at their defaults are off: written out explicitly by scenario_to_toml and read back,
// the scenario files and the every-option run are the recorded traces above, bit for bit.
TEST(Trace, ImperfectionKeysAtTheirDefaultsChangeNothing) {
  const auto again = [](const Scenario& s) {
    const std::string text = scenario_to_toml(s);
    for (const char* key : {"bias_walk_mps2_per_sqrt_s = 0.0\n", "estimator_jitter_s = 0.0\n",
                            "output_rate_hz = 0.0\n", "latency_s = 0.0\n", "[compliance]\nenabled = false\n"})
      EXPECT_NE(text.find(key), std::string::npos) << key;
    return load_scenario_string(text, "written.toml");
  };
  check("paper.toml written", run_hash(again(load_scenario_file(scenario_path("paper.toml")))), 0x58e9a3347b7f493bull);
  check("every option written", run_hash(again(every_option())), 0x1852a252de73ec59ull);
}

// Compliance switched off keeps its other keys out of the run: any frequency, damping and mass
// ratio with enabled = false is the recorded trace.
TEST(Trace, ComplianceOffIgnoresItsParameters) {
  Scenario s = load_scenario_file(scenario_path("paper.toml"));
  s.compliance.frequency_hz = 37;
  s.compliance.damping_ratio = 0.5;
  s.compliance.mass_ratio = 2;
  check("paper.toml, compliance off", run_hash(s), 0x58e9a3347b7f493bull);
}

// The imperfections on (scenarios/realistic_sensors.toml: compliance with a reaction, a 4 kHz
// output register with latency, a bias walk, uniform clock jitter; and the gaussian jitter), bit
// for bit as recorded when they were added (x86-64 Linux, glibc), so that a change that moves
// any of their bits shows here, as for the rest.
TEST(Trace, ImperfectionsBitForBit) {
  Scenario s = load_scenario_file(scenario_path("realistic_sensors.toml"));
  check("realistic_sensors.toml", run_hash(s), 0xdc7fe7e9762e2815ull);
  s.loop.estimator_jitter_distribution = JitterDistribution::gaussian;
  s.compliance.mass_ratio = 0;
  check("gaussian jitter, no reaction", run_hash(s), 0xdc574b0eb525c5adull);
}
