#include "rkse/studies/fault_study.hpp"

#include <cmath>
#include <functional>
#include <memory>
#include <stdexcept>
#include <iomanip>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <type_traits>

#include "rkse/design/baselines.hpp"
#include "rkse/design/guard.hpp"
#include "rkse/estimators/registry.hpp"
#include "rkse/io/atomic_file.hpp"
#include "rkse/sensor_guard.hpp"
#include "rkse/sim/simulator.hpp"

namespace rkse::studies {

namespace {

// One fault of the study: a [[fault]] table and the reference it runs on.
struct Case {
  std::string name;
  sim::FaultParams fault;
  bool fast_move = false;  // a point-to-point move beyond the accelerometer's range instead of the sinusoid
};

std::vector<Case> cases(const FaultStudyConfig& cfg) {
  using K = sim::FaultKind;
  const double t0 = cfg.fault_time_s;
  auto f = [&](K k, double duration) {
    sim::FaultParams p;
    p.kind = k;
    p.start_s = t0;
    p.duration_s = duration;
    return p;
  };
  std::vector<Case> v;
  sim::FaultParams p = f(K::encoder_glitch, 0);
  p.counts = 6;
  v.push_back({"encoder_glitch", p});
  p = f(K::encoder_lost_counts, 0);
  p.counts = -4;
  v.push_back({"encoder_lost_counts", p});
  v.push_back({"encoder_stuck", f(K::encoder_stuck, 0.02)});
  p = f(K::accel_saturation, 0.02);
  p.range_mps2 = 0.2;  // half the sinusoid's 0.39 m/s^2 peak acceleration
  v.push_back({"accel_saturation", p});
  v.push_back({"accel_dropout_stuck", f(K::accel_stuck, 0.02)});
  v.push_back({"accel_dropout_zero", f(K::accel_zero, 0.02)});
  v.push_back({"accel_nan", f(K::accel_nonfinite, 0.005)});
  p = f(K::accel_bias_step, 0);
  p.bias_mps2 = 0.5;
  v.push_back({"accel_bias_step", p});
  // A slowly drifting bias (temperature): a_m += rate * (t - t0) from t0 on.
  p = f(K::accel_bias_drift, 0);
  p.drift_mps2_per_s = cfg.drift_rate_mps2_per_s;
  v.push_back({"accel_bias_drift", p});
  p = f(K::late_sample, 0);
  p.delay_s = 30e-6;
  v.push_back({"late_sample", p});
  v.push_back({"missing_samples", f(K::missing_samples, 0.001)});
  p = f(K::jitter, 0.02);
  p.jitter_s = 15e-6;
  v.push_back({"jitter", p});
  v.push_back({"edge_missed", f(K::edge_missed, 0.02)});
  // Saturation where it happens in a drive: a fast move (+-60 m/s^2) through the sensor's own
  // 39.2 m/s^2 range, from t0 on. No [[fault]] table: the simulator's accelerometer clips.
  Case move{"accel_saturation_fast_move", f(K::accel_saturation, 0.01), true};
  move.fault.range_mps2 = 39.2;
  v.push_back(move);
  return v;
}

// The estimators of the study, each run over one simulation's samples; all share the callback.
struct Bank {
  std::vector<std::string> names;
  std::vector<std::function<Status(const sim::Sample&, bool first)>> step;
  std::vector<std::function<double()>> y;
};

// Any estimator of the registry (AnyEstimator: the edge rows step with the edge's age) or one
// behind the guard.
template <class E>
void add(Bank& b, const std::string& name, std::shared_ptr<E> e) {
  b.names.push_back(name);
  b.step.push_back([e](const sim::Sample& s, bool first) {
    if (first) return e->init(s.count, s.a_m_mps2, 0, 0);
    if constexpr (std::is_same<E, estimators::AnyEstimator<double>>::value)
      return e->step(s.count, s.a_m_mps2, s.h_s, s.t_s - s.t_edge_s);
    else
      return e->step(s.count, s.a_m_mps2, s.h_s);
  });
  b.y.push_back([e] { return e->y_um(); });
}

struct Trace {
  std::vector<double> t, y;                 // true position
  std::vector<std::vector<double>> y_hat;   // per estimator
  std::vector<std::uint32_t> bits;          // per estimator, union of Status
};

}  // namespace

std::vector<FaultRow> run_fault_study(const FaultStudyConfig& cfg) {
  sim::Scenario sine = cfg.base;
  sine.seed = cfg.seed;
  sine.reference.kind = sim::ReferenceKind::sinusoid;
  sine.reference.amplitude_um = cfg.r_um;
  sine.plant.initial_position_um = 0;
  sine.loop.estimator_period_s = 50e-6;
  sine.loop.controller_period_s = 50e-6;
  sine.controller.bandwidth_hz = 100;
  sine.loop.duration_s = cfg.duration_s;
  // The calibrated accelerometer density (docs/reproduction.md: 7.3 (m/s^2)^2 per 1 us draw, i.e.
  // 1.46e-5 (m/s^2)^2/Hz one-sided) drawn once per 50 us sample, as an anti-aliased ADC sees it.
  sine.accelerometer.noise_form = sim::NoiseForm::variance_per_sample;
  sine.accelerometer.noise_period_s = 50e-6;
  sine.accelerometer.noise_variance_mps2sq = 7.3 * 1e-6 / 50e-6;
  sine.accelerometer.filter_order = 0;
  sine.faults.clear();
  // Edge capture on (1 us clock): it changes nothing else in the run (tests/sim/test_edges.cpp).
  sine.encoder.edge_capture = true;
  sine.encoder.edge_resolution_s = 1e-6;
  // The fast move: 4 mm at up to 0.5 m/s and 60 m/s^2 (jerk 6e5 m/s^3), starting at the onset.
  sim::Scenario move = sine;
  move.reference.kind = sim::ReferenceKind::point_to_point;
  move.reference.offset_um = 0;
  move.reference.target_um = 4000;
  move.reference.start_time_s = cfg.fault_time_s;
  move.reference.max_velocity_mps = 0.5;
  move.reference.max_acceleration_mps2 = 60;
  move.reference.max_jerk_mps3 = 6e5;
  move.controller.bandwidth_hz = 150;
  move.accelerometer.range_mps2 = 1000;  // clean: a sensor that does not clip; the case uses 39.2

  const double T = sine.loop.estimator_period_s;
  const double delta = sine.encoder.resolution_um;
  // The registry's rows on the fault-study surface, made by its one factory for this setup: f_n
  // 40 Hz; kkf, rkse_ct_edge the accelerometer's noise density per sample; rkse_bias its bias pole;
  // kkf_bias the design's bias walk (and kkf_bias_fast a faster one); the 1 us edge capture.
  const estimators::Scales scales{delta, T, 1e6};
  const double q_a = design::accel_psd_from_sample_std(std::sqrt(sine.accelerometer.noise_variance_mps2sq), T);
  const auto settings_for = [&](const estimators::Kind& k) {
    estimators::Settings st = estimators::defaults(k);
    st.bandwidth_hz = 40;
    st.accel_noise_psd = q_a;
    st.bias_bandwidth_hz = cfg.bias_bandwidth_hz;
    st.bias_walk_psd = cfg.kkf_bias_walk_psd_m2ps5;
    st.edge_resolution_s = sine.encoder.edge_resolution_s;
    return st;
  };
  // The guard knows the range of the simulated sensor (accelerometer.range_mps2), not an
  // injected lower clip level; each guard is designed for the estimator it guards.
  const double v_peak = cfg.r_um * 1e-6 * 2 * sim::kPi * sine.reference.frequency_hz;
  const auto bank = [&](double range_mps2) {
    const design::GuardSpec gb = guard_spec(cfg, sine, range_mps2, v_peak);
    design::GuardSpec g = gb;
    g.bias_tau_s = 0;
    using A = estimators::AnyEstimator<double>;
    using Guarded = SensorGuard<A, double>;
    Bank b;
    for (const estimators::Kind& k : estimators::kinds()) {
      if (!k.on(estimators::kFaultStudy)) continue;
      const A e = estimators::make(k, settings_for(k), scales);
      add(b, k.name, std::make_shared<A>(e));
      // Behind the guard (not the edge estimators: the guard has no step_edge,
      // docs/estimators.md "Sensor faults"): the RKSEs and kkf, and rkse_paper with the guard's
      // bias estimate too.
      const bool rkse = k.family == estimators::Family::kinematic && k.mode == ResetMode::reset;
      if (k.edge || (!rkse && std::string(k.name) != "kkf")) continue;
      add(b, std::string(k.name) + "_guarded", std::make_shared<Guarded>(e, design::design_guard(g, e.coeffs()).config));
      if (std::string(k.name) == "rkse_paper")
        add(b, "rkse_paper_guarded_bias", std::make_shared<Guarded>(e, design::design_guard(gb, e.coeffs()).config));
    }
    // kkf_bias_fast: kkf_bias with a bias walk that learns a bias on rkse_bias's time scale.
    estimators::Settings fast = settings_for(estimators::kind("kkf_bias"));
    fast.bias_walk_psd = cfg.kkf_bias_fast_walk_psd_m2ps5;
    add(b, "kkf_bias_fast", std::make_shared<A>(estimators::make(estimators::kind("kkf_bias"), fast, scales)));
    return b;
  };
  const auto simulate = [&](const sim::Scenario& sc) {
    Bank b = bank(sc.accelerometer.range_mps2);
    Trace tr;
    tr.y_hat.resize(b.names.size());
    tr.bits.assign(b.names.size(), 0);
    bool first = true;
    const sim::RunResult run = sim::Simulator(sc).run([&](const sim::Sample& s) {
      tr.t.push_back(s.t_s);
      tr.y.push_back(s.y_um);
      for (std::size_t e = 0; e < b.names.size(); ++e) {
        tr.bits[e] |= rkse::bits(b.step[e](s, first));
        tr.y_hat[e].push_back(b.y[e]());
      }
      first = false;
    });
    if (!run.ok()) throw std::runtime_error("fault study: the simulation of scenario '" + sc.name + "' did not complete");
    return std::make_pair(tr, b.names);
  };
  const auto clean_sine = simulate(sine), clean_move = simulate(move);

  std::vector<FaultRow> rows;
  for (const Case& c : cases(cfg)) {
    sim::Scenario sc = c.fast_move ? move : sine;
    if (c.fast_move) sc.accelerometer.range_mps2 = c.fault.range_mps2;
    else sc.faults.push_back(c.fault);
    const auto& [clean, names] = c.fast_move ? clean_move : clean_sine;
    const Trace faulty = simulate(sc).first;
    const double t_on = cfg.fault_time_s - 1e-12;
    const double t_end = cfg.fault_time_s + (c.fault.duration_s > 0 ? c.fault.duration_s : T);
    const double t_late = faulty.t.back() - kLateWindowS;
    // Lost counts shift the reading the estimate should follow.
    const double shift_um =
        c.fault.kind == sim::FaultKind::encoder_lost_counts ? static_cast<double>(c.fault.counts) * delta : 0.0;
    for (std::size_t e = 0; e < names.size(); ++e) {
      FaultRow row;
      row.fault = c.name;
      row.estimator = names[e];
      row.status_bits = faulty.bits[e];
      double sq = 0, sq_clean = 0;
      int n_late = 0, n_late_clean = 0;
      for (std::size_t i = 0; i < clean.t.size(); ++i) {
        const double err = std::fabs(clean.y_hat[e][i] - clean.y[i]);
        if (clean.t[i] >= t_on) row.clean_error_um = std::max(row.clean_error_um, err);
        if (clean.t[i] > t_late) {
          sq_clean += err * err;
          ++n_late_clean;
        }
      }
      double last_out = -1;
      for (std::size_t i = 0; i < faulty.t.size(); ++i) {
        const double yh = faulty.y_hat[e][i];
        if (!std::isfinite(yh)) row.nan_seen = true;
        if (faulty.t[i] < t_on) continue;
        // Lost counts: following the shifted reading is as right as following the true position.
        double err = std::fabs(yh - faulty.y[i]);
        if (shift_um != 0) err = std::min(err, std::fabs(yh - faulty.y[i] - shift_um));
        row.peak_error_um = std::max(row.peak_error_um, err);
        if (faulty.t[i] > t_late) {
          sq += err * err;
          ++n_late;
        }
        if (err > row.clean_error_um + 0.1) last_out = faulty.t[i];
      }
      row.late_rms_um = n_late > 0 ? std::sqrt(sq / n_late) : 0.0;
      row.clean_late_rms_um = n_late_clean > 0 ? std::sqrt(sq_clean / n_late_clean) : 0.0;
      row.recovered = last_out < faulty.t.back() - kLateWindowS;
      row.recovery_ms = last_out < 0 ? 0.0 : std::max(0.0, (last_out - t_end) * 1e3);
      rows.push_back(row);
    }
  }
  return rows;
}

design::GuardSpec guard_spec(const FaultStudyConfig& cfg, const sim::Scenario& s, double range_mps2, double v_peak_mps) {
  design::GuardSpec g;
  g.accel_noise_mps2 = std::sqrt(s.accelerometer.white_variance_mps2sq());  // one draw per sample
  g.adc_step_mps2 = s.accelerometer.adc_resolution_mps2;
  g.accel_bias_mps2 = std::fabs(s.accelerometer.bias_mps2);
  g.accel_range_mps2 = range_mps2;
  g.initial_v_error_mps = v_peak_mps;  // the estimators start at v = 0
  g.tracker_hz = cfg.encoder_accel_hz;
  g.bias_tau_s = cfg.bias_tau_s;
  return g;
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
                         {"late_rms_um", r.late_rms_um},
                         {"clean_late_rms_um", r.clean_late_rms_um},
                         {"status_bits", r.status_bits}});
  j["settings"] = {{"r_um", cfg.r_um}, {"fault_time_s", cfg.fault_time_s}, {"duration_s", cfg.duration_s}, {"seed", cfg.seed},
                   {"estimator_period_s", 50e-6}, {"bandwidth_hz", 40}, {"guard_encoder_accel_hz", cfg.encoder_accel_hz},
                   {"guard_bias_tau_s", cfg.bias_tau_s}, {"drift_rate_mps2_per_s", cfg.drift_rate_mps2_per_s},
                   {"rkse_bias_bandwidth_hz", cfg.bias_bandwidth_hz}, {"kkf_bias_walk_psd_m2ps5", cfg.kkf_bias_walk_psd_m2ps5},
                   {"kkf_bias_fast_walk_psd_m2ps5", cfg.kkf_bias_fast_walk_psd_m2ps5}, {"late_window_s", kLateWindowS}};
  io::AtomicFile f(dir + "/faults.json");
  f.write(j.dump(2) + "\n");
  f.commit();
  md << "\n## Sensor faults\n\nEach fault is a `[[fault]]` table injected by the simulator (docs/simulator.md) into the "
     << "Section V.C setup (r = " << cfg.r_um << " um at 10 Hz, estimators every 50 us at 40 Hz, seed " << cfg.seed
     << "), starting at t = " << cfg.fault_time_s << " s; every estimator runs in the same simulation and is compared with "
     << "itself in the fault-free one. Peak error: max |y_hat - y| from the onset on (for lost counts, the smaller of the "
     << "errors against y and against the shifted reading the estimate should follow once it re-anchors); clean: the same "
     << "estimator without the fault over the same span; recovery: from the end of the fault until the error stays within "
     << "clean + 0.1 um (\"never\": still outside " << kLateWindowS * 1e3 << " ms before the end). Faults: glitch +6 counts for one sample; 4 counts "
     << "lost for good; encoder stuck 20 ms; accelerometer clipped at 0.2 m/s^2 (half the sinusoid's peak; a drop of "
     << "the range the guard does not know of) for 20 ms, "
     << "stuck or zero for 20 ms, NaN/Inf for 5 ms, bias +0.5 m/s^2 for good; `accel_bias_drift`: a bias growing at "
     << cfg.drift_rate_mps2_per_s << " m/s^2 per s from the onset; one sample 30 us late; 1 ms of samples "
     << "missing; +-15 us jitter for 20 ms; the edge capture missing every edge for 20 ms (`edge_missed`: the "
     << "estimators with edge times fall back to the plain transition reset when the capture is older than the period). "
     << "`accel_saturation_fast_move`: a 4 mm point-to-point move at 60 m/s^2 "
     << "(jerk 6e5 m/s^3) through the sensor's own 39.2 m/s^2 range (clean: a sensor that does not clip). `_guarded`: "
     << "the estimator behind `rkse::SensorGuard`, its thresholds derived for that estimator by `rkse::design::design_guard` "
     << "(docs/estimators.md \"Sensor faults\": the consistency interval of the counts, re-anchor after 3 samples, the "
     << "dropout run from the noise, the sensor's range, encoder-only acceleration tracker at " << cfg.encoder_accel_hz
     << " Hz as the fallback); `rkse_paper_guarded_bias` adds the bias estimate (time constant " << cfg.bias_tau_s
     << " s). `rkse`, the current discrete form; `sse_paper`, `rkse_paper` the paper's. `rkse_edge`, `rkse_ct_edge`: "
     << "the current-form RKSE and the crossing-time estimator with the encoder's edge times (1 us capture clock; "
     << "docs/estimators.md \"Edge timestamps\"; not guarded: the guard has no step_edge). `rkse_bias`: the RKSE with a "
     << "bias state (docs/estimators.md, bias pole " << cfg.bias_bandwidth_hz
     << " Hz); `kkf_bias`: the Kalman filter with its bias state, bias random walk "
     << cfg.kkf_bias_walk_psd_m2ps5 << " (m/s^3)^2/Hz (the design's default), `kkf_bias_fast` the same with "
     << cfg.kkf_bias_fast_walk_psd_m2ps5 << ". Late RMS: the RMS error over the last "
     << kLateWindowS * 1e3 << " ms of the run, with the fault and clean. Data: faults.json.\n\n"
     << "| fault | estimator | peak (um) | clean (um) | recovery (ms) | late RMS (um) | clean late RMS (um) | NaN seen |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  for (const FaultRow& r : rows) {
    std::ostringstream rec;
    if (r.recovered) rec << std::fixed << std::setprecision(1) << r.recovery_ms;
    else rec << "never";
    md << "| " << r.fault << " | " << r.estimator << " | " << std::fixed << std::setprecision(2) << r.peak_error_um << " | "
       << r.clean_error_um << " | " << rec.str() << " | " << r.late_rms_um << " | " << r.clean_late_rms_um << " | "
       << (r.nan_seen ? "**yes**" : "no") << " |\n";
  }
}

}  // namespace rkse::studies
