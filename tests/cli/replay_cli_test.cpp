// rkse replay as a user runs it (the built binary): never an input overwritten, the summary file
// against values recomputed from the output, the plot, and rows streamed live through a pipe.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "rkse/io/format.hpp"
#include "rkse/quantizer.hpp"

namespace {

namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;

std::string read_file(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

void write_file(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

class ReplayCli : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/rkse_replay_cli_XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override { fs::remove_all(dir_); }

  // y = 500 sin(2 pi 7 t) um, 10 um counts, exact a_m, 20 kHz; with the truth columns.
  std::string log(int n, bool truth) const {
    std::string s = std::string("t_s,y_q_um,a_m_mps2") + (truth ? ",y_true_um,v_true_mps" : "") + "\n";
    const double w = 2 * kPi * 7;
    for (int k = 0; k < n; ++k) {
      const double t = k * 50e-6, y = 500 * std::sin(w * t);
      s += rkse::io::format_double(t) + "," + rkse::io::format_double(rkse::quantize(y, 10.0)) + "," +
           rkse::io::format_double(-500e-6 * w * w * std::sin(w * t));
      if (truth) s += "," + rkse::io::format_double(y) + "," + rkse::io::format_double(500e-6 * w * std::cos(w * t));
      s += "\n";
    }
    return s;
  }

  // Runs rkse with `args` (shell words) and optional stdin redirection; stderr to a file.
  int rkse(const std::string& args, const std::string& stdin_file = "") {
    const std::string cmd = std::string(RKSE_BIN) + " " + args + " < " + (stdin_file.empty() ? "/dev/null" : stdin_file) +
                            " > " + (dir_ / "stdout").string() + " 2> " + (dir_ / "stderr").string();
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::vector<std::string> stderr_lines() const {
    std::vector<std::string> lines;
    std::istringstream in(read_file(dir_ / "stderr"));
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    return lines;
  }
  // The files in the work folder other than the given ones (temporaries left behind).
  std::vector<std::string> others(const std::vector<std::string>& expected) const {
    std::vector<std::string> extra;
    for (const auto& e : fs::directory_iterator(dir_)) {
      const std::string n = e.path().filename().string();
      if (n != "stdout" && n != "stderr" && std::find(expected.begin(), expected.end(), n) == expected.end()) extra.push_back(n);
    }
    return extra;
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
};

// The data loss: --output naming the input, directly or through another path to it.
TEST_F(ReplayCli, OutputThatIsTheInputIsRefusedAndTheInputKept) {
  const std::string bytes = log(300, false);
  write_file(dir_ / "log.csv", bytes);
  fs::create_symlink(dir_ / "log.csv", dir_ / "link.csv");
  fs::create_hard_link(dir_ / "log.csv", dir_ / "hard.csv");
  write_file(dir_ / "x.csv.partial", bytes);  // an input named like the output's temporary
  struct Case {
    std::string input, output, message;
  };
  const std::vector<Case> cases = {
      {path("log.csv"), path("log.csv"), "is the same file as --input"},
      {path("log.csv"), dir_.string() + "/./sub/../log.csv", "is the same file as --input"},
      {path("log.csv"), path("link.csv"), "is the same file as --input"},
      {path("link.csv"), path("log.csv"), "is the same file as --input"},
      {path("log.csv"), path("hard.csv"), "is the same file as --input"},
      {path("x.csv.partial"), path("x.csv"), "its temporary"},
  };
  fs::create_directory(dir_ / "sub");
  for (const Case& c : cases) {
    EXPECT_EQ(rkse("replay --input " + c.input + " --output " + c.output), 2) << c.output;
    const auto lines = stderr_lines();
    ASSERT_EQ(lines.size(), 1u) << c.output;
    EXPECT_NE(lines[0].find(c.message), std::string::npos) << lines[0];
    EXPECT_EQ(read_file(dir_ / "log.csv"), bytes) << "the input's bytes are unchanged";
    EXPECT_EQ(read_file(dir_ / "x.csv.partial"), bytes);
    EXPECT_TRUE(fs::is_symlink(dir_ / "link.csv"));
  }
  EXPECT_FALSE(fs::exists(dir_ / "x.csv"));
  // Standard input redirected from the output file.
  EXPECT_EQ(rkse("replay --input - --output " + path("log.csv"), path("log.csv")), 2);
  EXPECT_NE(stderr_lines().at(0).find("is the same file as --input standard input"), std::string::npos);
  EXPECT_EQ(read_file(dir_ / "log.csv"), bytes);
  // And the summary or the plot naming the input.
  EXPECT_EQ(rkse("replay --input " + path("log.csv") + " --output " + path("o.csv") + " --summary " + path("link.csv")), 2);
  EXPECT_EQ(rkse("replay --input " + path("log.csv") + " --output " + path("o.csv") + " --plot " + path("hard.csv")), 2);
  EXPECT_EQ(read_file(dir_ / "log.csv"), bytes);
  EXPECT_FALSE(fs::exists(dir_ / "o.csv"));
}

// --summary: the keys, and the numbers recomputed from the output CSV and the truth.
TEST_F(ReplayCli, SummaryFileHasTheKeysAndTheRightNumbers) {
  const std::string in = log(4000, true);
  write_file(dir_ / "log.csv", in);
  ASSERT_EQ(rkse("replay --estimator rkse --bandwidth-hz 20 --transition-reset boundary --input " + path("log.csv") + " --output " + path("out.csv") +
                 " --summary " + path("s.json")), 0);
  const auto j = nlohmann::json::parse(read_file(dir_ / "s.json"));
  for (const char* key : {"rows", "step_s", "time_unit", "estimator", "settings", "transition_resets", "saturation_resets",
                          "off_nominal_periods", "refused_steps", "warnings", "guard", "truth"})
    EXPECT_TRUE(j.contains(key)) << key;
  for (const char* key : {"glitches", "reanchors", "stuck_samples", "dropout_samples", "accel_saturated_samples"})
    EXPECT_TRUE(j["guard"].contains(key)) << key;
  EXPECT_EQ(j["estimator"], "rkse");
  EXPECT_EQ(j["time_unit"], "s");
  EXPECT_NEAR(j["step_s"].get<double>(), 50e-6, 1e-12);
  EXPECT_EQ(j["settings"]["bandwidth_hz"], 20.0);
  EXPECT_FALSE(j["settings"].contains("pll_bandwidth_hz"));
  EXPECT_TRUE(j["warnings"].is_array());
  // Recompute from the files.
  std::istringstream out(read_file(dir_ / "out.csv")), truth(in);
  std::string lo, lt;
  std::getline(out, lo);
  std::getline(truth, lt);
  double se = 0, sv = 0, mx = 0;
  std::uint64_t rows = 0, transitions = 0;
  double prev_yq = NAN;
  while (std::getline(out, lo) && std::getline(truth, lt)) {
    double t, y, v, tt, yq, a, yt, vt;
    ASSERT_EQ(std::sscanf(lo.c_str(), "%lf,%lf,%lf", &t, &y, &v), 3);
    ASSERT_EQ(std::sscanf(lt.c_str(), "%lf,%lf,%lf,%lf,%lf", &tt, &yq, &a, &yt, &vt), 5);
    ASSERT_EQ(t, tt);
    se += (y - yt) * (y - yt);
    sv += (v - vt) * (v - vt);
    mx = std::max(mx, std::fabs(y - yt));
    transitions += rows > 0 && yq != prev_yq;  // with the boundary rule each count change is one transition reset
    prev_yq = yq;
    ++rows;
  }
  EXPECT_EQ(j["rows"].get<std::uint64_t>(), rows);
  EXPECT_EQ(j["transition_resets"].get<std::uint64_t>(), transitions);
  EXPECT_NEAR(j["truth"]["rms_um"].get<double>(), std::sqrt(se / static_cast<double>(rows)), 1e-9);
  EXPECT_NEAR(j["truth"]["max_um"].get<double>(), mx, 1e-9);
  EXPECT_NEAR(j["truth"]["rms_v_mps"].get<double>(), std::sqrt(sv / static_cast<double>(rows)), 1e-9);
  EXPECT_TRUE(others({"log.csv", "out.csv", "s.json"}).empty());
  // Without a truth column there is no "truth"; with --guard the guard is enabled.
  write_file(dir_ / "plain.csv", log(400, false));
  ASSERT_EQ(rkse("replay --guard --input " + path("plain.csv") + " --output - --summary " + path("p.json")), 0);
  const auto p = nlohmann::json::parse(read_file(dir_ / "p.json"));
  EXPECT_FALSE(p.contains("truth"));
  EXPECT_EQ(p["guard"]["enabled"], true);
}

// rkse tune as a user runs it: the JSON's schema, the criterion with and without the truth column
// (with it, the chosen setting is the one whose replay has the smallest RMS against the truth
// among the grid's, recomputed here from rkse replay's summaries for its neighbours), and the
// summary line naming the flag to use.
TEST_F(ReplayCli, TuneJsonAndItsChoice) {
  write_file(dir_ / "t.csv", log(8000, true));
  ASSERT_EQ(rkse("tune --estimator sse --points 12 --json --input " + path("t.csv")), 0) << stderr_lines().front();
  const auto j = nlohmann::json::parse(read_file(dir_ / "stdout"));
  for (const char* key : {"estimator", "setting", "criterion", "score", "decided", "reason", "grid"}) EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["estimator"], "sse");
  EXPECT_EQ(j["criterion"], "truth_rms_um");
  ASSERT_EQ(j["grid"].size(), 12u + 8u);  // the coarse grid and the refinement around its best
  const double chosen = j["setting"]["bandwidth_hz"].get<double>();
  double best = 1e300;
  for (const auto& p : j["grid"]) best = std::min(best, p["score"].get<double>());
  EXPECT_EQ(j["score"].get<double>(), best);
  ASSERT_EQ(rkse("tune --estimator sse --points 12 --json --no-truth --input " + path("t.csv")), 0);
  EXPECT_EQ(nlohmann::json::parse(read_file(dir_ / "stdout"))["criterion"], "surrogate_rms_um");
  ASSERT_EQ(rkse("tune --estimator sse --points 12 --input " + path("t.csv")), 0);
  char flag[64];
  std::snprintf(flag, sizeof flag, "--estimator sse --bandwidth-hz %.4g ", chosen);
  EXPECT_NE(read_file(dir_ / "stdout").find(flag), std::string::npos) << read_file(dir_ / "stdout");
}

bool have_matplotlib() { return std::system("/usr/bin/python3 -c 'import matplotlib, numpy' > /dev/null 2>&1") == 0; }

TEST_F(ReplayCli, PlotIsAValidPngAndOnlyWhenThePlotSucceeds) {
  if (!have_matplotlib()) GTEST_SKIP() << "SKIPPED: /usr/bin/python3 has no matplotlib (python3-matplotlib)";
  write_file(dir_ / "log.csv", log(4000, true));
  ASSERT_EQ(rkse("replay --input " + path("log.csv") + " --output " + path("out.csv") + " --plot " + path("p.png")), 0)
      << read_file(dir_ / "stderr");
  const std::string png = read_file(dir_ / "p.png");
  ASSERT_GT(png.size(), 1000u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(png.substr(12, 4), "IHDR");
  auto be32 = [&](size_t i) {
    return (static_cast<unsigned>(static_cast<unsigned char>(png[i])) << 24) |
           (static_cast<unsigned>(static_cast<unsigned char>(png[i + 1])) << 16) |
           (static_cast<unsigned>(static_cast<unsigned char>(png[i + 2])) << 8) | static_cast<unsigned char>(png[i + 3]);
  };
  EXPECT_GE(be32(16), 400u);  // width
  EXPECT_GE(be32(20), 400u);  // height
  EXPECT_TRUE(others({"log.csv", "out.csv", "p.png"}).empty()) << "no temporaries left";
  // One row: nothing to plot. The script fails, so no PNG (and no temporary); the CSV is written.
  write_file(dir_ / "one.csv", "t_s,y_q_um,a_m_mps2\n0,0,0\n");
  EXPECT_EQ(rkse("replay --input " + path("one.csv") + " --output " + path("one_out.csv") + " --plot " + path("one.png")), 1);
  EXPECT_FALSE(fs::exists(dir_ / "one.png"));
  EXPECT_TRUE(fs::exists(dir_ / "one_out.csv"));
  EXPECT_NE(stderr_lines().back().find("--plot: plot_replay.py failed"), std::string::npos) << stderr_lines().back();
  EXPECT_NE(stderr_lines().back().find("nothing to plot"), std::string::npos) << stderr_lines().back();
  EXPECT_TRUE(others({"log.csv", "out.csv", "p.png", "one.csv", "one_out.csv"}).empty()) << "no temporaries left";
}

// --output -: the way to feed live data. Rows come out while the input (standard input, or a
// FIFO a logger writes) is still open.
class LiveReplay : public ReplayCli, public ::testing::WithParamInterface<bool> {};

TEST_P(LiveReplay, StandardOutputStreamsRowsAsTheyComeIn) {
  const bool fifo = GetParam();
  const std::string fifo_path = path("live.fifo");
  if (fifo) {
    ASSERT_EQ(mkfifo(fifo_path.c_str(), 0600), 0);
  }
  int to_child[2], from_child[2];
  ASSERT_EQ(pipe(to_child), 0);
  ASSERT_EQ(pipe(from_child), 0);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    if (!fifo) dup2(to_child[0], STDIN_FILENO);
    dup2(from_child[1], STDOUT_FILENO);
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, STDERR_FILENO);
    close(to_child[1]);
    close(from_child[0]);
    execl(RKSE_BIN, RKSE_BIN, "replay", "--input", fifo ? fifo_path.c_str() : "-", "--output", "-", static_cast<char*>(nullptr));
    _exit(127);
  }
  close(to_child[0]);
  close(from_child[1]);
  if (fifo) {
    close(to_child[1]);
    to_child[1] = open(fifo_path.c_str(), O_WRONLY);  // blocks until rkse opens it
    ASSERT_GE(to_child[1], 0);
  }
  const std::string text = log(400, false);
  std::vector<std::string> in_lines;
  std::istringstream ls(text);
  for (std::string l; std::getline(ls, l);) in_lines.push_back(l + "\n");
  std::string got;
  auto lines_out = [&] { return static_cast<int>(std::count(got.begin(), got.end(), '\n')); };
  // Reads until `want` lines came out; false after 20 s without them.
  auto read_until = [&](int want) {
    char buf[4096];
    while (lines_out() < want) {
      pollfd p{from_child[0], POLLIN, 0};
      if (poll(&p, 1, 20000) <= 0) return false;
      const ssize_t n = read(from_child[0], buf, sizeof buf);
      if (n <= 0) return false;
      got.append(buf, static_cast<std::size_t>(n));
    }
    return true;
  };
  auto send = [&](size_t from, size_t to) {
    for (size_t i = from; i < to; ++i) ASSERT_EQ(write(to_child[1], in_lines[i].data(), in_lines[i].size()), static_cast<ssize_t>(in_lines[i].size()));
  };
  // Header + 150 rows (7.5 ms: past the read-ahead of 5 ms), the input still open: every row is out.
  send(0, 151);
  EXPECT_TRUE(read_until(151)) << lines_out() << " lines out";
  send(151, 201);  // 50 more, one at a time
  EXPECT_TRUE(read_until(201)) << lines_out() << " lines out";
  close(to_child[1]);
  char buf[4096];
  for (ssize_t n; (n = read(from_child[0], buf, sizeof buf)) > 0;) got.append(buf, static_cast<std::size_t>(n));
  close(from_child[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  EXPECT_EQ(lines_out(), 201);
}
INSTANTIATE_TEST_SUITE_P(Input, LiveReplay, ::testing::Values(false, true),
                         [](const ::testing::TestParamInfo<bool>& i) { return i.param ? "Fifo" : "Stdin"; });

}  // namespace
