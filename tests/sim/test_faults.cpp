// [[fault]] injection: each fault checked sample by sample against the clean run of the same
// seed (the transformation written out here, independently of faults.cpp), timing faults against
// the tick arithmetic, and the scenario keys with their one-line errors.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "rkse/sim/scenario.hpp"
#include "rkse/sim/simulator.hpp"

using namespace rkse::sim;

namespace {

constexpr double kT = 50e-6;

Scenario base() {
  Scenario s;
  s.loop.duration_s = 0.02;
  s.loop.estimator_period_s = kT;
  s.loop.controller_period_s = kT;
  s.reference.amplitude_um = 100;
  s.reference.frequency_hz = 50;  // the stage crosses many cells within the 20 ms
  s.controller.bandwidth_hz = 150;
  return s;
}

std::vector<Sample> run(const Scenario& s, RunResult* out = nullptr) {
  std::vector<Sample> v;
  const RunResult r = Simulator(s).run([&](const Sample& smp) { v.push_back(smp); });
  EXPECT_TRUE(r.ok());
  if (out) *out = r;
  return v;
}

FaultParams fault(FaultKind k, double start, double duration) {
  FaultParams f;
  f.kind = k;
  f.start_s = start;
  f.duration_s = duration;
  return f;
}

std::string error_of(const std::string& text) {
  try {
    load_scenario_string(text, "f.toml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "accepted";
}

// Runs `f` and the clean scenario; calls check(clean, faulty, in_window) on every sample pair,
// and checks that the truth and the sample times are unchanged.
template <class Check>
void compare(const FaultParams& f, Check check) {
  const Scenario clean_s = base();
  Scenario faulty_s = base();
  faulty_s.faults.push_back(f);
  const auto clean = run(clean_s), faulty = run(faulty_s);
  ASSERT_EQ(clean.size(), faulty.size());
  // duration 0: one estimator period for a glitch, the rest of the run otherwise (params.hpp).
  const double end = f.duration_s > 0 ? f.start_s + f.duration_s : (f.kind == FaultKind::encoder_glitch ? f.start_s + kT : 1e9);
  int in = 0;
  for (std::size_t i = 0; i < clean.size(); ++i) {
    const Sample &c = clean[i], &x = faulty[i];
    ASSERT_EQ(c.step, x.step);
    ASSERT_EQ(c.y_um, x.y_um);  // the plant never sees a sensor fault
    ASSERT_EQ(c.v_mps, x.v_mps);
    ASSERT_DOUBLE_EQ(x.h_s, kT);
    const bool w = c.t_s >= f.start_s - 1e-9 && c.t_s < end - 1e-9;
    in += w;
    EXPECT_EQ(x.faults != 0, w) << "t = " << c.t_s;
    EXPECT_EQ(x.y_q_um, static_cast<double>(x.count) * 10.0);
    check(c, x, w);
  }
  EXPECT_GT(in, 0);
}

}  // namespace

TEST(Faults, EncoderGlitchIsOneSampleOfExtraCounts) {
  FaultParams f = fault(FaultKind::encoder_glitch, 0.01, 0);
  f.counts = 6;
  int hit = 0;
  compare(f, [&](const Sample& c, const Sample& x, bool) {
    const bool first = std::fabs(c.t_s - 0.01) < 1e-9;
    hit += first;
    EXPECT_EQ(x.count, c.count + (first ? 6 : 0)) << c.t_s;
    EXPECT_EQ(x.a_m_mps2, c.a_m_mps2);
  });
  EXPECT_EQ(hit, 1);
}

TEST(Faults, LostCountsPersistAndStuckEncoderFreezes) {
  FaultParams lost = fault(FaultKind::encoder_lost_counts, 0.005, 0);
  lost.counts = -4;
  compare(lost, [](const Sample& c, const Sample& x, bool w) { EXPECT_EQ(x.count, c.count + (w ? -4 : 0)); });
  rkse::Count frozen = 0;
  bool have = false, moved = false;
  compare(fault(FaultKind::encoder_stuck, 0.004, 0.006), [&](const Sample& c, const Sample& x, bool w) {
    if (!w) {
      EXPECT_EQ(x.count, c.count);
      return;
    }
    if (!have) frozen = c.count, have = true;
    moved = moved || c.count != frozen;
    EXPECT_EQ(x.count, frozen);
  });
  EXPECT_TRUE(moved);  // the stage really moved while the count was stuck
}

TEST(Faults, AccelerometerFaults) {
  FaultParams sat = fault(FaultKind::accel_saturation, 0.002, 0.01);
  sat.range_mps2 = 0.5;
  int clipped = 0;
  compare(sat, [&](const Sample& c, const Sample& x, bool w) {
    const double want = w ? std::fmin(0.5, std::fmax(-0.5, c.a_m_mps2)) : c.a_m_mps2;
    clipped += w && want != c.a_m_mps2;
    EXPECT_EQ(x.a_m_mps2, want);
  });
  EXPECT_GT(clipped, 10);
  double held = 0;
  bool have = false;
  compare(fault(FaultKind::accel_stuck, 0.003, 0.002), [&](const Sample& c, const Sample& x, bool w) {
    if (w && !have) held = c.a_m_mps2, have = true;
    EXPECT_EQ(x.a_m_mps2, w ? held : c.a_m_mps2);
    EXPECT_EQ(x.count, c.count);
  });
  compare(fault(FaultKind::accel_zero, 0.003, 0.002),
          [](const Sample& c, const Sample& x, bool w) { EXPECT_EQ(x.a_m_mps2, w ? 0.0 : c.a_m_mps2); });
  int nan = 0, inf = 0;
  compare(fault(FaultKind::accel_nonfinite, 0.003, 0.002), [&](const Sample& c, const Sample& x, bool w) {
    if (!w) {
      EXPECT_EQ(x.a_m_mps2, c.a_m_mps2);
      return;
    }
    EXPECT_FALSE(std::isfinite(x.a_m_mps2));
    nan += std::isnan(x.a_m_mps2);
    inf += std::isinf(x.a_m_mps2);
  });
  EXPECT_GT(nan, 5);
  EXPECT_GT(inf, 10);
  FaultParams bias = fault(FaultKind::accel_bias_step, 0.01, 0);
  bias.bias_mps2 = 0.25;
  compare(bias, [](const Sample& c, const Sample& x, bool w) { EXPECT_EQ(x.a_m_mps2, c.a_m_mps2 + (w ? 0.25 : 0.0)); });
  // A drifting bias: a_m + rate (t - start) from the start on, the clean a_m before it.
  FaultParams drift = fault(FaultKind::accel_bias_drift, 0.01, 0);
  drift.drift_mps2_per_s = 2.5;
  compare(drift, [](const Sample& c, const Sample& x, bool w) {
    EXPECT_EQ(x.a_m_mps2, c.a_m_mps2 + (w ? 2.5 * (c.t_s - 0.01) : 0.0));
    if (w) {
      EXPECT_GE(c.t_s, 0.01 - 1e-12);
    }
  });
}

TEST(Faults, LateMissingAndJitteredSamples) {
  const std::int64_t n = 50;  // T / h_sim
  {
    Scenario s = base();
    FaultParams f = fault(FaultKind::late_sample, 0.01, 0);
    f.delay_s = 30e-6;
    s.faults.push_back(f);
    const auto v = run(s);
    ASSERT_EQ(v.size(), 400u);
    for (std::size_t i = 0; i < v.size(); ++i) {
      const std::int64_t late = i == 200 ? 30 : 0;
      EXPECT_EQ(v[i].step, static_cast<std::int64_t>(i) * n + late);
      EXPECT_DOUBLE_EQ(v[i].h_s, i == 200 ? 80e-6 : (i == 201 ? 20e-6 : kT)) << i;
      EXPECT_EQ(v[i].faults != 0, i == 200);
    }
  }
  {
    Scenario s = base();
    s.faults.push_back(fault(FaultKind::missing_samples, 0.01, 0.001));  // 20 samples
    RunResult r;
    const auto v = run(s, &r);
    EXPECT_EQ(v.size(), 380u);
    EXPECT_EQ(r.estimator_samples_dropped, 20);
    EXPECT_EQ(v[200].step, 220 * n);
    EXPECT_DOUBLE_EQ(v[200].h_s, 21 * kT);
  }
  {
    Scenario s = base();
    FaultParams f = fault(FaultKind::jitter, 0.005, 0.01);
    f.jitter_s = 10e-6;
    s.faults.push_back(f);
    const auto v = run(s), again = run(s);
    ASSERT_EQ(v.size(), 400u);
    std::map<std::int64_t, int> seen;
    double sum_h = 0;
    for (std::size_t i = 0; i < v.size(); ++i) {
      EXPECT_EQ(v[i].step, again[i].step);  // deterministic for the seed
      const std::int64_t off = v[i].step - static_cast<std::int64_t>(i) * n;
      const bool w = i >= 100 && i < 300;
      if (!w) EXPECT_EQ(off, 0) << i;
      else ++seen[off];
      EXPECT_LE(std::abs(off), 10);
      if (i > 0) {
        EXPECT_DOUBLE_EQ(v[i].h_s, static_cast<double>(v[i].step - v[i - 1].step) * 1e-6);
        sum_h += v[i].h_s;
      }
    }
    EXPECT_NEAR(sum_h, static_cast<double>(v.back().step) * 1e-6, 1e-12);
    EXPECT_EQ(seen.size(), 21u);  // every offset in [-10, 10] occurs in 200 draws
    EXPECT_LE(seen.begin()->first, -10);
  }
}

TEST(Faults, ScenarioKeysLoadAndRoundTrip) {
  const std::string text =
      "[loop]\nduration_s = 0.1\n\n[[fault]]\nkind = \"encoder_glitch\"\nstart_s = 0.05\ncounts = -3\n\n"
      "[[fault]]\nkind = \"jitter\"\nstart_s = 0.01\nduration_s = 0.02\njitter_s = 5e-6\n";
  const Scenario s = load_scenario_string(text, "f.toml");
  ASSERT_EQ(s.faults.size(), 2u);
  EXPECT_EQ(s.faults[0].kind, FaultKind::encoder_glitch);
  EXPECT_EQ(s.faults[0].counts, -3);
  EXPECT_EQ(s.faults[1].jitter_s, 5e-6);
  const std::string back = scenario_to_toml(s);
  EXPECT_EQ(scenario_to_toml(load_scenario_string(back, "back")), back);
}

TEST(Faults, BadFaultKeysNameTableKeyAndLine) {
  EXPECT_EQ(error_of("[[fault]]\nkind = \"encoder_gltch\"\n"),
            "f.toml:2: key 'fault[1].kind' = \"encoder_gltch\": must be one of \"encoder_glitch\", \"encoder_lost_counts\", "
            "\"encoder_stuck\", \"accel_saturation\", \"accel_stuck\", \"accel_zero\", \"accel_nonfinite\", \"accel_bias_step\", "
            "\"late_sample\", \"missing_samples\", \"jitter\", \"edge_missed\", \"accel_bias_drift\"");
  EXPECT_EQ(error_of("[[fault]]\nstart_s = 1\n").rfind("f.toml:1: key 'fault[1].kind': missing: must be one of", 0), 0u);
  EXPECT_EQ(error_of("[[fault]]\nkind = \"accel_zero\"\nstart_s = 0.1\nduration_s = 0.01\ncounts = 2\n"),
            "f.toml:5: key 'fault[1].counts' = 2: does not apply to kind \"accel_zero\"");
  EXPECT_EQ(error_of("[[fault]]\nkind = \"encoder_glitch\"\nstart_s = 0.1\n"),
            "f.toml:1: key 'fault[1].counts' = 0 (not given): must be a non-zero whole number of counts within +-1e9");
  EXPECT_EQ(error_of("[[fault]]\nkind = \"accel_zero\"\nstart_s = 0.1\n"),
            "f.toml:1: key 'fault[1].duration_s' = 0 (not given): must be > 0 for kind \"accel_zero\"");
  EXPECT_EQ(error_of("[[fault]]\nkind = \"late_sample\"\ndelay_s = 60e-6\n"),
            "f.toml:3: key 'fault[1].delay_s' = 6e-05: must be shorter than loop.estimator_period_s = 5e-05");
  EXPECT_EQ(error_of("[[fault]]\nkind = \"jitter\"\nduration_s = 0.1\njitter_s = 2.5e-7\n"),
            "f.toml:4: key 'fault[1].jitter_s' = 2.5e-07: must be an integer multiple of loop.step_s = 1e-06 (ratio 0.25)");
  EXPECT_EQ(error_of("[[fault]]\nkind = \"accel_zero\"\nduration_s = 0.01\nstart = 1\n"),
            "f.toml:4: key 'fault[1].start' = 1: unknown key (kind, start_s, duration_s)");
  EXPECT_EQ(error_of("[fault]\nkind = \"accel_zero\"\n"),
            "f.toml:1: key 'fault' = <table>: must be an array of tables [[fault]]");
  EXPECT_EQ(error_of("[[fault]]\nkind = \"accel_bias_step\"\nbias_mps2 = nan\n"),
            "f.toml:3: key 'fault[1].bias_mps2' = nan: must be finite");
  EXPECT_EQ(error_of("[[fault]]\nkind = \"accel_bias_drift\"\n"),
            "f.toml:1: key 'fault[1].drift_mps2_per_s' = 0 (not given): must be non-zero");
  EXPECT_EQ(error_of("[[fault]]\nkind = \"accel_bias_drift\"\nbias_mps2 = 1\n"),
            "f.toml:3: key 'fault[1].bias_mps2' = 1: does not apply to kind \"accel_bias_drift\"");
}
