#include "rkse/studies/estimation_study.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "rkse/design/kinematic.hpp"
#include "rkse/kinematic_estimator.hpp"
#include "rkse/sim/simulator.hpp"
#include "rkse/studies/progress.hpp"

namespace rkse::studies {

std::vector<double> log_grid(double lo_hz, double hi_hz, int per_decade) {
  if (!(lo_hz > 0 && hi_hz > lo_hz && per_decade > 0)) throw std::invalid_argument("log_grid: bad range");
  const int n = static_cast<int>(std::ceil(std::log10(hi_hz / lo_hz) * per_decade));
  std::vector<double> g;
  for (int i = 0; i <= n; ++i) g.push_back(lo_hz * std::pow(hi_hz / lo_hz, static_cast<double>(i) / n));
  return g;
}

sim::Scenario job_scenario(const SweepConfig& cfg, const Reading& reading, double r_um, std::uint64_t seed) {
  sim::Scenario s = cfg.base;
  s.seed = seed;
  s.reference.kind = sim::ReferenceKind::sinusoid;
  s.reference.amplitude_um = r_um;
  s.plant.initial_position_um = 23;  // eq. (34): at rest at y(0) = 23 um
  s.plant.initial_velocity_mps = 0;
  s.loop.estimator_period_s = reading.estimator_period_s;
  s.accelerometer.noise_form = sim::NoiseForm::variance_per_sample;
  s.accelerometer.noise_period_s = reading.noise_period_s;
  s.accelerometer.filter_order = reading.accel_filter_order;
  s.controller.kind = sim::ControllerKind::pid;
  s.controller.bandwidth_hz = reading.pid_bandwidth_hz;
  s.loop.controller_period_s = reading.pid_period_s;
  // one estimator period past the last window, so its last sample is simulated
  s.loop.duration_s = std::max(reading.rms_window.end_s, reading.max_window.end_s) + s.loop.estimator_period_s;
  return s;
}

namespace {

constexpr double kResetIntervalS = 50e-6;  // Section V.C

struct Bank {
  std::vector<EstimatorCoeffs<double>> coeffs;  // one per bandwidth
};

// other: the other discrete form than the scenario's (its transition rule the form's default).
Bank make_bank(const sim::Scenario& s, const std::vector<double>& grid, bool other = false) {
  Bank b;
  for (double bw : grid) {
    design::KinematicSpec spec;
    spec.bandwidth_hz = bw;
    spec.zeta = s.estimator.zeta;
    spec.resolution_um = s.encoder.resolution_um;
    spec.step_s = s.loop.estimator_period_s;
    spec.reset_interval_s = kResetIntervalS;  // the paper's 50 us reset interval
    spec.form = s.estimator.form;             // the scenario's ([estimator] discrete_form; paper.toml: paper)
    spec.transition = s.estimator.transition;
    if (other) {
      spec.form = s.estimator.form == DiscreteForm::paper ? DiscreteForm::current : DiscreteForm::paper;
      spec.transition.reset();
    }
    b.coeffs.push_back(design::design_kinematic(spec).coeffs);
  }
  return b;
}

struct JobResult {
  std::vector<sim::ErrorStats> rkse_rms, sse_rms, rkse_max, sse_max;  // per bandwidth (and the
                                                                     // other form's after them)
  sim::ErrorStats q_rms, q_max;
  bool ok = true;
};

std::vector<sim::ErrorStats> stats_of(const std::vector<sim::ErrorAccumulator>& acc) {
  std::vector<sim::ErrorStats> out;
  for (const auto& a : acc) out.push_back(a.stats());
  return out;
}

// Every coefficient set of `bank` as RKSE and as SSE on one simulation of s.
JobResult run_job(const sim::Scenario& s, const Bank& bank, const Reading& reading) {
  const std::size_t n = bank.coeffs.size();
  std::vector<KinematicEstimator<double>> rk, ss;
  rk.reserve(n);
  ss.reserve(n);
  for (const auto& c : bank.coeffs) {
    rk.emplace_back(c, ResetMode::reset);
    ss.emplace_back(c, ResetMode::none);
  }
  JobResult r;
  std::vector<sim::ErrorAccumulator> rk_rms(n, sim::ErrorAccumulator(reading.rms_window)), ss_rms = rk_rms;
  std::vector<sim::ErrorAccumulator> rk_max(n, sim::ErrorAccumulator(reading.max_window)), ss_max = rk_max;
  sim::ErrorAccumulator q_rms(reading.rms_window), q_max(reading.max_window);
  bool first = true;
  const double delta = s.encoder.resolution_um;
  sim::Simulator simulator(s);
  const sim::RunResult run = simulator.run([&](const sim::Sample& smp) {
    for (std::size_t i = 0; i < n; ++i) {
      if (first) {
        const double off = reading.init_zero ? -count_to_position(smp.count, delta) : 0.0;
        rk[i].init(smp.count, smp.a_m_mps2, off, 0.0);
        ss[i].init(smp.count, smp.a_m_mps2, off, 0.0);
      } else {
        rk[i].step(smp.count, smp.a_m_mps2);
        ss[i].step(smp.count, smp.a_m_mps2);
      }
      const double er = smp.y_um - rk[i].y_um(), es = smp.y_um - ss[i].y_um();
      rk_rms[i].add(smp.t_s, er);
      ss_rms[i].add(smp.t_s, es);
      rk_max[i].add(smp.t_s, er);
      ss_max[i].add(smp.t_s, es);
    }
    first = false;
    q_rms.add(smp.t_s, smp.y_um - smp.y_q_um);
    q_max.add(smp.t_s, smp.y_um - smp.y_q_um);
  });
  r.rkse_rms = stats_of(rk_rms);
  r.sse_rms = stats_of(ss_rms);
  r.rkse_max = stats_of(rk_max);
  r.sse_max = stats_of(ss_max);
  r.q_rms = q_rms.stats();
  r.q_max = q_max.stats();
  r.ok = run.ok();
  return r;
}

void fill_curve(Curve& c, const std::vector<const std::vector<sim::ErrorStats>*>& rms, const std::vector<const std::vector<sim::ErrorStats>*>& mx,
                const std::vector<double>& grid) {
  const std::size_t n = grid.size(), seeds = rms.size();
  c.rms_um.assign(n, 0);
  c.max_um.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    double ms = 0;
    for (std::size_t k = 0; k < seeds; ++k) {
      ms += (*rms[k])[i].rms * (*rms[k])[i].rms;
      c.max_um[i] = std::max(c.max_um[i], (*mx[k])[i].max_abs);
    }
    c.rms_um[i] = std::sqrt(ms / static_cast<double>(seeds));
  }
  c.best = static_cast<std::size_t>(std::min_element(c.rms_um.begin(), c.rms_um.end()) - c.rms_um.begin());
  for (std::size_t k = 0; k < seeds; ++k) {
    std::size_t b = 0;
    for (std::size_t i = 1; i < n; ++i)
      if ((*rms[k])[i].rms < (*rms[k])[b].rms) b = i;
    c.best_bw_per_seed.push_back(grid[b]);
    c.best_rms_per_seed.push_back((*rms[k])[c.best].rms);
  }
}

}  // namespace

std::vector<RowResult> run_estimation_sweep(const SweepConfig& cfg, const Reading& reading) {
  if (cfg.bandwidths_hz.empty() || cfg.seeds < 1 || cfg.r_um.empty())
    throw std::invalid_argument("estimation sweep: empty bandwidth grid, seeds or amplitudes");
  Bank bank = make_bank(job_scenario(cfg, reading, cfg.r_um[0], cfg.first_seed), cfg.bandwidths_hz);
  const std::size_t n_bw = bank.coeffs.size();
  if (cfg.other_form) {  // one bank: the other form's coefficients after the scenario form's
    const Bank other = make_bank(job_scenario(cfg, reading, cfg.r_um[0], cfg.first_seed), cfg.bandwidths_hz, true);
    bank.coeffs.insert(bank.coeffs.end(), other.coeffs.begin(), other.coeffs.end());
  }
  const std::size_t n_jobs = cfg.r_um.size() * static_cast<std::size_t>(cfg.seeds);
  std::vector<JobResult> results(n_jobs);
  std::vector<std::string> errors(n_jobs);
  std::atomic<std::size_t> next{0};
  Progress progress("sweep " + reading.name, static_cast<std::int64_t>(n_jobs), cfg.quiet);
  auto worker = [&] {
    for (std::size_t j = next++; j < n_jobs; j = next++) {
      const double r = cfg.r_um[j / static_cast<std::size_t>(cfg.seeds)];
      const std::uint64_t seed = cfg.first_seed + j % static_cast<std::size_t>(cfg.seeds);
      try {
        results[j] = run_job(job_scenario(cfg, reading, r, seed), bank, reading);
      } catch (const std::exception& e) {
        errors[j] = e.what();
      }
      progress.tick();
    }
  };
  unsigned threads = cfg.threads ? cfg.threads : std::max(1u, std::thread::hardware_concurrency());
  threads = static_cast<unsigned>(std::min<std::size_t>(threads, n_jobs));
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  for (const std::string& e : errors)
    if (!e.empty()) throw std::runtime_error(e);

  std::vector<RowResult> rows;
  for (std::size_t ri = 0; ri < cfg.r_um.size(); ++ri) {
    RowResult row;
    row.r_um = cfg.r_um[ri];
    std::vector<const std::vector<sim::ErrorStats>*> rr, rm, sr, sm;
    double q_ms = 0, q_max = 0;
    for (int k = 0; k < cfg.seeds; ++k) {
      const JobResult& j = results[ri * static_cast<std::size_t>(cfg.seeds) + static_cast<std::size_t>(k)];
      rr.push_back(&j.rkse_rms);
      rm.push_back(&j.rkse_max);
      sr.push_back(&j.sse_rms);
      sm.push_back(&j.sse_max);
      q_ms += j.q_rms.rms * j.q_rms.rms;
      q_max = std::max(q_max, j.q_max.max_abs);
      row.runs_ok = row.runs_ok && j.ok;
    }
    // Split each job's stats into the scenario form's bandwidths and the other form's.
    std::vector<std::vector<sim::ErrorStats>> parts[4][2];  // rr, rm, sr, sm x (form, other)
    const std::vector<const std::vector<sim::ErrorStats>*>* all[4] = {&rr, &rm, &sr, &sm};
    for (int q = 0; q < 4; ++q)
      for (const auto* v : *all[q]) {
        parts[q][0].emplace_back(v->begin(), v->begin() + static_cast<std::ptrdiff_t>(n_bw));
        if (cfg.other_form) parts[q][1].emplace_back(v->begin() + static_cast<std::ptrdiff_t>(n_bw), v->end());
      }
    auto ptrs = [](const std::vector<std::vector<sim::ErrorStats>>& v) {
      std::vector<const std::vector<sim::ErrorStats>*> p;
      for (const auto& x : v) p.push_back(&x);
      return p;
    };
    fill_curve(row.rkse, ptrs(parts[0][0]), ptrs(parts[1][0]), cfg.bandwidths_hz);
    fill_curve(row.sse, ptrs(parts[2][0]), ptrs(parts[3][0]), cfg.bandwidths_hz);
    if (cfg.other_form) {
      fill_curve(row.rkse_other, ptrs(parts[0][1]), ptrs(parts[1][1]), cfg.bandwidths_hz);
      fill_curve(row.sse_other, ptrs(parts[2][1]), ptrs(parts[3][1]), cfg.bandwidths_hz);
    }
    row.quantizer_rms_um = std::sqrt(q_ms / cfg.seeds);
    row.quantizer_max_um = q_max;
    rows.push_back(std::move(row));
  }
  return rows;
}

std::vector<TraceRow> run_trace(const SweepConfig& cfg, const Reading& reading, double r_um, double rkse_bw_hz,
                                double sse_bw_hz, std::uint64_t seed) {
  const sim::Scenario s = job_scenario(cfg, reading, r_um, seed);
  const Bank bank = make_bank(s, {rkse_bw_hz, sse_bw_hz});
  KinematicEstimator<double> rk(bank.coeffs[0], ResetMode::reset), ss(bank.coeffs[1], ResetMode::none);
  std::vector<TraceRow> out;
  bool first = true;
  const double delta = s.encoder.resolution_um;
  sim::Simulator simulator(s);
  simulator.run([&](const sim::Sample& smp) {
    Status st = Status::ok;
    if (first) {
      const double off = reading.init_zero ? -count_to_position(smp.count, delta) : 0.0;
      rk.init(smp.count, smp.a_m_mps2, off, 0.0);
      ss.init(smp.count, smp.a_m_mps2, off, 0.0);
      first = false;
    } else {
      st = rk.step(smp.count, smp.a_m_mps2);
      ss.step(smp.count, smp.a_m_mps2);
    }
    out.push_back({smp.t_s, smp.y_um, smp.y_q_um, rk.y_um(), ss.y_um(), has(st, Status::transition_reset),
                   has(st, Status::saturation_reset)});
  });
  return out;
}

}  // namespace rkse::studies
