// Scenario files: the shipped paper setup, and every kind of bad input with its one-line message.
#include <gtest/gtest.h>

#include <string>

#include "rkse/sim/scenario.hpp"

using namespace rkse::sim;

namespace {

std::string error_of(const std::string& text) {
  try {
    load_scenario_string(text, "x.toml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "accepted";
}

}  // namespace

TEST(Scenario, PaperFileIsTheSetupOfTheExperiment) {
  const Scenario s = load_scenario_file(std::string(RKSE_SOURCE_DIR) + "/scenarios/paper.toml");
  EXPECT_EQ(s.name, "paper");
  EXPECT_EQ(s.plant.mass_kg, 3.31);                  // Table II
  EXPECT_EQ(s.plant.force_constant_n_per_v, 50.0);
  EXPECT_EQ(s.friction.viscous_n_s_per_m, 8.6);
  EXPECT_EQ(s.friction.coulomb_n, 11.5);
  EXPECT_EQ(s.friction.static_n, 3.3);
  EXPECT_EQ(s.friction.stribeck_velocity_mps, 0.023);
  EXPECT_EQ(s.encoder.resolution_um, 10.0);          // eq. (6)
  EXPECT_EQ(s.plant.initial_position_um, 23.0);      // eq. (34)
  EXPECT_EQ(s.accelerometer.noise_form, NoiseForm::variance_per_sample);
  EXPECT_EQ(s.accelerometer.noise_variance_mps2sq, 7.3);
  EXPECT_EQ(s.accelerometer.range_mps2, 39.2);
  EXPECT_EQ(s.loop.estimator_period_s, 50e-6);
  EXPECT_EQ(s.loop.controller_period_s, 2e-4);
  EXPECT_EQ(s.reference.kind, ReferenceKind::sinusoid);
  EXPECT_EQ(s.reference.amplitude_um, 50.0);
  EXPECT_EQ(s.reference.frequency_hz, 10.0);
  EXPECT_EQ(s.estimator.zeta, 0.707);
}

TEST(Scenario, OtherShippedScenariosLoad) {
  for (const char* f : {"step_payload.toml", "point_to_point.toml", "realistic_sensors.toml"})
    EXPECT_NO_THROW(load_scenario_file(std::string(RKSE_SOURCE_DIR) + "/scenarios/" + f)) << f;
}

TEST(Scenario, UnknownKeyAndSection) {
  EXPECT_EQ(error_of("[encoder]\n\nresolutio_um = 10\n"), "x.toml:3: key 'encoder.resolutio_um' = 10: unknown key");
  EXPECT_EQ(error_of("[encodr]\nresolution_um = 10\n"),
            "x.toml:1: key 'encodr' = <table>: unknown section or key");
  EXPECT_EQ(error_of("[plant.extra]\nx = 1\n"), "x.toml:1: key 'plant.extra' = <table>: unknown key");
}

TEST(Scenario, WrongTypes) {
  EXPECT_EQ(error_of("[encoder]\nresolution_um = \"10\"\n"),
            "x.toml:2: key 'encoder.resolution_um' = \"10\": must be a number");
  EXPECT_EQ(error_of("[friction]\nenabled = 1\n"), "x.toml:2: key 'friction.enabled' = 1: must be a boolean");
  EXPECT_EQ(error_of("[accelerometer]\nfilter_order = 1.5\n"),
            "x.toml:2: key 'accelerometer.filter_order' = 1.5: must be an integer");
  EXPECT_EQ(error_of("[reference]\nkind = \"sine\"\n"),
            "x.toml:2: key 'reference.kind' = \"sine\": must be one of \"none\", \"sinusoid\", \"step\", "
            "\"point_to_point\"");
}

TEST(Scenario, NonFiniteAndOutOfRange) {
  EXPECT_EQ(error_of("[encoder]\nresolution_um = nan\n"), "x.toml:2: key 'encoder.resolution_um' = nan: must be finite");
  EXPECT_EQ(error_of("[plant]\nmass_kg = inf\n"), "x.toml:2: key 'plant.mass_kg' = inf: must be finite");
  EXPECT_EQ(error_of("[encoder]\nresolution_um = -3\n"), "x.toml:2: key 'encoder.resolution_um' = -3: must be > 0");
  EXPECT_EQ(error_of("[accelerometer]\nfilter_order = 3\n"),
            "x.toml:2: key 'accelerometer.filter_order' = 3: must be 0 (off), 1 or 2");
  EXPECT_EQ(error_of("[seed]\nvalue = -1\n"), "x.toml:2: key 'seed.value' = -1: must be >= 0");
}

TEST(Scenario, InconsistentRatesNameTheKeyAndLine) {
  EXPECT_EQ(error_of("[loop]\nstep_s = 1e-6\nestimator_period_s = 5.05e-5\n"),
            "x.toml:3: key 'loop.estimator_period_s' = 5.05e-05: must be an integer multiple of loop.step_s = "
            "1e-06 (ratio 50.5)");
  // A default made inconsistent by a key of the file is reported as a default.
  EXPECT_EQ(error_of("[loop]\nstep_s = 3e-6\n").rfind("x.toml: key 'loop.estimator_period_s' = 5e-05 (default)", 0), 0u)
      << error_of("[loop]\nstep_s = 3e-6\n");
}

TEST(Scenario, OneNoiseFormOnly) {
  EXPECT_EQ(error_of("[accelerometer]\nnoise_variance_mps2sq = 1\nnoise_psd_mps2sq_per_hz = 1e-5\n"),
            "x.toml:3: key 'accelerometer.noise_psd_mps2sq_per_hz': give only one of "
            "accelerometer.noise_variance_mps2sq, noise_psd_mps2sq_per_hz, noise_asd_umps2_per_rthz");
  const Scenario s = load_scenario_string("[accelerometer]\nnoise_psd_mps2sq_per_hz = 1e-5\nnoise_period_s = 5e-5\n");
  EXPECT_EQ(s.accelerometer.noise_form, NoiseForm::psd);
  EXPECT_DOUBLE_EQ(s.accelerometer.white_variance_mps2sq(), 1e-5 / (2 * 5e-5));  // S = 2 sigma^2 T_n
}

TEST(Scenario, ParseErrorHasLine) {
  const std::string e = error_of("[plant]\nmass_kg = \n");
  EXPECT_EQ(e.rfind("x.toml:2: TOML parse error:", 0), 0u) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos);
}

TEST(Scenario, MissingFile) {
  EXPECT_THROW(load_scenario_file("/nonexistent/none.toml"), ScenarioError);
}

TEST(Scenario, RoundTripThroughToml) {
  Scenario s = load_scenario_file(std::string(RKSE_SOURCE_DIR) + "/scenarios/point_to_point.toml");
  const std::string text = scenario_to_toml(s);
  const Scenario back = load_scenario_string(text, "roundtrip");
  EXPECT_EQ(scenario_to_toml(back), text);
  EXPECT_EQ(back.accelerometer.noise_form, NoiseForm::asd_um);
  EXPECT_EQ(back.reference.target_um, 20000.0);
  EXPECT_EQ(back.loop.dac_resolution_v, 0.0048828125);
}

// Regression: found by tests/fuzz (fuzz_scenario). A NUL inside a table header made toml++ 3.3
// assert; the loader now rejects control characters with a one-line message naming the line.
TEST(Scenario, ControlCharactersAreRejectedBeforeParsing) {
  const std::string crash("[\0ne\0\0coder]\nresolut]\nresolution_on\xff\x01", 33);
  EXPECT_EQ(error_of(crash), "x.toml:1: control character 0x00 is not allowed in TOML");
  EXPECT_EQ(error_of("[plant]\nmass_kg = 3\x07\n"), "x.toml:2: control character 0x07 is not allowed in TOML");
  EXPECT_EQ(error_of("[plant]\r\n\tmass_kg = 3.0\r\n"), "accepted");  // tab and CRLF stay legal
  // Found by the fuzzer: a non-ASCII bare key made toml++ 3.3 reach __builtin_unreachable (UB).
  EXPECT_EQ(error_of("eeso \xcf\xa4 -esoo =[ -eso =oo =[ 3Alut-"),
            "x.toml:1: non-ASCII character outside a comment (scenario files are ASCII)");
  EXPECT_EQ(error_of("# r in \xc2\xb5m\n[reference]\namplitude_um = 50 # 50 \xc2\xb5m\n"), "accepted");  // comments may
  EXPECT_EQ(error_of("[scenario]\nname = \"st\xc3\xa4ge\"\n"),
            "x.toml:2: non-ASCII character outside a comment (scenario files are ASCII)");  // toml++ 3.3 UB in strings too
  // Also found by the fuzzer: a header that starts with '+' (toml++ asserts only without NDEBUG).
  EXPECT_EQ(error_of("[+encoder]\nresolution_um = 10\n").rfind("x.toml:1: TOML parse error:", 0), 0u);
}

TEST(Scenario, BiasWalkKey) {
  const Scenario s = load_scenario_string("[accelerometer]\nbias_walk_mps2_per_sqrt_s = 1e-3\n", "x.toml");
  EXPECT_EQ(s.accelerometer.bias_walk_mps2_per_sqrt_s, 1e-3);
  const std::string text = scenario_to_toml(s);
  EXPECT_NE(text.find("bias_walk_mps2_per_sqrt_s = 0.001\n"), std::string::npos);
  EXPECT_EQ(scenario_to_toml(load_scenario_string(text, "back")), text);
  EXPECT_EQ(error_of("[accelerometer]\n\nbias_walk_mps2_per_sqrt_s = -1\n"),
            "x.toml:3: key 'accelerometer.bias_walk_mps2_per_sqrt_s' = -1: must be >= 0");
}

TEST(Scenario, EstimatorJitterKeys) {
  const Scenario s = load_scenario_string("[loop]\nestimator_jitter_s = 5e-6\nestimator_jitter_distribution = \"gaussian\"\n", "x.toml");
  EXPECT_EQ(s.loop.estimator_jitter_s, 5e-6);
  EXPECT_EQ(s.loop.estimator_jitter_distribution, JitterDistribution::gaussian);
  const std::string text = scenario_to_toml(s);
  EXPECT_NE(text.find("estimator_jitter_distribution = \"gaussian\"\n"), std::string::npos);
  EXPECT_EQ(scenario_to_toml(load_scenario_string(text, "back")), text);
  EXPECT_EQ(error_of("[loop]\nestimator_jitter_s = 2.5e-5\n"),
            "x.toml:2: key 'loop.estimator_jitter_s' = 2.5e-05: must be shorter than half of loop.estimator_period_s = 5e-05");
  EXPECT_EQ(error_of("[loop]\nestimator_jitter_s = 2.5e-7\n"),
            "x.toml:2: key 'loop.estimator_jitter_s' = 2.5e-07: must be an integer multiple of loop.step_s = 1e-06 (ratio 0.25)");
  // Gaussian: any standard deviation, but the truncation at 4 sigma must stay within T / 2.
  EXPECT_EQ(error_of("[loop]\nestimator_jitter_s = 2.5e-7\nestimator_jitter_distribution = \"gaussian\"\n"), "accepted");
  EXPECT_EQ(error_of("[loop]\nestimator_jitter_distribution = \"gaussian\"\nestimator_jitter_s = 7e-6\n"),
            "x.toml:3: key 'loop.estimator_jitter_s' = 7e-06: 4 standard deviations must be shorter than half of "
            "loop.estimator_period_s = 5e-05 (the normal is truncated there)");
  EXPECT_EQ(error_of("[loop]\nestimator_jitter_distribution = \"cauchy\"\n"),
            "x.toml:2: key 'loop.estimator_jitter_distribution' = \"cauchy\": must be one of \"uniform\", \"gaussian\"");
  EXPECT_EQ(error_of("[loop]\nestimator_jitter_s = -1e-6\n"), "x.toml:2: key 'loop.estimator_jitter_s' = -1e-06: must be >= 0");
}

TEST(Scenario, OutputRateAndLatencyKeys) {
  const Scenario s = load_scenario_string("[accelerometer]\noutput_rate_hz = 3200\nlatency_s = 3e-4\n", "x.toml");
  EXPECT_EQ(s.accelerometer.output_rate_hz, 3200.0);
  EXPECT_EQ(s.accelerometer.latency_s, 3e-4);
  const std::string text = scenario_to_toml(s);
  EXPECT_EQ(scenario_to_toml(load_scenario_string(text, "back")), text);
  EXPECT_EQ(error_of("[accelerometer]\noutput_rate_hz = 2e6\n"),
            "x.toml:2: key 'accelerometer.output_rate_hz' = 2e+06: must be <= 1 / loop.step_s = 1e+06 (one "
            "conversion a plant step at most)");
  EXPECT_EQ(error_of("[accelerometer]\noutput_rate_hz = -1\n"), "x.toml:2: key 'accelerometer.output_rate_hz' = -1: must be >= 0");
  EXPECT_EQ(error_of("[accelerometer]\nlatency_s = 2.5e-7\n"),
            "x.toml:2: key 'accelerometer.latency_s' = 2.5e-07: must be an integer multiple of loop.step_s = 1e-06 (ratio 0.25)");
  EXPECT_EQ(error_of("[accelerometer]\nlatency_s = 0.2\n"), "x.toml:2: key 'accelerometer.latency_s' = 0.2: must be <= 0.1 s");
}

TEST(Scenario, ComplianceKeys) {
  const Scenario s = load_scenario_string(
      "[compliance]\nenabled = true\nfrequency_hz = 180\ndamping_ratio = 0.04\nmass_ratio = 0.3\n", "x.toml");
  EXPECT_TRUE(s.compliance.enabled);
  EXPECT_EQ(s.compliance.frequency_hz, 180.0);
  EXPECT_EQ(s.compliance.damping_ratio, 0.04);
  EXPECT_EQ(s.compliance.mass_ratio, 0.3);
  const std::string text = scenario_to_toml(s);
  EXPECT_NE(text.find("[compliance]\nenabled = true\nfrequency_hz = 180.0\n"), std::string::npos) << text;
  EXPECT_EQ(scenario_to_toml(load_scenario_string(text, "back")), text);
  EXPECT_EQ(error_of("[compliance]\nenabled = 1\n"), "x.toml:2: key 'compliance.enabled' = 1: must be a boolean");
  EXPECT_EQ(error_of("[compliance]\nfrequency_hz = 0\n"), "x.toml:2: key 'compliance.frequency_hz' = 0: must be > 0");
  EXPECT_EQ(error_of("[compliance]\ndamping_ratio = -0.1\n"), "x.toml:2: key 'compliance.damping_ratio' = -0.1: must be >= 0");
  EXPECT_EQ(error_of("[compliance]\ndamping_ratio = 11\n"), "x.toml:2: key 'compliance.damping_ratio' = 11: must be <= 10");
  EXPECT_EQ(error_of("[compliance]\nmass_ratio = 101\n"), "x.toml:2: key 'compliance.mass_ratio' = 101: must be <= 100");
  EXPECT_EQ(error_of("[compliance]\nmass_ratio = 1\nfrequency_hz = 8000\n"), "accepted");  // off: not checked against the step
  EXPECT_EQ(error_of("[compliance]\nenabled = true\nmass_ratio = 1\nfrequency_hz = 8000\n"),
            "x.toml:4: key 'compliance.frequency_hz' = 8000: must be <= 7071.07 (the coupled mode, frequency_hz sqrt(1 + "
            "mass_ratio) max(1, 2 damping_ratio sqrt(1 + mass_ratio)), below 0.01 / loop.step_s)");
  EXPECT_EQ(error_of("[compliance]\nenabled = true\nfrequency_hz = 8000\n"), "accepted");  // no reaction: exact
  EXPECT_EQ(error_of("[compliance]\nenabled = true\ndamping_ratio = 2\nfrequency_hz = 30000\n"),
            "x.toml:4: key 'compliance.frequency_hz' = 30000: must be <= 25000 (frequency_hz max(1, 2 damping_ratio) "
            "below 0.1 / loop.step_s)");
}
