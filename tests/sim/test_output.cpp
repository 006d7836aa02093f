// Output: atomic trace CSV, the one metric function, metrics JSON.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

#include "rkse/sim/output.hpp"

using namespace rkse::sim;
using namespace rkse::common;

namespace {

std::string temp_path(const std::string& name) {
  return ::testing::TempDir() + "rkse_sim_" + std::to_string(::getpid()) + "_" + name;
}
bool exists(const std::string& p) {
  std::ifstream f(p);
  return f.good();
}
std::string slurp(const std::string& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

}  // namespace

TEST(Output, TraceAppearsOnlyOnCommitAndRoundTrips) {
  const std::string path = temp_path("trace.csv");
  std::remove(path.c_str());
  Sample s;
  s.t_s = 5e-5;
  s.y_um = 23.000000000000004;
  s.v_mps = -1.25e-3;
  s.count = 2;
  s.y_q_um = 20;
  s.a_m_mps2 = 0.1;
  s.ref.y_um = 1.0 / 3;
  {
    TraceWriter w(path, {"rkse_y_um", "sse_y_um"});
    w.row(s, {22.5, 1.0 / 7});
    EXPECT_FALSE(exists(path));  // nothing that looks complete yet
    EXPECT_TRUE(exists(path + ".partial"));
    EXPECT_THROW(w.row(s, {1.0}), std::invalid_argument);
    w.commit();
  }
  EXPECT_FALSE(exists(path + ".partial"));
  std::istringstream in(slurp(path));
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  EXPECT_EQ(header, "t_s,y_um,v_mps,a_mps2,count,y_q_um,a_m_mps2,u_v,d_n,y_ref_um,rkse_y_um,sse_y_um");
  std::vector<std::string> f;
  std::stringstream rs(row);
  for (std::string x; std::getline(rs, x, ',');) f.push_back(x);
  ASSERT_EQ(f.size(), 12u);
  EXPECT_EQ(std::stod(f[1]), s.y_um);  // shortest round-trip text
  EXPECT_EQ(f[4], "2");
  EXPECT_EQ(std::stod(f[9]), 1.0 / 3);
  EXPECT_EQ(std::stod(f[11]), 1.0 / 7);
  std::remove(path.c_str());
}

TEST(Output, AbandonedTraceLeavesNoFile) {
  const std::string path = temp_path("abandoned.csv");
  {
    TraceWriter w(path, {});
    w.row(Sample{}, {});
  }
  EXPECT_FALSE(exists(path));
  EXPECT_FALSE(exists(path + ".partial"));
  EXPECT_THROW(TraceWriter(path, {"bad,name"}), std::invalid_argument);
  EXPECT_THROW(TraceWriter(path, {"y_um"}), std::invalid_argument);
}

// RMS of A sin over whole periods sampled uniformly is A / sqrt 2 exactly (N > 2); max is A
// when the peak is sampled; the window is half-open [begin, end).
TEST(Output, MetricIsRmsAndMaxOverTheWindow) {
  std::vector<double> t, e;
  const int per = 100;
  for (int k = 0; k < 10 * per; ++k) {
    t.push_back(k * 1e-3);
    e.push_back(3.0 * std::sin(kTwoPi * k / per));
  }
  e[950] = 100;  // outside the window below
  const TimeWindow w{0.2, 0.9};
  const ErrorStats s = error_stats(t, e, w);
  EXPECT_EQ(s.count, 700u);
  EXPECT_NEAR(s.rms, 3.0 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(s.max_abs, 3.0, 1e-12);
  const ErrorStats all = error_stats(t, e);
  EXPECT_EQ(all.max_abs, 100.0);
  EXPECT_DOUBLE_EQ(all.t_max_s, 0.95);
  e[300] = NAN;
  EXPECT_TRUE(std::isnan(error_stats(t, e, w).rms));
  EXPECT_EQ(error_stats(t, e, w).nonfinite, 1u);
  EXPECT_THROW(error_stats(t, std::vector<double>(3), w), std::invalid_argument);
}

TEST(Output, MetricsJsonIsWrittenAtomically) {
  const std::string path = temp_path("metrics.json");
  ErrorAccumulator acc(TimeWindow{0.0, 0.1});
  acc.add(0.0, 3.0);
  acc.add(0.05, -4.0);
  acc.add(0.1, 100.0);  // end is excluded
  nlohmann::json j;
  j["e_y"] = to_json(acc.stats(), acc.window(), "um");
  write_json_file(path, j);
  const auto back = nlohmann::json::parse(slurp(path));
  EXPECT_EQ(back["e_y"]["count"], 2);
  EXPECT_NEAR(back["e_y"]["rms"].get<double>(), std::sqrt(12.5), 1e-12);
  EXPECT_EQ(back["e_y"]["max_abs"].get<double>(), 4.0);
  EXPECT_EQ(back["e_y"]["window"]["end_s"].get<double>(), 0.1);
  EXPECT_FALSE(exists(path + ".partial"));
  std::remove(path.c_str());
}

TEST(ErrorBank, EachLaneEqualsAnErrorAccumulator) {
  // Many lanes at once, the same metric: bit for bit the accumulator's RMS and max, a lane with a
  // non-finite error reported as the accumulator does (rms NaN).
  const TimeWindow w{0.01, 0.05};
  const std::size_t lanes = 37;
  ErrorBank bank(w, lanes);
  std::vector<ErrorAccumulator> acc(lanes, ErrorAccumulator(w));
  std::vector<double> e(lanes);
  for (int k = 0; k < 10000; ++k) {
    const double t = k * 1e-5;
    for (std::size_t i = 0; i < lanes; ++i) {
      e[i] = std::sin(0.37 * k + static_cast<double>(i)) * (1 + static_cast<double>(i)) * 1e-3 + 1e-7 * k;
      if (i == 5 && k == 3000) e[i] = std::nan("");
    }
    bank.add(t, e.data());
    for (std::size_t i = 0; i < lanes; ++i) acc[i].add(t, e[i]);
  }
  for (std::size_t i = 0; i < lanes; ++i) {
    const ErrorStats a = acc[i].stats(), b = bank.stats(i);
    EXPECT_EQ(a.count, b.count);
    if (i == 5) {
      EXPECT_TRUE(std::isnan(b.rms));
      EXPECT_GT(b.nonfinite, 0u);
    } else {
      EXPECT_EQ(a.rms, b.rms) << i;
    }
    EXPECT_EQ(a.max_abs, b.max_abs) << i;
  }
}
