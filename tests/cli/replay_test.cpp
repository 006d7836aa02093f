// rkse replay: the streamed CSV path against direct stepping of the core, estimation quality on a
// known trajectory, and constant memory for a long log.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cmath>
#include <sstream>
#include <streambuf>
#include <string>
#include <vector>

#include "rkse/io/errors.hpp"
#include "rkse/io/sample_csv.hpp"
#include "rkse/io/format.hpp"
#include "rkse/studies/replay.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Row {
  double t, y, yq, a;
};

// y = 50 sin(2 pi 10 t) + 23 um, a exact; sampled every h.
std::vector<Row> sinusoid_log(int n, double h) {
  std::vector<Row> rows;
  const double w = 2 * kPi * 10;
  for (int k = 0; k < n; ++k) {
    const double t = k * h;
    const double y = 50 * std::sin(w * t) + 23;
    rows.push_back({t, y, rkse::quantize(y, 10.0), -50e-6 * w * w * std::sin(w * t)});
  }
  return rows;
}

std::string to_csv(const std::vector<Row>& rows) {
  std::string s = std::string(rkse::io::kSampleHeader) + "\n";
  for (const Row& r : rows)
    s += rkse::io::format_double(r.t) + "," + rkse::io::format_double(r.yq) + "," + rkse::io::format_double(r.a) + "\n";
  return s;
}

std::vector<std::vector<double>> parse_output(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, rkse::studies::kEstimateHeader);
  std::vector<std::vector<double>> out;
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream ls(line);
    std::string f;
    while (std::getline(ls, f, ',')) v.push_back(std::stod(f));
    out.push_back(v);
  }
  return out;
}

TEST(Replay, MatchesDirectSteppingOfTheCoreBitForBit) {
  const auto rows = sinusoid_log(4000, 50e-6);
  for (const char* name : {"sse", "rkse"}) {
    rkse::studies::ReplayOptions o;
    o.estimator = name;
    o.spec.step_s = 0;  // from the log
    std::istringstream in(to_csv(rows));
    std::ostringstream out;
    const auto sum = rkse::studies::replay(o, in, "mem", out);
    EXPECT_EQ(sum.rows, rows.size());
    EXPECT_DOUBLE_EQ(sum.step_s, 50e-6);
    const auto est = parse_output(out.str());
    ASSERT_EQ(est.size(), rows.size());
    auto spec = o.spec;
    spec.step_s = 50e-6;
    rkse::KinematicEstimator<double> e(rkse::design::design_kinematic(spec).coeffs,
                                       std::string(name) == "rkse" ? rkse::ResetMode::reset : rkse::ResetMode::none);
    for (size_t k = 0; k < rows.size(); ++k) {
      const rkse::Count c = rkse::quantize_count(rows[k].yq, 10.0);
      if (k == 0) e.init(c, rows[k].a);
      else e.step(c, rows[k].a, rows[k].t - rows[k - 1].t);
      ASSERT_EQ(est[k][0], rows[k].t);
      ASSERT_EQ(est[k][1], e.y_um()) << k;  // shortest round-trip text: exact
      ASSERT_EQ(est[k][2], e.v_mps()) << k;
    }
  }
}

TEST(Replay, EstimatorsWithExactAccelerationBeatTheQuantizer) {
  const auto rows = sinusoid_log(40000, 50e-6);  // 2 s
  rkse::studies::ReplayOptions o;
  for (const char* name : {"sse", "rkse"}) {
  o.estimator = name;
  // With a noise-free a_m the best bandwidth is low: the L term only pulls towards y_q.
  o.spec.bandwidth_hz = 3;
  o.initial_v_mps = 50e-6 * 2 * kPi * 10;  // the true initial velocity (flag --initial-v-mps)
  std::istringstream in(to_csv(rows));
  std::ostringstream out;
  rkse::studies::replay(o, in, "mem", out);
  const auto est = parse_output(out.str());
  double se = 0, sq = 0;
  int n = 0;
  for (size_t k = 20000; k < rows.size(); ++k, ++n) {  // after 1 s
    se += std::pow(rows[k].y - est[k][1], 2);
    sq += std::pow(rows[k].y - rows[k].yq, 2);
  }
  const double rms_e = std::sqrt(se / n), rms_q = std::sqrt(sq / n);
  // The quantizer's error is ~Delta/sqrt(12) = 2.9 um; with a noise-free a_m the estimate is far better.
  EXPECT_GT(rms_q, 2.0);
  EXPECT_LT(rms_e, 0.25 * rms_q) << name;
  }
}

// --guard: a log with a 6-count glitch and 20 ms of stuck accelerometer; behind the guard the
// glitch is held back (the estimate never leaves the truth by more than a cell), without it the
// RKSE resets onto the wrong boundary; the guard's counts reach the summary.
TEST(Replay, GuardHoldsBackAGlitchInALog) {
  auto rows = sinusoid_log(8000, 50e-6);  // 0.4 s
  rows[3000].yq += 60;
  for (int k = 5000; k < 5400; ++k) rows[k].a = rows[5000].a;
  rkse::studies::ReplayOptions o;
  o.estimator = "rkse";
  o.spec.bandwidth_hz = 10;
  o.initial_v_mps = 50e-6 * 2 * kPi * 10;
  auto worst = [&](const rkse::studies::ReplaySummary* want_guard) {
    std::istringstream in(to_csv(rows));
    std::ostringstream out;
    const auto sum = rkse::studies::replay(o, in, "mem", out);
    if (want_guard) {
      EXPECT_EQ(sum.encoder_glitches, 1u);
      EXPECT_EQ(sum.encoder_reanchors, 0u);
      EXPECT_GT(sum.accel_stuck, 300u);  // from the 20th identical sample on
    } else {
      EXPECT_EQ(sum.encoder_glitches + sum.accel_stuck, 0u);
    }
    const auto est = parse_output(out.str());
    double w = 0;
    for (size_t k = 100; k < rows.size(); ++k) w = std::max(w, std::fabs(est[k][1] - rows[k].y));
    return w;
  };
  const double plain = worst(nullptr);
  rkse::GuardConfig<double> g;
  g.glitch_threshold_um = 30;
  g.reanchor_samples = 3;
  g.accel_stuck_samples = 20;
  g.encoder_accel_hz = 250;
  o.guard = g;
  const rkse::studies::ReplaySummary marker;
  const double guarded = worst(&marker);
  EXPECT_GT(plain, 40.0);
  EXPECT_LT(guarded, 10.0);
}

TEST(Replay, NonUniformTimesAreRediscretised) {
  auto rows = sinusoid_log(100, 50e-6);
  for (size_t k = 10; k < rows.size(); ++k) rows[k].t += 20e-6;  // one late sample at k = 10
  for (size_t k = 50; k < rows.size(); ++k) rows[k].t += 100e-6; // and one at k = 50
  rkse::studies::ReplayOptions o;
  std::istringstream in(to_csv(rows));
  std::ostringstream out;
  const auto sum = rkse::studies::replay(o, in, "mem", out);
  EXPECT_EQ(sum.rediscretized, 2u);
}

TEST(Replay, SkipBadRowsCountsThem) {
  std::istringstream in("t_s,y_q_um,a_m_mps2\n0,0,0\n1e-3,abc,0\n2e-3,10,0\n2e-3,10,0\n3e-3,15,0\n4e-3,20,inf\n5e-3,20,0\n");
  rkse::studies::ReplayOptions o;
  o.skip_bad_rows = true;
  std::ostringstream out;
  const auto sum = rkse::studies::replay(o, in, "log.csv", out);
  EXPECT_EQ(sum.rows, 3u);
  EXPECT_EQ(sum.bad_rows, 4u);
  EXPECT_EQ(sum.first_bad.rfind("log.csv:3:", 0), 0u) << sum.first_bad;
  std::istringstream in2("t_s,y_q_um,a_m_mps2\n0,0,0\n1e-3,abc,0\n");
  o.skip_bad_rows = false;
  EXPECT_THROW(rkse::studies::replay(o, in2, "log.csv", out), rkse::io::InputError);
}

// A log of n rows generated on the fly, so the test itself holds no file in memory.
class GeneratedLog : public std::streambuf {
 public:
  explicit GeneratedLog(long n) : n_(n) { line_ = std::string(rkse::io::kSampleHeader) + "\n"; setg(line_.data(), line_.data(), line_.data() + line_.size()); }

 protected:
  int_type underflow() override {
    if (k_ >= n_) return traits_type::eof();
    const double t = static_cast<double>(k_) * 50e-6;
    line_ = rkse::io::format_double(t) + "," + rkse::io::format_double(10.0 * static_cast<double>((k_ / 37) % 11)) + ",0.5\n";
    ++k_;
    setg(line_.data(), line_.data(), line_.data() + line_.size());
    return traits_type::to_int_type(line_[0]);
  }

 private:
  long n_, k_ = 0;
  std::string line_;
};

class NullOut : public std::streambuf {
 protected:
  int_type overflow(int_type c) override { return c; }
  std::streamsize xsputn(const char*, std::streamsize n) override { return n; }
};

long max_rss_kb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

TEST(Replay, StreamsInConstantMemory) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer's quarantine keeps freed memory resident: RSS says nothing here";
#endif
  NullOut null_buf;
  std::ostream out(&null_buf);
  rkse::studies::ReplayOptions o;
  {
    GeneratedLog warm(1000);
    std::istream in(&warm);
    rkse::studies::replay(o, in, "gen", out);
  }
  const long before = max_rss_kb();
  GeneratedLog big(2000000);  // 2e6 rows, ~60 MB of text
  std::istream in(&big);
  const auto sum = rkse::studies::replay(o, in, "gen", out);
  EXPECT_EQ(sum.rows, 2000000u);
  EXPECT_LT(max_rss_kb() - before, 8 * 1024) << "replay must not hold the log in memory";
}

}  // namespace

namespace {

// Every estimator through the same replay path, each checked against what it must do.
TEST(Replay, EveryEstimatorRuns) {
  const auto rows = sinusoid_log(20000, 50e-6);  // 1 s, exact a_m
  for (const char* name : {"sse", "rkse", "kkf", "pll", "diff", "pf"}) {
    rkse::studies::ReplayOptions o;
    o.estimator = name;
    o.spec.bandwidth_hz = std::string(name) == "diff" ? 500 : std::string(name) == "pll" ? 40 : 3;
    o.kalman.accel_noise_psd_m2ps3 = 1e-9;  // nearly noise-free a_m
    o.particles = 300;
    o.initial_v_mps = 50e-6 * 2 * kPi * 10;
    std::istringstream in(to_csv(rows));
    std::ostringstream out;
    rkse::studies::replay(o, in, "mem", out);
    const auto est = parse_output(out.str());
    ASSERT_EQ(est.size(), rows.size()) << name;
    double se = 0, sq = 0, max_diff_yq = 0;
    int n = 0;
    for (size_t k = 10000; k < rows.size(); ++k, ++n) {
      se += std::pow(rows[k].y - est[k][1], 2);
      sq += std::pow(rows[k].y - rows[k].yq, 2);
      max_diff_yq = std::max(max_diff_yq, std::fabs(est[k][1] - rows[k].yq));
    }
    const double rms_e = std::sqrt(se / n), rms_q = std::sqrt(sq / n);
    if (std::string(name) == "diff") {
      EXPECT_EQ(max_diff_yq, 0.0) << "diff reports y_q as its position";
    } else if (std::string(name) == "pll") {
      EXPECT_LT(rms_e, 1.5 * rms_q) << "encoder-only loop: no better than the quantizer, but bounded";
    } else {
      EXPECT_LT(rms_e, 0.5 * rms_q) << name << ": with the accelerometer it beats the quantizer";
    }
  }
}

}  // namespace
