#include "rkse/studies/closed_loop.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "rkse/io/atomic_file.hpp"
#include "rkse/servo.hpp"
#include "rkse/sim/output.hpp"
#include "rkse/sim/simulator.hpp"
#include "rkse/studies/estimation_study.hpp"
#include "rkse/studies/progress.hpp"

namespace rkse::studies {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One run's metrics (the project's one metric, sim::ErrorAccumulator); pooled over seeds by pool().
struct Raw {
  sim::ErrorStats et, u, du;
  std::int64_t clamped = 0;
  bool ok = true;
};

Indices pool(const std::vector<Raw>& runs) {
  Indices x;
  double ms_et = 0, ms_u = 0, ms_du = 0;
  for (const Raw& r : runs) {
    ms_et += r.et.rms * r.et.rms;
    ms_u += r.u.rms * r.u.rms;
    ms_du += r.du.rms * r.du.rms;
    x.max_et_um = std::max(x.max_et_um, r.et.max_abs);
    x.max_u_v = std::max(x.max_u_v, r.u.max_abs);
    x.u_limited_samples += r.clamped;
    x.ok = x.ok && r.ok;
  }
  const double n = static_cast<double>(runs.size());
  x.rms_et_um = std::sqrt(ms_et / n);
  x.rms_u_v = std::sqrt(ms_u / n);
  x.rms_du_v = std::sqrt(ms_du / n);
  return x;
}

// The search's objective: RMS(e_t), +inf for a run that failed (unstable loop, travel limit).
double objective(const Indices& x) { return x.ok && std::isfinite(x.rms_et_um) ? x.rms_et_um : kInf; }

Raw run_one(const ClosedLoopConfig& cfg, const Problem& p, double bandwidth_hz, std::uint64_t seed, std::vector<TracePoint>* trace) {
  const sim::Scenario s = closed_loop_scenario(cfg, p, seed);
  const design::ServoDesign d = design::design_servo(closed_loop_servo_spec(cfg, p, bandwidth_hz));
  Servo<double> servo(d.coeffs);
  if (!servo.valid()) throw std::runtime_error("closed loop: servo coefficients refused at f_n = " + std::to_string(bandwidth_hz));
  const sim::Simulator simulator(s);
  const std::int64_t n_ctl = simulator.controller_steps();
  const std::int64_t k0 = std::llround(cfg.settle_s / cfg.step_s);
  const std::int64_t k1 = k0 + cfg.samples;
  Raw raw;
  sim::ErrorAccumulator acc_et, acc_u, acc_du;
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
      const double e_t = smp.ref.y_um - smp.y_um;  // eq. (40), true position
      acc_et.add(smp.t_s, e_t);
      acc_u.add(smp.t_s, u);
      if (have_prev) acc_du.add(smp.t_s, u - u_prev);
      u_prev = u;
      have_prev = true;
      if (has(st, Status::output_clamped)) ++raw.clamped;
      if (trace) trace->push_back({smp.t_s, smp.ref.y_um, smp.y_um, e_t, u, servo.u_d()});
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

// Runs f(i) for i in [0, n) on `threads` threads; the first error (in index order) is rethrown.
template <class F>
void parallel_for(std::size_t n, unsigned threads, Progress& bar, F&& f) {
  std::vector<std::string> errors(n);
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t j = next++; j < n; j = next++) {
      try {
        f(j);
      } catch (const std::exception& e) {
        errors[j] = e.what();
      }
      bar.tick();
    }
  };
  unsigned t = threads ? threads : std::max(1u, std::thread::hardware_concurrency());
  t = static_cast<unsigned>(std::min<std::size_t>(t, std::max<std::size_t>(n, 1)));
  std::vector<std::thread> pool;
  for (unsigned i = 1; i < t; ++i) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();
  for (const std::string& e : errors)
    if (!e.empty()) throw std::runtime_error(e);
}

Indices evaluate(const ClosedLoopConfig& cfg, const Problem& p, double bw) {
  std::vector<Raw> runs;
  for (int k = 0; k < cfg.seeds; ++k) runs.push_back(run_one(cfg, p, bw, cfg.first_seed + static_cast<std::uint64_t>(k), nullptr));
  return pool(runs);
}

// Golden-section search on log f_n in [lo, hi], seeded with the grid's results; updates t.
void refine(const ClosedLoopConfig& cfg, Tuned& t, double lo, double hi) {
  const double phi = (std::sqrt(5.0) - 1) / 2;
  double a = std::log(lo), b = std::log(hi);
  auto f = [&](double x) {
    const double bw = std::exp(x);
    const Indices idx = evaluate(cfg, t.problem, bw);
    t.evaluated.emplace_back(bw, idx.rms_et_um);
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

std::string fmt(double v, int prec = 3) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream s;
  s << std::fixed << std::setprecision(prec) << v;
  return s.str();
}

const char* exp_name(design::Experiment e) { return e == design::Experiment::a ? "A" : "B"; }

void write_file(const std::filesystem::path& p, const std::string& text) {
  io::AtomicFile f(p.string());
  f.stream() << text;
  f.commit();
}

// log-linear interpolation of the Delta where rms crosses target between (d_meet, r_meet) and
// (d_miss, r_miss), r_meet <= target < r_miss.
double crossing(double d_meet, double r_meet, double d_miss, double r_miss, double target) {
  if (!(r_miss > r_meet)) return d_meet;
  const double w = (target - r_meet) / (r_miss - r_meet);
  return std::exp(std::log(d_meet) + w * (std::log(d_miss) - std::log(d_meet)));
}

}  // namespace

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
  s.reference.kind = sim::ReferenceKind::sinusoid;  // eq. (35)
  s.reference.amplitude_um = p.r_um;
  s.reference.offset_um = 0;
  s.reference.phase_rad = 0;
  s.loop.controller_period_s = cfg.step_s;
  s.loop.estimator_period_s = cfg.step_s / p.variant.estimator_ratio;
  s.loop.duration_s = cfg.settle_s + cfg.samples * cfg.step_s;
  s.controller.kind = sim::ControllerKind::none;  // the servo is the controller callback
  sim::AccelerometerParams& a = s.accelerometer;
  a.filter_order = p.variant.accel_filter_order;
  a.bandwidth_hz = p.variant.accel_bandwidth_hz;
  a.noise_through_filter = false;
  a.colored_psd_mps2sq_per_hz = 0;
  if (p.variant.noise == AccelNoiseModel::density) {
    a.noise_form = sim::NoiseForm::psd;
    a.noise_psd_mps2sq_per_hz = cfg.noise_density_mps2sq_per_hz * p.variant.noise_scale;
    a.noise_period_s = s.loop.estimator_period_s;  // one independent draw per estimator sample
  } else {
    a.noise_form = sim::NoiseForm::variance_per_sample;
    a.noise_period_s = 1e-6;
    a.noise_variance_mps2sq = cfg.noise_density_mps2sq_per_hz * p.variant.noise_scale / (2 * a.noise_period_s);
  }
  return s;
}

design::ServoSpec closed_loop_servo_spec(const ClosedLoopConfig& cfg, const Problem& p, double bandwidth_hz) {
  design::ServoSpec sp;
  sp.experiment = p.exp;
  sp.plant.kf_n_per_v = cfg.base.plant.force_constant_n_per_v;  // nominal: the payload is not known
  sp.plant.mass_kg = cfg.base.plant.mass_kg;
  sp.step_s = cfg.step_s;
  sp.estimator_ratio = p.variant.estimator_ratio;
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
  return pool({run_one(cfg, p, bandwidth_hz, seed, trace)});
}

std::vector<Tuned> tune(const ClosedLoopConfig& cfg, const std::vector<Problem>& problems) {
  if (cfg.seeds < 1 || !(cfg.bw_min_hz_a > 0 && cfg.bw_min_hz_b > 0 && cfg.bw_max_hz > std::max(cfg.bw_min_hz_a, cfg.bw_min_hz_b)))
    throw std::invalid_argument("closed loop: seeds >= 1 and 0 < bw_min_hz_a, bw_min_hz_b < bw_max_hz required");
  const std::vector<double> grid_a = log_grid(cfg.bw_min_hz_a, cfg.bw_max_hz, cfg.grid_per_decade);
  const std::vector<double> grid_b = log_grid(cfg.bw_min_hz_b, cfg.bw_max_hz, cfg.grid_per_decade);
  auto grid_of = [&](const Problem& p) -> const std::vector<double>& { return p.exp == design::Experiment::a ? grid_a : grid_b; };
  const std::size_t np = problems.size(), ns = static_cast<std::size_t>(cfg.seeds);
  // Jobs (problem, grid point, seed) in a fixed order.
  struct Job {
    std::size_t pi, gi, si;
  };
  std::vector<Job> jobs;
  for (std::size_t pi = 0; pi < np; ++pi)
    for (std::size_t gi = 0; gi < grid_of(problems[pi]).size(); ++gi)
      for (std::size_t si = 0; si < ns; ++si) jobs.push_back({pi, gi, si});
  std::vector<Raw> raws(jobs.size());
  {
    Progress bar("closed loop: grid", static_cast<std::int64_t>(jobs.size()), cfg.quiet);
    parallel_for(jobs.size(), cfg.threads, bar, [&](std::size_t j) {
      const Job& jb = jobs[j];
      raws[j] = run_one(cfg, problems[jb.pi], grid_of(problems[jb.pi])[jb.gi], cfg.first_seed + jb.si, nullptr);
    });
  }
  std::vector<Tuned> out(np);
  std::vector<std::size_t> best_gi(np, 0);
  std::size_t j = 0;
  for (std::size_t pi = 0; pi < np; ++pi) {
    Tuned& t = out[pi];
    t.problem = problems[pi];
    const std::vector<double>& grid = grid_of(problems[pi]);
    for (std::size_t gi = 0; gi < grid.size(); ++gi, j += ns) {
      const auto first = raws.begin() + static_cast<std::ptrdiff_t>(j);
      const Indices idx = pool(std::vector<Raw>(first, first + static_cast<std::ptrdiff_t>(ns)));
      t.evaluated.emplace_back(grid[gi], idx.rms_et_um);
      if (gi == 0 || objective(idx) < objective(t.best)) {
        t.best = idx;
        t.bandwidth_hz = grid[gi];
        best_gi[pi] = gi;
      }
    }
  }
  Progress bar("closed loop: refine", static_cast<std::int64_t>(np), cfg.quiet);
  parallel_for(np, cfg.threads, bar, [&](std::size_t pi) {
    if (!std::isfinite(objective(out[pi].best))) return;  // nothing stable on the grid
    const std::vector<double>& grid = grid_of(problems[pi]);
    const std::size_t gi = best_gi[pi], ng = grid.size();
    refine(cfg, out[pi], grid[gi > 0 ? gi - 1 : 0], grid[gi + 1 < ng ? gi + 1 : ng - 1]);
  });
  return out;
}

namespace {

Problem exp_b_at(const ClosedLoopConfig& cfg, double delta_um, double tau_s) {
  Problem p{design::Experiment::b, cfg.resolution_r_um, 0.0, delta_um, cfg.variant};
  p.variant.position_dob_tau_s = tau_s;
  return p;
}

Level level_of(double delta_um, std::vector<Tuned> per_tau) {
  Level l;
  l.resolution_um = delta_um;
  l.all = std::move(per_tau);
  l.best = l.all.front();
  for (const Tuned& t : l.all)
    if (objective(t.best) < objective(l.best.best)) l.best = t;
  return l;
}

// Exp B tuned at each Delta for every tau (one parallel batch).
std::vector<Level> tune_levels(const ClosedLoopConfig& cfg, const std::vector<double>& deltas, const std::vector<double>& taus) {
  std::vector<Problem> ps;
  for (double d : deltas)
    for (double tau : taus) ps.push_back(exp_b_at(cfg, d, tau));
  const std::vector<Tuned> t = tune(cfg, ps);
  std::vector<Level> out;
  for (std::size_t i = 0; i < deltas.size(); ++i)
    out.push_back(level_of(deltas[i], std::vector<Tuned>(t.begin() + static_cast<std::ptrdiff_t>(i * taus.size()),
                                                          t.begin() + static_cast<std::ptrdiff_t>((i + 1) * taus.size()))));
  return out;
}

// Scan from Delta0 (at_d0) away in the direction that can cross the target (finer if Exp B misses
// it at Delta0, coarser if it meets it), then bisect the first bracket in log Delta and
// interpolate the crossing. `scan_down` may be precomputed (same taus).
void solve_equivalence(const ClosedLoopConfig& cfg, ResolutionEquivalence& eq, const Level& at_d0, std::vector<Level> scan_down) {
  const auto meets = [&](const Level& l) { return objective(l.best.best) <= eq.target_rms_et_um; };
  eq.levels = {at_d0};
  eq.bound_um = at_d0.resolution_um;
  const bool up = meets(at_d0);
  const std::vector<double>& list = up ? cfg.resolution_up_um : cfg.resolution_down_um;
  const bool precomputed = !up && !scan_down.empty();
  if (precomputed)
    for (Level& l : scan_down) eq.levels.push_back(std::move(l));
  eq.reached = false;
  eq.exp_b_resolution_um = eq.ratio = kNaN;
  const std::size_t chunk = std::max<std::size_t>(cfg.resolution_chunk, 1);
  for (std::size_t i = 1, next = 0;; ++i) {
    if (i >= eq.levels.size()) {  // scan on, a chunk of Delta values per batch
      if (precomputed || next >= list.size()) break;
      const std::vector<double> part(list.begin() + static_cast<std::ptrdiff_t>(next),
                                     list.begin() + static_cast<std::ptrdiff_t>(std::min(list.size(), next + chunk)));
      next += part.size();
      for (Level& l : tune_levels(cfg, part, eq.taus_s)) eq.levels.push_back(std::move(l));
    }
    const Level l = eq.levels[i];
    const Level prev = eq.levels[i - 1];
    eq.bound_um = l.resolution_um;
    if (meets(l) == up) continue;
    // Bracket [prev, l]: one side meets the target, the other does not.
    const Level& meet0 = up ? prev : l;
    const Level& miss0 = up ? l : prev;
    double d_meet = meet0.resolution_um, r_meet = meet0.best.best.rms_et_um;
    double d_miss = miss0.resolution_um, r_miss = objective(miss0.best.best);
    std::vector<Level> extra;
    for (int k = 0; k < cfg.resolution_bisections; ++k) {
      const double mid = std::sqrt(d_meet * d_miss);
      Level m = tune_levels(cfg, {mid}, eq.taus_s).front();
      if (meets(m)) {
        d_meet = mid;
        r_meet = m.best.best.rms_et_um;
      } else {
        d_miss = mid;
        r_miss = objective(m.best.best);
      }
      extra.push_back(std::move(m));
    }
    eq.reached = true;
    eq.exp_b_resolution_um = std::isfinite(r_miss) ? crossing(d_meet, r_meet, d_miss, r_miss, eq.target_rms_et_um) : d_meet;
    eq.ratio = eq.exp_a_resolution_um / eq.exp_b_resolution_um;
    for (Level& m : extra) eq.levels.push_back(std::move(m));
    break;
  }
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
  // Batch 1 also holds the literal equivalence's finer encoders and the re-tuned taus at Delta0.
  const std::vector<double> tau_lit{cfg.variant.position_dob_tau_s};
  std::vector<double> taus_re;
  for (double tau : cfg.retuned_tau_s)
    if (tau != cfg.variant.position_dob_tau_s) taus_re.push_back(tau);
  const bool eq_on = cfg.resolution_equivalence;
  if (eq_on) {
    for (double d : cfg.resolution_down_um) problems.push_back(exp_b_at(cfg, d, tau_lit[0]));
    for (double tau : taus_re) problems.push_back(exp_b_at(cfg, d0, tau));
  }
  const std::size_t n_eq = problems.size() - n_main;
  if (cfg.sensitivity) {
    const double r = cfg.r_um.front();
    auto variant = [&](const std::string& name) {
      LoopVariant v = cfg.variant;
      v.name = name;
      return v;
    };
    LoopVariant v50 = variant("estimator at T_s/4 = 50 us (N = 4)");
    v50.estimator_ratio = 4;
    LoopVariant raw = variant("raw 1 us noise draws sampled (aliased: variance 7.3 per sample)");
    raw.noise = AccelNoiseModel::raw_draws;
    LoopVariant quiet = variant("accelerometer noise density / 10");
    quiet.noise_scale = 0.1;
    LoopVariant silent = variant("no accelerometer noise");
    silent.noise_scale = 0;
    LoopVariant lp1 = variant("sensor DC-100 Hz, first order");
    lp1.accel_filter_order = 1;
    LoopVariant lp2 = variant("sensor DC-100 Hz, second-order Butterworth");
    lp2.accel_filter_order = 2;
    problems.push_back({design::Experiment::a, r, 0.0, d0, v50});
    problems.push_back({design::Experiment::b, r, 0.0, d0, v50});
    LoopVariant nofric = variant("no friction");
    nofric.friction = false;
    for (const LoopVariant& v : {raw, quiet, silent, lp1, lp2}) problems.push_back({design::Experiment::a, r, 0.0, d0, v});
    problems.push_back({design::Experiment::a, r, 0.0, d0, nofric});
    problems.push_back({design::Experiment::b, r, 0.0, d0, nofric});
  }
  const std::size_t n_sens = problems.size() - n_main - n_eq;
  for (double r : cfg.form_r_um)
    for (DiscreteForm f : {DiscreteForm::paper, DiscreteForm::current}) {
      LoopVariant v = cfg.variant;
      v.form = f;
      v.name = std::string(design::form_name(f)) + " form";
      problems.push_back({design::Experiment::a, r, 0.0, d0, v});
    }
  const std::vector<Tuned> all = tune(cfg, problems);
  res.rows.assign(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(n_main));
  res.sensitivity.assign(all.begin() + static_cast<std::ptrdiff_t>(n_main + n_eq),
                         all.begin() + static_cast<std::ptrdiff_t>(n_main + n_eq + n_sens));
  res.forms.assign(all.begin() + static_cast<std::ptrdiff_t>(n_main + n_eq + n_sens), all.end());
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

  // The cost claim: the encoder with which Exp B matches Exp A at Delta0.
  const Tuned* a0 = find(cfg.resolution_r_um, 0, design::Experiment::a);
  const Tuned* b0 = find(cfg.resolution_r_um, 0, design::Experiment::b);
  for (ResolutionEquivalence* eq : {&res.resolution, &res.resolution_retuned}) {
    eq->r_um = cfg.resolution_r_um;
    eq->exp_a_resolution_um = d0;
    eq->exp_b_resolution_um = eq->ratio = kNaN;
  }
  res.resolution.name = "Exp B as specified (tau = " + fmt(cfg.variant.position_dob_tau_s * 1e3, 2) + " ms), f_n re-tuned";
  res.resolution_retuned.name = "Exp B with f_n and the position DOB's tau re-tuned at each Delta";
  if (eq_on && a0 && b0) {
    const std::size_t nd = cfg.resolution_down_um.size();
    // literal: tau fixed
    ResolutionEquivalence& lit = res.resolution;
    lit.target_rms_et_um = a0->best.rms_et_um;
    lit.taus_s = tau_lit;
    std::vector<Level> down;
    for (std::size_t i = 0; i < nd; ++i) down.push_back(level_of(cfg.resolution_down_um[i], {all[n_main + i]}));
    solve_equivalence(cfg, lit, level_of(d0, {*b0}), std::move(down));
    // re-tuned: every tau of retuned_tau_s (the specified one first)
    ResolutionEquivalence& re = res.resolution_retuned;
    re.target_rms_et_um = a0->best.rms_et_um;
    re.taus_s = tau_lit;
    std::vector<Tuned> at0{*b0};
    for (std::size_t i = 0; i < taus_re.size(); ++i) {
      re.taus_s.push_back(taus_re[i]);
      at0.push_back(all[n_main + nd + i]);
    }
    solve_equivalence(cfg, re, level_of(d0, at0), {});
  }
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

int write_closed_loop_outputs(const ClosedLoopResult& r, const std::filesystem::path& dir, std::ostream& md) {
  using nlohmann::json;
  const ClosedLoopConfig& cfg = r.cfg;
  const design::Experiment A = design::Experiment::a, B = design::Experiment::b;
  auto find = [&](double rr, double m, design::Experiment e) -> const Tuned* {
    for (const Tuned& t : r.rows)
      if (t.problem.r_um == rr && t.problem.payload_kg == m && t.problem.exp == e) return &t;
    return nullptr;
  };
  auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  double m1 = 0;
  for (double m : cfg.payloads_kg)
    if (m > 0) {
      m1 = m;
      break;
    }
  const bool has_payload = m1 > 0;
  const LoopVariant& v = cfg.variant;
  const double t_est = cfg.step_s / v.estimator_ratio;

  // ---- claims ----
  struct Claim {
    std::string text;
    bool holds;
    std::string detail;
  };
  std::vector<Claim> claims;
  {
    bool ok = true, du_ok = true, pay_ok = true;
    std::string d, ddu, dpay;
    for (double rr : cfg.r_um) {
      const Tuned* a = find(rr, 0, A);
      const Tuned* b = find(rr, 0, B);
      if (!a || !b) continue;
      const std::string at = "r = " + fmt(rr, 0) + ": ";
      std::string here;
      if (!(a->best.rms_et_um < b->best.rms_et_um)) here += "RMS(e_t) " + fmt(a->best.rms_et_um) + " vs " + fmt(b->best.rms_et_um) + "; ";
      if (!(a->best.max_et_um < b->best.max_et_um)) here += "max|e_t| " + fmt(a->best.max_et_um) + " vs " + fmt(b->best.max_et_um) + "; ";
      if (!(a->best.rms_u_v < b->best.rms_u_v)) here += "RMS(u) " + fmt(a->best.rms_u_v) + " vs " + fmt(b->best.rms_u_v) + "; ";
      if (!(a->best.max_u_v < b->best.max_u_v)) here += "max|u| " + fmt(a->best.max_u_v) + " vs " + fmt(b->best.max_u_v) + "; ";
      if (!here.empty()) {
        ok = false;
        d += at + here;
      }
      if (!(a->best.rms_du_v < b->best.rms_du_v)) {
        du_ok = false;
        ddu += at + fmt(a->best.rms_du_v, 4) + " vs " + fmt(b->best.rms_du_v, 4) + "; ";
      }
      const Tuned* a1 = find(rr, m1, A);
      const Tuned* b1 = find(rr, m1, B);
      if (has_payload && a1 && b1) {
        const double da = std::fabs(a1->best.rms_et_um - a->best.rms_et_um), db = std::fabs(b1->best.rms_et_um - b->best.rms_et_um);
        if (!(da < db)) {
          pay_ok = false;
          dpay += at + "|change| A " + fmt(da) + " vs B " + fmt(db) + "; ";
        }
      }
    }
    claims.push_back({"Exp A beats Exp B on RMS(e_t), max|e_t|, RMS(u) and max|u| at every r (no payload)", ok, d});
    if (has_payload) claims.push_back({"the payload changes RMS(e_t) less for Exp A than for Exp B at every r", pay_ok, dpay});
    claims.push_back({"the control signal of Exp A is smoother: RMS of u(k) - u(k-1) below Exp B's at every r", du_ok, ddu});
  }
  auto eq_claim = [&](const ResolutionEquivalence& eq) {
    Claim c{"Exp B needs an encoder at least twice finer to match Exp A (Section VII): " + eq.name, false, ""};
    if (eq.reached) {
      c.holds = eq.ratio >= 2;
      if (!c.holds) c.detail = "matches at " + fmt(eq.exp_b_resolution_um, 2) + " um: ratio " + fmt(eq.ratio, 2);
    } else if (eq.bound_um < eq.exp_a_resolution_um) {
      c.holds = true;
      c.detail = "Exp B does not reach Exp A's RMS(e_t) with any encoder down to " + fmt(eq.bound_um, 2) + " um (ratio > " +
                 fmt(eq.exp_a_resolution_um / eq.bound_um, 0) + ")";
    } else {
      c.detail = "Exp B beats Exp A's RMS(e_t) even with a " + fmt(eq.bound_um, 1) + " um encoder (ratio < " +
                 fmt(eq.exp_a_resolution_um / eq.bound_um, 2) + ")";
    }
    return c;
  };
  if (cfg.resolution_equivalence) {
    claims.push_back(eq_claim(r.resolution));
    claims.push_back(eq_claim(r.resolution_retuned));
  }
  int failed = 0;
  json jclaims = json::array();
  for (const Claim& c : claims) {
    failed += !c.holds;
    jclaims.push_back({{"claim", c.text}, {"holds", c.holds}, {"where_not", c.detail}});
  }

  // ---- closed_loop.json ----
  json rows = json::array();
  for (const Tuned& t : r.rows)
    rows.push_back({{"r_um", t.problem.r_um},
                    {"payload_kg", t.problem.payload_kg},
                    {"exp", exp_name(t.problem.exp)},
                    {"rms_et_um", num(t.best.rms_et_um)},
                    {"max_et_um", num(t.best.max_et_um)},
                    {"rms_u_v", num(t.best.rms_u_v)},
                    {"max_u_v", num(t.best.max_u_v)},
                    {"bandwidth_hz", t.bandwidth_hz},
                    {"rms_du_v", num(t.best.rms_du_v)},
                    {"u_limited_samples", t.best.u_limited_samples},
                    {"simulation_ok", t.best.ok}});
  auto tuned_json = [&](const Tuned& t) {
    json ev = json::array();
    for (const auto& [bw, rms] : t.evaluated) ev.push_back({bw, num(rms)});
    return json{{"exp", exp_name(t.problem.exp)},
                {"r_um", t.problem.r_um},
                {"payload_kg", t.problem.payload_kg},
                {"resolution_um", t.problem.resolution_um},
                {"variant", t.problem.variant.name},
                {"position_dob_tau_s", t.problem.variant.position_dob_tau_s},
                {"bandwidth_hz", t.bandwidth_hz},
                {"rms_et_um", num(t.best.rms_et_um)},
                {"max_et_um", num(t.best.max_et_um)},
                {"rms_u_v", num(t.best.rms_u_v)},
                {"max_u_v", num(t.best.max_u_v)},
                {"rms_du_v", num(t.best.rms_du_v)},
                {"u_limited_samples", t.best.u_limited_samples},
                {"simulation_ok", t.best.ok},
                {"evaluated_bandwidth_rms", ev}};
  };
  auto eq_json = [&](const ResolutionEquivalence& eq) {
    json lv = json::array();
    for (const Level& l : eq.levels) {
      json per_tau = json::array();
      for (const Tuned& t : l.all) per_tau.push_back({{"position_dob_tau_s", t.problem.variant.position_dob_tau_s},
                                                      {"bandwidth_hz", t.bandwidth_hz}, {"rms_et_um", num(t.best.rms_et_um)}});
      lv.push_back({{"resolution_um", l.resolution_um}, {"rms_et_um", num(l.best.best.rms_et_um)}, {"bandwidth_hz", l.best.bandwidth_hz},
                    {"position_dob_tau_s", l.best.problem.variant.position_dob_tau_s}, {"per_tau", per_tau}});
    }
    return json{{"r_um", eq.r_um},
                {"exp_a_resolution_um", eq.exp_a_resolution_um},
                {"exp_b_resolution_um", eq.reached ? num(eq.exp_b_resolution_um) : json(nullptr)},
                {"ratio", eq.reached ? num(eq.ratio) : json(nullptr)},
                {"reached", eq.reached},
                {"bound_um", eq.bound_um},
                {"what", eq.name},
                {"target_rms_et_um", eq.target_rms_et_um},
                {"position_dob_taus_s", eq.taus_s},
                {"levels", lv}};
  };
  json jsens = json::array();
  for (const Tuned& t : r.sensitivity) jsens.push_back(tuned_json(t));
  json jforms = json::array();
  for (const Tuned& t : r.forms) {
    json x = tuned_json(t);
    x["discrete_form"] = design::form_name(*t.problem.variant.form);
    jforms.push_back(x);
  }
  json settings = {
      {"step_s", cfg.step_s},
      {"estimator_ratio", v.estimator_ratio},
      {"estimator_period_s", t_est},
      {"settle_s", cfg.settle_s},
      {"samples", cfg.samples},
      {"reference", {{"kind", "sinusoid"}, {"frequency_hz", cfg.base.reference.frequency_hz}, {"initial_state", "rest at y = 0"}}},
      {"plant", {{"mass_kg", cfg.base.plant.mass_kg}, {"kf_n_per_v", cfg.base.plant.force_constant_n_per_v},
                 {"friction", cfg.base.friction.enabled ? "Table II (eq. (1), Karnopp)" : "off"},
                 {"amplifier_limit_v", cfg.base.plant.amplifier_limit_v}, {"h_sim_s", cfg.base.loop.step_s}}},
      {"encoder_resolution_um", cfg.base.encoder.resolution_um},
      {"accelerometer", {{"noise_model", v.noise == AccelNoiseModel::density ? "density: one draw per estimator period" : "raw 1 us draws"},
                         {"noise_density_mps2sq_per_hz", cfg.noise_density_mps2sq_per_hz * v.noise_scale},
                         {"noise_variance_per_sample_mps2sq", cfg.noise_density_mps2sq_per_hz * v.noise_scale / (2 * t_est)},
                         {"noise_period_s", t_est},
                         {"filter_order", v.accel_filter_order},
                         {"filter_bandwidth_hz", v.accel_filter_order ? json(v.accel_bandwidth_hz) : json(nullptr)},
                         {"range_mps2", cfg.base.accelerometer.range_mps2}}},
      {"accel_dob_bandwidth_hz", cfg.accel_dob_bandwidth_hz},
      {"position_dob_tau_s", v.position_dob_tau_s},
      {"imp_poles_rad_s", "-88.8 +- 88.9i, -107 +- 107i (exact_poles at T_s)"},
      {"u_limit_v", cfg.base.plant.amplifier_limit_v},
      {"estimator_zeta", cfg.base.estimator.zeta},
      {"bandwidth_search", {{"exp_a_min_hz", cfg.bw_min_hz_a}, {"exp_b_min_hz", cfg.bw_min_hz_b}, {"max_hz", cfg.bw_max_hz},
                            {"grid_per_decade", cfg.grid_per_decade}, {"golden_section_evaluations", cfg.refine_iterations},
                            {"objective", "RMS(e_t) pooled over the seeds"}}},
      {"seeds", cfg.seeds},
      {"first_seed", cfg.first_seed},
      {"wall_s", r.wall_s}};
  json j = {{"rows", rows},
            {"resolution_equivalence", eq_json(r.resolution)},
            {"resolution_equivalence_dob_retuned", eq_json(r.resolution_retuned)},
            {"sensitivity", jsens},
            {"discrete_forms", jforms},
            {"claims", jclaims},
            {"settings", settings}};
  write_file(dir / "closed_loop.json", j.dump(2) + "\n");

  // ---- figure data ----
  if (!r.trace_a.empty() && r.trace_a.size() == r.trace_b.size()) {
    std::ostringstream f;
    f << std::setprecision(10) << "t_s,a_y_r_um,a_y_um,a_e_t_um,a_u_v,a_u_d_v,b_y_r_um,b_y_um,b_e_t_um,b_u_v,b_u_d_v\n";
    for (std::size_t i = 0; i < r.trace_a.size(); ++i) {
      const TracePoint &a = r.trace_a[i], &b = r.trace_b[i];
      f << a.t_s << ',' << a.y_r_um << ',' << a.y_um << ',' << a.e_t_um << ',' << a.u_v << ',' << a.u_d_v << ',' << b.y_r_um << ','
        << b.y_um << ',' << b.e_t_um << ',' << b.u_v << ',' << b.u_d_v << '\n';
    }
    write_file(dir / "fig10.csv", f.str());
  }
  {
    std::ostringstream f;
    f << std::setprecision(8)
      << "r_um,a_rms_et_um,a_max_et_um,a_rms_u_v,a_max_u_v,a_rms_du_v,a_bandwidth_hz,b_rms_et_um,b_max_et_um,b_rms_u_v,b_max_u_v,b_rms_du_v,"
         "b_bandwidth_hz\n";
    for (double rr : cfg.r_um) {
      const Tuned* a = find(rr, 0, A);
      const Tuned* b = find(rr, 0, B);
      if (!a || !b) continue;
      f << rr;
      for (const Tuned* t : {a, b})
        f << ',' << t->best.rms_et_um << ',' << t->best.max_et_um << ',' << t->best.rms_u_v << ',' << t->best.max_u_v << ','
          << t->best.rms_du_v << ',' << t->bandwidth_hz;
      f << '\n';
    }
    write_file(dir / "fig11.csv", f.str());
  }
  if (has_payload) {
    std::ostringstream f;
    f << std::setprecision(8) << "r_um,a_rms_et_um_no_payload,a_rms_et_um_payload,b_rms_et_um_no_payload,b_rms_et_um_payload,payload_kg\n";
    for (double rr : cfg.r_um) {
      const Tuned *a = find(rr, 0, A), *b = find(rr, 0, B), *a1 = find(rr, m1, A), *b1 = find(rr, m1, B);
      if (!a || !b || !a1 || !b1) continue;
      f << rr << ',' << a->best.rms_et_um << ',' << a1->best.rms_et_um << ',' << b->best.rms_et_um << ',' << b1->best.rms_et_um << ',' << m1
        << '\n';
    }
    write_file(dir / "fig12.csv", f.str());
  }

  // ---- report section ----
  auto sens = [&](const std::string& prefix) -> const Tuned* {
    for (const Tuned& t : r.sensitivity)
      if (t.problem.variant.name.rfind(prefix, 0) == 0 && t.problem.exp == A) return &t;
    return nullptr;
  };
  md << "\n# Closed loop: Exp A vs Exp B (Section VII, Figs. 10-12) in simulation\n\n"
     << "Exp A: acceleration DOB (" << fmt(cfg.accel_dob_bandwidth_hz, 0) << " Hz, eq. (8)) + RKSE driven by a_m + IMP (48); "
     << "Exp B: position DOB of eq. (51) (tau = " << fmt(v.position_dob_tau_s * 1e3, 1) << " ms) + model-based SSE driven by u_c + IMP. "
     << "y_r = r sin(2 pi " << fmt(cfg.base.reference.frequency_hz, 0) << " t), T_s = " << fmt(cfg.step_s * 1e3, 1) << " ms; the loop "
     << "starts at rest at y = 0 and runs " << fmt(cfg.settle_s, 2) << " s before the window of " << cfg.samples
     << " controller samples opens; e_t = y_r - y with the true y; u = u_c + u_d as applied. IMP poles -88.8 +- 88.9i, -107 +- 107i "
     << "rad/s placed exactly on the sampled loop; |u| limited at " << fmt(cfg.base.plant.amplifier_limit_v, 0)
     << " V (the amplifier's limit). Plant: Table II with friction (eq. (1), Karnopp), encoder " << fmt(cfg.base.encoder.resolution_um, 0)
     << " um. The estimator bandwidth f_n (eq. (33), zeta = 0.707) is tuned per row to minimise RMS(e_t): a " << cfg.grid_per_decade
     << "-per-decade log grid over " << fmt(cfg.bw_min_hz_a, 0) << "-" << fmt(cfg.bw_max_hz, 0) << " Hz (Exp A) or " << fmt(cfg.bw_min_hz_b, 0)
     << "-" << fmt(cfg.bw_max_hz, 0) << " Hz (Exp B), then " << cfg.refine_iterations
     << " golden-section evaluations on log f_n between the best grid point's neighbours. Every index is pooled over " << cfg.seeds
     << " noise seeds (seeds " << cfg.first_seed << ".." << cfg.first_seed + static_cast<std::uint64_t>(cfg.seeds) - 1
     << "; the same seeds for every row). Wall time " << fmt(r.wall_s, 1) << " s.\n\n";
  md << "## Settings and why\n\n"
     << "- **Estimator rate: "
     << (v.estimator_ratio == 1 ? std::string("at T_s (N = 1), as on the paper's DSP") : "T_s / " + std::to_string(v.estimator_ratio))
     << ".** Section VII runs the whole controller at 0.2 ms; the 50 us estimator of Section V.C simulated the estimator alone. "
     << "The sensitivity table repeats r = " << fmt(cfg.r_um.front(), 0) << " um with the estimator at 50 us (N = 4).\n"
     << "- **Accelerometer noise: the calibrated density.** The estimation study's reading (docs/reproduction.md, \"The reading\") is "
     << "7.3 (m/s^2)^2 per 1 us draw, i.e. a white density S = 2 x 7.3 x 1 us = " << cfg.noise_density_mps2sq_per_hz
     << " (m/s^2)^2/Hz seen by an estimator that integrates continuously. A loop sampling at T sees that density only behind an "
     << "anti-aliasing (integrating) ADC, so the simulation draws one independent sample per estimator period with variance S/(2T) = "
     << fmt(cfg.noise_density_mps2sq_per_hz / (2 * t_est), 4) << " (m/s^2)^2. Sampling the raw 1 us draws instead (variance 7.3 per "
     << "sample) would alias the whole 500 kHz band into the loop, " << fmt(t_est / 1e-6, 0) << " times the density (sensitivity table).\n"
     << "- **Sensor bandwidth (DC-100 Hz): not modelled in the main table.** A 600 Hz DOB closes its loop through the sensor; a "
     << "100 Hz lag inside it costs phase where the DOB loop crosses over. The paper's 600 Hz DOB worked on the real sensor, so the "
     << "acceleration reaching it cannot have lagged like a sharp 100 Hz filter; the sensitivity table runs Exp A with a first-order "
     << "and a second-order (Butterworth) 100 Hz sensor model (noise added at the output, same density)";
  if (const Tuned* l1 = sens("sensor DC-100 Hz, first")) md << ": first order RMS(e_t) " << fmt(l1->best.rms_et_um) << " um";
  if (const Tuned* l2 = sens("sensor DC-100 Hz, second"))
    md << ", second order " << fmt(l2->best.rms_et_um) << " um (max|u| " << fmt(l2->best.max_u_v, 2) << " V"
       << (l2->best.max_u_v >= 0.999 * cfg.base.plant.amplifier_limit_v ? ": the DOB loop oscillates at the drive limit" : "") << ")";
  md << ".\n- **Position DOB of Exp B: tau = " << fmt(v.position_dob_tau_s * 1e3, 1) << " ms as the paper.** The resolution "
     << "equivalence is given twice: with Exp B exactly as specified, and with the DOB's tau re-tuned too (a finer encoder lets a "
     << "no-accelerometer design raise its DOB bandwidth, which is what an engineer buying the finer encoder would do).\n"
     << "- The DOBs use the applied u(k-1); Exp A's DOB averages the a_m samples of the last controller period (N = 1: the one sample); "
     << "the estimator callback calls `estimator_step` only between controller ticks, the controller callback `step` and returns `u()`.\n\n";

  md << "## Results (Fig. 11 and Fig. 12 data)\n\n"
     << "| r (um) | payload (kg) | exp | f_n (Hz) | RMS(e_t) (um) | max|e_t| (um) | RMS(u) (V) | max|u| (V) | RMS(du) (V) | ok |\n"
     << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Tuned& t : r.rows)
    md << "| " << fmt(t.problem.r_um, 0) << " | " << fmt(t.problem.payload_kg, 0) << " | " << exp_name(t.problem.exp) << " | "
       << fmt(t.bandwidth_hz, 1) << " | " << fmt(t.best.rms_et_um) << " | " << fmt(t.best.max_et_um) << " | " << fmt(t.best.rms_u_v)
       << " | " << fmt(t.best.max_u_v) << " | " << fmt(t.best.rms_du_v, 4) << " | " << (t.best.ok ? "yes" : "**no**") << " |\n";
  if (has_payload) {
    md << "\n| r (um) | A: RMS(e_t) 0 kg / " << fmt(m1, 0) << " kg (change) | B: RMS(e_t) 0 kg / " << fmt(m1, 0)
       << " kg (change) |\n|---|---|---|\n";
    for (double rr : cfg.r_um) {
      const Tuned *a = find(rr, 0, A), *b = find(rr, 0, B), *a1 = find(rr, m1, A), *b1 = find(rr, m1, B);
      if (!a || !b || !a1 || !b1) continue;
      md << "| " << fmt(rr, 0) << " | " << fmt(a->best.rms_et_um) << " / " << fmt(a1->best.rms_et_um) << " ("
         << fmt(a1->best.rms_et_um - a->best.rms_et_um) << ") | " << fmt(b->best.rms_et_um) << " / " << fmt(b1->best.rms_et_um) << " ("
         << fmt(b1->best.rms_et_um - b->best.rms_et_um) << ") |\n";
    }
  }
  if (cfg.resolution_equivalence) {
    md << "\n## Encoder resolution equivalent to the accelerometer (Section VII)\n\n"
       << "Target: Exp A's RMS(e_t) at r = " << fmt(r.resolution.r_um, 0) << " um with the " << fmt(r.resolution.exp_a_resolution_um, 0)
       << " um encoder, " << fmt(r.resolution.target_rms_et_um) << " um. Exp B is re-tuned at each resolution; the scan goes away "
       << "from 10 um in the direction that can cross the target, then " << cfg.resolution_bisections << " bisections in log Delta on "
       << "the first bracket, the crossing interpolated in log Delta.\n";
    for (const ResolutionEquivalence* eq : {&r.resolution, &r.resolution_retuned}) {
      md << "\n**" << eq->name << "** (taus tried:";
      for (double tau : eq->taus_s) md << " " << fmt(tau * 1e3, 2);
      md << " ms)\n\n| Delta (um) | best tau (ms) | Exp B f_n (Hz) | Exp B RMS(e_t) (um) |\n|---|---|---|---|\n";
      std::vector<const Level*> sorted;
      for (const Level& l : eq->levels) sorted.push_back(&l);
      std::stable_sort(sorted.begin(), sorted.end(), [](const Level* x, const Level* y) { return x->resolution_um > y->resolution_um; });
      for (const Level* l : sorted)
        md << "| " << fmt(l->resolution_um, 3) << " | " << fmt(l->best.problem.variant.position_dob_tau_s * 1e3, 2) << " | "
           << fmt(l->best.bandwidth_hz, 1) << " | " << fmt(l->best.best.rms_et_um) << " |\n";
      if (eq->reached)
        md << "\nExp B matches Exp A at Delta = " << fmt(eq->exp_b_resolution_um, 3) << " um: ratio " << fmt(eq->ratio, 2) << ".\n";
      else if (eq->bound_um < eq->exp_a_resolution_um)
        md << "\nNot reached down to " << fmt(eq->bound_um, 2) << " um: ratio > " << fmt(eq->exp_a_resolution_um / eq->bound_um, 0) << ".\n";
      else
        md << "\nExp B stays below the target up to " << fmt(eq->bound_um, 1) << " um: ratio < " << fmt(eq->exp_a_resolution_um / eq->bound_um, 2)
           << ".\n";
    }
  }
  if (!r.sensitivity.empty()) {
    md << "\n## Sensitivity to the loop choices (r = " << fmt(cfg.r_um.front(), 0) << " um, no payload)\n\n"
       << "| variant | exp | f_n (Hz) | RMS(e_t) (um) | max|e_t| (um) | RMS(u) (V) | max|u| (V) | RMS(du) (V) | samples at the u limit | ok |\n"
       << "|---|---|---|---|---|---|---|---|---|---|\n";
    std::vector<const Tuned*> list{find(cfg.r_um.front(), 0, A), find(cfg.r_um.front(), 0, B)};
    for (const Tuned& t : r.sensitivity) list.push_back(&t);
    for (std::size_t i = 0; i < list.size(); ++i) {
      const Tuned* t = list[i];
      if (!t) continue;
      md << "| " << (i < 2 ? "main table" : t->problem.variant.name) << " | " << exp_name(t->problem.exp) << " | " << fmt(t->bandwidth_hz, 1)
         << " | " << fmt(t->best.rms_et_um) << " | " << fmt(t->best.max_et_um) << " | " << fmt(t->best.rms_u_v) << " | "
         << fmt(t->best.max_u_v) << " | " << fmt(t->best.rms_du_v, 4) << " | " << t->best.u_limited_samples << " | "
         << (t->best.ok ? "yes" : "**no**") << " |\n";
    }
  }
  if (!r.forms.empty()) {
    md << "\n## Exp A with the estimator in both discrete forms\n\n"
       << "The same loop with the RKSE in the paper's form (the continuous estimator over each period with the count "
       << "held) and the current form (predict with a_m, correct with the newest count; docs/estimators.md), f_n tuned "
       << "for each, no payload. At T_s = " << fmt(cfg.step_s * 1e3, 1) << " ms the paper's form lags the encoder by about "
       << "|v| T_s / 2; r = 2 mm at 10 Hz moves up to 0.13 m/s, " << fmt(0.126 * 1e6 * cfg.step_s / cfg.base.encoder.resolution_um, 1)
       << " cells per sample.\n\n| r (um) | form | f_n (Hz) | RMS(e_t) (um) | max|e_t| (um) | RMS(u) (V) | RMS(du) (V) | ok |\n"
       << "|---|---|---|---|---|---|---|---|\n";
    for (const Tuned& t : r.forms)
      md << "| " << fmt(t.problem.r_um, 0) << " | " << design::form_name(*t.problem.variant.form) << " | " << fmt(t.bandwidth_hz, 1)
         << " | " << fmt(t.best.rms_et_um) << " | " << fmt(t.best.max_et_um) << " | " << fmt(t.best.rms_u_v) << " | "
         << fmt(t.best.rms_du_v, 4) << " | " << (t.best.ok ? "yes" : "**no**") << " |\n";
  }
  md << "\n## The paper's claims (closed loop)\n\n| claim | holds | where not |\n|---|---|---|\n";
  for (const Claim& c : claims) md << "| " << c.text << " | " << (c.holds ? "yes" : "**no**") << " | " << c.detail << " |\n";
  // Why a claim does not hold, from the sensitivity runs.
  auto sens_of = [&](const std::string& prefix, design::Experiment e) -> const Tuned* {
    for (const Tuned& t : r.sensitivity)
      if (t.problem.variant.name.rfind(prefix, 0) == 0 && t.problem.exp == e) return &t;
    return nullptr;
  };
  auto rm = [](const Tuned* t) { return t ? "RMS(e_t) " + fmt(t->best.rms_et_um) + " um, max|e_t| " + fmt(t->best.max_et_um) + " um" : std::string("n/a"); };
  bool any_fail = false;
  for (const Claim& c : claims) any_fail = any_fail || !c.holds;
  if (any_fail || cfg.resolution_equivalence) md << "\n### Where a claim does not hold, and why\n\n";
  if (!claims.empty() && !claims[0].holds)
    md << "- **Exp A vs Exp B on every index** (" << claims[0].detail << "): Exp A's tracking error is dominated by the accelerometer "
       << "noise, not by the encoder. Inside the 600 Hz DOB the noise reaches the stage's acceleration all-pass below the DOB bandwidth "
       << "(eq. (9): the n_a term has gain k_f/(tau s + k_f) ~ 1), i.e. it is a real force on the stage, and the IMP loop rejects it only "
       << "below its ~20 Hz bandwidth; the low-frequency wander it leaves gives Exp A a long-tailed error (max/RMS "
       << (find(cfg.r_um.front(), 0, A) ? fmt(find(cfg.r_um.front(), 0, A)->best.max_et_um / find(cfg.r_um.front(), 0, A)->best.rms_et_um, 1) : std::string("n/a"))
       << "). Exp A at r = "
       << fmt(cfg.r_um.front(), 0) << " um: calibrated density " << rm(find(cfg.r_um.front(), 0, A)) << "; density / 10 "
       << rm(sens_of("accelerometer noise density / 10", A)) << "; no noise " << rm(sens_of("no accelerometer noise", A))
       << ". The calibrated density (fitted to Table III through the estimation study) is therefore the setting that decides this "
       << "index; a sensor whose noise is band-limited (its DC-100 Hz bandwidth, an anti-aliasing filter) puts less of it into the DOB.\n";
  if (cfg.resolution_equivalence) {
    const Tuned* bn = sens_of("no friction", B);
    md << "- **Exp B as specified, finer encoder:** its RMS(e_t) does not fall with Delta (" << fmt(r.resolution.levels.front().best.best.rms_et_um)
       << " um at 10 um, " << fmt(r.resolution.levels.back().best.best.rms_et_um) << " um at " << fmt(r.resolution.levels.back().resolution_um, 2)
       << " um): the floor is friction, not quantization. The 100 Hz position DOB leaves the friction reversals (Coulomb + Stribeck, "
       << "about 30 N of step at each velocity reversal) largely to the IMP loop; without friction Exp B gives " << rm(bn) << " at 10 um. "
       << "So \"never reached\" is the literal answer, and it says nothing about the encoder.\n";
    if (r.resolution_retuned.reached || r.resolution_retuned.bound_um != r.resolution_retuned.exp_a_resolution_um) {
      const Level& l0 = r.resolution_retuned.levels.front();
      md << "- **Exp B with its DOB re-tuned:** already at 10 um, tau = " << fmt(l0.best.problem.variant.position_dob_tau_s * 1e3, 2)
         << " ms gives RMS(e_t) " << fmt(l0.best.best.rms_et_um) << " um against Exp A's " << fmt(r.resolution_retuned.target_rms_et_um)
         << " um: with the calibrated accelerometer noise the accelerometer is worth an encoder ratio of "
         << (r.resolution_retuned.reached ? fmt(r.resolution_retuned.ratio, 2) : std::string("n/a"))
         << " (the paper: at least 2). The paper's tau = 1.6 ms was chosen for its 10 um encoder and its real noise; with a quieter "
         << "accelerometer (no noise: " << rm(sens_of("no accelerometer noise", A)) << ") the target, and the equivalent encoder, would be finer.\n";
    }
  }
  md << "\n## Figures\n\n![Fig. 10](fig10.png)\n\n*Fig. 10: y_r, y, e_t and u over the measurement window, r = " << fmt(cfg.r_um.front(), 0)
     << " um, seed " << cfg.first_seed << ": (a) Exp A, (b) Exp B (data: fig10.csv).*\n\n"
     << "![Fig. 11](fig11.png)\n\n*Fig. 11: the indices against r, Exp A and Exp B, no payload (data: fig11.csv).*\n\n";
  if (has_payload) md << "![Fig. 12](fig12.png)\n\n*Fig. 12: RMS(e_t) with and without the " << fmt(m1, 0) << " kg payload (data: fig12.csv).*\n";
  return failed;
}

}  // namespace rkse::studies
