#include "rkse/studies/estimator_comparison.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <memory>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "rkse/bias_estimator.hpp"
#include "rkse/crossing_estimator.hpp"
#include "rkse/design/baselines.hpp"
#include "rkse/design/bias.hpp"
#include "rkse/design/crossing.hpp"
#include "rkse/design/kinematic.hpp"
#include "rkse/design/names.hpp"
#include "rkse/diff_estimator.hpp"
#include "rkse/estimator_bank.hpp"
#include "rkse/estimators/registry.hpp"
#include "rkse/io/atomic_file.hpp"
#include "rkse/io/format.hpp"
#include "rkse/kalman_estimator.hpp"
#include "rkse/kinematic_estimator.hpp"
#include "rkse/estimators/bayes_filter.hpp"
#include "rkse/estimators/pf_design.hpp"
#include "rkse/estimators/particle_filter.hpp"
#include "rkse/pll_estimator.hpp"
#include "rkse/sim/simulator.hpp"
#include "rkse/studies/estimation_study.hpp"
#include "rkse/studies/fault_study.hpp"
#include "rkse/studies/progress.hpp"
#include "rkse/studies/report_kit.hpp"

namespace rkse::studies {

using nlohmann::json;

namespace {

using report::fmt;  // the report kit's: "n/a" for a number that is not finite
using report::fmt_g;

constexpr std::uint64_t kPfSeedOffset = 0x5eed0000;  // pf generator seed = noise seed + this
constexpr std::uint64_t kReportSeedOffset = 1000;     // report seeds: first_seed + this + k
constexpr std::uint64_t kBayesSeedOffset = 0xba7e0000;  // bayes generator seed = noise seed + this
constexpr int kBayesCheckFactor = 4;                    // the convergence check's particle factor
constexpr double kBayesConvergedChange = 0.02;          // converged: |RMS change| < this at 4x
constexpr const char* kEdgeMark = "(edge)";             // marks the rows that read the edge capture
constexpr double kEdgeResolutionS = 1e-6;             // the edge capture's clock period
constexpr double kBiasPoleRatio = 0.25;               // rkse_bias: f_b = f_n / 4 (10 Hz at 40 Hz, the fault study's)

// The calibrated reading of docs/reproduction.md ("The reading"), with the estimators started at
// [y_q(0); 0] and the metrics over the steady-state window.
// The study's reading with the comparison's own start and windows: every estimator from
// [y_q(0); 0], scored after the start-up transient.
Reading comparison_reading(const ComparisonConfig& cfg) {
  Reading r = cfg.reading;
  r.init_zero = false;
  r.first_reset_at_zero = false;  // (a reset at t = 0 does nothing from y_q(0))
  r.rms_window = cfg.window;
  r.max_window = cfg.window;
  return r;
}

bool parse_r(const std::string& name, const std::string& prefix, double& r_um) {
  if (name.rfind(prefix, 0) != 0) return false;
  const std::string digits = name.substr(prefix.size());
  if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos) return false;
  r_um = std::stod(digits);
  return true;
}

// The estimator names of the comparison, in the order of the rows: the registry's rows on the
// comparison surface (sse, rkse: the current form; *_paper: the paper's discrete form).
const std::vector<std::string>& estimator_order() {
  static const std::vector<std::string> names = estimators::name_list(estimators::kComparison);
  return names;
}

// Rows that read the encoder's edge capture (registry Kind::edge): information bayes does not have.
bool uses_edge_times(const std::string& name) {
  const estimators::Kind* k = estimators::find(name);
  return k != nullptr && k->edge;
}

// The offline rows of the Bayesian reference (registry Family::bayes).
bool in_family(const std::string& name, estimators::Family f) {
  const estimators::Kind* k = estimators::find(name);
  return k != nullptr && k->family == f;
}
bool is_bayes(const std::string& name) { return in_family(name, estimators::Family::bayes); }

// Estimators tuned by f_n (registry Family::kinematic and bias).
bool is_kinematic(const std::string& name) {
  return in_family(name, estimators::Family::kinematic) || in_family(name, estimators::Family::bias);
}
bool is_crossing(const std::string& name) { return in_family(name, estimators::Family::crossing); }

// "<base>@<k>k" -> (base, rate in Hz); no suffix: rate 0 (the paper's reading, 1 us).
std::pair<std::string, double> split_rate(const std::string& name) {
  const auto at = name.find('@');
  if (at == std::string::npos) return {name, 0.0};
  const std::string r = name.substr(at + 1);
  if (r.size() < 2 || r.back() != 'k' || r.find_first_not_of("0123456789") != r.size() - 1 || r[0] == '0')
    throw std::invalid_argument("estimator comparison: rate '" + r + "' of scenario '" + name + "' is not <kHz>k (e.g. 4k)");
  return {name.substr(0, at), 1e3 * std::stod(r.substr(0, r.size() - 1))};
}

// The scenarios that exist only at a drive's rate (fast motion, where the rate matters).
bool real_rate_only(const std::string& base) {
  return base == "move20mm" || base == "vib150hz_res1um" || base == "stroke2mm_40hz";
}

// "<base>_drift": the base scenario with an accelerometer bias drifting at the fault study's rate
// (FaultStudyConfig::drift_rate_mps2_per_s) from the window's start on (fault accel_bias_drift),
// scored over [0.1, 0.5) s.
constexpr const char* kDriftSuffix = "_drift";
bool is_drift(const std::string& base) {
  const std::string suf(kDriftSuffix);
  return base.size() > suf.size() && base.compare(base.size() - suf.size(), suf.size(), suf) == 0;
}

// The saturation reset interval T: the paper's 50 us where the estimator runs faster, else every sample.
double reset_interval(double h) { return h < kPaperResetIntervalS * (1 - 1e-9) ? kPaperResetIntervalS : 0.0; }

struct Candidate {
  std::string estimator;
  double parameter = 0;   // the swept value
  json tuning;
};

// Every grid point of every real-time estimator for one scenario, stepped by one simulation: the
// kinematic ones in one KinematicBank, the steady-state Kalman filters in one KalmanBank, the
// rest (time-varying Kalman, pll, diff) as objects.
struct Bank {
  // kin (bank), kkf (steady, then time-varying), pll, diff, crossing (rkse_ct, rkse_ct_edge),
  // then the kinematic ones that step with edge times (objects)
  std::vector<Candidate> cand;
  std::vector<EstimatorCoeffs<double>> kin_c;
  std::vector<ResetMode> kin_mode;
  std::vector<KalmanCoeffs<double>> kkf_c;     // steady-state gain: the KalmanBank's lanes
  std::vector<KalmanCoeffs<double>> kkf_tv_c;  // time-varying gain
  std::vector<PllCoeffs<double>> pll_c;
  std::vector<DiffCoeffs<double>> diff_c;
  std::vector<CrossingCoeffs<double>> ct_c;
  std::vector<bool> ct_edge;  // per ct_c: steps with the edge times
  std::vector<EstimatorCoeffs<double>> kin_edge_c;  // kinematic lanes with edge times (RKSE)
  std::vector<BiasCoeffs<double>> bias_c;           // rkse_bias (objects, after kin_edge)
  design::KalmanDesign true_kalman;  // the true noise model (for pf)
  double q_true = 0;
};

double true_accel_psd(const sim::Scenario& s) {
  return s.accelerometer.white_variance_mps2sq() * s.accelerometer.noise_period_s;  // two-sided sigma^2 T_n
}

design::AccelNoiseModel noise_model(const sim::Scenario& s) {
  // Noise drawn once per estimator period is exactly the held-per-sample model; otherwise white.
  return std::fabs(s.accelerometer.noise_period_s - s.loop.estimator_period_s) <= 1e-9 * s.loop.estimator_period_s
             ? design::AccelNoiseModel::held_per_sample
             : design::AccelNoiseModel::white;
}

json grid_json(const std::vector<double>& g) { return {{"min", g.front()}, {"max", g.back()}, {"points", g.size()}}; }

Bank make_bank(const ComparisonConfig& cfg, const sim::Scenario& s) {
  Bank b;
  const double h = s.loop.estimator_period_s, delta = s.encoder.resolution_um;
  const double T = reset_interval(h);
  auto kinematic_candidates = [&](bool edge) {
  for (const estimators::Kind& k : estimators::kinds()) {
    if (k.family != estimators::Family::kinematic || k.edge != edge) continue;
    for (double bw : cfg.bandwidths_hz) {
      estimators::Settings st = estimators::defaults(k);
      st.bandwidth_hz = bw;
      st.zeta = s.estimator.zeta;
      st.reset_interval_s = T;
      const design::KinematicDesign d = design::design_kinematic(estimators::kinematic_spec(k, st, {delta, h, 1e6}));
      if (edge) {
        b.kin_edge_c.push_back(d.coeffs);
      } else {
        b.kin_c.push_back(d.coeffs);
        b.kin_mode.push_back(k.mode);
      }
      json t = {{"bandwidth_hz", bw}, {"zeta", s.estimator.zeta}, {"grid_hz", grid_json(cfg.bandwidths_hz)}};
      if (k.form == DiscreteForm::current) t["discrete_form"] = "current";  // (absent: the paper's form)
      if (k.mode == ResetMode::reset) {
        t["reset_direction"] = design::reset_direction_name(k.direction);
        t["reset_interval_s"] = T;
        if (k.form == DiscreteForm::current) t["transition_reset"] = design::transition_name(*d.spec.transition);
        if (edge) t["edge_resolution_s"] = s.encoder.edge_resolution_s;
      }
      b.cand.push_back({k.name, bw, t});
    }
  }
  };
  kinematic_candidates(false);
  b.q_true = true_accel_psd(s);
  design::KalmanSpec ks;
  ks.noise_model = noise_model(s);
  ks.resolution_um = delta;
  ks.step_s = h;
  ks.accel_noise_psd_m2ps3 = b.q_true;
  b.true_kalman = design::design_kalman(ks);
  std::vector<KalmanGainMode> modes{KalmanGainMode::steady_state};
  if (cfg.kkf_time_varying) modes.push_back(KalmanGainMode::time_varying);
  for (KalmanGainMode mode : modes)
    for (double ratio : mode == KalmanGainMode::steady_state ? cfg.kkf_noise_ratios : cfg.kkf_tv_noise_ratios) {
      ks.accel_noise_psd_m2ps3 = ratio * b.q_true;
      ks.mode = mode;
      (mode == KalmanGainMode::steady_state ? b.kkf_c : b.kkf_tv_c).push_back(design::design_kalman(ks).coeffs);
      b.cand.push_back({mode == KalmanGainMode::steady_state ? "kkf" : "kkf_tv", ratio,
                        {{"accel_noise_psd_m2ps3", ks.accel_noise_psd_m2ps3},
                         {"ratio_to_true", ratio},
                         {"true_accel_noise_psd_m2ps3", b.q_true},
                         {"noise_model", design::choice_name(design::kAccelNoiseModelNames, ks.noise_model)},
                         {"measurement_noise_um2", delta * delta / 12},
                         {"gain", mode == KalmanGainMode::steady_state ? "steady_state" : "time_varying"},
                         {"ratio_grid", grid_json(cfg.kkf_noise_ratios)}}});
    }
  // The pll and diff grids stop where their designs do at this rate: k_p h = 4 pi f h < 1
  // (the firmware's rule, design_pll) and a corner below Nyquist (design_diff).
  for (double bw : cfg.pll_bandwidths_hz) {
    if (!(4 * sim::kPi * bw * h < 1)) continue;
    design::PllSpec ps;
    ps.bandwidth_hz = bw;
    ps.resolution_um = delta;
    ps.step_s = h;
    const design::PllDesign d = design::design_pll(ps);
    b.pll_c.push_back(d.coeffs);
    b.cand.push_back({"pll", bw, {{"bandwidth_hz", bw}, {"minus3db_hz", d.minus3db_hz}, {"grid_hz", grid_json(cfg.pll_bandwidths_hz)}}});
  }
  for (double fc : cfg.diff_cutoffs_hz) {
    if (!(fc < 0.5 / h)) continue;
    design::DiffSpec ds;
    ds.cutoff_hz = fc;
    ds.resolution_um = delta;
    ds.step_s = h;
    b.diff_c.push_back(design::design_diff(ds).coeffs);
    b.cand.push_back({"diff", fc, {{"cutoff_hz", fc}, {"grid_hz", grid_json(cfg.diff_cutoffs_hz)},
                                   {"note", "position = y_q for every cutoff; the cutoff is chosen by the velocity RMS"}}});
  }
  // rkse_ct, rkse_ct_edge: the accelerometer noise density they assume, as kkf's, and how the
  // accelerometer enters over a period (docs/estimators.md: held, linear, or the newest sample
  // held, which is exact for a force held over the period), chosen on the tuning seeds.
  for (const estimators::Kind& k : estimators::kinds()) {
    if (k.family != estimators::Family::crossing) continue;
    for (const auto& hold : design::kInputHoldNames)
    for (double ratio : cfg.crossing_noise_ratios) {
      design::CrossingSpec cs;
      cs.input_hold = hold.value;
      cs.accel_noise_psd_m2ps3 = ratio * b.q_true;
      cs.noise_model = noise_model(s);
      cs.resolution_um = delta;
      cs.step_s = h;
      if (k.edge) cs.edge_resolution_s = s.encoder.edge_resolution_s;
      const design::CrossingDesign d = design::design_crossing(cs);
      b.ct_c.push_back(d.coeffs);
      b.ct_edge.push_back(k.edge);
      json t = {{"accel_noise_psd_m2ps3", cs.accel_noise_psd_m2ps3},
                {"ratio_to_true", ratio},
                {"input_hold", hold.name},
                {"initial_v_std_mps", cs.initial_v_std_mps},
                {"r_min_um2", d.coeffs.r_min_um2},
                {"ratio_grid", grid_json(cfg.crossing_noise_ratios)}};
      if (k.edge) t["edge_resolution_s"] = cs.edge_resolution_s;
      b.cand.push_back({k.name, ratio, t});
    }
  }
  kinematic_candidates(true);
  // rkse_bias: the kinematic grid of f_n, its bias pole at f_n * kBiasPoleRatio.
  for (const estimators::Kind& k : estimators::kinds()) {
    if (k.family != estimators::Family::bias) continue;
    for (double bw : cfg.bandwidths_hz) {
      estimators::Settings st = estimators::defaults(k);
      st.bandwidth_hz = bw;
      st.bias_bandwidth_hz = bw * kBiasPoleRatio;
      st.zeta = s.estimator.zeta;
      st.reset_interval_s = T;
      const design::BiasSpec bs = estimators::bias_spec(k, st, {delta, h, 1e6});
      const design::BiasDesign d = design::design_bias(bs);
      b.bias_c.push_back(d.coeffs);
      b.cand.push_back({k.name, bw,
                        {{"bandwidth_hz", bw}, {"zeta", bs.zeta}, {"bias_bandwidth_hz", bs.bias_bandwidth_hz},
                         {"grid_hz", grid_json(cfg.bandwidths_hz)}, {"discrete_form", "current"},
                         {"reset_direction", design::reset_direction_name(k.direction)}, {"reset_interval_s", T},
                         {"transition_reset", design::transition_name(*d.spec.transition)}}});
    }
  }
  return b;
}

struct Stats {
  double ms_y = 0, max_y = 0, ms_v = 0;
};

struct JobOut {
  std::vector<Stats> est;     // per candidate (bank jobs), one (pf jobs), filter and smoother (bayes jobs)
  std::int64_t regenerations = 0;  // bayes: cloud regenerations inside the window
  Stats quantizer;
  double max_speed_mps = 0;   // max |v| over the window
  bool ok = true;
};

Stats to_stats(const common::ErrorAccumulator& y, const common::ErrorAccumulator& v) {
  const common::ErrorStats sy = y.stats(), sv = v.stats();
  return {sy.rms * sy.rms, sy.max_abs, sv.rms * sv.rms};
}

JobOut run_bank_job(const sim::Scenario& s, const Bank& b, const common::TimeWindow& w) {
  auto kin = std::make_unique<KinematicBank<double, 1024>>();
  for (std::size_t i = 0; i < b.kin_c.size(); ++i)
    if (kin->add(b.kin_c[i], b.kin_mode[i]) != Status::ok) throw std::invalid_argument("estimator comparison: kinematic bank full or refused");
  auto kkf = std::make_unique<KalmanBank<double, 128>>();
  for (const auto& c : b.kkf_c)
    if (kkf->add(c) != Status::ok) throw std::invalid_argument("estimator comparison: Kalman bank full or refused");
  std::vector<Kkf<double>> kkf_tv;
  for (const auto& c : b.kkf_tv_c) kkf_tv.emplace_back(c);
  std::vector<PllEstimator<double>> pll;
  for (const auto& c : b.pll_c) pll.emplace_back(c);
  std::vector<DiffEstimator<double>> diff;
  for (const auto& c : b.diff_c) diff.emplace_back(c);
  std::vector<CrossingEstimator<double>> ct;
  for (const auto& c : b.ct_c) ct.emplace_back(c);
  std::vector<KinematicEstimator<double>> kin_edge;
  for (const auto& c : b.kin_edge_c) kin_edge.emplace_back(c, ResetMode::reset);
  std::vector<BiasEstimator<double>> bias;
  for (const auto& c : b.bias_c) bias.emplace_back(c);
  const std::size_t n = b.cand.size(), nk = b.kin_c.size(), nq = b.kkf_c.size();
  common::ErrorBank ay(w, n), av(w, n);
  std::vector<double> ey(n), ev(n);
  common::ErrorAccumulator qy(w), qv(w);
  double max_v = 0;
  bool first = true;
  const double delta = s.encoder.resolution_um;
  const sim::Simulator simulator(s);
  const sim::RunResult run = simulator.run([&](const sim::Sample& smp) {
    if (first) {  // [y_q(0); 0]
      kin->init(smp.count, smp.a_m_mps2);
      kkf->init(smp.count, smp.a_m_mps2);
    } else {
      kin->step(smp.count, smp.a_m_mps2);
      kkf->step(smp.count, smp.a_m_mps2);
    }
    auto step_all = [&](auto& v) {
      for (auto& e : v) {
        if (first) e.init(smp.count, smp.a_m_mps2);
        else e.step(smp.count, smp.a_m_mps2);
      }
    };
    step_all(kkf_tv);
    step_all(pll);
    step_all(diff);
    step_all(bias);
    // Edge times: the age of the latest capture (NaN, none yet: the plain step).
    const double edge_age = smp.t_s - smp.t_edge_s;
    for (std::size_t i = 0; i < ct.size(); ++i) {
      if (first) ct[i].init(smp.count, smp.a_m_mps2);
      else if (b.ct_edge[i]) ct[i].step_edge(smp.count, smp.a_m_mps2, edge_age);
      else ct[i].step(smp.count, smp.a_m_mps2);
    }
    for (auto& e : kin_edge) {
      if (first) e.init(smp.count, smp.a_m_mps2);
      else e.step_edge(smp.count, smp.a_m_mps2, edge_age);
    }
    first = false;
    if (!w.contains(smp.t_s)) return;
    // e = y - y_hat, y_hat = count * Delta + offset as the objects' y_um() forms it.
    std::size_t j = 0;
    const double ck = static_cast<double>(kin->count()) * delta, cq = static_cast<double>(kkf->count()) * delta;
    for (std::size_t i = 0; i < nk; ++i, ++j) {
      ey[j] = smp.y_um - (ck + kin->y_offsets_um()[i]);
      ev[j] = smp.v_mps - kin->velocities_mps()[i];
    }
    for (std::size_t i = 0; i < nq; ++i, ++j) {
      ey[j] = smp.y_um - (cq + kkf->y_offset_um(i));
      ev[j] = smp.v_mps - static_cast<double>(kkf->v_mps(i));
    }
    auto errors_of = [&](const auto& v) {
      for (const auto& e : v) {
        ey[j] = smp.y_um - e.y_um();
        ev[j] = smp.v_mps - static_cast<double>(e.v_mps());
        ++j;
      }
    };
    errors_of(kkf_tv);
    errors_of(pll);
    errors_of(diff);
    errors_of(ct);
    errors_of(kin_edge);
    errors_of(bias);
    ay.add(smp.t_s, ey.data());
    av.add(smp.t_s, ev.data());
    qy.add(smp.t_s, smp.y_um - smp.y_q_um);
    max_v = std::max(max_v, std::fabs(smp.v_mps));
  });
  JobOut out;
  for (std::size_t i = 0; i < n; ++i) {
    const common::ErrorStats sy = ay.stats(i), sv = av.stats(i);
    out.est.push_back({sy.rms * sy.rms, sy.max_abs, sv.rms * sv.rms});
  }
  out.quantizer = to_stats(qy, qv);
  out.max_speed_mps = max_v;
  out.ok = run.ok();
  return out;
}

// pf: started warm_up_s before the window from the state of a kkf with the true noise model that
// runs from t = 0. The pf costs O(N) per 1 us sample, and it is a reference for how low RMS(e_y)
// can go in operation, not a real-time estimator whose start-up is compared. (Started cold at
// t = 0 with a few hundred to a thousand particles it is worse in the window: its cloud does not
// recover fully from the start-up within 0.1 s.)
JobOut run_pf_job(const sim::Scenario& s, const Bank& b, std::int64_t particles, const common::TimeWindow& w,
                  double warm_up_s) {
  estimators::ParticleFilter<double> f(estimators::pf_coeffs(b.true_kalman, particles, s.seed + kPfSeedOffset));
  Kkf<double> starter(b.true_kalman.coeffs);
  std::vector<common::ErrorAccumulator> ay(1, common::ErrorAccumulator(w)), av = ay;
  const double t_start = std::max(0.0, w.begin_s - warm_up_s);
  bool first = true, pf_on = false;
  const double delta = s.encoder.resolution_um;
  const sim::Simulator simulator(s);
  const sim::RunResult run = simulator.run([&](const sim::Sample& smp) {
    if (first) starter.init(smp.count, smp.a_m_mps2);
    else starter.step(smp.count, smp.a_m_mps2);
    first = false;
    if (!pf_on) {
      if (smp.t_s < t_start) return;
      f.init(smp.count, smp.a_m_mps2, starter.y_um() - count_to_position(smp.count, delta), starter.v_mps());
      pf_on = true;
    } else {
      f.step(smp.count, smp.a_m_mps2);
    }
    if (w.contains(smp.t_s)) {
      ay[0].add(smp.t_s, smp.y_um - f.y_um());
      av[0].add(smp.t_s, smp.v_mps - f.v_mps());
    }
  });
  JobOut out;
  out.est.push_back(to_stats(ay[0], av[0]));
  out.ok = run.ok();
  return out;
}



// The Bayesian reference on one seed: the same samples as the bank's (the simulation runs on for
// the smoother's lag past the window; the samples before are the same bit for bit), the filter
// and the fixed-lag smoother over the whole log, scored on the window. est = {filter, smoother}.
estimators::BayesModel bayes_model_of(const sim::Scenario& s) {
  return estimators::bayes_model(s.loop.estimator_period_s, s.encoder.resolution_um, std::sqrt(s.accelerometer.white_variance_mps2sq()),
                         s.loop.controller_period_s);
}

estimators::BayesConfig bayes_config(const ComparisonConfig& cfg, std::int64_t particles, std::uint64_t noise_seed) {
  estimators::BayesConfig c;
  c.particles = particles;
  c.seed = noise_seed + kBayesSeedOffset;
  c.lags_s = {cfg.bayes_lag_s};
  return c;
}

JobOut run_bayes_job(const ComparisonConfig& cfg, sim::Scenario s, std::int64_t particles, const common::TimeWindow& w) {
  s.loop.duration_s += cfg.bayes_lag_s;
  std::vector<Count> counts;
  std::vector<double> a, y, v, t;
  const sim::RunResult run = sim::Simulator(s).run([&](const sim::Sample& smp) {
    counts.push_back(smp.count);
    a.push_back(smp.a_m_mps2);
    y.push_back(smp.y_um);
    v.push_back(smp.v_mps);
    t.push_back(smp.t_s);
  });
  const estimators::BayesRun r = estimators::run_bayes(bayes_model_of(s), bayes_config(cfg, particles, s.seed), counts, a);
  std::vector<common::ErrorAccumulator> ay(2, common::ErrorAccumulator(w)), av = ay;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!w.contains(t[i])) continue;
    ay[0].add(t[i], y[i] - r.y_um[i]);
    av[0].add(t[i], v[i] - r.v_mps[i]);
    ay[1].add(t[i], y[i] - r.smooth_y_um[0][i]);
    av[1].add(t[i], v[i] - r.smooth_v_mps[0][i]);
  }
  JobOut out;
  out.est = {to_stats(ay[0], av[0]), to_stats(ay[1], av[1])};
  for (std::int64_t g : r.regenerations)
    if (w.contains(t[static_cast<std::size_t>(g)])) ++out.regenerations;
  out.ok = run.ok();
  return out;
}

// Pools the per-seed stats of one candidate.
ComparisonRow pool(const std::vector<const Stats*>& per_seed) {
  ComparisonRow r;
  double ms_y = 0, ms_v = 0;
  std::vector<double> rms;
  for (const Stats* s : per_seed) {
    ms_y += s->ms_y;
    ms_v += s->ms_v;
    r.max_um = std::max(r.max_um, s->max_y);
    rms.push_back(std::sqrt(s->ms_y));
  }
  const double n = static_cast<double>(per_seed.size());
  r.rms_um = std::sqrt(ms_y / n);
  r.rms_v_mps = std::sqrt(ms_v / n);
  r.rms_seeds = spread_of(rms);
  r.seeds = static_cast<int>(per_seed.size());
  return r;
}


}  // namespace

ComparisonConfig default_comparison_config() {
  ComparisonConfig c;
  c.bandwidths_hz = log_grid(3, 1000, 8);
  c.pll_bandwidths_hz = log_grid(3, 3000, 8);
  c.diff_cutoffs_hz = log_grid(3, 3000, 8);
  c.kkf_noise_ratios = log_grid(1e-6, 1e4, 3);  // up to 1e4: a fast vibration at 4 kHz wants > 1e2
  // The time-varying filter (a scalar object: ~2.5x the steady-state step) on a grid a third as
  // dense: its gain reaches the steady state within milliseconds, so it lands where kkf does.
  c.kkf_tv_noise_ratios = log_grid(1e-6, 1e4, 1);
  // rkse_ct: at a high rate the assumed density cancels from its gains (P grows in proportion to
  // it between crossings), at a drive's rate a fast vibration wants ~1e2 (the held input's lag).
  c.crossing_noise_ratios = log_grid(1e-2, 1e4, 2);
  return c;
}

Reading default_reading() {
  Reading r;
  r.noise_period_s = 1e-6;
  r.accel_clip = true;
  r.estimator_period_s = 1e-6;
  r.accel_filter_order = 0;
  r.pid_bandwidth_hz = 100;
  r.pid_period_s = 50e-6;
  return r;
}

std::vector<std::string> default_scenarios() {
  const std::vector<std::string> paper{"table3_r50",     "table3_r100", "table3_r150",  "table3_r200",
                                       "table3_r250",    "point_to_point", "res1um_r100", "res20um_r100"};
  const std::vector<std::string> rates{"4k", "8k", "20k"};
  std::vector<std::string> v = paper;
  for (const std::string& r : rates)
    for (const std::string& p : paper) v.push_back(p + "@" + r);
  for (const char* b : {"move20mm", "vib150hz_res1um", "stroke2mm_40hz"})
    for (const std::string& r : rates) v.push_back(std::string(b) + "@" + r);
  // A drifting accelerometer bias (every MEMS part, with temperature): rkse_bias's case, at a
  // drive's rate (at the paper's 1 us over 0.5 s it would cost as much as ten other scenarios).
  v.push_back(std::string("table3_r100") + kDriftSuffix + "@8k");
  return v;
}

std::uint64_t report_seed(const ComparisonConfig& cfg, int k) { return cfg.first_seed + kReportSeedOffset + static_cast<std::uint64_t>(k); }

common::TimeWindow scenario_window(const ComparisonConfig& cfg, const std::string& name) {
  const std::string base = split_rate(name).first;
  return real_rate_only(base) || is_drift(base) ? common::TimeWindow{0.1, 0.5} : cfg.window;
}

sim::Scenario comparison_scenario(const ComparisonConfig& cfg, const std::string& name, std::uint64_t seed) {
  const Reading reading = comparison_reading(cfg);
  SweepConfig sc;
  sc.base = cfg.base;
  const auto [full_base, rate_hz] = split_rate(name);
  const bool drift = is_drift(full_base);
  const std::string base = drift ? full_base.substr(0, full_base.size() - std::string(kDriftSuffix).size()) : full_base;
  auto build = [&]() -> sim::Scenario {
    double r_um = 0;
    if (real_rate_only(base) && rate_hz == 0)
      throw std::invalid_argument("estimator comparison: scenario '" + base + "' exists only at a drive's rate (" + base + "@4k, ...)");
    if (parse_r(base, "table3_r", r_um)) return job_scenario(sc, reading, r_um, seed);
    if (base == "res1um_r100" || base == "res20um_r100") {
      sim::Scenario s = job_scenario(sc, reading, 100, seed);
      s.encoder.resolution_um = base == "res1um_r100" ? 1.0 : 20.0;
      return s;
    }
    if (base == "point_to_point" || base == "move20mm") {
      // point_to_point: a 2 mm rest-to-rest S-curve (|v| <= 0.1 m/s, |a| <= 1 m/s^2, |jerk| <= 100
      // m/s^3: peak velocity 0.04 m/s, 0.1 s long) from the start of the window, after the stage
      // has settled from y(0) = 23 um onto y_r = 0. move20mm: 20 mm strokes back and forth at up to
      // 0.2 m/s, 5 m/s^2, 500 m/s^3 with 10 ms at each end, from t = 0.02 s (|v| h / Delta up to 5
      // at 4 kHz).
      sim::Scenario s = job_scenario(sc, reading, 0, seed);
      s.reference.kind = sim::ReferenceKind::point_to_point;
      s.reference.offset_um = 0;
      if (base == "point_to_point") {
        s.reference.target_um = 2000;
        s.reference.start_time_s = cfg.window.begin_s;
        s.reference.max_velocity_mps = 0.1;
        s.reference.max_acceleration_mps2 = 1.0;
        s.reference.max_jerk_mps3 = 100.0;
      } else {
        s.reference.target_um = 20000;
        s.reference.start_time_s = 0.02;
        s.reference.max_velocity_mps = 0.2;
        s.reference.max_acceleration_mps2 = 5.0;
        s.reference.max_jerk_mps3 = 500.0;
        s.reference.reciprocate = true;
        s.reference.dwell_s = 0.01;
      }
      return s;
    }
    if (base == "vib150hz_res1um") {  // a 150 Hz 30 um vibration seen by a 1 um encoder
      sim::Scenario s = job_scenario(sc, reading, 30, seed);
      s.reference.frequency_hz = 150;
      s.encoder.resolution_um = 1.0;
      return s;
    }
    if (base == "stroke2mm_40hz") {  // a slow 2 mm stroke at 3 Hz with a 40 Hz 100 um component
      sim::Scenario s = job_scenario(sc, reading, 2000, seed);
      s.reference.frequency_hz = 3;
      s.reference.amplitude2_um = 100;
      s.reference.frequency2_hz = 40;
      return s;
    }
    throw std::invalid_argument("estimator comparison: unknown scenario '" + name +
                                "' (table3_r<um>, point_to_point, res1um_r100, res20um_r100, each optionally @<kHz>k; "
                                "move20mm@<kHz>k, vib150hz_res1um@<kHz>k, stroke2mm_40hz@<kHz>k; any with _drift "
                                "before the @)");
  };
  sim::Scenario s = build();
  const common::TimeWindow w = scenario_window(cfg, name);
  if (drift) {
    sim::FaultParams f;
    f.kind = sim::FaultKind::accel_bias_drift;
    f.start_s = w.begin_s;
    f.drift_mps2_per_s = FaultStudyConfig{}.drift_rate_mps2_per_s;
    s.faults.push_back(f);
  }
  if (rate_hz > 0) {
    // A drive's rate: the estimators and the accelerometer samples every 1/rate (a whole number of
    // plant steps), the accelerometer's noise density that of the paper's reading (7.3 (m/s^2)^2
    // per 1 us draw: variance 7.3 * 1 us / h per sample, what an anti-aliased ADC sees).
    const double h = 1.0 / rate_hz;
    if (std::fabs(std::round(h / s.loop.step_s) * s.loop.step_s * rate_hz - 1) > 1e-9)
      throw std::invalid_argument("estimator comparison: rate " + name + " is not a whole number of 1 us plant steps");
    const double density = s.accelerometer.noise_variance_mps2sq * s.accelerometer.noise_period_s;
    s.loop.estimator_period_s = h;
    s.accelerometer.noise_period_s = h;
    s.accelerometer.noise_variance_mps2sq = density / h;
  }
  s.loop.duration_s = w.end_s + s.loop.estimator_period_s;  // its last sample is simulated
  // Edge times for rkse_edge and rkse_ct_edge: a timer capture at 1 us, no latency (nothing else
  // reads them; the data is the same bit for bit with the capture off).
  s.encoder.edge_capture = true;
  s.encoder.edge_resolution_s = kEdgeResolutionS;
  s.encoder.edge_latency_s = 0;
  // Each seed its own encoder alignment (where a reversal falls in its cell).
  s.encoder.offset_um = cfg.random_alignment ? alignment_offset_um(seed, s.encoder.resolution_um) : 0.0;
  return s;
}

ComparisonResult run_estimator_comparison(const ComparisonConfig& cfg_in) {
  ComparisonConfig cfg = cfg_in;
  const ComparisonConfig def = default_comparison_config();
  if (cfg.bandwidths_hz.empty()) cfg.bandwidths_hz = def.bandwidths_hz;
  if (cfg.pll_bandwidths_hz.empty()) cfg.pll_bandwidths_hz = def.pll_bandwidths_hz;
  if (cfg.diff_cutoffs_hz.empty()) cfg.diff_cutoffs_hz = def.diff_cutoffs_hz;
  if (cfg.kkf_noise_ratios.empty()) cfg.kkf_noise_ratios = def.kkf_noise_ratios;
  if (cfg.kkf_tv_noise_ratios.empty()) cfg.kkf_tv_noise_ratios = def.kkf_tv_noise_ratios;
  if (cfg.crossing_noise_ratios.empty()) cfg.crossing_noise_ratios = def.crossing_noise_ratios;
  if (cfg.scenarios.empty() || cfg.seeds < 1 || cfg.tuning_seeds < 1 || cfg.pf_seeds < 0 || cfg.pf_seeds > cfg.seeds)
    throw std::invalid_argument("estimator comparison: need scenarios, seeds >= 1, tuning_seeds >= 1 and 0 <= pf_seeds <= seeds");
  if (!(cfg.window.end_s > cfg.window.begin_s && cfg.window.begin_s >= 0 && std::isfinite(cfg.window.end_s)))
    throw std::invalid_argument("estimator comparison: the window must be finite with end > begin >= 0");
  if (!(cfg.pf_warm_up_s >= 0 && std::isfinite(cfg.pf_warm_up_s)))
    throw std::invalid_argument("estimator comparison: pf_warm_up_s must be finite and >= 0");
  if (cfg.pf_particles < 1) throw std::invalid_argument("estimator comparison: pf_particles must be >= 1");
  if (cfg.bayes_particles < 0 || cfg.bayes_particles > (std::int64_t{1} << 26))
    throw std::invalid_argument("estimator comparison: bayes_particles must be in [0, 2^26]");
  if (cfg.bayes_check_seeds < 1 || cfg.bayes_check_seeds > cfg.seeds)
    throw std::invalid_argument("estimator comparison: bayes_check_seeds must be in [1, seeds]");
  if (!(cfg.bayes_lag_s > 0 && std::isfinite(cfg.bayes_lag_s)))
    throw std::invalid_argument("estimator comparison: bayes_lag_s must be finite and > 0");

  const std::size_t n_sc = cfg.scenarios.size(), n_tune = static_cast<std::size_t>(cfg.tuning_seeds),
                    n_rep = static_cast<std::size_t>(cfg.seeds), n_pf_seed = static_cast<std::size_t>(cfg.pf_seeds);
  const bool pf_on = n_pf_seed > 0;
  std::vector<Bank> banks;
  for (const std::string& name : cfg.scenarios) banks.push_back(make_bank(cfg, comparison_scenario(cfg, name, cfg.first_seed)));

  // Jobs: the bayes checks at 4x particles and pf first (the longest), then bayes, then the banks
  // on the tuning seeds and on the report seeds. Seeds: tuning first_seed + k, report first_seed
  // + kReportSeedOffset + k (the pf's and bayes's are the report seeds').
  enum class JobKind { bank, pf, bayes };
  struct Job {
    std::size_t sc;
    std::uint64_t seed;
    JobKind kind;
    std::int64_t particles;
  };
  const bool bayes_on = cfg.bayes_particles > 0;
  const std::size_t n_check = static_cast<std::size_t>(cfg.bayes_check_seeds);
  const std::int64_t check_particles = kBayesCheckFactor * cfg.bayes_particles;
  std::vector<Job> jobs;
  auto report_seed_k = [&](std::size_t k) { return report_seed(cfg, static_cast<int>(k)); };
  // bayes on the scenarios of its model only: a drifting bias is outside it (no bias state; it
  // diverges there), so those scenarios have no bayes rows and no ratio_to_bayes.
  auto in_bayes_model = [&](std::size_t sc) { return !is_drift(split_rate(cfg.scenarios[sc]).first); };
  std::vector<std::size_t> check_at(n_sc, 0), bayes_at(n_sc, 0);  // each scenario's first job of the kind
  if (bayes_on)
    for (std::size_t sc = 0; sc < n_sc; ++sc) {
      check_at[sc] = jobs.size();
      if (in_bayes_model(sc))
        for (std::size_t k = 0; k < n_check; ++k) jobs.push_back({sc, report_seed_k(k), JobKind::bayes, check_particles});
    }
  const std::size_t first_pf = jobs.size();
  if (pf_on)
    for (std::size_t sc = 0; sc < n_sc; ++sc)
      for (std::size_t k = 0; k < n_pf_seed; ++k) jobs.push_back({sc, report_seed_k(k), JobKind::pf, cfg.pf_particles});
  if (bayes_on)
    for (std::size_t sc = 0; sc < n_sc; ++sc) {
      bayes_at[sc] = jobs.size();
      if (in_bayes_model(sc))
        for (std::size_t k = 0; k < n_rep; ++k) jobs.push_back({sc, report_seed_k(k), JobKind::bayes, cfg.bayes_particles});
    }
  const std::size_t first_bank = jobs.size();
  for (std::size_t sc = 0; sc < n_sc; ++sc) {
    for (std::size_t k = 0; k < n_tune; ++k) jobs.push_back({sc, cfg.first_seed + k, JobKind::bank, 0});
    for (std::size_t k = 0; k < n_rep; ++k) jobs.push_back({sc, report_seed_k(k), JobKind::bank, 0});
  }
  const std::vector<JobOut> out = run_jobs(jobs.size(), RunOptions{cfg.threads, cfg.quiet}, "estimator comparison", [&](std::size_t j) {
    const Job& job = jobs[j];
    const sim::Scenario s = comparison_scenario(cfg, cfg.scenarios[job.sc], job.seed);
    const common::TimeWindow w = scenario_window(cfg, cfg.scenarios[job.sc]);
    switch (job.kind) {
      case JobKind::pf: return run_pf_job(s, banks[job.sc], job.particles, w, cfg.pf_warm_up_s);
      case JobKind::bayes: return run_bayes_job(cfg, s, job.particles, w);
      case JobKind::bank: break;
    }
    return run_bank_job(s, banks[job.sc], w);
  });
  auto check_job = [&](std::size_t sc, std::size_t k) -> const JobOut& { return out[check_at[sc] + k]; };
  auto pf_job = [&](std::size_t sc, std::size_t k) -> const JobOut& { return out[first_pf + sc * n_pf_seed + k]; };
  auto bayes_job = [&](std::size_t sc, std::size_t k) -> const JobOut& { return out[bayes_at[sc] + k]; };
  auto bank_job = [&](std::size_t sc, std::size_t k, bool tuning) -> const JobOut& {
    return out[first_bank + sc * (n_tune + n_rep) + (tuning ? k : n_tune + k)];
  };

  ComparisonResult res;
  res.config = cfg;
  for (std::size_t sc = 0; sc < n_sc; ++sc) {
    const Bank& b = banks[sc];
    const sim::Scenario s0 = comparison_scenario(cfg, cfg.scenarios[sc], cfg.first_seed);
    ScenarioSummary sum;
    sum.name = cfg.scenarios[sc];
    double q_ms = 0;
    std::vector<const JobOut*> tune_jobs, rep_jobs;
    for (std::size_t k = 0; k < n_tune; ++k) tune_jobs.push_back(&bank_job(sc, k, true));
    for (std::size_t k = 0; k < n_rep; ++k) {
      rep_jobs.push_back(&bank_job(sc, k, false));
      q_ms += rep_jobs.back()->quantizer.ms_y;
      sum.quantizer_max_um = std::max(sum.quantizer_max_um, rep_jobs.back()->quantizer.max_y);
    }
    for (const JobOut* j : tune_jobs) sum.runs_ok = sum.runs_ok && j->ok;
    for (const JobOut* j : rep_jobs) {
      sum.max_speed_mps = std::max(sum.max_speed_mps, j->max_speed_mps);
      sum.runs_ok = sum.runs_ok && j->ok;
    }
    sum.quantizer_rms_um = std::sqrt(q_ms / static_cast<double>(n_rep));
    sum.max_counts_per_sample = sum.max_speed_mps * 1e6 /* um per m */ * s0.loop.estimator_period_s / s0.encoder.resolution_um;
    const common::TimeWindow win = scenario_window(cfg, sum.name);
    sum.description = {{"resolution_um", s0.encoder.resolution_um},
                       {"reference", s0.reference.kind == sim::ReferenceKind::point_to_point ? "point_to_point" : "sinusoid"},
                       {"amplitude_um", s0.reference.amplitude_um},
                       {"frequency_hz", s0.reference.frequency_hz},
                       {"target_um", s0.reference.target_um},
                       {"move_start_s", s0.reference.start_time_s},
                       {"duration_s", s0.loop.duration_s},
                       {"estimator_period_s", s0.loop.estimator_period_s},
                       {"window_s", {win.begin_s, win.end_s}},
                       {"reference_2", {{"amplitude_um", s0.reference.amplitude2_um}, {"frequency_hz", s0.reference.frequency2_hz}}},
                       {"reciprocate", s0.reference.reciprocate},
                       {"accel_noise_variance_mps2sq", s0.accelerometer.white_variance_mps2sq()},
                       {"accel_noise_period_s", s0.accelerometer.noise_period_s},
                       {"true_accel_noise_psd_m2ps3", b.q_true}};
    for (const sim::FaultParams& f : s0.faults)
      if (f.kind == sim::FaultKind::accel_bias_drift)
        sum.description["accel_bias_drift"] = {{"start_s", f.start_s}, {"rate_mps2_per_s", f.drift_mps2_per_s}};

    // Real-time estimators: best grid point per estimator name.
    for (const std::string& name : estimator_order()) {
      if (name == "pf" || is_bayes(name)) continue;
      std::vector<std::size_t> idx;
      for (std::size_t i = 0; i < b.cand.size(); ++i)
        if (b.cand[i].estimator == name) idx.push_back(i);
      if (idx.empty()) continue;
      // Chosen on the tuning seeds, reported on the report seeds.
      std::vector<ComparisonRow> pooled;
      for (std::size_t i : idx) {
        std::vector<const Stats*> ps;
        for (const JobOut* j : tune_jobs) ps.push_back(&j->est[i]);
        pooled.push_back(pool(ps));
      }
      // diff's position is y_q whatever the corner: choose the corner by the velocity RMS.
      const bool by_v = name == "diff";
      std::size_t best = 0;
      for (std::size_t k = 1; k < pooled.size(); ++k) {
        const double a = by_v ? pooled[k].rms_v_mps : pooled[k].rms_um, bb = by_v ? pooled[best].rms_v_mps : pooled[best].rms_um;
        if (a < bb) best = k;
      }
      std::vector<const Stats*> ps;
      for (const JobOut* j : rep_jobs) ps.push_back(&j->est[idx[best]]);
      ComparisonRow row = pool(ps);
      row.rms_um_tuning = pooled[best].rms_um;
      row.scenario = sum.name;
      row.estimator = name;
      row.tuning = b.cand[idx[best]].tuning;
      if (is_crossing(name)) {  // candidates run hold-major over the ratio grid: the edge is the ratio's
        const double ratio = row.tuning.value("ratio_to_true", 0.0);
        row.at_grid_edge = ratio == cfg.crossing_noise_ratios.front() || ratio == cfg.crossing_noise_ratios.back();
      } else {
        row.at_grid_edge = best == 0 || best + 1 == pooled.size();
      }
      res.rows.push_back(row);
    }
    // pf: one particle count, not chosen on the data it is reported on.
    if (pf_on) {
      std::vector<const Stats*> ps;
      for (std::size_t k = 0; k < n_pf_seed; ++k) ps.push_back(&pf_job(sc, k).est[0]);
      ComparisonRow row = pool(ps);
      row.rms_um_tuning = std::numeric_limits<double>::quiet_NaN();
      row.scenario = sum.name;
      row.estimator = "pf";
      row.tuning = {{"particles", cfg.pf_particles},
                    {"accel_noise_psd_m2ps3", b.q_true},
                    {"soft_fraction", 0.01},
                    {"resample_fraction", 0.5},
                    {"start_s", std::max(0.0, win.begin_s - cfg.pf_warm_up_s)},
                    {"started_from", "state of a steady-state kkf with the true noise model"},
                    {"seed", "noise seed + " + std::to_string(kPfSeedOffset)},
                    {"converged", "not shown: a particle filter at this count is an upper bound on the floor"}};
      row.at_grid_edge = false;
      res.rows.push_back(row);
    }
    // bayes (est 0) and bayes_smoother (est 1) on every report seed; converged when the RMS over
    // the check seeds moves by < 2 % at 4x particles. ratio_to_bayes of every row: over its seeds.
    if (bayes_on && in_bayes_model(sc)) {
      const estimators::BayesModel bm = bayes_model_of(s0);
      for (std::size_t e = 0; e < 2; ++e) {
        std::vector<const Stats*> ps, base, check;
        std::int64_t regen = 0;
        for (std::size_t k = 0; k < n_rep; ++k) {
          ps.push_back(&bayes_job(sc, k).est[e]);
          regen += bayes_job(sc, k).regenerations;
          sum.runs_ok = sum.runs_ok && bayes_job(sc, k).ok;
        }
        for (std::size_t k = 0; k < n_check; ++k) {
          base.push_back(&bayes_job(sc, k).est[e]);
          check.push_back(&check_job(sc, k).est[e]);
        }
        ComparisonRow row = pool(ps);
        const double rb = pool(base).rms_um, rc = pool(check).rms_um, change = (rb - rc) / rc;
        const bool converged = std::fabs(change) < kBayesConvergedChange;
        row.rms_um_tuning = std::numeric_limits<double>::quiet_NaN();
        row.scenario = sum.name;
        row.estimator = e == 0 ? "bayes" : "bayes_smoother";
        row.tuning = {{"particles", cfg.bayes_particles},
                      {"converged", converged},
                      {"check_particles", check_particles},
                      {"check_seeds", cfg.bayes_check_seeds},
                      {"rms_um_on_check_seeds", rb},
                      {"rms_um_at_check_particles", rc},
                      {"rms_change_at_check_particles", change},
                      {"regenerations_in_window", regen},
                      {"prior", "y(0) uniform in the cell of the first count, v(0) uniform in +-" +
                                    report::fmt_g(estimators::BayesConfig{}.prior_v_mps) + " m/s"},
                      {"model_newest_v_weight", bm.newest_v_weight},
                      {"model_newest_y_weight", bm.newest_y_weight},
                      {"seed", "noise seed + " + std::to_string(kBayesSeedOffset)}};
        if (e == 1) row.tuning["lag_s"] = cfg.bayes_lag_s;
        row.at_grid_edge = false;
        res.rows.push_back(row);
      }
      // The ratio over the same seeds: the bank rows and bayes over every report seed, pf over its own.
      std::vector<const Stats*> all, pf_seeds;
      for (std::size_t k = 0; k < n_rep; ++k) {
        all.push_back(&bayes_job(sc, k).est[0]);
        if (k < n_pf_seed) pf_seeds.push_back(&bayes_job(sc, k).est[0]);
      }
      const double floor_all = pool(all).rms_um, floor_pf = pf_seeds.empty() ? floor_all : pool(pf_seeds).rms_um;
      for (std::size_t i = 0; i < res.rows.size(); ++i) {
        ComparisonRow& row = res.rows[i];
        if (row.scenario != sum.name) continue;
        row.ratio_to_bayes = row.rms_um / (row.estimator == "pf" ? floor_pf : floor_all);
      }
    }
    res.scenarios.push_back(sum);
  }
  return res;
}

// Cost per sample, measured in one session on the merged tree (2026-12-15, 22:08 UTC, load 0.4 on
// 2 cores; docs/performance.md). ns/step: CPU time, double, Release -O3, `rkse_bench
// --benchmark_filter='BM_Step/<name>/double$' --benchmark_min_time=0.3`. Instructions/step:
// `scripts/callgrind-steps.sh build <names>` (the edge figures include ~3 instructions of the
// benchmark's age lookup). The *_balanced and *_boundary variants run the same step as their
// base (only the coefficients differ). pf: 5.0 / 49.8 / 513 us per step at N = 100 / 1000 / 10000
// (BM_Step/pf/double/N, 2026-12-13), linear in N, so N * 50 ns is used for other N.
StepCost step_cost(const std::string& estimator, std::int64_t pf_particles) {
  struct C {
    const char* name;
    double ns, ir;
  };
  static constexpr C kCosts[] = {{"sse_paper", 5.45, 49.8},     {"rkse_paper", 5.75, 62.6},
                                 {"rkse_paper_balanced", 5.75, 62.6}, {"sse", 6.27, 49.9},
                                 {"rkse", 5.65, 62.7},          {"rkse_boundary", 5.65, 62.7},
                                 {"rkse_balanced", 5.65, 62.7},
                                 {"rkse_ct", 5.65, 97.6},        {"rkse_edge", 3.85, 66.8},
                                 {"rkse_ct_edge", 5.33, 101.1},  {"rkse_bias", 6.11, 103.6},
                                 {"kkf", 6.30, 64.5},            {"kkf_tv", 17.0, 162.5},
                                 {"pll", 4.60, 31.5},            {"diff", 1.95, 19.0}};
  for (const C& c : kCosts)
    if (estimator == c.name) return {estimator, c.ns, c.ir};
  if (estimator == "pf") {
    const double n = static_cast<double>(pf_particles);
    const double ns = pf_particles == 100 ? 5.0e3 : pf_particles == 1000 ? 49.8e3 : pf_particles == 10000 ? 513e3 : 50.0 * n;
    return {estimator, ns, 0};
  }
  return {estimator, 0, 0};
}

json to_json(const ComparisonResult& r) {
  json rows = json::array();
  for (const ComparisonRow& row : r.rows) {
    const std::int64_t n = row.estimator == "pf" ? row.tuning.value("particles", std::int64_t{0}) : 0;
    const StepCost c = step_cost(row.estimator, n);
    json cost = {{"ns_per_step_double", c.ns_double}};
    if (c.instructions > 0) cost["instructions_per_step"] = c.instructions;
    if (is_bayes(row.estimator)) cost = {{"offline", "over the whole log, not per step (docs/performance.md)"}};
    json extra = json::object();
    if (is_bayes(row.estimator)) {
      extra["converged"] = row.tuning["converged"];
      extra["particles"] = row.tuning["particles"];
    }
    if (uses_edge_times(row.estimator)) extra["uses_edge_times"] = true;
    rows.push_back({{"scenario", row.scenario},
                    {"estimator", row.estimator},
                    {"rms_um", row.rms_um},
                    {"rms_um_tuning", report::num(row.rms_um_tuning)},
                    {"max_um", row.max_um},
                    {"rms_v_mps", row.rms_v_mps},
                    {"tuning", row.tuning},
                    {"tuning_at_grid_edge", row.at_grid_edge},
                    {"seeds", row.seeds},
                    {"rms_um_over_seeds", report::spread_json(row.rms_seeds)},
                    {"ratio_to_bayes", report::num(row.ratio_to_bayes)},
                    {"cost", cost}});
    rows.back().update(extra);
  }
  json sc = json::array();
  for (const ScenarioSummary& s : r.scenarios)
    sc.push_back({{"name", s.name},
                  {"quantizer_rms_um", s.quantizer_rms_um},
                  {"quantizer_max_um", s.quantizer_max_um},
                  {"max_speed_mps", s.max_speed_mps},
                  {"max_counts_per_sample", s.max_counts_per_sample},
                  {"simulation_ok", s.runs_ok},
                  {"setup", s.description}});
  const ComparisonConfig& c = r.config;
  const Reading rd = comparison_reading(c);
  return {{"rows", rows},
          {"scenarios", sc},
          {"window_s", {c.window.begin_s, c.window.end_s}},
          {"tuning_seeds", c.tuning_seeds},
          {"seeds", c.seeds},
          {"pf_seeds", c.pf_seeds},
          {"first_seed", c.first_seed},
          {"first_report_seed", c.first_seed + kReportSeedOffset},
          {"pf_particles", c.pf_particles},
          {"bayes_particles", c.bayes_particles},
          {"bayes_check_particles", kBayesCheckFactor * c.bayes_particles},
          {"bayes_check_seeds", c.bayes_check_seeds},
          {"bayes_smoother_lag_s", c.bayes_lag_s},
          {"ratio_to_bayes", "rms_um / bayes's rms_um on the same seeds of the scenario; rows with uses_edge_times read the "
                             "encoder's edge capture, information the bayes model does not have: not a floor comparison"},
          {"encoder_alignment", c.random_alignment ? "offset uniform in [0, Delta) per seed" : "none"},
          {"estimator_initial_state", "y_q(0), v = 0"},
          {"selection", "per estimator the grid point with the smallest RMS(e_y) pooled over the tuning seeds (diff: "
                        "smallest velocity RMS); rms_um etc. on the report seeds, rms_um_tuning on the tuning seeds"},
          {"reading", rd.name() + "; the estimators every " + report::fmt_g(rd.estimator_period_s * 1e6) +
                          " us with saturation resets every 50 us; <name>@<k>k: estimators and a_m samples at k kHz, the "
                          "same noise density (variance x noise period / h per sample), saturation resets every sample"}};
}

void write_comparison_markdown(const ComparisonResult& r, std::ostream& md) {
  const ComparisonConfig& c = r.config;
  const Reading rd = comparison_reading(c);
  md << "\n## Estimators on the same data\n\n"
     << "Every estimator on the same simulated runs, each at its own best tuning. Setup: the Section V.C stage in the "
     << "stored reading (" << rd.name() << ": estimators stepped every " << fmt_g(rd.estimator_period_s * 1e6)
     << " us, saturation resets every " << fmt_g(kPaperResetIntervalS * 1e6) << " us, a_m noise of variance "
     << fmt_g(c.base.accelerometer.white_variance_mps2sq()) << " (m/s^2)^2 per " << fmt_g(rd.noise_period_s * 1e6)
     << " us draw, PID at " << fmt_g(rd.pid_bandwidth_hz) << " Hz every " << fmt_g(rd.pid_period_s * 1e6)
     << " us on the true position). Unlike Table III, every estimator "
     << "starts at [y_q(0); 0] and the metrics are taken over the **steady-state window t in [" << c.window.begin_s << ", "
     << c.window.end_s << ") s**, after the start-up transient, so they say how good each estimator is in operation. "
     << "(The paper's Table III window, the first 0.1 s from a zero initial state, mostly measures convergence from a "
     << "wrong initial state: docs/reproduction.md, \"Transient and steady state\".)\n\n"
     << "Tuning: a log grid per estimator, the point with the smallest RMS(e_y) pooled over " << c.seeds
     << " noise seeds kept: sse / rkse and their variants f_n " << fmt_g(c.bandwidths_hz.front()) << "-" << fmt_g(c.bandwidths_hz.back())
     << " Hz (" << c.bandwidths_hz.size() << " points, zeta 0.707; the reset direction H is the paper's Lyapunov one, *_balanced = "
     << "`ResetDirection::balanced_lyapunov`); pll w/2pi " << fmt_g(c.pll_bandwidths_hz.front()) << "-"
     << fmt_g(c.pll_bandwidths_hz.back()) << " Hz (" << c.pll_bandwidths_hz.size() << " points); kkf assumed accelerometer "
     << "noise density " << fmt_g(c.kkf_noise_ratios.front()) << "-" << fmt_g(c.kkf_noise_ratios.back()) << " times the true one ("
     << c.kkf_noise_ratios.size() << " points; R = Delta^2/12; steady-state gain = kkf, time-varying = kkf_tv); diff: position "
     << "= y_q whatever the corner, so its low-pass corner (" << fmt_g(c.diff_cutoffs_hz.front()) << "-"
     << fmt_g(c.diff_cutoffs_hz.back()) << " Hz) is chosen by the velocity RMS. pf: the true noise model, not swept, "
     << "started " << fmt_g(c.pf_warm_up_s * 1e3) << " ms before the window from the state of a steady-state kkf with the "
     << "true noise model (the pf costs O(N) per 1 us sample; started cold at t = 0 like the others it does worse in the "
     << "window, e.g. 0.615 instead of 0.478 um at N = 1000 on table3_r50 seed 1: with so few particles its cloud does not "
     << "recover fully from the start-up within 0.1 s); " << c.pf_particles << " particles on " << c.pf_seeds
     << " of the report seeds (one count, not chosen on these data; not shown to be converged: an upper bound on the floor). "
     << "Tunings marked * lie on the edge of their grid.\n\n";
  if (c.bayes_particles > 0)
    md << "**The Bayesian reference** (docs/estimators.md, \"The Bayesian reference\"): bayes is a particle filter over the "
       << "whole log with the exact cell likelihood and the model of the accelerometer's noise and the controller's hold "
       << "(not tuned), " << c.bayes_particles << " particles on every report seed; bayes_smoother is its fixed-lag "
       << "smoother (lag " << fmt_g(c.bayes_lag_s * 1e3) << " ms), what post-processing of the log can reach. \"converged\": "
       << "rerun at " << kBayesCheckFactor * c.bayes_particles << " particles on the first " << c.bayes_check_seeds
       << " report seed(s), the RMS moves by less than " << fmt_g(kBayesConvergedChange * 100) << " %. ratio_to_bayes = RMS / "
       << "bayes RMS on the same seeds. Estimators marked " << kEdgeMark << " read the encoder's edge capture (the time of the "
       << "count change), information the bayes model does not have: their ratio is not a comparison with a floor.\n\n";
  md
     << "**Fair by construction:** each estimator's tuning is chosen on " << c.tuning_seeds << " tuning seeds (" << c.first_seed
     << ".." << c.first_seed + static_cast<std::uint64_t>(c.tuning_seeds) - 1 << ") and every figure below is measured on "
     << c.seeds << " other seeds (" << c.first_seed + kReportSeedOffset << ".."
     << c.first_seed + kReportSeedOffset + static_cast<std::uint64_t>(c.seeds) - 1 << "); every seed has its own noise and its own "
     << "encoder alignment (the encoder counts y + offset, offset uniform in the cell), so no estimator is favoured by "
     << "reversals that the scenarios' round numbers put at cell centres. The reading: " << comparison_reading(c).name()
     << " (docs/reproduction.md, \"The reading\").\n\n";

  // Summary: RMS(e_y) per scenario (rows) and estimator (columns).
  auto find_row = [&](const std::string& sc, const std::string& est) -> const ComparisonRow* {
    for (const ComparisonRow& x : r.rows)
      if (x.scenario == sc && x.estimator == est) return &x;
    return nullptr;
  };
  std::vector<std::string> cols;
  for (const std::string& name : estimator_order())
    for (const ComparisonRow& x : r.rows)
      if (x.estimator == name) {
        cols.push_back(name);
        break;
      }
  auto header = [](const std::string& name) { return uses_edge_times(name) ? name + " " + kEdgeMark : name; };
  auto offline = is_bayes;
  md << "### RMS(e_y) in um, every scenario\n\n"
     << "Scenario names: the paper's reading (estimators every 1 us), or `@<k>k`: estimators and accelerometer at k kHz "
     << "(the same noise density). \"cells/sample\" is the largest |v| h / Delta in the window: how many encoder cells "
     << "the stage moves between two estimator samples. sse, rkse: the current discrete form (predict with a_m, "
     << "correct with the newest count; docs/estimators.md); `*_paper`: the paper's form. Best of each row "
     << "in bold (the offline bayes rows aside).\n\n| scenario | cells/sample |";
  for (const std::string& c : cols) md << " " << header(c) << " |";
  md << " quantizer |\n|---|---:|";
  for (std::size_t i = 0; i < cols.size(); ++i) md << "---:|";
  md << "---:|\n";
  for (const ScenarioSummary& s : r.scenarios) {
    double best = 1e300;
    for (const std::string& c : cols)
      if (const ComparisonRow* x = find_row(s.name, c); x && !offline(c)) best = std::min(best, x->rms_um);
    md << "| " << s.name << " | " << fmt(s.max_counts_per_sample, 2) << " |";
    for (const std::string& c : cols) {
      const ComparisonRow* x = find_row(s.name, c);
      if (!x) {
        md << " |";
        continue;
      }
      const std::string v = fmt(x->rms_um, 3) + (x->at_grid_edge ? "*" : "");
      md << " " << (x->rms_um == best && !offline(c) ? "**" + v + "**" : v) << " |";
    }
    md << " " << fmt(s.quantizer_rms_um, 3) << " |\n";
  }
  if (c.bayes_particles > 0) {
    md << "\n### ratio_to_bayes: RMS(e_y) / bayes RMS(e_y), every scenario\n\n"
       << "bayes: its RMS in um, the particle count, and whether it converged (the RMS change at "
       << kBayesCheckFactor << "x particles). Below 1: better than the filter's floor under its prior (a deterministic "
       << "path, or " << kEdgeMark << ": the edge times; docs/estimators.md, \"The Bayesian reference\").\n\n"
       << "| scenario | bayes um | N | converged (change at " << kBayesCheckFactor << "x) |";
    for (const std::string& c : cols)
      if (c != "bayes") md << " " << header(c) << " |";
    md << "\n|---|---:|---:|---|";
    for (const std::string& c : cols)
      if (c != "bayes") md << "---:|";
    md << "\n";
    for (const ScenarioSummary& s : r.scenarios) {
      const ComparisonRow* b = find_row(s.name, "bayes");
      if (!b) continue;
      md << "| " << s.name << " | " << fmt(b->rms_um, 3) << " | " << b->tuning.value("particles", std::int64_t{0}) << " | "
         << (b->tuning.value("converged", false) ? "yes" : "**no**")
         << " ("
         << fmt(100 * b->tuning.value("rms_change_at_check_particles", 0.0), 1) << " %) |";
      for (const std::string& c : cols) {
        if (c == "bayes") continue;
        const ComparisonRow* x = find_row(s.name, c);
        md << " " << (x ? fmt(x->ratio_to_bayes, 2) : std::string()) << " |";
      }
      md << "\n";
    }
  }
  md << "\n![RMS against speed](fig_rates.png)\n\n*RMS(e_y) / Delta against |v| h / Delta, the encoder cells moved per "
     << "estimator sample, over every scenario above, one point per scenario, rate and "
     << "estimator (scenarios that never move a cell per sample are drawn at 0.001; data: rates.csv).*\n";
  md << "\nCost per step (double): ";
  std::vector<std::string> real_time;
  for (const std::string& c : cols)
    if (!offline(c)) real_time.push_back(c);
  for (const std::string& c : real_time) {
    std::int64_t pf_n = 0;
    if (c == "pf")
      for (const ComparisonRow& x : r.rows)
        if (x.estimator == "pf") pf_n = std::max(pf_n, x.tuning.value("particles", std::int64_t{0}));
    const StepCost cost = step_cost(c, pf_n);
    md << c << " " << (c == "pf" ? fmt(cost.ns_double / 1e3, 1) + " us at N = " + std::to_string(pf_n) : fmt(cost.ns_double, 1) + " ns");
    if (cost.instructions > 0) md << " / " << fmt(cost.instructions, 1) << " instructions";
    md << (c == real_time.back() ? ".\n\n" : "; ");
  }
  md << "Cost per sample: ns/step is the CPU time of `BM_Step/<estimator>/double` (`rkse_bench "
     << "--benchmark_filter=BM_Step --benchmark_min_time=0.3`, one session, 2 cores at load 0.4; docs/performance.md), "
     << "instructions/step from callgrind, `scripts/callgrind-steps.sh build <names>` (RKSE / SSE = 1.26 in the paper "
     << "form; rkse_ct / rkse = 1.56). Variants with other coefficients (*_balanced, *_boundary) run their "
     << "base's step. pf: BM_Step/pf/double/N is 5.0 / 49.8 / 513 us at N = 100 / 1000 / 10000, linear in N; other N "
     << "are scaled at 50 ns per particle.\n";

  for (const ScenarioSummary& s : r.scenarios) {
    if (s.name.find('@') != std::string::npos) continue;  // real rates: the table above and estimators.json
    md << "\n### " << s.name << "\n\n" << "Delta = " << fmt_g(s.description.value("resolution_um", 0.0)) << " um; ";
    if (s.description.value("reference", std::string()) == "point_to_point")
      md << "2 mm S-curve move (|v| <= 0.1 m/s, |a| <= 1 m/s^2, |jerk| <= 100 m/s^3) from t = "
         << fmt_g(s.description.value("move_start_s", 0.0)) << " s";
    else
      md << "y_r = " << fmt_g(s.description.value("amplitude_um", 0.0)) << " sin(2 pi 10 t) um";
    if (s.description.contains("accel_bias_drift"))
      md << "; the accelerometer's bias drifts at " << fmt_g(s.description["accel_bias_drift"].value("rate_mps2_per_s", 0.0))
         << " m/s^2 per s from t = " << fmt_g(s.description["accel_bias_drift"].value("start_s", 0.0))
         << " s (outside bayes's model, which has no bias state: no bayes rows, no ratio_to_bayes)";
    md << "; quantizer RMS " << fmt(s.quantizer_rms_um, 3) << " um, max " << fmt(s.quantizer_max_um, 2) << " um"
       << (s.runs_ok ? "" : "; **a simulation failed**") << ".\n\n"
       << "| estimator | RMS(e_y) um | ratio_to_bayes | max abs(e_y) um | RMS(e_v) mm/s | tuning | ns/step (double) | instructions/step |\n"
       << "|---|---:|---:|---:|---:|---|---:|---:|\n";
    for (const ComparisonRow& row : r.rows) {
      if (row.scenario != s.name) continue;
      std::string tuning;
      const json& t = row.tuning;
      if (is_kinematic(row.estimator))
        tuning = "f_n " + fmt_g(t.value("bandwidth_hz", 0.0)) + " Hz";
      else if (is_crossing(row.estimator))
        tuning = "q_a " + fmt_g(t.value("accel_noise_psd_m2ps3", 0.0)) + " m^2/s^3 (" + fmt_g(t.value("ratio_to_true", 0.0)) +
                 " x true), input " + t.value("input_hold", std::string());
      else if (row.estimator == "kkf" || row.estimator == "kkf_tv")
        tuning = "q_a " + fmt_g(t.value("accel_noise_psd_m2ps3", 0.0)) + " m^2/s^3 (" + fmt_g(t.value("ratio_to_true", 0.0)) +
                 " x true)";
      else if (row.estimator == "pll")
        tuning = "w/2pi " + fmt_g(t.value("bandwidth_hz", 0.0)) + " Hz (-3 dB " + fmt_g(t.value("minus3db_hz", 0.0)) + " Hz)";
      else if (row.estimator == "diff")
        tuning = "f_c " + fmt_g(t.value("cutoff_hz", 0.0)) + " Hz";
      else if (row.estimator == "pf") {
        tuning = "N = " + std::to_string(t.value("particles", std::int64_t{0})) + " (not swept)";
      } else if (offline(row.estimator)) {
        tuning = "N = " + std::to_string(t.value("particles", std::int64_t{0})) +
                 (t.value("converged", false) ? ", converged" : ", **not converged**") + " (" +
                 fmt(100 * t.value("rms_change_at_check_particles", 0.0), 1) + " % at " + std::to_string(t.value("check_particles", std::int64_t{0})) + ")";
        if (t.contains("lag_s")) tuning += ", lag " + fmt_g(t.value("lag_s", 0.0) * 1e3) + " ms";
      }
      if (row.at_grid_edge) tuning += " *";
      const std::int64_t n = row.estimator == "pf" ? t.value("particles", std::int64_t{0}) : 0;
      const StepCost cost = step_cost(row.estimator, n);
      md << "| " << header(row.estimator) << " | " << fmt(row.rms_um, 3) << " (" << fmt(row.rms_seeds.min, 3) << "-"
         << fmt(row.rms_seeds.max, 3) << ") | " << (std::isfinite(row.ratio_to_bayes) ? fmt(row.ratio_to_bayes, 2) : std::string())
         << " | " << fmt(row.max_um, 2) << " | " << fmt(row.rms_v_mps * 1e3, 3) << " | " << tuning
         << " | " << (row.estimator == "pf" ? fmt(cost.ns_double / 1e3, 1) + " us" : offline(row.estimator) ? std::string("offline") : fmt(cost.ns_double, 1)) << " | "
         << (cost.instructions > 0 ? fmt(cost.instructions, 1) : std::string("")) << " |\n";
    }
  }
}

void write_comparison_outputs(const ComparisonResult& r, const std::string& dir, std::ostream& md) {
  io::AtomicFile f((std::filesystem::path(dir) / "estimators.json").string());
  f.stream() << to_json(r).dump(2) << "\n";
  f.commit();
  // rates.csv (the figure fig_rates.png of scripts/plot_reproduction.py): per scenario the cells
  // moved per sample, Delta and the RMS of the estimators compared there (not the bias-drift
  // scenarios: the figure is about speed, and bayes there is outside its model).
  {
    const std::vector<std::string> est{"sse_paper", "sse",     "rkse_paper",   "rkse",
                                        "rkse_edge", "rkse_ct", "rkse_ct_edge", "kkf", "bayes"};
    io::AtomicFile c((std::filesystem::path(dir) / "rates.csv").string());
    c.stream() << "scenario,cells_per_sample,resolution_um";
    for (const std::string& e : est) c.stream() << "," << e << "_rms_um";
    c.stream() << ",quantizer_rms_um\n";
    std::string line;
    for (const ScenarioSummary& s : r.scenarios) {
      if (is_drift(split_rate(s.name).first)) continue;
      line = s.name + ",";
      io::append_double(line, s.max_counts_per_sample);
      line += ",";
      io::append_double(line, s.description.value("resolution_um", 0.0));
      for (const std::string& e : est) {
        line += ",";
        for (const ComparisonRow& x : r.rows)
          if (x.scenario == s.name && x.estimator == e) io::append_double(line, x.rms_um);
      }
      line += ",";
      io::append_double(line, s.quantizer_rms_um);
      c.stream() << line << "\n";
    }
    c.commit();
  }
  // estimators.csv: every row (scenario, estimator) with its ratio to bayes; converged for the
  // bayes rows, empty elsewhere; uses_edge_times 1 where the ratio is not a floor comparison.
  {
    io::AtomicFile c((std::filesystem::path(dir) / "estimators.csv").string());
    c.stream() << "scenario,estimator,rms_um,rms_um_tuning,max_um,rms_v_mps,seeds,ratio_to_bayes,uses_edge_times,particles,converged\n";
    std::string line;
    for (const ComparisonRow& x : r.rows) {
      line = x.scenario + "," + x.estimator;
      for (double v : {x.rms_um, x.rms_um_tuning, x.max_um, x.rms_v_mps}) {
        line += ",";
        io::append_double(line, v);
      }
      line += "," + std::to_string(x.seeds) + ",";
      io::append_double(line, x.ratio_to_bayes);
      line += uses_edge_times(x.estimator) ? ",1," : ",0,";
      if (x.tuning.contains("particles")) line += std::to_string(x.tuning.value("particles", std::int64_t{0}));
      line += ",";
      if (is_bayes(x.estimator)) line += x.tuning.value("converged", false) ? "1" : "0";
      c.stream() << line << "\n";
    }
    c.commit();
  }
  write_comparison_markdown(r, md);
}

}  // namespace rkse::studies
