// rkse tune (issue 21) against the truth: the log twin identifies what a simulated accelerometer
// really has (its filter's lag, its scale error and bias, its noise), its surrogates carry the
// identified noise, the criterion's choice on validation logs with the truth hidden is close to the
// best setting against the truth (the oracle), a log without motion is reported undecided, a given
// setting is held fixed, and with a truth column the choice is the truth's best.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "rkse/io/errors.hpp"
#include "rkse/sim/scenario.hpp"
#include "rkse/studies/tune_validation.hpp"
#include "rkse/studies/validation_logs.hpp"
#include "rkse/tools/log_twin.hpp"

namespace {

using namespace rkse::studies;
using namespace rkse::tools;
namespace sim = rkse::sim;

const std::string kDir = std::string(RKSE_SOURCE_DIR) + "/scenarios/validation";

sim::Scenario validation(const std::string& name) { return sim::load_scenario_file(kDir + "/" + name + ".toml"); }

LoadedLog loaded(const sim::Scenario& s, const std::string& estimator = "rkse") {
  ReplayOptions o;
  o.estimator = estimator;
  o.resolution_um = s.encoder.resolution_um;
  std::istringstream in(log_csv(simulate_log(s)));
  return load_log(o, in, s.name);
}

// The sensor's filter, scale error and bias as the twin finds them, against the simulator's: a
// first-order filter of corner f lags a slow motion by 1 / (2 pi f); a scale error and a bias are
// what a_m = (1 + s) a + b says.
TEST(LogTwin, IdentifiesTheAccelerometersFilterScaleAndBias) {
  sim::Scenario s = validation("lpf1_100hz_sine10hz5mm_4k");
  const LogTwin lag = identify_twin(loaded(validation_instance(s, 1)));
  EXPECT_NEAR(lag.accel.lag_s, 1 / (2 * sim::kPi * 100), 0.15 / (2 * sim::kPi * 100));
  s.accelerometer.filter_order = 0;
  s.accelerometer.scale_factor_error = 0.03;
  s.accelerometer.bias_mps2 = 0.2;
  const LogTwin sb = identify_twin(loaded(validation_instance(s, 1)));
  EXPECT_LE(sb.accel.lag_s, s.loop.estimator_period_s + 1e-12);  // no filter: at most one period (measured: one)
  EXPECT_NEAR(sb.accel.scale_error, 0.03, 0.005);
  EXPECT_NEAR(sb.accel.bias_mps2, 0.2, 0.02);
  // The twin's trajectory follows the truth within a fraction of a cell (the encoder's offset
  // aside), on a motion of up to 2 cells per sample.
  const sim::Scenario x = validation_instance(validation("white_sine10hz_8k"), 1);
  const std::vector<rkse::io::Sample> rows = simulate_log(x);
  const LogTwin tw = identify_twin(loaded(x));
  double se = 0;
  for (std::size_t k = 0; k < rows.size(); ++k) se += std::pow(tw.y_um[k] - (rows[k].y_true_um + x.encoder.offset_um), 2);
  EXPECT_LT(std::sqrt(se / static_cast<double>(rows.size())), 0.25 * x.encoder.resolution_um);
}

// A surrogate's accelerometer error (a_m less the sensor model applied to the twin's acceleration)
// has the variance the identified spectrum integrates to, and the white part the log shows.
TEST(LogTwin, SurrogateNoiseHasTheModelsVariance) {
  const sim::Scenario s = validation_instance(validation("white_sine10hz_8k"), 2);
  const LogTwin tw = identify_twin(loaded(s));
  double sum = 0, sq = 0, n = 0;
  for (std::uint64_t i = 0; i < 8; ++i) {
    const std::vector<rkse::io::Sample> rows = surrogate_log(tw, 7, i);
    for (std::size_t k = 1; k + 1 < rows.size(); ++k) {
      const double point = 0.5 * (tw.a_mps2[k - 1] + tw.a_mps2[k]);
      // no filter was found on this sensor: the model's error is a_m - (1 + s) point - b
      const double e = rows[k].a_m_mps2 - (1 + tw.accel.scale_error) * point - tw.accel.bias_mps2;
      sum += e;
      sq += e * e;
      n += 1;
    }
  }
  ASSERT_LT(tw.accel.lag_s, 1e-4);
  const double sd = std::sqrt(sq / n - (sum / n) * (sum / n));
  EXPECT_NEAR(sd, tw.accel.noise_std_mps2(), 0.05 * tw.accel.noise_std_mps2());
  // Each sample reads one draw of the simulator's white noise (no filter on this sensor).
  EXPECT_NEAR(tw.accel.white_std_mps2, std::sqrt(s.accelerometer.white_variance_mps2sq()), 0.05 * tw.accel.white_std_mps2);
}

// A reduced validation, chosen by rule before running it: four of the validation logs (a white
// sensor, a filtered one with several cells per sample, a coloured and scaled one with a bias walk,
// a compliant one read at its own rate), two seeds, the estimators of each family. Asserted as
// measured (docs/estimators.md "Tuning" has the full set): the median within 2 %, at most 4 of
// the 40 rows beyond 10 %, none beyond 60 %.
TEST(Tune, CloseToTheOracleOnRealisticSensors) {
  TuneValidationConfig cfg;
  cfg.run.quiet = true;
  for (const char* n : {"white_sine10hz_8k", "lpf1_100hz_sine10hz5mm_4k", "coloured_walk_scale2pct_p2p_10k", "compliance_odr_jitter_20k"})
    cfg.logs.push_back(validation(n));
  cfg.seeds = {1, 2};
  cfg.estimators = {"rkse", "rkse_paper", "kkf", "pll", "rkse_ct"};
  const std::vector<TuneValidationRow> rows = run_tune_validation(cfg);
  ASSERT_EQ(rows.size(), cfg.logs.size() * cfg.seeds.size() * cfg.estimators.size());
  std::vector<double> ratios;
  std::size_t beyond = 0;
  for (const TuneValidationRow& r : rows) {
    EXPECT_GE(r.ratio(), 1.0 - 1e-12) << r.log << " / " << r.estimator;  // the oracle is the truth's best
    EXPECT_LE(r.ratio(), 1.6) << r.log << " / " << r.estimator << ": " << r.setting << " " << r.tuned_rms << " against " << r.oracle_rms;
    beyond += r.ratio() > 1.10;
    ratios.push_back(r.ratio());
  }
  std::sort(ratios.begin(), ratios.end());
  EXPECT_LE(ratios[ratios.size() / 2], 1.02);
  EXPECT_LE(beyond, 4u);
  std::printf("tune vs oracle on %zu rows: %zu beyond 10 %%, median %.3f, worst %.3f\n", rows.size(), beyond,
              ratios[ratios.size() / 2], ratios.back());
}

// With a truth column the score is the truth's RMS (recomputed here from the replay's own output)
// and no point of the grid does better; without it (use_truth false) the criterion is the
// surrogates'.
TEST(Tune, WithATruthColumnItTunesOnTheTruth) {
  const sim::Scenario s = validation_instance(validation("white_sine10hz_8k"), 1);
  const std::vector<rkse::io::Sample> samples = simulate_log(s);
  const std::string csv = log_csv(samples);
  TuneOptions o;
  o.replay.estimator = "rkse";
  std::istringstream in(csv);
  const LoadedLog log = load_log(o.replay, in, "mem");
  const TuneResult r = tune(o, log);
  EXPECT_EQ(r.criterion, "truth_rms_um");
  for (const TunePoint& p : r.grid)
    if (p.valid) {
      EXPECT_GE(p.score, r.score);
    }
  ReplayOptions ro = o.replay;
  apply_tuned(r, ro);
  std::istringstream in2(csv);
  std::ostringstream out;
  replay(ro, in2, "mem", out);
  std::istringstream est(out.str());
  std::string line;
  std::getline(est, line);
  double se = 0;
  std::size_t k = 0, n = 0;
  const std::size_t k0 = static_cast<std::size_t>(0.2 * static_cast<double>(samples.size()));
  while (std::getline(est, line)) {
    const double y = std::stod(line.substr(line.find(',') + 1));
    if (k >= k0) {
      se += std::pow(y - samples[k].y_true_um, 2);
      ++n;
    }
    ++k;
  }
  EXPECT_NEAR(std::sqrt(se / static_cast<double>(n)), r.score, 1e-9 * r.score);
  o.use_truth = false;
  EXPECT_EQ(tune(o, log).criterion, "surrogate_rms_um");
}

// A given setting is held fixed (only the other one is tuned); two settings are tuned jointly;
// a stage at rest is not decided, and says why; an estimator rkse tune does not set is refused.
TEST(Tune, HeldSettingsJointSettingsAndUndecidedLogs) {
  sim::Scenario s = validation_instance(validation("white_sine10hz_8k"), 3);
  TuneOptions o;
  o.use_truth = false;
  o.points = 8;
  o.replay.estimator = "rkse_bias";
  const LoadedLog log = loaded(s, "rkse_bias");
  const TuneResult both = tune(o, log);
  ASSERT_EQ(both.setting.size(), 2u);
  EXPECT_EQ(both.setting[0].first, "bandwidth_hz");
  EXPECT_EQ(both.setting[1].first, "bias_bandwidth_hz");
  o.replay.settings.emplace_back("bandwidth_hz", rkse::estimators::Value(25.0));
  const TuneResult held = tune(o, log);
  ASSERT_EQ(held.setting.size(), 1u);
  EXPECT_EQ(held.setting[0].first, "bias_bandwidth_hz");
  const nlohmann::json j = tune_json(held);
  EXPECT_TRUE(j.contains("accelerometer") && j.contains("decided") && j.contains("reason"));
  // At rest: no motion to tune on.
  s.reference.amplitude_um = 0;
  s.plant.initial_velocity_mps = 0;
  TuneOptions r;
  r.use_truth = false;
  r.points = 8;
  r.replay.estimator = "rkse";
  const TuneResult rest = tune(r, loaded(s));
  EXPECT_FALSE(rest.decided);
  EXPECT_NE(rest.reason.find("does not show enough motion"), std::string::npos) << rest.reason;
  r.replay.estimator = "pf";
  EXPECT_THROW(tune(r, loaded(s, "pf")), rkse::io::InputError);
}

}  // namespace
