// rkse replay: the streamed CSV path against direct stepping of the core, the reader on real-world
// CSVs and units, the period inference, the truth column, the initial state, the convergence
// check, long gaps, and constant memory for a long log.
#include <gtest/gtest.h>

#include <type_traits>
#include <sys/resource.h>

#include <cmath>
#include <map>
#include <sstream>
#include <streambuf>
#include <string>
#include <vector>

#include "rkse/crossing_estimator.hpp"
#include "rkse/design/crossing.hpp"
#include "rkse/design/errors.hpp"
#include "rkse/io/errors.hpp"
#include "rkse/io/format.hpp"
#include "rkse/io/sample_csv.hpp"
#include "rkse/sim/random.hpp"
#include "rkse/tools/replay.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;
using rkse::io::format_double;
using rkse::tools::ReplayOptions;
using rkse::tools::ReplaySummary;

// A setting by name, as the command line's flag gives it (the registry checks it).
template <class T>
void set(ReplayOptions& o, const char* name, T v) {
  if constexpr (std::is_integral<T>::value) o.settings.emplace_back(name, rkse::estimators::Value(static_cast<std::int64_t>(v)));
  else o.settings.emplace_back(name, rkse::estimators::Value(static_cast<double>(v)));
}

struct Row {
  double t, y, v, yq, a;  // truth y (um) and v (m/s), reading y_q (um), a_m (m/s^2)
};

// y = 50 sin(2 pi 10 t) + 23 um, a exact; sampled every h.
std::vector<Row> sinusoid_log(int n, double h) {
  std::vector<Row> rows;
  const double w = 2 * kPi * 10;
  for (int k = 0; k < n; ++k) {
    const double t = k * h;
    const double y = 50 * std::sin(w * t) + 23;
    rows.push_back({t, y, 50e-6 * w * std::cos(w * t), rkse::quantize(y, 10.0), -50e-6 * w * w * std::sin(w * t)});
  }
  return rows;
}

// The clean log: y = 2 mm sin(2 pi 3 t) + 100 um sin(2 pi 40 t), 10 um encoder, a_m with
// white noise of std sigma per sample (0.38 m/s^2 at 20 kHz is the paper's accelerometer). It
// starts in motion: v(0) = 62.8 mm/s.
std::vector<Row> motion_log(int n, double h, double sigma, std::uint64_t seed) {
  std::vector<Row> rows;
  rkse::common::NormalGenerator noise(seed);
  const double w1 = 2 * kPi * 3, w2 = 2 * kPi * 40;
  for (int k = 0; k < n; ++k) {
    const double t = k * h;
    const double y = 2000 * std::sin(w1 * t) + 100 * std::sin(w2 * t);
    const double v = 1e-6 * (2000 * w1 * std::cos(w1 * t) + 100 * w2 * std::cos(w2 * t));
    const double a = -1e-6 * (2000 * w1 * w1 * std::sin(w1 * t) + 100 * w2 * w2 * std::sin(w2 * t));
    rows.push_back({t, y, v, rkse::quantize(y, 10.0), a + sigma * noise.next()});
  }
  return rows;
}
constexpr double kMotionV0 = 1e-6 * (2000 * 2 * kPi * 3 + 100 * 2 * kPi * 40);

std::string to_csv(const std::vector<Row>& rows, bool truth = false, bool v_truth = false) {
  std::string s = std::string(rkse::io::kSampleHeader) + (truth ? ",y_true_um" : "") + (v_truth ? ",v_true_mps" : "") + "\n";
  for (const Row& r : rows) {
    s += format_double(r.t) + "," + format_double(r.yq) + "," + format_double(r.a);
    if (truth) s += "," + format_double(r.y);
    if (v_truth) s += "," + format_double(r.v);
    s += "\n";
  }
  return s;
}

std::vector<std::vector<double>> parse_output(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, rkse::tools::kEstimateHeader);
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

struct Result {
  ReplaySummary sum;
  std::string text;
  std::vector<std::vector<double>> est;
};

// The replay of `csv` with the settings of `given` that its estimator takes (a test sets one bundle
// for several estimators; the refusal of the others is the bad-input table's).
Result run(const ReplayOptions& given, const std::string& csv) {
  ReplayOptions o = given;
  o.settings.clear();
  for (const auto& s : given.settings)
    if (rkse::estimators::kind(o.estimator).takes(s.first)) o.settings.push_back(s);
  std::istringstream in(csv);
  std::ostringstream out;
  Result r;
  r.sum = rkse::tools::replay(o, in, "mem", out);
  r.text = out.str();
  r.est = parse_output(r.text);
  return r;
}

// RMS of the position error over rows with t in [from, to).
double rms_error(const std::vector<Row>& rows, const std::vector<std::vector<double>>& est, double from, double to = 1e300) {
  double s = 0;
  int n = 0;
  for (size_t k = 0; k < rows.size(); ++k)
    if (rows[k].t >= from && rows[k].t < to) {
      s += std::pow(est[k][1] - rows[k].y, 2);
      ++n;
    }
  return std::sqrt(s / n);
}

TEST(Replay, MatchesDirectSteppingOfTheCoreBitForBit) {
  const auto rows = sinusoid_log(4000, 50e-6);
  for (const char* name : {"sse", "rkse"}) {
    ReplayOptions o;
    o.estimator = name;
    const Result r = run(o, to_csv(rows));
    EXPECT_EQ(r.sum.rows, rows.size());
    EXPECT_DOUBLE_EQ(r.sum.step_s, 50e-6);
    ASSERT_EQ(r.est.size(), rows.size());
    rkse::design::KinematicSpec spec;  // rkse replay's defaults
    spec.step_s = r.sum.step_s;
    rkse::KinematicEstimator<double> e(rkse::design::design_kinematic(spec).coeffs,
                                       std::string(name) == "rkse" ? rkse::ResetMode::reset : rkse::ResetMode::none);
    for (size_t k = 0; k < rows.size(); ++k) {
      const rkse::Count c = rkse::quantize_count(rows[k].yq, 10.0);
      if (k == 0) e.init(c, rows[k].a, 0.0, r.sum.initial_v_mps);
      else e.step(c, rows[k].a, rows[k].t - rows[k - 1].t);
      ASSERT_EQ(r.est[k][0], rows[k].t);
      ASSERT_EQ(r.est[k][1], e.y_um()) << k;  // shortest round-trip text: exact
      ASSERT_EQ(r.est[k][2], e.v_mps()) << k;
    }
  }
}

// A drive's or a data logger's CSV: byte-order mark, CRLF, spaces and tabs around fields, the
// columns in another order with extra ones, blank lines at the end. Same estimates, bit for bit.
TEST(Replay, RealWorldCsvGivesTheSameEstimates) {
  const auto rows = sinusoid_log(3000, 50e-6);
  std::string quirky = "\xEF\xBB\xBF" "drive_state, a_m_mps2 ,\tt_s,y_q_um\r\n";
  for (const Row& r : rows)
    quirky += "ok, " + format_double(r.a) + " ,\t" + format_double(r.t) + "\t," + format_double(r.yq) + "  \r\n";
  quirky += "\r\n  \r\n\n";
  for (const char* name : {"rkse", "kkf"}) {
    ReplayOptions o;
    o.estimator = name;
    const Result plain = run(o, to_csv(rows)), real = run(o, quirky);
    EXPECT_EQ(real.sum.rows, rows.size());
    EXPECT_EQ(real.text, plain.text) << name;
  }
}

// The same log with times in s, ms, us and positions in um, mm, counts: the same estimates.
TEST(Replay, UnitsOfTimeAndPositionGiveTheSameEstimates) {
  const auto rows = sinusoid_log(2000, 50e-6);
  using rkse::io::PositionUnit;
  using rkse::io::TimeUnit;
  for (TimeUnit tu : rkse::io::kTimeUnits)
    for (PositionUnit pu : rkse::io::kPositionUnits) {
      std::string unit_csv = rkse::io::time_column(tu) + "," + rkse::io::position_column(pu) + ",a_m_mps2\n";
      std::string si_csv = std::string(rkse::io::kSampleHeader) + "\n";
      for (size_t k = 0; k < rows.size(); ++k) {
        const double t = static_cast<double>(k) * 50.0 / rkse::io::per_second(TimeUnit::us) * rkse::io::per_second(tu);
        const rkse::Count c = rkse::quantize_count(rows[k].yq, 10.0);
        const double y = pu == PositionUnit::counts ? static_cast<double>(c) : pu == PositionUnit::mm ? c * 1e-2 : c * 10.0;
        unit_csv += format_double(t) + "," + format_double(y) + "," + format_double(rows[k].a) + "\n";
        si_csv += format_double(std::stod(format_double(t)) / rkse::io::per_second(tu)) + "," + format_double(c * 10.0) + "," +
                  format_double(rows[k].a) + "\n";
      }
      ReplayOptions o;
      const Result si = run(o, si_csv);
      o.time_unit = tu;  // given, or from the header: the same
      const Result given = run(o, unit_csv);
      o.time_unit.reset();
      const Result from_header = run(o, unit_csv);
      EXPECT_EQ(given.text, si.text) << rkse::io::unit_name(tu) << " " << rkse::io::unit_name(pu);
      EXPECT_EQ(from_header.text, si.text) << rkse::io::unit_name(tu) << " " << rkse::io::unit_name(pu);
      EXPECT_EQ(given.sum.time_unit, tu);
      EXPECT_EQ(given.sum.position_unit, pu);
    }
}

TEST(Replay, HeaderErrorsShowInvisibleCharacters) {
  auto message = [](const std::string& csv) {
    std::istringstream in(csv);
    std::ostringstream out;
    try {
      rkse::tools::replay(ReplayOptions{}, in, "log.csv", out);
    } catch (const rkse::io::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  // A no-break space after y_q_um, and a second CR: neither prints.
  const std::string nbsp = message("t_s,y_q_um\xC2\xA0,a_m_mps2\n0,0,0\n");
  EXPECT_NE(nbsp.find("log.csv:1: no position column"), std::string::npos) << nbsp;
  EXPECT_NE(nbsp.find("y_q_um\\xC2\\xA0"), std::string::npos) << nbsp;
  const std::string cr = message("t_s,y_q_um,a_m_mps2\r\r\n0,0,0\n");
  EXPECT_NE(cr.find("a_m_mps2\\r'"), std::string::npos) << cr;
  EXPECT_NE(message("t_s,y_q_um,a_m_mps2,t_ms\n0,0,0,0\n").find("two time columns, 't_s' and 't_ms'"), std::string::npos);
  EXPECT_NE(message("t_s,y_q_um,a_m_mps2\n0,0,0\n\n1e-4,0,0\n").find("log.csv:3: blank line inside the data"),
            std::string::npos);
  for (const std::string& m : {nbsp, cr})
    for (char c : m) EXPECT_TRUE(c >= 0x20 && c < 0x7F) << m;
}

// The nominal period is the median of the first intervals: robust to jitter and a gap; a time
// column in the wrong unit or a --step-s that disagrees is refused naming both numbers.
TEST(Replay, PeriodIsInferredAndChecked) {
  auto rows = sinusoid_log(400, 50e-6);
  rkse::common::Xoshiro256ss rng(7);
  for (size_t k = 1; k < rows.size(); ++k) rows[k].t += (rng.uniform() - 0.5) * 2e-6;  // +-1 us jitter
  for (size_t k = 10; k < rows.size(); ++k) rows[k].t += 250e-6;                        // a 6-period gap
  ReplayOptions o;
  Result r = run(o, to_csv(rows));
  EXPECT_EQ(r.sum.step_source, "log");
  EXPECT_NEAR(r.sum.step_s, 50e-6, 1e-6);
  EXPECT_GT(r.sum.rediscretized, 300u);  // the jitter: every interval is off-nominal
  o.step_s = 50.2e-6;                    // within 1 %: accepted, used
  r = run(o, to_csv(rows));
  EXPECT_EQ(r.sum.step_s, 50.2e-6);
  EXPECT_EQ(r.sum.step_source, "--step-s");
  auto error = [&](const ReplayOptions& opt, const std::string& csv) {
    try {
      run(opt, csv);
    } catch (const rkse::io::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  o.step_s = 51e-6;  // 2 % off
  std::string m = error(o, to_csv(rows));
  EXPECT_NE(m.find("mem:2: field 't_s'"), std::string::npos) << m;
  EXPECT_NE(m.find("5.1e-05 s"), std::string::npos) << m;
  EXPECT_NE(m.find("--time-unit"), std::string::npos) << m;
  // Times in ms under a t_s header: a "period" of 0.05 s.
  auto ms = sinusoid_log(100, 50e-6);
  for (Row& x : ms) x.t *= 1e3;
  o.step_s.reset();
  m = error(o, to_csv(ms));
  EXPECT_NE(m.find("0.05 s"), std::string::npos) << m;
  EXPECT_NE(m.find("outside 1e-06 s - 0.01 s"), std::string::npos) << m;
  EXPECT_NE(m.find("--time-unit"), std::string::npos) << m;
  o.step_s = 50e-6;
  m = error(o, to_csv(ms));
  EXPECT_NE(m.find("0.05 s"), std::string::npos) << m;
  EXPECT_NE(m.find("5e-05 s"), std::string::npos) << m;
}

// The truth column's scores are the RMS and max of the estimate's error, recomputed here from
// the output rows and the generated truth.
TEST(Replay, TruthColumnScoresTheEstimate) {
  const auto rows = motion_log(4000, 50e-6, 0.38, 3);
  ReplayOptions o;
  o.estimator = "kkf";
  set(o, "accel_noise_psd", 0.38 * 0.38 * 50e-6);
  const Result r = run(o, to_csv(rows, true, true));
  ASSERT_TRUE(r.sum.has_truth);
  ASSERT_TRUE(r.sum.has_v_truth);
  double se = 0, sq = 0, sv = 0, mx = 0;
  for (size_t k = 0; k < rows.size(); ++k) {
    se += std::pow(r.est[k][1] - rows[k].y, 2);
    sq += std::pow(rows[k].yq - rows[k].y, 2);
    sv += std::pow(r.est[k][2] - rows[k].v, 2);
    mx = std::max(mx, std::fabs(r.est[k][1] - rows[k].y));
  }
  const double n = static_cast<double>(rows.size());
  EXPECT_NEAR(r.sum.truth_rms_um, std::sqrt(se / n), 1e-9);
  EXPECT_NEAR(r.sum.truth_max_um, mx, 1e-9);
  EXPECT_NEAR(r.sum.quantizer_rms_um, std::sqrt(sq / n), 1e-9);
  EXPECT_NEAR(r.sum.truth_rms_v_mps, std::sqrt(sv / n), 1e-12);
  EXPECT_NEAR(r.sum.quantizer_rms_um, 10 / std::sqrt(12.0), 0.15);  // a moving stage: Delta/sqrt(12)
  EXPECT_LT(r.sum.truth_rms_um, 0.5 * r.sum.quantizer_rms_um);
  const Result without = run(o, to_csv(rows));
  EXPECT_FALSE(without.sum.has_truth);
  EXPECT_EQ(without.text, r.text);
}

// A log that starts in motion (the 63 mm/s): the initial velocity comes from the first
// transitions, so RKSE starts about as well as from the true velocity (the issue: 4221
// saturation resets from v = 0 against 31 from the true v).
TEST(Replay, InitialVelocityIsFittedToTheFirstTransitions) {
  const auto rows = motion_log(20000, 50e-6, 0.38, 4);
  ReplayOptions o;
  const Result fitted = run(o, to_csv(rows));
  EXPECT_EQ(fitted.sum.initial_v_source, "log");
  EXPECT_GT(fitted.sum.initial_transitions, 20u);  // 5 ms at 63 mm/s through 10 um cells: ~31
  EXPECT_NEAR(fitted.sum.initial_v_mps, kMotionV0, 0.03 * kMotionV0);
  EXPECT_LT(std::fabs(fitted.sum.initial_v_mps - kMotionV0), 4 * fitted.sum.log_v_std_mps + 1e-4);
  o.initial_v_mps = kMotionV0;
  const Result truth = run(o, to_csv(rows));
  o.initial_v_mps = 0.0;
  const Result zero = run(o, to_csv(rows));
  EXPECT_EQ(zero.sum.initial_v_source, "option");
  EXPECT_LE(fitted.sum.saturation_resets, 2 * truth.sum.saturation_resets + 10);
  EXPECT_GT(zero.sum.saturation_resets, 5 * truth.sum.saturation_resets + 100);
  // Every estimator starts from it.
  for (const char* name : {"sse", "kkf", "pll", "diff", "pf"}) {
    ReplayOptions p;
    p.estimator = name;
    set(p, "particles", std::int64_t{100});
    set(p, "pll_bandwidth_hz", 300);
    const Result x = run(p, to_csv(std::vector<Row>(rows.begin(), rows.begin() + 200)));
    // The pf's estimate is the mean of its particles (spread s, 100 of them).
    const double tol = p.estimator == "pf" ? 4 * x.sum.pf_initial_v_std_mps / 10 : 1e-12;
    EXPECT_NEAR(x.est[0][2], fitted.sum.initial_v_mps, tol) << name;
  }
}

// Started in motion, the particle filter converges to within 2x of the kkf's RMS within 50 ms,
// from the fitted velocity and from a wrong --initial-v-mps 0 (its spread then covers the log's
// velocity).
TEST(Replay, ParticleFilterStartedInMotionConverges) {
  const auto rows = motion_log(10000, 50e-6, 0.38, 5);  // 0.5 s
  ReplayOptions o;
  set(o, "accel_noise_psd", 0.38 * 0.38 * 50e-6);  // the log's noise (held per sample)
  o.estimator = "kkf";
  const double kkf = rms_error(rows, run(o, to_csv(rows)).est, 0.05);
  o.estimator = "pf";
  set(o, "particles", std::int64_t{500});
  for (const std::optional<double> v0 : {std::optional<double>(), std::optional<double>(0.0)}) {
    o.initial_v_mps = v0;
    const Result r = run(o, to_csv(rows));
    const double pf = rms_error(rows, r.est, 0.05);
    EXPECT_LT(pf, 2 * kkf) << "v0 " << (v0 ? "0" : "fitted");
    EXPECT_GE(r.sum.pf_initial_v_std_mps, std::fabs(r.sum.initial_v_mps - kMotionV0)) << "the spread covers the motion";
    EXPECT_TRUE(r.sum.converged);
  }
}

// The convergence warning: the estimate leaves the reading's cell on more than 1/sqrt(12) of the
// last samples only when its error is larger than the encoder's. Fires for a mis-started slow SSE
// and a pll too slow for the motion; silent for every estimator suitably set on the same log.
TEST(Replay, ConvergenceWarningFiresOnlyWhenTheEstimateIsWorseThanTheEncoder) {
  const auto rows = motion_log(8000, 50e-6, 0.38, 6);  // 0.4 s
  const std::string csv = to_csv(rows, true);
  ReplayOptions good;
  set(good, "accel_noise_psd", 0.38 * 0.38 * 50e-6);
  set(good, "pll_bandwidth_hz", 300);
  set(good, "particles", std::int64_t{300});
  for (const char* name : {"sse", "rkse", "kkf", "pll", "diff", "pf"}) {
    good.estimator = name;
    const Result r = run(good, csv);
    EXPECT_TRUE(r.sum.convergence_checked) << name;
    EXPECT_EQ(r.sum.convergence_window_rows, 2000u) << name;  // the last quarter, at most 0.1 s
    EXPECT_TRUE(r.sum.converged) << name << ": " << r.sum.convergence_cell_exits << " exits";
    EXPECT_TRUE(r.sum.warnings.empty()) << name;
  }
  ReplayOptions bad = good;
  bad.estimator = "sse";
  set(bad, "bandwidth_hz", 2);
  bad.initial_v_mps = -kMotionV0;
  const Result slow = run(bad, csv);
  EXPECT_FALSE(slow.sum.converged);
  ASSERT_EQ(slow.sum.warnings.size(), 1u);
  EXPECT_NE(slow.sum.warnings[0].find("'sse' has not converged"), std::string::npos) << slow.sum.warnings[0];
  EXPECT_GT(rms_error(rows, slow.est, 0.3), 10 / std::sqrt(12.0)) << "the warning is true";
  bad.estimator = "pll";
  set(bad, "pll_bandwidth_hz", 30);
  bad.initial_v_mps.reset();
  const Result pll = run(bad, csv);
  EXPECT_FALSE(pll.sum.converged);
  EXPECT_GT(rms_error(rows, pll.est, 0.3), 10 / std::sqrt(12.0)) << "the warning is true";
}

// A 5 ms gap (100 missing samples) with the pll at 300 Hz (k_p h = 18.8 over the gap): counted
// as one off-nominal period, not refused, and the estimate stays on the truth after it.
TEST(Replay, LongGapIsCountedAndPropagated) {
  auto rows = motion_log(6000, 50e-6, 0.0, 1);
  rows.erase(rows.begin() + 2000, rows.begin() + 2100);
  ReplayOptions o;
  set(o, "pll_bandwidth_hz", 300);
  for (const char* name : {"sse", "rkse", "kkf", "pll", "diff", "pf"}) {
    o.estimator = name;
    set(o, "particles", std::int64_t{200});
    const Result r = run(o, to_csv(rows));
    EXPECT_EQ(r.sum.rediscretized, 1u) << name;
    EXPECT_EQ(r.sum.refused_steps, 0u) << name;
    if (std::string(name) == "pll") {
      double worst = 0;
      for (size_t k = 2000; k < 2400; ++k) worst = std::max(worst, std::fabs(r.est[k][1] - rows[k].y));
      EXPECT_LT(worst, 10.0) << "within a cell of the truth after the gap";
    }
  }
}

// Design errors carry the replay's own setting names (the flags --pll-bandwidth-hz, ...).
TEST(Replay, DesignErrorsNameTheReplaySetting) {
  const std::string csv = to_csv(sinusoid_log(10, 50e-6));
  auto parameter = [&](ReplayOptions o) {
    try {
      run(o, csv);
    } catch (const rkse::design::DesignError& e) {
      return e.parameter();
    }
    return std::string("no error");
  };
  ReplayOptions o;
  o.estimator = "pll";
  set(o, "pll_bandwidth_hz", 5000);  // k_p h = 3.1 at 50 us
  EXPECT_EQ(parameter(o), "pll_bandwidth_hz");
  o.estimator = "diff";
  set(o, "diff_cutoff_hz", 20000);  // above Nyquist
  EXPECT_EQ(parameter(o), "diff_cutoff_hz");
  // A value outside the setting's own range is refused before any design, naming the flag.
  o.estimator = "kkf";
  set(o, "accel_noise_psd", 0);
  try {
    run(o, csv);
    ADD_FAILURE() << "accel_noise_psd 0 accepted";
  } catch (const rkse::io::InputError& e) {
    EXPECT_EQ(std::string(e.what()), "--accel-noise-psd: value 0 must be a finite number > 0");
  }
  EXPECT_TRUE(rkse::estimators::kind("pll").takes("pll_bandwidth_hz"));
  EXPECT_FALSE(rkse::estimators::kind("pll").takes("bandwidth_hz"));
  EXPECT_EQ(rkse::estimators::setting_users("accel_noise_psd"), "rkse_ct, rkse_ct_edge, kkf, kkf_tv, kkf_bias, pf");
}

TEST(Replay, EstimatorsWithExactAccelerationBeatTheQuantizer) {
  const auto rows = sinusoid_log(40000, 50e-6);  // 2 s
  for (const char* name : {"sse", "rkse"}) {
    ReplayOptions o;
    o.estimator = name;
    // With a noise-free a_m the best bandwidth is low: the L term only pulls towards y_q.
    set(o, "bandwidth_hz", 3);
    o.initial_v_mps = 50e-6 * 2 * kPi * 10;  // the true initial velocity (flag --initial-v-mps)
    const Result r = run(o, to_csv(rows));
    double sq = 0;
    for (size_t k = 20000; k < rows.size(); ++k) sq += std::pow(rows[k].y - rows[k].yq, 2);
    const double rms_e = rms_error(rows, r.est, 1.0), rms_q = std::sqrt(sq / 20000);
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
  ReplayOptions o;
  o.estimator = "rkse";
  set(o, "bandwidth_hz", 10);
  o.initial_v_mps = 50e-6 * 2 * kPi * 10;
  auto worst = [&](bool want_guard) {
    const Result r = run(o, to_csv(rows));
    if (want_guard) {
      EXPECT_EQ(r.sum.encoder_glitches, 1u);
      EXPECT_EQ(r.sum.encoder_reanchors, 0u);
      EXPECT_GT(r.sum.accel_stuck, 300u);  // from the 20th identical sample on
    } else {
      EXPECT_EQ(r.sum.encoder_glitches + r.sum.accel_stuck, 0u);
    }
    double w = 0;
    for (size_t k = 100; k < rows.size(); ++k) w = std::max(w, std::fabs(r.est[k][1] - rows[k].y));
    return w;
  };
  const double plain = worst(false);
  ReplayOptions::Guard g;  // the derived thresholds (this log's a_m is exact: the noise is estimated as 0)
  g.spec.accel_stuck_samples = 20;
  o.guard = g;
  const double guarded = worst(true);
  EXPECT_GT(plain, 40.0);
  EXPECT_LT(guarded, 10.0);
}

TEST(Replay, NonUniformTimesAreRediscretised) {
  auto rows = sinusoid_log(100, 50e-6);
  for (size_t k = 10; k < rows.size(); ++k) rows[k].t += 20e-6;  // one late sample at k = 10
  for (size_t k = 50; k < rows.size(); ++k) rows[k].t += 100e-6; // and one at k = 50
  EXPECT_EQ(run(ReplayOptions{}, to_csv(rows)).sum.rediscretized, 2u);
}

TEST(Replay, SkipBadRowsCountsThem) {
  std::istringstream in("t_s,y_q_um,a_m_mps2\n0,0,0\n1e-3,abc,0\n2e-3,10,0\n2e-3,10,0\n3e-3,15,0\n4e-3,20,inf\n5e-3,20,0\n\n6e-3,20,0\n");
  ReplayOptions o;
  o.skip_bad_rows = true;
  std::ostringstream out;
  const auto sum = rkse::tools::replay(o, in, "log.csv", out);
  EXPECT_EQ(sum.rows, 4u);
  EXPECT_EQ(sum.bad_rows, 5u);
  EXPECT_EQ(sum.first_bad.rfind("log.csv:3:", 0), 0u) << sum.first_bad;
  ASSERT_EQ(sum.warnings.size(), 1u);
  EXPECT_NE(sum.warnings[0].find("5 bad rows skipped"), std::string::npos);
  std::istringstream in2("t_s,y_q_um,a_m_mps2\n0,0,0\n1e-3,abc,0\n");
  o.skip_bad_rows = false;
  EXPECT_THROW(rkse::tools::replay(o, in2, "log.csv", out), rkse::io::InputError);
}

// A log of n rows generated on the fly, so the test itself holds no file in memory.
class GeneratedLog : public std::streambuf {
 public:
  explicit GeneratedLog(long n) : n_(n) { line_ = std::string(rkse::io::kSampleHeader) + "\n"; setg(line_.data(), line_.data(), line_.data() + line_.size()); }

 protected:
  int_type underflow() override {
    if (k_ >= n_) return traits_type::eof();
    const double t = static_cast<double>(k_) * 50e-6;
    line_ = format_double(t) + "," + format_double(10.0 * static_cast<double>((k_ / 37) % 11)) + ",0.5\n";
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
  ReplayOptions o;
  {
    GeneratedLog warm(1000);
    std::istream in(&warm);
    rkse::tools::replay(o, in, "gen", out);
  }
  const long before = max_rss_kb();
  GeneratedLog big(2000000);  // 2e6 rows, ~60 MB of text
  std::istream in(&big);
  const auto sum = rkse::tools::replay(o, in, "gen", out, &out);  // with the plot's trace too
  EXPECT_EQ(sum.rows, 2000000u);
  EXPECT_LT(max_rss_kb() - before, 8 * 1024) << "replay must not hold the log in memory";
}

// Every estimator through the same replay path, each checked against what it must do.
TEST(Replay, EveryEstimatorRuns) {
  const auto rows = sinusoid_log(20000, 50e-6);  // 1 s, exact a_m
  for (const char* name : {"sse", "rkse", "kkf", "pll", "diff", "pf", "rkse_ct", "rkse_bias"}) {
    ReplayOptions o;
    o.estimator = name;
    set(o, "bandwidth_hz", 3);
    set(o, "bias_bandwidth_hz", 0.5);
    set(o, "pll_bandwidth_hz", 40);
    set(o, "diff_cutoff_hz", 500);
    set(o, "accel_noise_psd", 1e-9);  // nearly noise-free a_m
    set(o, "particles", std::int64_t{300});
    o.initial_v_mps = 50e-6 * 2 * kPi * 10;
    const Result r = run(o, to_csv(rows));
    ASSERT_EQ(r.est.size(), rows.size()) << name;
    double sq = 0, max_diff_yq = 0;
    for (size_t k = 10000; k < rows.size(); ++k) {
      sq += std::pow(rows[k].y - rows[k].yq, 2);
      max_diff_yq = std::max(max_diff_yq, std::fabs(r.est[k][1] - rows[k].yq));
    }
    const double rms_e = rms_error(rows, r.est, 0.5), rms_q = std::sqrt(sq / 10000);
    if (std::string(name) == "diff") {
      EXPECT_EQ(max_diff_yq, 0.0) << "diff reports y_q as its position";
    } else if (std::string(name) == "pll") {
      EXPECT_LT(rms_e, 1.5 * rms_q) << "encoder-only loop: no better than the quantizer, but bounded";
    } else {
      EXPECT_LT(rms_e, 0.5 * rms_q) << name << ": with the accelerometer it beats the quantizer";
    }
  }
}

// The edge kinds over a log with a t_edge_s column (the exact time of the last crossing, a 1 us
// capture clock): the replay equals the core's step_edge on the same samples bit for bit; against
// the truth the edge times help where the stage moves a large part of a cell per sample.
std::string edge_csv(const std::vector<Row>& rows, const std::vector<double>& edge) {
  std::string s = std::string(rkse::io::kSampleHeader) + ",t_edge_s\n";
  for (size_t k = 0; k < rows.size(); ++k)
    s += format_double(rows[k].t) + "," + format_double(rows[k].yq) + "," + format_double(rows[k].a) + "," +
         (std::isnan(edge[k]) ? std::string() : format_double(edge[k])) + "\n";
  return s;
}

TEST(Replay, EdgeKindsEqualTheCoreAndUseTheEdgeTimes) {
  const double h = 250e-6;  // 4 kHz: the 3 Hz 2 mm motion moves up to 1.6 cells per sample
  const auto rows = motion_log(8000, h, 0.05, 7);
  // The last crossing before each sample, found on the analytic trajectory, rounded up to 1 us.
  const double w1 = 2 * kPi * 3, w2 = 2 * kPi * 40;
  auto y = [&](double t) { return 2000 * std::sin(w1 * t) + 100 * std::sin(w2 * t); };
  std::vector<double> edge(rows.size(), std::nan(""));
  double last = std::nan("");
  for (size_t k = 1; k < rows.size(); ++k) {
    if (rows[k].yq != rows[k - 1].yq) {
      const double up = rows[k].yq > rows[k - 1].yq ? 1 : -1, b = rows[k].yq - up * 5;
      double lo = rows[k - 1].t, hi = rows[k].t;
      for (int i = 0; i < 60; ++i) {
        const double mid = 0.5 * (lo + hi);
        ((y(mid) - b) * (y(hi) - b) > 0 ? hi : lo) = mid;
      }
      last = std::min(rows[k].t, std::ceil(hi / 1e-6 - 1e-9) * 1e-6);
    }
    edge[k] = last;
  }
  const std::string csv = edge_csv(rows, edge);
  std::map<std::string, double> rms;
  for (const char* name : {"rkse", "rkse_edge", "rkse_ct", "rkse_ct_edge"}) {
    ReplayOptions o;
    o.estimator = name;
    set(o, "bandwidth_hz", 30);
    set(o, "accel_noise_psd", rkse::design::accel_psd_from_sample_std(0.05, h));
    const Result r = run(o, csv);
    ASSERT_EQ(r.est.size(), rows.size()) << name;
    rms[name] = rms_error(rows, r.est, 0.2);
    rkse::design::KinematicSpec spec;  // rkse replay's defaults, f_n 30 Hz
    spec.step_s = r.sum.step_s;
    const bool ct = std::string(name).rfind("rkse_ct", 0) == 0, with_edge = std::string(name).find("edge") != std::string::npos;
    rkse::design::CrossingSpec cs;
    cs.accel_noise_psd_m2ps3 = rkse::design::accel_psd_from_sample_std(0.05, h);
    cs.step_s = spec.step_s;
    cs.edge_resolution_s = with_edge ? rkse::estimators::Settings{}.edge_resolution_s : 0.0;
    rkse::KinematicEstimator<double> ke(rkse::design::design_kinematic(spec).coeffs, rkse::ResetMode::reset);
    rkse::CrossingEstimator<double> ce(rkse::design::design_crossing(cs).coeffs);
    for (size_t k = 0; k < rows.size(); ++k) {
      const rkse::Count c = rkse::quantize_count(rows[k].yq, 10.0);
      const double dt = k ? rows[k].t - rows[k - 1].t : 0, age = with_edge ? rows[k].t - edge[k] : std::nan("");
      if (ct) {
        if (k == 0) ce.init(c, rows[k].a, 0.0, r.sum.initial_v_mps);
        else ce.step_edge(c, rows[k].a, age, dt);
      } else {
        if (k == 0) ke.init(c, rows[k].a, 0.0, r.sum.initial_v_mps);
        else ke.step_edge(c, rows[k].a, age, dt);
      }
      ASSERT_EQ(r.est[k][1], ct ? ce.y_um() : ke.y_um()) << name << " " << k;
      ASSERT_EQ(r.est[k][2], ct ? ce.v_mps() : ke.v_mps()) << name << " " << k;
    }
  }
  EXPECT_LT(rms["rkse_edge"], 0.8 * rms["rkse"]);
  EXPECT_LT(rms["rkse_ct_edge"], 0.8 * rms["rkse_ct"]);
}

// rkse_bias from the replay: on a log whose a_m gains a +0.5 m/s^2 bias at 0.5 s it returns to its
// error before the step, and the 2-state rkse on the same log does not; the setting
// bias_bandwidth_hz is rkse_bias's alone.
TEST(Replay, BiasStateRecoversFromABiasStepInALog) {
  auto rows = sinusoid_log(40000, 50e-6);  // 2 s
  for (Row& r : rows)
    if (r.t >= 0.5) r.a += 0.5;
  double before[2], after[2];
  int i = 0;
  for (const char* name : {"rkse_bias", "rkse"}) {
    ReplayOptions o;
    o.estimator = name;
    set(o, "bandwidth_hz", 40);
    o.initial_v_mps = 50e-6 * 2 * kPi * 10;
    const Result r = run(o, to_csv(rows));
    before[i] = rms_error(rows, r.est, 0.2, 0.5);
    after[i] = rms_error(rows, r.est, 1.5);
    ++i;
  }
  EXPECT_LT(after[0], 1.2 * before[0]) << "rkse_bias: back to its error before the step";
  EXPECT_GT(after[1], 2 * before[1]) << "rkse: the bias stays a position error";
  EXPECT_TRUE(rkse::estimators::kind("rkse_bias").takes("bias_bandwidth_hz"));
  EXPECT_FALSE(rkse::estimators::kind("rkse").takes("bias_bandwidth_hz"));
}

}  // namespace
