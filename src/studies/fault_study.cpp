#include "rkse/studies/fault_study.hpp"

#include <cmath>
#include <functional>
#include <iomanip>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "rkse/design/baselines.hpp"
#include "rkse/design/kinematic.hpp"
#include "rkse/io/atomic_file.hpp"
#include "rkse/kalman_estimator.hpp"
#include "rkse/kinematic_estimator.hpp"
#include "rkse/sensor_guard.hpp"
#include "rkse/sim/simulator.hpp"

namespace rkse::studies {

namespace {

struct Stream {
  std::vector<double> t, y, a;
  std::vector<Count> c;
};

// A fault: rewrites the clean stream (samples may be dropped: t increases by more than T).
struct Fault {
  std::string name;
  double duration_s;  // how long the sensor is faulty (0: one sample)
  std::function<void(Stream&, std::size_t onset, std::size_t end)> apply;
};

std::vector<Fault> faults(double T) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  return {
      {"encoder_glitch", 0, [](Stream& s, std::size_t k, std::size_t) { s.c[k] += 6; }},
      {"encoder_lost_counts", 0, [](Stream& s, std::size_t k, std::size_t) {
         for (std::size_t i = k; i < s.c.size(); ++i) s.c[i] -= 4;
       }},
      {"encoder_stuck", 0.02, [](Stream& s, std::size_t k, std::size_t e) {
         for (std::size_t i = k; i < e; ++i) s.c[i] = s.c[k];
       }},
      {"accel_saturation", 0.02, [](Stream& s, std::size_t k, std::size_t e) {
         for (std::size_t i = k; i < e; ++i) s.a[i] = std::fabs(s.a[i]) > 0.5 ? std::copysign(0.5, s.a[i]) : s.a[i];
       }},
      {"accel_dropout_stuck", 0.02, [](Stream& s, std::size_t k, std::size_t e) {
         for (std::size_t i = k; i < e; ++i) s.a[i] = s.a[k];
       }},
      {"accel_dropout_zero", 0.02, [](Stream& s, std::size_t k, std::size_t e) {
         for (std::size_t i = k; i < e; ++i) s.a[i] = 0;
       }},
      {"accel_nan", 0.005, [nan](Stream& s, std::size_t k, std::size_t e) {
         for (std::size_t i = k; i < e; ++i) s.a[i] = (i % 2) ? nan : std::numeric_limits<double>::infinity();
       }},
      {"accel_bias_step", 0, [](Stream& s, std::size_t k, std::size_t) {
         for (std::size_t i = k; i < s.a.size(); ++i) s.a[i] += 0.5;
       }},
      {"late_sample", 0, [T](Stream& s, std::size_t k, std::size_t) { s.t[k] += 0.6 * T; }},
      {"missing_samples", 0.001, [](Stream& s, std::size_t k, std::size_t e) {
         for (std::size_t i = k; i < e; ++i) s.t[i] = -1;  // dropped (removed below)
       }},
      {"jitter", 0.02, [T](Stream& s, std::size_t k, std::size_t e) {
         for (std::size_t i = k; i < e; ++i) s.t[i] += 0.3 * T * std::sin(12.9898 * static_cast<double>(i));
       }},
  };
}

using Runner = std::function<void(const Stream&, std::vector<double>& y_hat, std::uint32_t& bits)>;

template <class E>
Runner runner(E proto) {
  return [proto](const Stream& s, std::vector<double>& y_hat, std::uint32_t& bits) {
    E e = proto;
    y_hat.assign(s.t.size(), 0.0);
    bits = 0;
    for (std::size_t i = 0; i < s.t.size(); ++i) {
      const Status st = i == 0 ? e.init(s.c[0], s.a[0], 0, 0) : e.step(s.c[i], s.a[i], s.t[i] - s.t[i - 1]);
      bits |= rkse::bits(st);
      y_hat[i] = e.y_um();
    }
  };
}

}  // namespace

std::vector<FaultRow> run_fault_study(const FaultStudyConfig& cfg) {
  sim::Scenario sc = cfg.base;
  sc.seed = cfg.seed;
  sc.reference.kind = sim::ReferenceKind::sinusoid;
  sc.reference.amplitude_um = cfg.r_um;
  sc.plant.initial_position_um = 0;
  sc.loop.estimator_period_s = 50e-6;
  sc.loop.controller_period_s = 50e-6;
  sc.controller.bandwidth_hz = 100;
  sc.loop.duration_s = cfg.duration_s;
  // The calibrated accelerometer density (docs/reproduction.md: 7.3 (m/s^2)^2 per 1 us draw, i.e.
  // 1.46e-5 (m/s^2)^2/Hz one-sided) drawn once per 50 us sample, as an anti-aliased ADC sees it.
  sc.accelerometer.noise_form = sim::NoiseForm::variance_per_sample;
  sc.accelerometer.noise_period_s = 50e-6;
  sc.accelerometer.noise_variance_mps2sq = 7.3 * 1e-6 / 50e-6;
  sc.accelerometer.filter_order = 0;
  const double T = sc.loop.estimator_period_s;
  Stream clean;
  sim::Simulator(sc).run([&](const sim::Sample& s) {
    clean.t.push_back(s.t_s);
    clean.y.push_back(s.y_um);
    clean.a.push_back(s.a_m_mps2);
    clean.c.push_back(s.count);
  });

  design::KinematicSpec ks;
  ks.bandwidth_hz = 40;
  ks.step_s = T;
  ks.resolution_um = sc.encoder.resolution_um;
  const auto kin = design::design_kinematic(ks).coeffs;
  design::KalmanSpec kk;
  kk.step_s = T;
  kk.resolution_um = sc.encoder.resolution_um;
  kk.accel_noise_psd_m2ps3 = design::accel_psd_from_sample_std(std::sqrt(sc.accelerometer.noise_variance_mps2sq), T);
  const auto kal = design::design_kalman(kk).coeffs;
  GuardConfig<double> g;
  g.delta_um = sc.encoder.resolution_um;
  g.step_s = T;
  g.glitch_threshold_um = sc.encoder.resolution_um;
  g.reanchor_samples = 3;
  g.stuck_travel_um = 3 * sc.encoder.resolution_um;
  g.accel_range_mps2 = 0.5;  // the range the saturation fault clips at
  g.accel_stuck_samples = 20;
  const std::vector<std::pair<std::string, Runner>> estimators = {
      {"sse", runner(KinematicEstimator<double>(kin, ResetMode::none))},
      {"rkse", runner(KinematicEstimator<double>(kin, ResetMode::reset))},
      {"rkse_guarded", runner(SensorGuard<KinematicEstimator<double>, double>(KinematicEstimator<double>(kin, ResetMode::reset), g))},
      {"kkf", runner(Kkf<double>(kal))},
      {"kkf_guarded", runner(SensorGuard<Kkf<double>, double>(Kkf<double>(kal), g))},
  };
  const std::size_t onset = static_cast<std::size_t>(std::lround(cfg.fault_time_s / T));
  std::vector<FaultRow> rows;
  for (const Fault& f : faults(T)) {
    Stream s = clean;
    const std::size_t end = onset + std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(f.duration_s / T)));
    f.apply(s, onset, end);
    // Drop removed samples (t = -1), keeping the truth aligned.
    Stream kept;
    for (std::size_t i = 0; i < s.t.size(); ++i)
      if (s.t[i] >= 0) {
        kept.t.push_back(s.t[i]);
        kept.y.push_back(s.y[i]);
        kept.a.push_back(s.a[i]);
        kept.c.push_back(s.c[i]);
      }
    const double t_end = clean.t[std::min(end, clean.t.size() - 1)];
    for (const auto& [name, run] : estimators) {
      std::vector<double> yc, yf;
      std::uint32_t bits_clean = 0, bits = 0;
      run(clean, yc, bits_clean);
      run(kept, yf, bits);
      FaultRow row;
      row.fault = f.name;
      row.estimator = name;
      row.status_bits = bits;
      const double t_on = cfg.fault_time_s - 1e-12;
      for (std::size_t i = 0; i < clean.t.size(); ++i)
        if (clean.t[i] >= t_on) row.clean_error_um = std::max(row.clean_error_um, std::fabs(yc[i] - clean.y[i]));
      // The fault's own shift of the reading (lost counts) is what the estimate should follow.
      const double shift = f.name == "encoder_lost_counts" ? -4 * sc.encoder.resolution_um : 0.0;
      double last_out = -1;
      for (std::size_t i = 0; i < kept.t.size(); ++i) {
        if (!std::isfinite(yf[i])) row.nan_seen = true;
        if (kept.t[i] < t_on) continue;
        const double e = std::fabs(yf[i] - kept.y[i] - (shift != 0 && kept.t[i] > t_on ? shift : 0.0));
        const double e_raw = std::fabs(yf[i] - kept.y[i]);
        row.peak_error_um = std::max(row.peak_error_um, shift != 0 ? std::min(e, e_raw) : e);
        if ((shift != 0 ? std::min(e, e_raw) : e) > row.clean_error_um + 0.1) last_out = kept.t[i];
      }
      row.recovered = last_out < kept.t.back() - 0.05;
      row.recovery_ms = last_out < 0 ? 0.0 : std::max(0.0, (last_out - t_end) * 1e3);
      rows.push_back(row);
    }
  }
  return rows;
}

void write_fault_outputs(const std::vector<FaultRow>& rows, const FaultStudyConfig& cfg, const std::string& dir,
                         std::ostream& md) {
  nlohmann::json j;
  j["rows"] = nlohmann::json::array();
  for (const FaultRow& r : rows)
    j["rows"].push_back({{"fault", r.fault},
                         {"estimator", r.estimator},
                         {"peak_error_um", r.peak_error_um},
                         {"clean_error_um", r.clean_error_um},
                         {"recovery_ms", r.recovered ? nlohmann::json(r.recovery_ms) : nlohmann::json(nullptr)},
                         {"recovered", r.recovered},
                         {"nan_seen", r.nan_seen},
                         {"status_bits", r.status_bits}});
  j["settings"] = {{"r_um", cfg.r_um}, {"fault_time_s", cfg.fault_time_s}, {"duration_s", cfg.duration_s}, {"seed", cfg.seed},
                   {"estimator_period_s", 50e-6}, {"bandwidth_hz", 40}};
  io::AtomicFile f(dir + "/faults.json");
  f.write(j.dump(2) + "\n");
  f.commit();
  md << "\n## Sensor faults\n\nOne clean simulation (r = " << cfg.r_um << " um, estimators every 50 us at 40 Hz, seed " << cfg.seed
     << "); each fault starts at t = " << cfg.fault_time_s << " s. Peak error: max |y_hat - y| from the onset on (for lost counts, "
     << "relative to the shifted reading the estimate should follow once it re-anchors); clean: the same estimator without the "
     << "fault over the same span; recovery: from the end of the fault until the error stays within clean + 0.1 um "
     << "(\"never\": still outside 50 ms before the end). `_guarded` is the estimator behind `rkse::SensorGuard` "
     << "(glitch threshold one cell, re-anchor after 3 samples, dropout after 20 identical a_m, range 0.5 m/s^2 for the "
     << "saturation fault). Data: faults.json.\n\n| fault | estimator | peak (um) | clean (um) | recovery (ms) | NaN seen |\n"
     << "|---|---|---|---|---|---|\n";
  for (const FaultRow& r : rows) {
    std::ostringstream rec;
    if (r.recovered) rec << std::fixed << std::setprecision(1) << r.recovery_ms;
    else rec << "never";
    md << "| " << r.fault << " | " << r.estimator << " | " << std::fixed << std::setprecision(2) << r.peak_error_um << " | "
       << r.clean_error_um << " | " << rec.str() << " | " << (r.nan_seen ? "**yes**" : "no") << " |\n";
  }
}

}  // namespace rkse::studies
