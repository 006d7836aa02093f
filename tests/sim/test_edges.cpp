// Edge timestamps of the encoder (encoder.edge_capture): the captured instant against the crossing
// found independently from the sampled trajectory, the capture clock's rounding and latency, and
// the rest of the data unchanged by switching the capture on.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "rkse/sim/simulator.hpp"

using namespace rkse::sim;

namespace {

// The paper's loop, with the estimator sampling every plant step so that consecutive samples
// bracket every crossing.
Scenario fine(double resolution_s, double latency_s = 0) {
  Scenario s;
  s.plant.initial_position_um = 23;
  s.loop.duration_s = 0.1;
  s.reference.frequency_hz = 20;
  s.loop.estimator_period_s = s.loop.step_s;
  s.encoder.offset_um = 3.7;
  s.encoder.edge_capture = true;
  s.encoder.edge_resolution_s = resolution_s;
  s.encoder.edge_latency_s = latency_s;
  return s;
}

std::vector<Sample> run(const Scenario& s) {
  std::vector<Sample> v;
  Simulator(s).run([&](const Sample& smp) { v.push_back(smp); });
  return v;
}

}  // namespace

TEST(EdgeCapture, ExactInstantIsTheInterpolatedCrossingOfTheSampledTrajectory) {
  const std::vector<Sample> v = run(fine(0));
  const double delta = 10;
  int edges = 0;
  for (std::size_t k = 1; k < v.size(); ++k) {
    if (v[k].count == v[k - 1].count) {
      EXPECT_TRUE(std::isnan(v[k].t_edge_s) ? std::isnan(v[k - 1].t_edge_s) : v[k].t_edge_s == v[k - 1].t_edge_s);
      continue;
    }
    ++edges;
    // The boundary crossed last, between the two samples, where the sampled position meets it.
    const bool up = v[k].y_um > v[k - 1].y_um;
    const double b = (static_cast<double>(v[k].count) + (up ? -0.5 : 0.5)) * delta;
    const double f = (b - v[k - 1].y_um) / (v[k].y_um - v[k - 1].y_um);
    const double t = v[k - 1].t_s + f * (v[k].t_s - v[k - 1].t_s);
    EXPECT_GT(v[k].t_edge_s, v[k - 1].t_s - 1e-15);
    EXPECT_LE(v[k].t_edge_s, v[k].t_s + 1e-15);
    EXPECT_NEAR(v[k].t_edge_s, t, 1e-12);
  }
  EXPECT_GT(edges, 20);  // a 50 um, 20 Hz sinusoid through many cells
}

TEST(EdgeCapture, ClockRoundsUpAndLatencyDelays) {
  const std::vector<Sample> exact = run(fine(0));
  const std::vector<Sample> clocked = run(fine(0.25e-6));
  const std::vector<Sample> late = run(fine(0, 2e-6));
  ASSERT_EQ(exact.size(), clocked.size());
  ASSERT_EQ(exact.size(), late.size());
  int seen = 0;
  for (std::size_t k = 0; k < exact.size(); ++k) {
    if (std::isnan(exact[k].t_edge_s)) continue;
    EXPECT_DOUBLE_EQ(clocked[k].t_edge_s, std::ceil(exact[k].t_edge_s / 0.25e-6) * 0.25e-6);
    // 2 us late: the capture becomes readable 2 us after the edge; until then the previous one.
    std::size_t j = k;
    while (j > 0 && exact[j].t_edge_s + 2e-6 > exact[k].t_s + 1e-12) --j;
    if (j > 0 && exact[j].t_edge_s + 2e-6 <= exact[k].t_s + 1e-12) {
      EXPECT_DOUBLE_EQ(late[k].t_edge_s, exact[j].t_edge_s + 2e-6);
      ++seen;
    }
  }
  EXPECT_GT(seen, 100);
}

TEST(EdgeCapture, SwitchingItOnChangesNothingElse) {
  Scenario off = fine(1e-6);
  off.encoder.edge_capture = false;
  const std::vector<Sample> a = run(off), b = run(fine(1e-6));
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_TRUE(std::isnan(a[k].t_edge_s));
    ASSERT_EQ(a[k].y_um, b[k].y_um);
    ASSERT_EQ(a[k].count, b[k].count);
    ASSERT_EQ(a[k].a_m_mps2, b[k].a_m_mps2);
  }
}

// Fault edge_missed: inside its window no crossing is latched, so every sample there reports the
// last capture before the window (and is flagged once per missed crossing); after it the captures
// are the clean run's again. Without edge capture the fault is refused.
TEST(EdgeCapture, MissedEdgesKeepTheOldCaptureInTheWindowOnly) {
  Scenario clean = fine(1e-6);
  Scenario faulty = clean;
  FaultParams f;
  f.kind = FaultKind::edge_missed;
  f.start_s = 0.045;  // through a zero crossing of the 20 Hz sine: the stage at its fastest
  f.duration_s = 0.01;
  faulty.faults.push_back(f);
  const std::vector<Sample> a = run(clean), b = run(faulty);
  ASSERT_EQ(a.size(), b.size());
  double before = std::nan("");  // the last capture before the window
  int flagged = 0, crossings_in_window = 0, equal_after = 0;
  for (std::size_t k = 1; k < a.size(); ++k) {
    const double t = a[k].t_s;
    ASSERT_EQ(a[k].count, b[k].count);
    const bool crossed = a[k].t_edge_s != a[k - 1].t_edge_s;  // a new capture in the clean run
    if (a[k].t_edge_s < f.start_s) before = a[k].t_edge_s;
    const bool missed = (b[k].faults & fault_bit(FaultKind::edge_missed)) != 0;
    if (crossed && a[k].t_edge_s >= f.start_s && a[k].t_edge_s < f.start_s + f.duration_s) {
      ++crossings_in_window;
      EXPECT_TRUE(missed) << k;
      EXPECT_EQ(b[k].t_edge_s, before) << k;  // the register kept the old capture
      flagged += missed;
    } else {
      EXPECT_FALSE(missed) << k;
    }
    if (t >= f.start_s + f.duration_s && a[k].t_edge_s >= f.start_s + f.duration_s) {
      ASSERT_EQ(a[k].t_edge_s, b[k].t_edge_s) << k;
      ++equal_after;
    }
  }
  EXPECT_GE(crossings_in_window, 5);  // 63 um of travel at 6.3 mm/s
  EXPECT_EQ(flagged, crossings_in_window);
  EXPECT_GT(equal_after, 1000);

  Scenario no_capture = faulty;
  no_capture.encoder.edge_capture = false;
  EXPECT_THROW(validate(no_capture), ConfigError);
}
