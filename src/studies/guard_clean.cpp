#include "rkse/studies/guard_clean.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "rkse/detail/count_delta.hpp"
#include "rkse/io/atomic_file.hpp"
#include "rkse/io/format.hpp"
#include "rkse/sim/reference.hpp"
#include "rkse/sim/simulator.hpp"
#include "rkse/studies/estimator_comparison.hpp"
#include "rkse/studies/sweep.hpp"

namespace rkse::studies {

namespace {

using nlohmann::json;

// A sine y = a sin(2 pi f t): the peak accelerations stay below 32 m/s^2, so that with the
// largest noise (4 x 0.38 m/s^2 at 20 kHz) a_m keeps 6.5 sigma from the 39.2 m/s^2 range.
struct Sine {
  const char* name;
  double f_hz, a_um;
};
constexpr Sine kSines[] = {{"sine_1hz_5mm", 1, 5000},      {"sine_10hz_5mm", 10, 5000},  {"sine_40hz_300um", 40, 300},
                           {"sine_100hz_50um", 100, 50},   {"sine_200hz_20um", 200, 20}};

constexpr const char* kAdcSuffix = "_adc8bit";

std::vector<std::string> motions() {
  std::vector<std::string> m{"standstill"};
  for (const Sine& s : kSines) m.emplace_back(s.name);
  for (const char* n : {"stroke2mm_40hz", "scurve20mm", "fastmove10mm", "vib150hz_res1um"}) m.emplace_back(n);
  // An 8-bit accelerometer ADC over +-39.2 m/s^2 (a step of 0.31 m/s^2, about twice the noise's
  // std at 4 kHz): clean samples repeat often, and the dropout run must allow for it.
  for (const char* n : {"standstill", "sine_1hz_5mm", "scurve20mm"}) m.emplace_back(std::string(n) + kAdcSuffix);
  return m;
}

}  // namespace

std::vector<CleanLog> guard_clean_logs() {
  std::vector<CleanLog> v;
  for (const std::string& m : motions())
    for (double rate : {4e3, 8e3, 20e3})
      for (double f : {1.0, 4.0}) {
        CleanLog l;
        l.motion = m;
        l.rate_hz = rate;
        l.noise_factor = f;
        l.name = m + "@" + std::to_string(static_cast<int>(rate / 1e3)) + "k_noise" + std::to_string(static_cast<int>(f)) + "x";
        v.push_back(l);
      }
  return v;
}

sim::Scenario clean_log_scenario(const sim::Scenario& base, const CleanLog& log, std::uint64_t seed, double duration_s) {
  ComparisonConfig cc = default_comparison_config();
  cc.base = base;
  const std::string rate = "@" + std::to_string(static_cast<int>(std::lround(log.rate_hz / 1e3))) + "k";
  std::string motion = log.motion;
  const std::size_t adc_at = motion.find(kAdcSuffix);
  const bool adc = adc_at != std::string::npos && adc_at + std::string(kAdcSuffix).size() == motion.size();
  if (adc) motion.resize(adc_at);
  sim::Scenario s;
  if (motion == "stroke2mm_40hz" || motion == "vib150hz_res1um") {
    s = comparison_scenario(cc, motion + rate, seed);
  } else if (motion == "scurve20mm") {  // 20 mm strokes at 0.2 m/s, 5 m/s^2, 500 m/s^3
    s = comparison_scenario(cc, "move20mm" + rate, seed);
  } else {
    s = comparison_scenario(cc, "table3_r50" + rate, seed);
    if (motion == "standstill") {
      s.reference.amplitude_um = 0;
    } else if (motion == "fastmove10mm") {  // 10 mm strokes at 0.5 m/s, 25 m/s^2 reached in 1 ms
      s.reference.kind = sim::ReferenceKind::point_to_point;
      s.reference.offset_um = 0;
      s.reference.target_um = 10000;
      s.reference.start_time_s = 0.02;
      s.reference.max_velocity_mps = 0.5;
      s.reference.max_acceleration_mps2 = 25;
      s.reference.max_jerk_mps3 = 2.5e4;
      s.reference.reciprocate = true;
      s.reference.dwell_s = 0.01;
      s.controller.bandwidth_hz = 150;
    } else {
      const Sine* sine = nullptr;
      for (const Sine& x : kSines)
        if (motion == x.name) sine = &x;
      if (sine == nullptr) throw std::invalid_argument("guard clean set: unknown motion '" + log.motion + "'");
      s.reference.amplitude_um = sine->a_um;
      s.reference.frequency_hz = sine->f_hz;
    }
  }
  if (adc) s.accelerometer.adc_resolution_mps2 = 2 * s.accelerometer.range_mps2 / 256;
  if (log.resolution_um > 0) s.encoder.resolution_um = log.resolution_um;
  if (!(log.noise_factor > 0)) throw std::invalid_argument("guard clean set: noise factor must be > 0");
  s.accelerometer.noise_variance_mps2sq *= log.noise_factor * log.noise_factor;
  // The stage starts on its trajectory (at rest where the reference is).
  const sim::ReferenceSample r0 = sim::Reference(s.reference).at(0);
  s.plant.initial_position_um = r0.y_um;
  s.plant.initial_velocity_mps = r0.v_mps;
  s.loop.duration_s = duration_s;
  s.seed = seed;
  s.name = log.name;
  return s;
}

std::vector<io::Sample> simulate_clean_log(const sim::Scenario& s) {
  std::vector<io::Sample> rows;
  const sim::RunResult run = sim::Simulator(s).run([&](const sim::Sample& smp) {
    io::Sample r;
    r.t_s = smp.t_s;
    r.count = smp.count;
    r.y_q_um = smp.y_q_um;
    r.a_m_mps2 = smp.a_m_mps2;
    r.y_true_um = smp.y_um;
    r.v_true_mps = smp.v_mps;
    r.line = rows.size() + 2;
    rows.push_back(r);
  });
  if (!run.ok()) throw std::runtime_error("guard clean set: the simulation of '" + s.name + "' did not complete");
  if (run.accel_saturated_samples > 0)
    throw std::runtime_error("guard clean set: the accelerometer of '" + s.name + "' saturated: not a clean log");
  return rows;
}

std::string samples_csv(const std::vector<io::Sample>& rows) {
  std::string s = std::string(io::kSampleHeader) + ",y_true_um,v_true_mps\n";
  s.reserve(rows.size() * 80);
  for (const io::Sample& r : rows) {
    for (double x : {r.t_s, r.y_q_um, r.a_m_mps2, r.y_true_um}) {
      io::append_double(s, x);
      s += ',';
    }
    io::append_double(s, r.v_true_mps);
    s += '\n';
  }
  return s;
}

std::vector<std::pair<std::string, tools::ReplayOptions>> guard_clean_estimators(std::int64_t pf_particles) {
  std::vector<std::pair<std::string, tools::ReplayOptions>> v;
  for (const char* e : {"sse", "rkse", "rkse_paper", "kkf", "pll", "diff", "pf"}) {
    tools::ReplayOptions o;
    o.estimator = e;
    if (std::string(e) == "pf") o.settings.emplace_back("particles", estimators::Value(pf_particles));
    v.emplace_back(e, o);
  }
  return v;
}

std::vector<GuardCleanRow> run_guard_clean(const GuardCleanConfig& cfg) {
  const auto estimators = guard_clean_estimators(cfg.pf_particles);
  // One job per log (its simulation and every estimator's two replays), on the runner's threads;
  // the rows are gathered in the logs' order.
  const auto per_log = run_jobs(cfg.logs.size(), cfg.run, "guard clean set", [&](std::size_t i) {
    const CleanLog& log = cfg.logs[i];
    sim::Scenario s = clean_log_scenario(cfg.base, log, cfg.seed, cfg.duration_s);
    s.name = log.name;
    const std::vector<io::Sample> samples = simulate_clean_log(s);
    const std::string csv = samples_csv(samples);
    double max_a = 0, max_cells = 0;
    for (std::size_t k = 0; k < samples.size(); ++k) {
      max_a = std::max(max_a, std::fabs(samples[k].a_m_mps2));
      if (k > 0) max_cells = std::max(max_cells, std::fabs(detail::count_delta<double>(samples[k].count, samples[k - 1].count)));
    }
    std::vector<GuardCleanRow> rows;
    for (const auto& [name, base] : estimators) {
      GuardCleanRow row;
      row.log = log.name;
      row.estimator = name;
      row.max_abs_a_m = max_a;
      row.max_cells_per_sample = max_cells;
      for (bool guard : {false, true}) {
        tools::ReplayOptions o = base;
        o.resolution_um = s.encoder.resolution_um;
        if (guard) o.guard = tools::ReplayOptions::Guard{};
        std::istringstream in(csv);
        std::ostringstream out;
        (guard ? row.guarded : row.plain) = tools::replay(o, in, log.name, out);
      }
      rows.push_back(row);
    }
    return rows;
  });
  std::vector<GuardCleanRow> rows;
  for (const auto& r : per_log) rows.insert(rows.end(), r.begin(), r.end());
  return rows;
}

void write_guard_clean_outputs(const std::vector<GuardCleanRow>& rows, const GuardCleanConfig& cfg, const std::string& dir,
                               std::ostream& md) {
  json j;
  j["settings"] = {{"duration_s", cfg.duration_s}, {"seed", cfg.seed}, {"pf_particles", cfg.pf_particles},
                   {"logs", cfg.logs.size()}};
  j["rows"] = json::array();
  for (const GuardCleanRow& r : rows)
    j["rows"].push_back({{"log", r.log},
                         {"estimator", r.estimator},
                         {"glitches", r.guarded.encoder_glitches},
                         {"reanchors", r.guarded.encoder_reanchors},
                         {"stuck_samples", r.guarded.encoder_stuck},
                         {"dropout_samples", r.guarded.accel_stuck},
                         {"accel_saturated_samples", r.guarded.accel_saturated},
                         {"rows", r.guarded.rows},
                         {"rms_um", r.plain.truth_rms_um},
                         {"rms_guarded_um", r.guarded.truth_rms_um},
                         {"max_abs_a_m_mps2", r.max_abs_a_m},
                         {"max_cells_per_sample", r.max_cells_per_sample}});
  io::AtomicFile f(dir + "/guard_clean.json");
  f.write(j.dump(2) + "\n");
  f.commit();
  // Per estimator: samples flagged over the whole set, and the largest change of the RMS.
  std::vector<std::string> names;
  for (const GuardCleanRow& r : rows)
    if (std::find(names.begin(), names.end(), r.estimator) == names.end()) names.push_back(r.estimator);
  md << "\n## The sensor guard on clean logs\n\n" << cfg.logs.size() << " clean simulated logs of " << cfg.duration_s
     << " s (docs/estimators.md \"Sensor faults\": stand-still, sines 1-200 Hz of 20 um - 5 mm, the 3 Hz 2 mm + 40 Hz "
     << "100 um stroke, 20 mm S-curves, 10 mm moves at 25 m/s^2, a 150 Hz vibration on a 1 um encoder, and three of "
     << "them with an 8-bit accelerometer ADC; 4, 8, 20 kHz; the paper's accelerometer noise and 4 times its std), "
     << "replayed with and without `--guard` at each estimator's default setting (pf: " << cfg.pf_particles
     << " particles). Flagged: samples with a glitch, re-anchor, stuck, dropout or saturation flag; RMS change: the "
     << "largest |RMS guarded - RMS plain| against the truth. Data: guard_clean.json.\n\n"
     << "| estimator | samples | flagged | logs with a flag | max RMS change (um) |\n|---|---|---|---|---|\n";
  for (const std::string& n : names) {
    std::uint64_t samples = 0, flagged = 0, logs = 0;
    double change = 0;
    for (const GuardCleanRow& r : rows) {
      if (r.estimator != n) continue;
      samples += r.guarded.rows;
      flagged += r.flagged();
      logs += r.flagged() > 0;
      change = std::max(change, std::fabs(r.guarded.truth_rms_um - r.plain.truth_rms_um));
    }
    std::ostringstream c;
    c << std::setprecision(3) << change;
    md << "| " << n << " | " << samples << " | " << flagged << " | " << logs << " | " << c.str() << " |\n";
  }
}

}  // namespace rkse::studies
