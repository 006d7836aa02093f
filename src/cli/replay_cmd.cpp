// rkse replay: any estimator over a CSV log (docs/estimators.md "Replay").
#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <vector>

#include "cli_common.hpp"
#include "design_cmd.hpp"
#include "log_flags.hpp"
#include "rkse/design/names.hpp"
#include "rkse/io/atomic_file.hpp"
#include "rkse/io/errors.hpp"
#include "rkse/io/format.hpp"
#include "rkse/tools/replay.hpp"
#include "rkse/tools/tune.hpp"

extern char** environ;

namespace rkse::cli {

namespace {

namespace fs = std::filesystem;

constexpr const char* kPython = "/usr/bin/python3";  // Debian's, which sees python3-matplotlib
constexpr const char* kPlotScript = "plot_replay.py";

// Runs argv[0] with the arguments, standard output discarded and standard error to `log` (or
// discarded); returns its exit status (-1 when it could not be started or did not exit).
int run_program(const std::vector<std::string>& args, const std::string& log) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, STDERR_FILENO, log.empty() ? "/dev/null" : log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) return -1;
  int status = 0;
  if (waitpid(pid, &status, 0) != pid || !WIFEXITED(status)) return -1;
  return WEXITSTATUS(status);
}

std::string last_line(const std::string& path) {
  std::ifstream f(path);
  std::string line, last;
  while (std::getline(f, line))
    if (!line.empty()) last = line;
  return last;
}

// Checked before any work: the interpreter, matplotlib and the script are there.
std::string plot_script() {
  const fs::path script = data_dir() / kPlotScript;
  std::error_code ec;
  if (!fs::is_regular_file(script, ec))
    throw io::InputError("--plot: the plotting script '" + script.string() +
                         "' is missing (set RKSE_DATA_DIR to the folder holding " + kPlotScript + ")");
  if (run_program({kPython, "-c", "import matplotlib, numpy"}, "") != 0)
    throw io::InputError(std::string("--plot: needs ") + kPython + " with matplotlib and numpy (Debian: apt-get install " +
                         "python3-matplotlib python3-numpy)");
  return script.string();
}

bool is_png(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  char sig[8] = {};
  f.read(sig, 8);
  return f && std::string(sig, 8) == std::string("\x89PNG\r\n\x1a\n", 8);
}

// The PNG appears only when the script succeeded and wrote a PNG.
void plot(const std::string& script, const std::string& trace, const std::string& png, const std::string& title) {
  io::AtomicFile out(png, true);
  const std::string log = out.temp_path() + ".log";
  const int rc = run_program({kPython, script, trace, out.temp_path(), title}, log);
  const std::string why = last_line(log);
  std::remove(log.c_str());
  if (rc != 0) throw ToolError("--plot: " + std::string(kPlotScript) + " failed (exit " + std::to_string(rc) + ")" +
                               (why.empty() ? "" : ": " + why) + "; no plot written");
  if (!is_png(out.temp_path())) throw ToolError("--plot: " + std::string(kPlotScript) + " wrote no PNG; no plot written");
  out.commit();
}

bool regular_input(const std::string& input) {
  struct stat st {};
  const int rc = input == "-" ? fstat(STDIN_FILENO, &st) : stat(input.c_str(), &st);
  return rc == 0 && S_ISREG(st.st_mode);
}

// Four significant digits for the human line (the summary file has every digit).
std::string g4(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

void print_summary(const tools::ReplaySummary& s, const tools::ReplayOptions& o) {
  std::cerr << "rkse replay: " << o.estimator << ", " << s.rows << " rows, period " << g4(s.step_s) << " s ("
            << s.step_source << "), initial v " << g4(s.initial_v_mps) << " m/s (" << s.initial_v_source
            << "), " << s.transition_resets << " transition resets, " << s.saturation_resets << " saturation resets, "
            << s.rediscretized << " off-nominal periods, " << s.refused_steps << " refused steps";
  if (s.has_truth)
    std::cerr << "; against the truth: RMS " << g4(s.truth_rms_um) << " um, max "
              << g4(s.truth_max_um) << " um (the encoder's RMS " << g4(s.quantizer_rms_um) << " um)";
  if (s.has_v_truth) std::cerr << "; velocity RMS error " << g4(s.truth_rms_v_mps) << " m/s";
  if (o.guard)
    std::cerr << "; guard: " << s.encoder_glitches << " glitches held back, " << s.encoder_reanchors << " re-anchors, "
              << s.encoder_stuck << " stuck-encoder samples, " << s.accel_saturated << " saturated and " << s.accel_stuck
              << " dropout samples";
  std::cerr << '\n';
  for (const std::string& w : s.warnings) std::cerr << "rkse replay: warning: " << w << '\n';
  for (const std::string& n : s.notes) std::cerr << "rkse replay: note: " << n << '\n';
  if (!s.setting_warning.empty()) std::cerr << "rkse replay: warning: " << s.setting_warning << '\n';
  if (o.tuned) std::cerr << "rkse replay: settings tuned from the log: " << (*o.tuned)["setting"].dump() << '\n';
}

std::vector<std::string> names_of(std::string (*choices)()) {
  std::vector<std::string> v;
  std::string s = choices();
  for (std::size_t start = 0;;) {
    const std::size_t bar = s.find('|', start);
    v.push_back(s.substr(start, bar == std::string::npos ? std::string::npos : bar - start));
    if (bar == std::string::npos) break;
    start = bar + 1;
  }
  return v;
}

}  // namespace

void add_log_flags(CLI::App* cmd, LogFlags& f, const std::vector<std::string>& estimators) {
  f.cmd = cmd;
  tools::ReplayOptions* opt = &f.options;
  std::string names;
  for (const std::string& e : estimators) names += (names.empty() ? "" : ", ") + e;
  cmd->add_option("--estimator", opt->estimator, "Estimator: " + names)->check(CLI::IsMember(estimators))->capture_default_str();
  // Every estimator setting of the registry, as text: the registry checks it for the estimator.
  const estimators::Settings d;
  for (const estimators::SettingInfo& st : estimators::setting_table()) {
    std::string flag = st.name;
    for (char& c : flag)
      if (c == '_') c = '-';
    std::string help = std::string(st.help);
    if (*st.unit) help += ", " + std::string(st.unit);
    if (st.type == estimators::SettingType::choice) {
      std::string list;
      for (const std::string& c : st.choices()) list += (list.empty() ? "" : "|") + c;
      help += " (" + list + ")";
    }
    if (!st.alias_of) {
      std::visit(
          [&](const auto& v) {
            using V = std::decay_t<decltype(v)>;
            if constexpr (std::is_same<V, std::string>::value) {
              if (!v.empty()) help += " [default: " + v + "]";
            } else if constexpr (std::is_same<V, double>::value) {
              help += " [default: " + io::format_double(v) + "]";
            } else if constexpr (!std::is_same<V, bool>::value) {
              help += " [default: " + std::to_string(v) + "]";
            }
          },
          st.get(d));
    }
    cmd->add_option("--" + flag, f.settings[st.name], help)->option_text(st.type == estimators::SettingType::choice ? "TEXT" : "NUMBER");
  }
  cmd->add_option("--resolution-um", f.resolution_um, "Encoder resolution Delta, um")->check(PositiveFinite)->capture_default_str();
  cmd->add_option("--ky", f.ky, "Position scale k_y, um per m")->check(PositiveFinite)->capture_default_str();
  cmd->add_option("--input", f.input, "Input CSV (- for standard input)")->required();
  cmd->add_option("--step-s", f.step_s, "Nominal sample period, s (default: the log's, the median of its first intervals)")
      ->check(PositiveFinite);
  cmd->add_option("--time-unit", f.time_unit, "Unit of the time column t_<unit> (default: the header's): " + io::time_unit_choices())
      ->check(CLI::IsMember(names_of(io::time_unit_choices)));
  cmd->add_option("--position-unit", f.position_unit,
                  "Unit of the position column y_q_<unit> (default: the header's; counts need --resolution-um): " +
                      io::position_unit_choices())
      ->check(CLI::IsMember(names_of(io::position_unit_choices)));
  cmd->add_option("--initial-y-um", f.init_y, "Initial position estimate, um (default y_q(0); not for diff)")->check(Finite);
  cmd->add_option("--initial-v-mps", f.init_v, "Initial velocity estimate, m/s (default: fitted to the log's first transitions)")
      ->check(Finite);
  cmd->add_flag("--skip-bad-rows", opt->skip_bad_rows, "Skip, count and report bad rows instead of stopping");
}

tools::ReplayOptions options_from(const LogFlags& f) {
  tools::ReplayOptions o = f.options;
  // The settings given, in the order of the table, checked by the registry for the estimator (a
  // setting it does not take is an error, not silence).
  for (const estimators::SettingInfo& st : estimators::setting_table()) {
    std::string flag = st.name;
    for (char& c : flag)
      if (c == '_') c = '-';
    if (f.cmd->get_option("--" + flag)->count() > 0) o.settings.emplace_back(st.name, estimators::Value(f.settings.at(st.name)));
  }
  o.resolution_um = f.resolution_um;
  o.ky = f.ky;
  if (f.cmd->get_option("--step-s")->count()) o.step_s = f.step_s;
  o.resolution_given = f.cmd->get_option("--resolution-um")->count() > 0;
  if (f.cmd->get_option("--initial-y-um")->count()) {
    if (tools::replay_kind(o).family == estimators::Family::diff)
      throw io::InputError("--initial-y-um: --estimator " + o.estimator +
                           " does not use it (a setting of every estimator but diff: its position is the reading)");
    o.initial_y_um = f.init_y;
  }
  if (f.cmd->get_option("--initial-v-mps")->count()) o.initial_v_mps = f.init_v;
  if (!f.time_unit.empty()) o.time_unit = io::parse_time_unit(f.time_unit);
  if (!f.position_unit.empty()) o.position_unit = io::parse_position_unit(f.position_unit);
  tools::replay_settings(o);  // checked now: exit 2 before any input is read
  return o;
}

std::istream& open_input(const std::string& input, std::ifstream& file) {
  if (input == "-") return std::cin;
  std::error_code ec;
  if (fs::is_directory(input, ec)) throw io::InputError("--input: '" + input + "' is a folder");
  file.open(input, std::ios::binary);
  if (!file) throw io::InputError("--input: cannot open '" + input + "'");
  return file;
}

void add_replay_command(CLI::App& app) {
  auto log = std::make_shared<LogFlags>();
  auto output = std::make_shared<std::string>("-");
  auto summary = std::make_shared<std::string>();
  auto png = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("replay", "Run an estimator over a CSV log (t_s,y_q_um,a_m_mps2; docs/estimators.md)");
  add_log_flags(cmd, *log, estimators::name_list(estimators::kReplay));
  cmd->add_option("--output", *output,
                  "Output CSV t_s,y_hat_um,v_hat_mps (- for standard output: rows as they come in, for live data)")
      ->capture_default_str();
  cmd->add_option("--summary", *summary, "Write the run's summary as JSON to this file (- for standard output)");
  cmd->add_option("--plot", *png, "Write a PNG: counts, estimate (and truth) against time, a zoom on a reversal, the velocity");
  auto tune = std::make_shared<bool>(false);
  cmd->add_flag("--tune", *tune,
                "Choose the settings rkse tune would (those not given) from the log first, then replay with them (a file: "
                "the log is read twice)");
  auto guard = std::make_shared<GuardFlags>();
  add_guard_flags(cmd, *guard,
                  "Run the estimator behind the sensor guard, its thresholds derived from the log (noise, ADC step) and "
                  "the sensor flags (docs/estimators.md, sensor faults)");
  cmd->callback([=] {
    tools::ReplayOptions o = options_from(*log);
    const std::string& input = log->input;
    if (guard->on) {
      tools::ReplayOptions::Guard g;
      g.spec = guard_spec_from(*guard);
      if (guard->noise->count()) g.accel_noise_mps2 = guard->noise_mps2;
      if (guard->adc->count()) g.adc_step_mps2 = guard->adc_mps2;
      if (guard->tracker->count()) g.tracker_hz = guard->tracker_hz;
      o.guard = g;
    }
    // Never destroy data: every output is checked against the input and the other outputs first.
    io::require_output_path("--output", *output);
    io::require_not_input("--output", *output, "--input", input);
    if (!summary->empty()) {
      if (*summary == "-" && *output == "-") throw io::InputError("--summary: - (standard output) is taken by --output -");
      io::require_output_path("--summary", *summary);
      io::require_not_input("--summary", *summary, "--input", input);
      if (*summary != "-") io::require_not_input("--summary", *summary, "--output", *output);
    }
    std::string script;
    if (!png->empty()) {
      if (*png == "-") throw io::InputError("--plot: needs a file name");
      io::require_output_path("--plot", *png);
      io::require_not_input("--plot", *png, "--input", input);
      io::require_not_input("--plot", *png, "--output", *output);
      if (!summary->empty()) io::require_not_input("--plot", *png, "--summary", *summary);
      script = plot_script();
    }
    if (*tune) {
      if (input == "-") throw io::InputError("--tune: needs a file (--input -: the log would have to be read twice)");
      std::ifstream tf;
      const tools::LoadedLog lg = tools::load_log(o, open_input(input, tf), input);
      tools::TuneOptions t;
      t.replay = o;
      const tools::TuneResult r = tools::tune(t, lg);
      tools::apply_tuned(r, o);
      nlohmann::json j = tools::tune_json(r);
      j.erase("grid");
      o.tuned = j;
      if (!r.decided) std::cerr << "rkse replay: warning: --tune: the log does not decide the setting: " << r.reason << '\n';
    }
    std::ifstream file;
    std::istream* in = &open_input(input, file);
    // Live data (a pipe, a FIFO, a device) to standard output: every row as soon as it is made.
    o.flush_rows = *output == "-" && !regular_input(input);
    io::AtomicFile out(*output);
    std::unique_ptr<io::AtomicFile> trace;
    if (!png->empty()) trace = std::make_unique<io::AtomicFile>(*png + ".data.csv");  // never committed: removed
    const tools::ReplaySummary s =
        tools::replay(o, *in, input == "-" ? "<stdin>" : input, out.stream(), trace ? &trace->stream() : nullptr);
    out.commit();
    if (!summary->empty()) {
      io::AtomicFile js(*summary);
      js.stream() << tools::summary_json(s, o).dump(2) << '\n';
      js.commit();
    }
    print_summary(s, o);
    if (trace) {
      trace->stream().flush();
      if (!trace->stream()) throw io::InputError(*png + ".data.csv.partial: write failed");
      plot(script, trace->temp_path(), *png, "rkse replay --estimator " + o.estimator + ": " + input);
    }
  });
}

}  // namespace rkse::cli
