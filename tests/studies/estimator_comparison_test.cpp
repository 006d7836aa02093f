// Integration test of the estimator comparison (issue 6) on a reduced set: table3_r50, short
// window, coarse grids, few seeds. Asserts what must hold whatever the tuning details.
#include "rkse/studies/estimator_comparison.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "rkse/design/baselines.hpp"
#include "rkse/design/bias.hpp"
#include "rkse/design/kinematic.hpp"
#include "rkse/kalman_estimator.hpp"
#include "rkse/kinematic_estimator.hpp"
#include "rkse/estimators/bayes_filter.hpp"
#include "rkse/pll_estimator.hpp"
#include "rkse/sim/output.hpp"
#include "rkse/sim/simulator.hpp"
#include "rkse/studies/estimation_study.hpp"

namespace rkse::studies {
namespace {

ComparisonConfig reduced() {
  ComparisonConfig c;
  c.scenarios = {"table3_r50"};
  c.window = {0.05, 0.1};
  c.seeds = 2;
  c.pf_seeds = 1;
  c.pf_particles = {1000};
  c.pf_warm_up_s = 0.005;
  c.bandwidths_hz = log_grid(10, 300, 3);
  c.pll_bandwidths_hz = log_grid(10, 1000, 3);
  c.diff_cutoffs_hz = log_grid(10, 1000, 2);
  c.kkf_noise_ratios = log_grid(1e-6, 1, 1);
  c.threads = 2;
  c.quiet = true;
  return c;
}

std::map<std::string, ComparisonRow> by_name(const ComparisonResult& r) {
  std::map<std::string, ComparisonRow> m;
  for (const ComparisonRow& row : r.rows) m[row.estimator] = row;
  return m;
}

class EstimatorComparison : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { result_ = new ComparisonResult(run_estimator_comparison(reduced())); }
  static void TearDownTestSuite() {
    delete result_;
    result_ = nullptr;
  }
  static ComparisonResult* result_;
};
ComparisonResult* EstimatorComparison::result_ = nullptr;

TEST_F(EstimatorComparison, EveryEstimatorHasOneRowWithFiniteMetrics) {
  const auto m = by_name(*result_);
  for (const char* name : {"sse_paper", "sse", "rkse_paper", "rkse", "rkse_boundary", "rkse_paper_balanced",
                           "rkse_balanced", "rkse_edge", "rkse_ct", "rkse_ct_edge", "rkse_bias", "kkf", "kkf_tv", "pll", "diff", "pf",
                           "bayes", "bayes_smoother"}) {
    ASSERT_EQ(m.count(name), 1u) << name;
    const ComparisonRow& r = m.at(name);
    EXPECT_EQ(r.scenario, "table3_r50");
    EXPECT_TRUE(std::isfinite(r.rms_um) && r.rms_um > 0) << name;
    EXPECT_TRUE(std::isfinite(r.rms_v_mps) && r.rms_v_mps > 0) << name;
    EXPECT_GE(r.max_um, r.rms_um) << name;  // max |e| >= RMS over the same samples
    EXPECT_LE(r.rms_seeds.min, r.rms_um + 1e-12) << name;
    EXPECT_GE(r.rms_seeds.max, r.rms_um - 1e-12) << name;
  }
  EXPECT_EQ(result_->rows.size(), 18u);
  ASSERT_EQ(result_->scenarios.size(), 1u);
  EXPECT_TRUE(result_->scenarios[0].runs_ok);
}

TEST_F(EstimatorComparison, EveryEstimatorBeatsTheQuantizerExceptDiffWhichIsIt) {
  const double q = result_->scenarios[0].quantizer_rms_um;
  // Delta / sqrt(12) = 2.89 um for a moving stage, within a few percent over a short window.
  EXPECT_NEAR(q, 10 / std::sqrt(12.0), 0.5);
  for (const ComparisonRow& r : result_->rows) {
    if (r.estimator == "diff") {
      EXPECT_DOUBLE_EQ(r.rms_um, q);  // position = y_q
      EXPECT_DOUBLE_EQ(r.max_um, result_->scenarios[0].quantizer_max_um);
    } else {
      EXPECT_LT(r.rms_um, q) << r.estimator;
    }
  }
}

// The crossing-time RKSE uses what a count change says about the crossing instant and the speed
// (docs/estimators.md): on the same data it is well ahead of the RKSE with the paper's H.
TEST_F(EstimatorComparison, CrossingTimeRkseBeatsTheFixedDirectionRkse) {
  const auto m = by_name(*result_);
  EXPECT_LT(m.at("rkse_ct").rms_um, 0.8 * m.at("rkse").rms_um);
  EXPECT_LT(m.at("rkse_ct").rms_um, 0.8 * m.at("rkse_paper").rms_um);
}

TEST_F(EstimatorComparison, AccelerometerEstimatorsBeatEncoderOnlyOnes) {
  const auto m = by_name(*result_);
  for (const char* with_a : {"rkse_paper", "kkf"})
    for (const char* encoder_only : {"pll", "diff"}) {
      EXPECT_LT(m.at(with_a).rms_um, m.at(encoder_only).rms_um) << with_a << " vs " << encoder_only;
      EXPECT_LT(m.at(with_a).rms_v_mps, m.at(encoder_only).rms_v_mps) << with_a << " vs " << encoder_only;
    }
}

TEST_F(EstimatorComparison, DeterministicForASeedAndAnyThreadCount) {
  ComparisonConfig c = reduced();
  c.threads = 1;
  const ComparisonResult again = run_estimator_comparison(c);
  ASSERT_EQ(again.rows.size(), result_->rows.size());
  for (std::size_t i = 0; i < again.rows.size(); ++i) {
    EXPECT_EQ(again.rows[i].estimator, result_->rows[i].estimator);
    EXPECT_EQ(again.rows[i].rms_um, result_->rows[i].rms_um) << again.rows[i].estimator;  // bit-identical
    EXPECT_EQ(again.rows[i].max_um, result_->rows[i].max_um);
    EXPECT_EQ(again.rows[i].rms_v_mps, result_->rows[i].rms_v_mps);
    EXPECT_EQ(again.rows[i].tuning, result_->rows[i].tuning);
  }
}

TEST_F(EstimatorComparison, JsonHasTheIssueSchema) {
  const nlohmann::json j = to_json(*result_);
  ASSERT_TRUE(j.at("rows").is_array());
  for (const auto& row : j.at("rows")) {
    for (const char* k : {"scenario", "estimator", "rms_um", "max_um", "rms_v_mps", "tuning"}) EXPECT_TRUE(row.contains(k)) << k;
    EXPECT_TRUE(row.at("tuning").is_object());
  }
}

// The Bayesian reference beside them: its rows carry the particle count and "converged", every
// row its RMS over bayes's on the same seeds; on this scenario it is the floor of the causal ones.
TEST_F(EstimatorComparison, BayesRowsAndTheRatioToBayes) {
  const auto m = by_name(*result_);
  const ComparisonRow& b = m.at("bayes");
  EXPECT_EQ(b.seeds, 2);
  EXPECT_EQ(b.tuning.value("particles", std::int64_t{0}), reduced().bayes_particles);
  EXPECT_EQ(b.tuning.value("check_particles", std::int64_t{0}), 4 * reduced().bayes_particles);
  const double change = b.tuning.value("rms_change_at_check_particles", 1.0);
  EXPECT_EQ(b.tuning.value("converged", false), std::fabs(change) < 0.02);
  EXPECT_NEAR(change, (b.tuning.value("rms_um_on_check_seeds", 0.0) - b.tuning.value("rms_um_at_check_particles", 0.0)) /
                          b.tuning.value("rms_um_at_check_particles", 0.0), 1e-12);
  EXPECT_DOUBLE_EQ(b.ratio_to_bayes, 1.0);
  for (const auto& [name, row] : m) {
    if (name == "pf") continue;  // over its own seeds
    EXPECT_NEAR(row.ratio_to_bayes, row.rms_um / b.rms_um, 1e-12) << name;
  }
  // The smoother sees the future: better than the filter; the filter better than the causal
  // estimators (rkse_ct, at 0.77x here, and pf, on one seed, aside: docs/estimators.md, "The
  // Bayesian reference", on where an estimator beats it).
  EXPECT_LT(m.at("bayes_smoother").rms_um, b.rms_um);
  for (const char* name : {"rkse_paper", "rkse", "kkf", "kkf_tv", "pll"})
    EXPECT_LT(b.rms_um, m.at(name).rms_um + (m.at(name).rms_seeds.max - m.at(name).rms_seeds.min)) << name;
  const nlohmann::json j = to_json(*result_);
  for (const auto& row : j.at("rows")) {
    ASSERT_TRUE(row.contains("ratio_to_bayes"));
    EXPECT_TRUE(row.at("ratio_to_bayes").is_number()) << row.at("estimator");
    const std::string e = row.at("estimator");
    EXPECT_EQ(row.contains("converged"), e == "bayes" || e == "bayes_smoother") << e;
    EXPECT_EQ(row.at("cost").contains("offline"), e == "bayes" || e == "bayes_smoother") << e;  // no ns per step
    EXPECT_EQ(row.value("uses_edge_times", false), e == "rkse_edge" || e == "rkse_ct_edge") << e;
  }
}

// Second method for the bayes rows: run_bayes on its own simulation of the same seed, scored by
// the one metric function; the 4x rerun likewise.
TEST(EstimatorComparisonSingle, BayesRowsMatchAnIndependentRun) {
  ComparisonConfig c = reduced();
  c.seeds = 1;
  c.pf_seeds = 0;
  c.bayes_particles = 500;
  c.bandwidths_hz = {40};
  c.pll_bandwidths_hz = {200};
  c.diff_cutoffs_hz = {100};
  c.kkf_noise_ratios = {1e-3};
  const auto m = by_name(run_estimator_comparison(c));
  sim::Scenario s = comparison_scenario(c, "table3_r50", report_seed(c, 0));
  s.loop.duration_s += c.bayes_lag_s;  // the smoother's look-ahead
  std::vector<Count> counts;
  std::vector<double> a, t, y;
  sim::Simulator(s).run([&](const sim::Sample& smp) {
    counts.push_back(smp.count);
    a.push_back(smp.a_m_mps2);
    t.push_back(smp.t_s);
    y.push_back(smp.y_um);
  });
  const estimators::BayesModel bm = estimators::bayes_model(s.loop.estimator_period_s, s.encoder.resolution_um,
                                            std::sqrt(s.accelerometer.white_variance_mps2sq()), s.loop.controller_period_s);
  auto rms = [&](std::int64_t n, bool smoother) {
    estimators::BayesConfig bc;
    bc.particles = n;
    bc.seed = s.seed + 0xba7e0000;
    bc.lags_s = {c.bayes_lag_s};
    const estimators::BayesRun r = estimators::run_bayes(bm, bc, counts, a);
    std::vector<double> e;
    for (std::size_t i = 0; i < y.size(); ++i) e.push_back(y[i] - (smoother ? r.smooth_y_um[0][i] : r.y_um[i]));
    return common::error_stats(t, e, c.window).rms;
  };
  const double f = rms(500, false);
  EXPECT_NEAR(m.at("bayes").rms_um, f, 1e-12 * f);
  EXPECT_NEAR(m.at("bayes_smoother").rms_um, rms(500, true), 1e-12 * f);
  EXPECT_NEAR(m.at("bayes").tuning.value("rms_um_at_check_particles", 0.0), rms(2000, false), 1e-12 * f);
}

TEST_F(EstimatorComparison, CsvHasEveryRowWithItsRatio) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "rkse_cmp_csv_test";
  std::filesystem::create_directories(dir);
  std::ostringstream md;
  write_comparison_outputs(*result_, dir.string(), md);
  std::ifstream f(dir / "estimators.csv");
  std::string line;
  std::getline(f, line);
  EXPECT_EQ(line, "scenario,estimator,rms_um,rms_um_tuning,max_um,rms_v_mps,seeds,ratio_to_bayes,uses_edge_times,particles,converged");
  std::size_t rows = 0;
  while (std::getline(f, line)) {
    ++rows;
    if (line.rfind("table3_r50,bayes,", 0) == 0) {
      EXPECT_NE(line.find(",1,0,"), std::string::npos) << line;  // ratio 1, no edge
    }
  }
  EXPECT_EQ(rows, result_->rows.size());
  EXPECT_NE(md.str().find("ratio_to_bayes"), std::string::npos);
  std::filesystem::remove_all(dir);
}

// Second method: one grid point per estimator, the rows recomputed by stepping each estimator
// alone on its own simulation of the same seed and the one metric function over the trace.
TEST(EstimatorComparisonSingle, RowsMatchAnIndependentRunOfEachEstimator) {
  ComparisonConfig c = reduced();
  c.seeds = 1;
  c.pf_seeds = 0;
  c.bandwidths_hz = {40};
  c.pll_bandwidths_hz = {200};
  c.diff_cutoffs_hz = {100};
  c.kkf_noise_ratios = {1e-3};
  const auto m = by_name(run_estimator_comparison(c));
  EXPECT_EQ(m.count("pf"), 0u);

  const sim::Scenario s = comparison_scenario(c, "table3_r50", report_seed(c, 0));  // where the rows are measured
  design::KinematicSpec ks;
  ks.bandwidth_hz = 40;
  ks.zeta = s.estimator.zeta;
  ks.resolution_um = s.encoder.resolution_um;
  ks.step_s = s.loop.estimator_period_s;
  ks.reset_interval_s = 50e-6;
  ks.form = rkse::DiscreteForm::paper;  // the comparison runs the paper form here
  const auto paper = design::design_kinematic(ks).coeffs;
  ks.direction = design::ResetDirection::balanced_lyapunov;
  const auto balanced = design::design_kinematic(ks).coeffs;
  design::KalmanSpec kk;
  kk.resolution_um = s.encoder.resolution_um;
  kk.step_s = s.loop.estimator_period_s;
  kk.noise_model = design::AccelNoiseModel::held_per_sample;  // noise drawn every estimator step
  kk.accel_noise_psd_m2ps3 = 1e-3 * s.accelerometer.noise_variance_mps2sq * s.accelerometer.noise_period_s;
  const auto kkf_c = design::design_kalman(kk).coeffs;
  design::PllSpec ps;
  ps.bandwidth_hz = 200;
  ps.resolution_um = s.encoder.resolution_um;
  ps.step_s = s.loop.estimator_period_s;
  const auto pll_c = design::design_pll(ps).coeffs;

  auto check = [&](const char* name, auto est) {
    std::vector<double> t, ey, ev;
    bool first = true;
    sim::Simulator(s).run([&](const sim::Sample& smp) {
      if (first) est.init(smp.count, smp.a_m_mps2);
      else est.step(smp.count, smp.a_m_mps2);
      first = false;
      t.push_back(smp.t_s);
      ey.push_back(smp.y_um - est.y_um());
      ev.push_back(smp.v_mps - static_cast<double>(est.v_mps()));
    });
    const common::ErrorStats sy = common::error_stats(t, ey, c.window), sv = common::error_stats(t, ev, c.window);
    EXPECT_NEAR(m.at(name).rms_um, sy.rms, 1e-12 * sy.rms) << name;
    EXPECT_EQ(m.at(name).max_um, sy.max_abs) << name;
    EXPECT_NEAR(m.at(name).rms_v_mps, sv.rms, 1e-12 * sv.rms) << name;
  };
  check("sse_paper", KinematicEstimator<double>(paper, ResetMode::none));
  check("rkse_paper", KinematicEstimator<double>(paper, ResetMode::reset));
  check("rkse_paper_balanced", KinematicEstimator<double>(balanced, ResetMode::reset));
  check("kkf", Kkf<double>(kkf_c));
  check("pll", PllEstimator<double>(pll_c));
  design::BiasSpec bs;  // rkse_bias: the same f_n, its bias pole at f_n / 4
  bs.bandwidth_hz = 40;
  bs.bias_bandwidth_hz = 10;
  bs.zeta = s.estimator.zeta;
  bs.resolution_um = s.encoder.resolution_um;
  bs.step_s = s.loop.estimator_period_s;
  bs.reset_interval_s = 50e-6;
  check("rkse_bias", BiasEstimator<double>(design::design_bias(bs).coeffs));
}

TEST(EstimatorComparisonScenarios, NamesMapToTheirSetups) {
  const ComparisonConfig c = default_comparison_config();
  EXPECT_EQ(comparison_scenario(c, "table3_r150", 3).reference.amplitude_um, 150);
  EXPECT_EQ(comparison_scenario(c, "table3_r150", 3).seed, 3u);
  EXPECT_EQ(comparison_scenario(c, "res1um_r100", 1).encoder.resolution_um, 1);
  EXPECT_EQ(comparison_scenario(c, "res20um_r100", 1).encoder.resolution_um, 20);
  EXPECT_EQ(comparison_scenario(c, "res20um_r100", 1).reference.amplitude_um, 100);
  const sim::Scenario p = comparison_scenario(c, "point_to_point", 1);
  EXPECT_EQ(p.reference.kind, sim::ReferenceKind::point_to_point);
  EXPECT_EQ(p.reference.target_um - p.reference.offset_um, 2000);
  EXPECT_GE(p.loop.duration_s, c.window.end_s);
  EXPECT_THROW(comparison_scenario(c, "table3_rx", 1), std::invalid_argument);
  EXPECT_THROW(comparison_scenario(c, "nope", 1), std::invalid_argument);
}

TEST(EstimatorComparisonScenarios, RatesKeepTheNoiseDensity) {
  const ComparisonConfig c = default_comparison_config();
  const sim::Scenario paper = comparison_scenario(c, "table3_r50", 1);
  const sim::Scenario fast = comparison_scenario(c, "table3_r50@4k", 1);
  EXPECT_EQ(fast.loop.estimator_period_s, 250e-6);
  EXPECT_EQ(fast.accelerometer.noise_period_s, 250e-6);
  // sigma^2 T_n, the two-sided density, is the paper reading's 7.3 (m/s^2)^2 x 1 us.
  EXPECT_NEAR(fast.accelerometer.noise_variance_mps2sq * fast.accelerometer.noise_period_s,
              paper.accelerometer.noise_variance_mps2sq * paper.accelerometer.noise_period_s, 1e-18);
  EXPECT_NEAR(paper.accelerometer.noise_variance_mps2sq * paper.accelerometer.noise_period_s, 7.3e-6, 1e-18);
  EXPECT_EQ(fast.reference.amplitude_um, 50);
  EXPECT_GE(fast.loop.duration_s, c.window.end_s);
  const sim::Scenario m = comparison_scenario(c, "move20mm@20k", 2);
  EXPECT_EQ(m.loop.estimator_period_s, 50e-6);
  EXPECT_TRUE(m.reference.reciprocate);
  EXPECT_EQ(m.reference.target_um, 20000);
  EXPECT_EQ(scenario_window(c, "move20mm@20k").end_s, 0.5);
  EXPECT_GE(m.loop.duration_s, 0.5);
  EXPECT_EQ(comparison_scenario(c, "vib150hz_res1um@8k", 1).encoder.resolution_um, 1.0);
  EXPECT_EQ(comparison_scenario(c, "stroke2mm_40hz@8k", 1).reference.amplitude2_um, 100);
  EXPECT_THROW(comparison_scenario(c, "move20mm", 1), std::invalid_argument);        // real rates only
  EXPECT_THROW(comparison_scenario(c, "table3_r50@4", 1), std::invalid_argument);    // no unit
  EXPECT_THROW(comparison_scenario(c, "table3_r50@3k", 1), std::invalid_argument);   // not whole 1 us steps
  for (const std::string& name : default_scenarios()) EXPECT_NO_THROW(comparison_scenario(c, name, 1)) << name;
  // _drift: the same scenario with a drifting bias from the window's start, scored to 0.5 s.
  const sim::Scenario d = comparison_scenario(c, "table3_r100_drift@8k", 1);
  const sim::Scenario nd = comparison_scenario(c, "table3_r100@8k", 1);
  ASSERT_EQ(d.faults.size(), 1u);
  EXPECT_TRUE(nd.faults.empty());
  EXPECT_EQ(d.faults[0].kind, sim::FaultKind::accel_bias_drift);
  EXPECT_EQ(d.faults[0].start_s, c.window.begin_s);
  EXPECT_GT(d.faults[0].drift_mps2_per_s, 0);
  EXPECT_EQ(d.reference.amplitude_um, nd.reference.amplitude_um);
  EXPECT_EQ(d.loop.estimator_period_s, nd.loop.estimator_period_s);
  EXPECT_EQ(scenario_window(c, "table3_r100_drift").end_s, 0.5);
  EXPECT_THROW(comparison_scenario(c, "nope_drift", 1), std::invalid_argument);
}

TEST(EstimatorComparisonSingle, CurrentFormRowsMatchAnIndependentRunAtADriveRate) {
  ComparisonConfig c = reduced();
  c.scenarios = {"point_to_point@8k"};
  c.seeds = 1;
  c.pf_seeds = 0;
  c.bandwidths_hz = {60};
  c.pll_bandwidths_hz = {200};
  c.diff_cutoffs_hz = {100};
  c.kkf_noise_ratios = {1};
  const ComparisonResult res = run_estimator_comparison(c);
  const auto m = by_name(res);
  const sim::Scenario s = comparison_scenario(c, "point_to_point@8k", report_seed(c, 0));
  const common::TimeWindow w = scenario_window(c, "point_to_point@8k");
  design::KinematicSpec ks;
  ks.bandwidth_hz = 60;
  ks.zeta = s.estimator.zeta;
  ks.resolution_um = s.encoder.resolution_um;
  ks.step_s = s.loop.estimator_period_s;  // 125 us: saturation resets every sample
  ks.form = rkse::DiscreteForm::current;  // the form's default transition rule, if_outside
  KinematicEstimator<double> est(design::design_kinematic(ks).coeffs, ResetMode::reset);
  std::vector<double> t, ey;
  double vmax = 0;
  bool first = true;
  sim::Simulator(s).run([&](const sim::Sample& smp) {
    if (first) est.init(smp.count, smp.a_m_mps2);
    else est.step(smp.count, smp.a_m_mps2);
    first = false;
    t.push_back(smp.t_s);
    ey.push_back(smp.y_um - est.y_um());
    if (w.contains(smp.t_s)) vmax = std::max(vmax, std::fabs(smp.v_mps));
  });
  const common::ErrorStats sy = common::error_stats(t, ey, w);
  EXPECT_NEAR(m.at("rkse").rms_um, sy.rms, 1e-12 * sy.rms);
  EXPECT_EQ(m.at("rkse").tuning.value("transition_reset", std::string()), "if_outside");
  ASSERT_EQ(res.scenarios.size(), 1u);
  EXPECT_NEAR(res.scenarios[0].max_counts_per_sample, vmax * 1e6 * 125e-6 / s.encoder.resolution_um, 1e-12);
}

}  // namespace
}  // namespace rkse::studies

namespace rkse::studies {
namespace {
TEST(EstimatorComparisonFairness, TuningIsChosenOnTuningSeedsAndReportedOnOthers) {
  ComparisonConfig c = reduced();
  c.scenarios = {"table3_r100@8k"};
  c.tuning_seeds = 1;
  c.seeds = 1;
  c.pf_seeds = 0;
  c.bandwidths_hz = {15, 60, 240};
  c.pll_bandwidths_hz = {200};
  c.diff_cutoffs_hz = {100};
  c.kkf_noise_ratios = {1};
  c.kkf_tv_noise_ratios = {1};
  const auto m = by_name(run_estimator_comparison(c));
  // An independent run of the rkse (paper form) at each bandwidth on the tuning seed and on the report seed.
  auto rms_at = [&](double bw, std::uint64_t seed) {
    const sim::Scenario s = comparison_scenario(c, "table3_r100@8k", seed);
    design::KinematicSpec ks;
    ks.bandwidth_hz = bw;
    ks.zeta = s.estimator.zeta;
    ks.resolution_um = s.encoder.resolution_um;
    ks.step_s = s.loop.estimator_period_s;
    ks.form = rkse::DiscreteForm::paper;
    KinematicEstimator<double> e(design::design_kinematic(ks).coeffs, ResetMode::reset);
    std::vector<double> t, ey;
    bool first = true;
    sim::Simulator(s).run([&](const sim::Sample& smp) {
      if (first) e.init(smp.count, smp.a_m_mps2);
      else e.step(smp.count, smp.a_m_mps2);
      first = false;
      t.push_back(smp.t_s);
      ey.push_back(smp.y_um - e.y_um());
    });
    return common::error_stats(t, ey, scenario_window(c, "table3_r100@8k")).rms;
  };
  double best_bw = 0, best = 1e300;
  for (double bw : c.bandwidths_hz)
    if (const double r = rms_at(bw, c.first_seed); r < best) {
      best = r;
      best_bw = bw;
    }
  const ComparisonRow& row = m.at("rkse_paper");
  EXPECT_EQ(row.tuning.value("bandwidth_hz", 0.0), best_bw);        // chosen on the tuning seed
  EXPECT_NEAR(row.rms_um_tuning, best, 1e-12 * best);
  EXPECT_NEAR(row.rms_um, rms_at(best_bw, report_seed(c, 0)), 1e-12 * best);  // reported on the other
  EXPECT_NE(report_seed(c, 0), c.first_seed);
}

// A drifting bias is outside bayes's model: the drift scenario has no bayes rows and no ratio,
// the scenario beside it has both; rkse_bias beats rkse under the drift (its reason to exist).
TEST(EstimatorComparisonSingle, DriftScenarioHasNoBayesFloorAndFavoursTheBiasState) {
  ComparisonConfig c = reduced();
  c.scenarios = {"table3_r100_drift@8k", "table3_r100@8k"};
  c.bayes_particles = 200;
  c.pf_seeds = 0;
  const ComparisonResult r = run_estimator_comparison(c);
  std::map<std::string, std::map<std::string, ComparisonRow>> rows;
  for (const ComparisonRow& row : r.rows) rows[row.scenario][row.estimator] = row;
  const auto& drift = rows["table3_r100_drift@8k"];
  const auto& clean = rows["table3_r100@8k"];
  EXPECT_EQ(drift.count("bayes"), 0u);
  EXPECT_EQ(drift.count("bayes_smoother"), 0u);
  EXPECT_EQ(clean.count("bayes"), 1u);
  ASSERT_EQ(drift.count("rkse_bias"), 1u);
  EXPECT_TRUE(std::isnan(drift.at("rkse_bias").ratio_to_bayes));
  EXPECT_TRUE(std::isfinite(clean.at("rkse_bias").ratio_to_bayes));
  EXPECT_LT(drift.at("rkse_bias").rms_um, 0.8 * drift.at("rkse_paper").rms_um);
}

TEST(EstimatorComparisonFairness, EverySeedHasItsOwnEncoderAlignment) {
  const ComparisonConfig c = default_comparison_config();
  const sim::Scenario a = comparison_scenario(c, "table3_r50", 1), b = comparison_scenario(c, "table3_r50", 2);
  EXPECT_EQ(a.encoder.offset_um, alignment_offset_um(1, 10.0));
  EXPECT_NE(a.encoder.offset_um, b.encoder.offset_um);
  EXPECT_GE(a.encoder.offset_um, 0.0);
  EXPECT_LT(a.encoder.offset_um, 10.0);
  ComparisonConfig off = c;
  off.random_alignment = false;
  EXPECT_EQ(comparison_scenario(off, "table3_r50", 1).encoder.offset_um, 0.0);
}
}  // namespace
}  // namespace rkse::studies
