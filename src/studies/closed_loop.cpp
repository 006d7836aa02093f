#include "rkse/studies/closed_loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "rkse/design/kinematic.hpp"
#include "rkse/servo.hpp"
#include "rkse/sim/output.hpp"
#include "rkse/common/random.hpp"
#include "rkse/sim/simulator.hpp"
#include "rkse/studies/estimation_study.hpp"

namespace rkse::studies {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kTauPaper = 0.0016;                      // Section VII: tau of eq. (51)

// One run's metrics (the project's one metric, common::ErrorAccumulator); pooled by pool_runs.
struct Raw {
  common::ErrorStats et, u, du;
  std::int64_t clamped = 0;
  bool ok = true;
};

Indices pool_runs(const std::vector<Raw>& runs) {
  Indices x;
  std::vector<common::ErrorStats> et, u, du;
  for (const Raw& r : runs) {
    et.push_back(r.et);
    u.push_back(r.u);
    du.push_back(r.du);
    x.u_limited_samples += r.clamped;
    x.ok = x.ok && r.ok;
  }
  x.et = pool_stats(et);
  x.u = pool_stats(u);
  x.du = pool_stats(du);
  x.seeds = static_cast<int>(runs.size());
  return x;
}

// The search's objective: RMS(e_t), +inf for a run that failed (unstable loop, travel limit).
double objective(const Indices& x) { return x.ok && std::isfinite(x.rms_et_um()) ? x.rms_et_um() : kInf; }

double bw_max_b(const ClosedLoopConfig& cfg, const Problem& p) {
  return cfg.bw_max_hz_b > 0 ? cfg.bw_max_hz_b : 0.5 / (cfg.step_s / p.variant.estimator_ratio) * 0.999;
}

Raw run_one(const ClosedLoopConfig& cfg, const Problem& p, double bandwidth_hz, std::uint64_t seed, std::vector<TracePoint>* trace) {
  const sim::Scenario s = closed_loop_scenario(cfg, p, seed);
  const design::ServoDesign d = design::design_servo(closed_loop_servo_spec(cfg, p, bandwidth_hz, seed));
  Servo<double> servo(d.coeffs);
  if (!servo.valid()) throw std::runtime_error("closed loop: servo coefficients refused at f_n = " + std::to_string(bandwidth_hz));
  const sim::Simulator simulator(s);
  const std::int64_t n_ctl = simulator.controller_steps();
  const std::int64_t k0 = std::llround(cfg.settle_s / cfg.step_s);
  const std::int64_t k1 = k0 + cfg.samples;
  const double offset = s.encoder.offset_um;
  Raw raw;
  common::ErrorAccumulator acc_et, acc_u, acc_du;
  double u_prev = 0;
  bool have_prev = false;
  if (trace) trace->clear();
  // The estimator ticks between controller ticks; on a controller tick servo.step() runs the
  // estimator itself (the simulator calls the estimator callback first on the same tick).
  const auto on_est = [&](const sim::Sample& smp) {
    if (!smp.controller_tick) servo.estimator_step(smp.count, smp.a_m_mps2);
  };
  const auto on_ctl = [&](const sim::Sample& smp) {
    const Status st = servo.step(smp.count, smp.a_m_mps2, smp.ref.y_um);
    const double u = servo.u();
    const std::int64_t kc = smp.step / n_ctl;
    if (kc >= k0 && kc < k1) {
      const double y = smp.y_um - offset;  // the true position in the reference's frame
      const double e_t = smp.ref.y_um - y;  // eq. (40)
      acc_et.add(smp.t_s, e_t);
      acc_u.add(smp.t_s, u);
      if (have_prev) acc_du.add(smp.t_s, u - u_prev);
      u_prev = u;
      have_prev = true;
      if (has(st, Status::output_clamped)) ++raw.clamped;
      if (trace) trace->push_back({smp.t_s, smp.ref.y_um, y, e_t, u, servo.u_d()});
    }
    return u;
  };
  const sim::RunResult run = simulator.run(on_est, on_ctl);
  raw.et = acc_et.stats();
  raw.u = acc_u.stats();
  raw.du = acc_du.stats();
  raw.ok = run.ok() && raw.et.count == static_cast<std::size_t>(cfg.samples) && raw.et.nonfinite == 0 && raw.u.nonfinite == 0 &&
           std::isfinite(raw.et.rms) && std::isfinite(raw.u.rms);
  return raw;
}

Indices evaluate(const ClosedLoopConfig& cfg, const Problem& p, double bw) {
  std::vector<Raw> runs;
  for (int k = 0; k < cfg.seeds; ++k) runs.push_back(run_one(cfg, p, bw, cfg.first_seed + static_cast<std::uint64_t>(k), nullptr));
  return pool_runs(runs);
}

// Golden-section search on log f_n in [lo, hi]; updates t.
void refine(const ClosedLoopConfig& cfg, Tuned& t, double lo, double hi) {
  const double phi = (std::sqrt(5.0) - 1) / 2;
  double a = std::log(lo), b = std::log(hi);
  auto f = [&](double x) {
    const double bw = std::exp(x);
    const Indices idx = evaluate(cfg, t.problem, bw);
    t.evaluated.emplace_back(bw, idx.rms_et_um());
    if (objective(idx) < objective(t.best)) {
      t.best = idx;
      t.bandwidth_hz = bw;
    }
    return objective(idx);
  };
  if (cfg.refine_iterations < 2) return;
  double c = b - phi * (b - a), d = a + phi * (b - a);
  double fc = f(c), fd = f(d);
  for (int i = 2; i < cfg.refine_iterations; ++i) {
    if (fc <= fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - phi * (b - a);
      fc = f(c);
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + phi * (b - a);
      fd = f(d);
    }
  }
}

}  // namespace

double encoder_offset_um(const ClosedLoopConfig& cfg, double resolution_um, std::uint64_t seed) {
  return cfg.random_alignment ? alignment_offset_um(seed, resolution_um) : 0.0;
}

sim::Scenario closed_loop_scenario(const ClosedLoopConfig& cfg, const Problem& p, std::uint64_t seed) {
  if (!(cfg.step_s > 0) || p.variant.estimator_ratio < 1 || cfg.samples < 2 || !(cfg.settle_s >= 0))
    throw std::invalid_argument("closed loop: step_s > 0, estimator_ratio >= 1, samples >= 2 and settle_s >= 0 required");
  sim::Scenario s = cfg.base;
  s.name = "closed_loop";
  s.seed = seed;
  s.plant.payload_kg = p.payload_kg;  // Delta_m = m / (M + m)
  s.friction.enabled = s.friction.enabled && p.variant.friction;
  s.plant.initial_position_um = 0;
  s.plant.initial_velocity_mps = 0;
  s.encoder.resolution_um = p.resolution_um;
  s.encoder.offset_um = encoder_offset_um(cfg, p.resolution_um, seed);  // the grid against the motion
  s.reference.kind = sim::ReferenceKind::sinusoid;  // eq. (35)
  s.reference.amplitude_um = p.r_um;
  s.reference.offset_um = 0;
  s.reference.phase_rad = 0;
  s.reference.amplitude2_um = 0;
  s.loop.controller_period_s = cfg.step_s;
  s.loop.estimator_period_s = cfg.step_s / p.variant.estimator_ratio;
  // The plant step: at most plant_step_s, a whole fraction of the estimator period.
  s.loop.step_s = s.loop.estimator_period_s / std::ceil(s.loop.estimator_period_s / cfg.plant_step_s * (1 - 1e-9));
  s.loop.duration_s = cfg.settle_s + cfg.samples * cfg.step_s;
  s.controller.kind = sim::ControllerKind::none;  // the servo is the controller callback
  sim::AccelerometerParams& a = s.accelerometer;
  a.filter_order = p.variant.accel_filter_order;
  a.bandwidth_hz = p.variant.accel_bandwidth_hz;
  a.noise_through_filter = false;
  a.colored_psd_mps2sq_per_hz = 0;
  // The reading's noise (variance per draw of cfg.noise_period_s, the scenario's variance) as a density.
  const double density = 2 * cfg.base.accelerometer.white_variance_mps2sq() * cfg.noise_period_s * p.variant.noise_scale;
  if (p.variant.noise == AccelNoiseModel::density) {
    a.noise_form = sim::NoiseForm::psd;
    a.noise_psd_mps2sq_per_hz = density;
    a.noise_period_s = s.loop.estimator_period_s;  // one independent draw per estimator sample
  } else {
    // The raw draws sampled as they are: each estimator sample gets one draw of the reading's
    // variance (drawn every plant step: the samples see independent draws either way).
    a.noise_form = sim::NoiseForm::variance_per_sample;
    a.noise_period_s = s.loop.step_s;
    a.noise_variance_mps2sq = cfg.base.accelerometer.white_variance_mps2sq() * p.variant.noise_scale;
  }
  return s;
}

design::ServoSpec closed_loop_servo_spec(const ClosedLoopConfig& cfg, const Problem& p, double bandwidth_hz, std::uint64_t seed) {
  design::ServoSpec sp;
  sp.experiment = p.exp;
  sp.plant.kf_n_per_v = cfg.base.plant.force_constant_n_per_v;  // nominal: the payload is not known
  sp.plant.mass_kg = cfg.base.plant.mass_kg;
  sp.step_s = cfg.step_s;
  sp.estimator_ratio = p.variant.estimator_ratio;
  sp.encoder_offset_um = encoder_offset_um(cfg, p.resolution_um, seed);  // known from homing
  sp.u_limit_v = cfg.base.plant.amplifier_limit_v;  // at the amplifier's limit
  sp.estimator.bandwidth_hz = bandwidth_hz;           // eq. (33)
  sp.estimator.zeta = cfg.base.estimator.zeta;
  sp.estimator.resolution_um = p.resolution_um;
  sp.estimator.reset_interval_s = 0;                  // saturation reset every estimator sample
  sp.estimator.form = p.variant.form.value_or(cfg.base.estimator.form);  // the scenario's ([estimator] discrete_form)
  sp.estimator.transition = p.variant.form ? std::nullopt : cfg.base.estimator.transition;  // an override: its default
  sp.accel_dob.bandwidth_hz = cfg.accel_dob_bandwidth_hz;
  sp.position_dob.tau_s = p.variant.position_dob_tau_s;  // eq. (51)
  sp.imp.w0_rad_s = sim::kTwoPi * cfg.base.reference.frequency_hz;
  return sp;
}

Indices simulate_closed_loop(const ClosedLoopConfig& cfg, const Problem& p, double bandwidth_hz, std::uint64_t seed,
                             std::vector<TracePoint>* trace) {
  return pool_runs({run_one(cfg, p, bandwidth_hz, seed, trace)});
}

namespace {
bool same_problem(const Problem& a, const Problem& b) {
  const LoopVariant &x = a.variant, &y = b.variant;
  return a.exp == b.exp && a.r_um == b.r_um && a.payload_kg == b.payload_kg && a.resolution_um == b.resolution_um &&
         x.estimator_ratio == y.estimator_ratio && x.noise == y.noise && x.accel_filter_order == y.accel_filter_order &&
         x.accel_bandwidth_hz == y.accel_bandwidth_hz && x.noise_scale == y.noise_scale &&
         x.position_dob_tau_s == y.position_dob_tau_s && x.friction == y.friction && x.form == y.form;
}
std::vector<Tuned> tune_distinct(const ClosedLoopConfig& cfg, const std::vector<Problem>& problems);
}  // namespace

// Problems that run the same loop (the resolution scans share levels) are tuned once.
std::vector<Tuned> tune(const ClosedLoopConfig& cfg, const std::vector<Problem>& problems) {
  std::vector<Problem> distinct;
  std::vector<std::size_t> which;
  for (const Problem& p : problems) {
    std::size_t k = 0;
    while (k < distinct.size() && !same_problem(distinct[k], p)) ++k;
    if (k == distinct.size()) distinct.push_back(p);
    which.push_back(k);
  }
  const std::vector<Tuned> t = tune_distinct(cfg, distinct);
  std::vector<Tuned> out;
  for (std::size_t i = 0; i < problems.size(); ++i) {
    out.push_back(t[which[i]]);
    out.back().problem = problems[i];  // its own name
  }
  return out;
}

namespace {
std::vector<Tuned> tune_distinct(const ClosedLoopConfig& cfg, const std::vector<Problem>& problems) {
  if (cfg.seeds < 1 || !(cfg.bw_min_hz_a > 0 && cfg.bw_min_hz_b > 0 && cfg.bw_max_hz_a > cfg.bw_min_hz_a))
    throw std::invalid_argument("closed loop: seeds >= 1 and 0 < bw_min_hz_a < bw_max_hz_a, bw_min_hz_b > 0 required");
  std::vector<std::vector<double>> grids;
  for (const Problem& p : problems)
    grids.push_back(p.exp == design::Experiment::a ? log_grid(cfg.bw_min_hz_a, cfg.bw_max_hz_a, cfg.grid_per_decade)
                                                   : log_grid(cfg.bw_min_hz_b, bw_max_b(cfg, p), cfg.grid_per_decade));
  const std::size_t np = problems.size(), ns = static_cast<std::size_t>(cfg.seeds);
  // Jobs (problem, grid point, seed) in a fixed order.
  struct Job {
    std::size_t pi, gi, si;
  };
  std::vector<Job> jobs;
  for (std::size_t pi = 0; pi < np; ++pi)
    for (std::size_t gi = 0; gi < grids[pi].size(); ++gi)
      for (std::size_t si = 0; si < ns; ++si) jobs.push_back({pi, gi, si});
  const std::vector<Raw> raws = run_jobs(jobs.size(), cfg.run, "closed loop: grid", [&](std::size_t j) {
    const Job& jb = jobs[j];
    return run_one(cfg, problems[jb.pi], grids[jb.pi][jb.gi], cfg.first_seed + jb.si, nullptr);
  });
  std::vector<Tuned> out(np);
  std::vector<std::size_t> best_gi(np, 0);
  std::size_t j = 0;
  for (std::size_t pi = 0; pi < np; ++pi) {
    Tuned& t = out[pi];
    t.problem = problems[pi];
    for (std::size_t gi = 0; gi < grids[pi].size(); ++gi, j += ns) {
      const auto first = raws.begin() + static_cast<std::ptrdiff_t>(j);
      const Indices idx = pool_runs(std::vector<Raw>(first, first + static_cast<std::ptrdiff_t>(ns)));
      t.evaluated.emplace_back(grids[pi][gi], idx.rms_et_um());
      if (gi == 0 || objective(idx) < objective(t.best)) {
        t.best = idx;
        t.bandwidth_hz = grids[pi][gi];
        best_gi[pi] = gi;
      }
    }
  }
  const std::vector<Tuned> refined = run_jobs(np, cfg.run, "closed loop: refine", [&](std::size_t pi) {
    Tuned t = out[pi];
    if (!std::isfinite(objective(t.best))) return t;  // nothing stable on the grid
    const std::vector<double>& grid = grids[pi];
    const std::size_t gi = best_gi[pi], ng = grid.size();
    refine(cfg, t, grid[gi > 0 ? gi - 1 : 0], grid[gi + 1 < ng ? gi + 1 : ng - 1]);
    return t;
  });
  return refined;
}
}  // namespace

namespace {

Problem exp_b_at(const ClosedLoopConfig& cfg, double delta_um, double tau_s) {
  Problem p{design::Experiment::b, cfg.resolution_r_um, 0.0, delta_um, cfg.variant};
  p.variant.position_dob_tau_s = tau_s;
  return p;
}

// The taus a scan tries at one Delta.
std::vector<double> taus_for(const ClosedLoopConfig& cfg, TauRule rule, double delta_um, double delta0_um) {
  switch (rule) {
    case TauRule::fixed: return {kTauPaper};
    case TauRule::sqrt_rule: return {kTauPaper * std::sqrt(delta_um / delta0_um)};
    case TauRule::chatter_capped: return cfg.tau_choices_s;
  }
  return {};
}

// The largest Delta at which Exp B's RMS(e_t) meets the target, interpolated in log-log between
// the scan's neighbours (levels coarse to fine).
void solve_crossing(ResolutionEquivalence& eq) {
  eq.reached = false;
  eq.exp_b_resolution_um = eq.ratio = kNaN;
  const auto rms = [](const Level& l) { return l.within_cap ? l.best.best.rms_et_um() : kInf; };
  for (std::size_t i = 0; i < eq.levels.size(); ++i) {
    const Level& l = eq.levels[i];
    if (!(rms(l) <= eq.target_rms_et_um)) continue;
    eq.reached = true;
    if (i == 0) {  // already at the coarsest Delta: the ratio is below Delta0 / that
      eq.exp_b_resolution_um = l.resolution_um;
      eq.bound_um = l.resolution_um;
    } else {
      const Level& c = eq.levels[i - 1];  // coarser, misses
      const double r0 = rms(c), r1 = rms(l);
      double d = l.resolution_um;
      if (std::isfinite(r0) && r0 > r1) {
        const double w = (std::log(r0) - std::log(eq.target_rms_et_um)) / (std::log(r0) - std::log(r1));
        d = std::exp(std::log(c.resolution_um) + w * (std::log(l.resolution_um) - std::log(c.resolution_um)));
      }
      eq.exp_b_resolution_um = d;
    }
    eq.ratio = eq.exp_a_resolution_um / eq.exp_b_resolution_um;
    return;
  }
  eq.bound_um = eq.levels.empty() ? kNaN : eq.levels.back().resolution_um;
}

}  // namespace

ClosedLoopResult run_closed_loop_study(const ClosedLoopConfig& cfg) {
  const auto t0 = std::chrono::steady_clock::now();
  if (cfg.r_um.empty() || cfg.payloads_kg.empty()) throw std::invalid_argument("closed loop: empty amplitude or payload list");
  ClosedLoopResult res;
  res.cfg = cfg;
  const double d0 = cfg.base.encoder.resolution_um;
  std::vector<Problem> problems;
  for (double r : cfg.r_um)
    for (double m : cfg.payloads_kg)
      for (design::Experiment e : {design::Experiment::a, design::Experiment::b}) problems.push_back({e, r, m, d0, cfg.variant});
  const std::size_t n_main = problems.size();
  // The resolution scans: every (rule, Delta, tau) an Exp B problem; Exp A at Delta0 is in the main table.
  const TauRule rules[] = {TauRule::fixed, TauRule::chatter_capped, TauRule::sqrt_rule};
  struct ScanProblem {
    std::size_t rule, level, problem;
  };
  std::vector<ScanProblem> scan;
  if (cfg.resolution_equivalence) {
    if (std::find(cfg.resolution_scan_um.begin(), cfg.resolution_scan_um.end(), d0) == cfg.resolution_scan_um.end())
      throw std::invalid_argument("closed loop: resolution_scan_um must contain the encoder's resolution");
    for (std::size_t ri = 0; ri < 3; ++ri)
      for (std::size_t li = 0; li < cfg.resolution_scan_um.size(); ++li)
        for (double tau : taus_for(cfg, rules[ri], cfg.resolution_scan_um[li], d0)) {
          scan.push_back({ri, li, problems.size()});
          problems.push_back(exp_b_at(cfg, cfg.resolution_scan_um[li], tau));
        }
  }
  const std::size_t n_eq_end = problems.size();
  if (cfg.sensitivity) {
    const double r = cfg.r_um.front();
    auto variant = [&](const std::string& name) {
      LoopVariant v = cfg.variant;
      v.name = name;
      return v;
    };
    LoopVariant v50 = variant("estimator at T_s/4 = 50 us (N = 4)");
    v50.estimator_ratio = 4;
    LoopVariant raw = variant("raw noise draws sampled (aliased: the draw's variance per sample)");
    raw.noise = AccelNoiseModel::raw_draws;
    LoopVariant quiet = variant("accelerometer noise density / 10");
    quiet.noise_scale = 0.1;
    LoopVariant silent = variant("no accelerometer noise");
    silent.noise_scale = 0;
    LoopVariant lp1 = variant("sensor DC-100 Hz, first order");
    lp1.accel_filter_order = 1;
    LoopVariant lp2 = variant("sensor DC-100 Hz, second-order Butterworth");
    lp2.accel_filter_order = 2;
    LoopVariant nofric = variant("no friction");
    nofric.friction = false;
    problems.push_back({design::Experiment::a, r, 0.0, d0, v50});
    problems.push_back({design::Experiment::b, r, 0.0, d0, v50});
    for (const LoopVariant& v : {raw, quiet, silent, lp1, lp2}) problems.push_back({design::Experiment::a, r, 0.0, d0, v});
    problems.push_back({design::Experiment::a, r, 0.0, d0, nofric});
    problems.push_back({design::Experiment::b, r, 0.0, d0, nofric});
  }
  const std::size_t n_sens_end = problems.size();
  for (double r : cfg.form_r_um)
    for (DiscreteForm f : {DiscreteForm::paper, DiscreteForm::current}) {
      LoopVariant v = cfg.variant;
      v.form = f;
      v.name = std::string(design::form_name(f)) + " form";
      problems.push_back({design::Experiment::a, r, 0.0, d0, v});
    }
  const std::vector<Tuned> all = tune(cfg, problems);
  res.rows.assign(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(n_main));
  res.sensitivity.assign(all.begin() + static_cast<std::ptrdiff_t>(n_eq_end), all.begin() + static_cast<std::ptrdiff_t>(n_sens_end));
  res.forms.assign(all.begin() + static_cast<std::ptrdiff_t>(n_sens_end), all.end());
  auto find = [&](double r, double m, design::Experiment e) -> const Tuned* {
    for (const Tuned& t : res.rows)
      if (t.problem.r_um == r && t.problem.payload_kg == m && t.problem.exp == e) return &t;
    return nullptr;
  };

  // Fig. 10 traces at the first r, no payload, first seed, at the tuned bandwidths.
  const Tuned* ta = find(cfg.r_um.front(), 0, design::Experiment::a);
  const Tuned* tb = find(cfg.r_um.front(), 0, design::Experiment::b);
  if (ta && tb) {
    run_one(cfg, ta->problem, ta->bandwidth_hz, cfg.first_seed, &res.trace_a);
    run_one(cfg, tb->problem, tb->bandwidth_hz, cfg.first_seed, &res.trace_b);
  }

  // The cost claim: the encoder with which Exp B matches Exp A at Delta0, three ways.
  const Tuned* a0 = find(cfg.resolution_r_um, 0, design::Experiment::a);
  if (cfg.resolution_equivalence && a0) {
    const char* keys[] = {"tau_fixed", "chatter_capped", "sqrt_rule"};
    const char* names[] = {"Exp B as specified (tau = 1.6 ms at every Delta), f_n re-tuned",
                           "Exp B with tau and f_n re-tuned, its control chatter RMS(du) capped at its value at Delta0",
                           "Exp B with tau = 1.6 ms sqrt(Delta / Delta0) (the same jump of u per count), f_n re-tuned"};
    for (std::size_t ri = 0; ri < 3; ++ri) {
      ResolutionEquivalence eq;
      eq.rule = rules[ri];
      eq.key = keys[ri];
      eq.name = names[ri];
      eq.r_um = cfg.resolution_r_um;
      eq.exp_a_resolution_um = d0;
      eq.target_rms_et_um = a0->best.rms_et_um();
      for (std::size_t li = 0; li < cfg.resolution_scan_um.size(); ++li) {
        Level l;
        l.resolution_um = cfg.resolution_scan_um[li];
        for (const ScanProblem& sp : scan)
          if (sp.rule == ri && sp.level == li) l.all.push_back(all[sp.problem]);
        eq.levels.push_back(std::move(l));
      }
      // The cap: Exp B at Delta0 with the paper's tau (the fixed scan's level at Delta0).
      if (rules[ri] == TauRule::chatter_capped)
        for (const ScanProblem& sp : scan)
          if (sp.rule == 0 && cfg.resolution_scan_um[sp.level] == d0) eq.du_cap_v = all[sp.problem].best.rms_du_v();
      for (Level& l : eq.levels) {
        // The best tau at this Delta (within the cap for the capped scan).
        const Tuned* best = nullptr;
        for (const Tuned& t : l.all) {
          const bool ok = rules[ri] != TauRule::chatter_capped || t.best.rms_du_v() <= eq.du_cap_v * (1 + 1e-12);
          if (ok && (!best || objective(t.best) < objective(best->best))) best = &t;
        }
        l.within_cap = best != nullptr;
        if (!best) best = &l.all.front();
        l.best = *best;
        l.tau_s = best->problem.variant.position_dob_tau_s;
      }
      std::stable_sort(eq.levels.begin(), eq.levels.end(), [](const Level& x, const Level& y) { return x.resolution_um > y.resolution_um; });
      solve_crossing(eq);
      res.equivalence.push_back(std::move(eq));
    }
  }
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace rkse::studies
