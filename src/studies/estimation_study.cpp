#include "rkse/studies/estimation_study.hpp"

#include <algorithm>
#include <memory>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "rkse/design/kinematic.hpp"
#include "rkse/estimator_bank.hpp"
#include "rkse/kinematic_estimator.hpp"
#include "rkse/sim/simulator.hpp"

namespace rkse::studies {

std::vector<double> log_grid(double lo_hz, double hi_hz, int per_decade) {
  if (!(lo_hz > 0 && hi_hz > lo_hz && per_decade > 0)) throw std::invalid_argument("log_grid: bad range");
  const int n = static_cast<int>(std::ceil(std::log10(hi_hz / lo_hz) * per_decade));
  std::vector<double> g;
  for (int i = 0; i <= n; ++i) g.push_back(lo_hz * std::pow(hi_hz / lo_hz, static_cast<double>(i) / n));
  return g;
}

std::string Reading::name() const {
  std::ostringstream s;
  auto us = [](double t) { return std::to_string(static_cast<long long>(std::llround(t * 1e6))) + "us"; };
  s << "est " << us(estimator_period_s) << ", noise/" << us(noise_period_s) << (accel_filter_order ? ", lp100" : "")
    << ", pid " << static_cast<long long>(std::llround(pid_bandwidth_hz)) << (feedforward ? "" : ", no ff")
    << (friction ? "" : ", no friction") << (first_reset_at_zero ? ", reset at 0" : "") << (accel_clip ? ", clipped" : "")
    << (init_zero ? "" : ", init y_q");
  return s.str();
}

bool Reading::operator==(const Reading& o) const {
  return noise_period_s == o.noise_period_s && estimator_period_s == o.estimator_period_s &&
         accel_filter_order == o.accel_filter_order && pid_bandwidth_hz == o.pid_bandwidth_hz &&
         pid_period_s == o.pid_period_s && friction == o.friction && feedforward == o.feedforward &&
         first_reset_at_zero == o.first_reset_at_zero && accel_clip == o.accel_clip && init_zero == o.init_zero &&
         rms_window.begin_s == o.rms_window.begin_s && rms_window.end_s == o.rms_window.end_s &&
         max_window.begin_s == o.max_window.begin_s && max_window.end_s == o.max_window.end_s;
}

namespace {

constexpr double kUnclipped = 1e9;         // m/s^2: a range no motion of the study reaches

double end_of(const SweepConfig& cfg, const Reading& reading) {
  double end = std::max(reading.rms_window.end_s, reading.max_window.end_s);
  if (cfg.steady_window) end = std::max(end, cfg.steady_window->end_s);
  return end;
}

}  // namespace

sim::Scenario job_scenario(const SweepConfig& cfg, const Reading& reading, double r_um, std::uint64_t seed) {
  sim::Scenario s = cfg.base;
  s.seed = seed;
  s.reference.kind = sim::ReferenceKind::sinusoid;
  s.reference.amplitude_um = r_um;
  s.plant.initial_position_um = 23;  // eq. (34): at rest at y(0) = 23 um
  s.plant.initial_velocity_mps = 0;
  s.friction.enabled = s.friction.enabled && reading.friction;
  s.loop.estimator_period_s = reading.estimator_period_s;
  s.accelerometer.noise_form = sim::NoiseForm::variance_per_sample;
  s.accelerometer.noise_period_s = reading.noise_period_s;
  s.accelerometer.filter_order = reading.accel_filter_order;
  if (!reading.accel_clip) s.accelerometer.range_mps2 = kUnclipped;
  s.controller.kind = sim::ControllerKind::pid;
  s.controller.bandwidth_hz = reading.pid_bandwidth_hz;
  s.controller.acceleration_feedforward = reading.feedforward;
  s.loop.controller_period_s = reading.pid_period_s;
  // one estimator period past the last window, so its last sample is simulated
  s.loop.duration_s = end_of(cfg, reading) + s.loop.estimator_period_s;
  return s;
}

namespace {

// One coefficient set per bandwidth in the scenario's discrete form, then (other) in the other
// form with that form's default transition rule.
std::vector<EstimatorCoeffs<double>> make_bank(const sim::Scenario& s, const std::vector<double>& grid, bool other) {
  std::vector<EstimatorCoeffs<double>> bank;
  for (int pass = 0; pass < (other ? 2 : 1); ++pass)
    for (double bw : grid) {
      design::KinematicSpec spec;
      spec.bandwidth_hz = bw;
      spec.zeta = s.estimator.zeta;
      spec.resolution_um = s.encoder.resolution_um;
      spec.step_s = s.loop.estimator_period_s;
      spec.reset_interval_s = kPaperResetIntervalS;
      spec.form = s.estimator.form;  // the scenario's ([estimator] discrete_form; paper.toml: paper)
      spec.transition = s.estimator.transition;
      if (pass == 1) {
        spec.form = s.estimator.form == DiscreteForm::paper ? DiscreteForm::current : DiscreteForm::paper;
        spec.transition.reset();
      }
      bank.push_back(design::design_kinematic(spec).coeffs);
    }
  return bank;
}

struct JobResult {
  std::vector<common::ErrorStats> rkse_rms, rkse_max, rkse_steady, sse_rms, sse_max, sse_steady;
  common::ErrorStats q_rms, q_max, q_steady;
  std::int64_t clipped = 0;
  bool ok = true;
};

// Up to 2 x 2 x 128 lanes: RKSE and SSE of each coefficient set (both forms, a 128-point grid).
using Bank = KinematicBank<double, 512>;

JobResult run_job(const sim::Scenario& s, const std::vector<EstimatorCoeffs<double>>& coeffs, const Reading& reading,
                  const common::TimeWindow& steady) {
  const std::size_t n = coeffs.size();
  // Lanes 0..n-1 the RKSE of each coefficient set, n..2n-1 the SSE.
  auto bank = std::make_unique<Bank>();
  for (ResetMode m : {ResetMode::reset, ResetMode::none})
    for (const auto& c : coeffs)
      if (bank->add(c, m) != Status::ok) throw std::invalid_argument("estimation sweep: more lanes than the bank holds, or bad coefficients");
  common::ErrorBank rms(reading.rms_window, 2 * n), mx(reading.max_window, 2 * n), st(steady, 2 * n);
  common::ErrorAccumulator q_rms(reading.rms_window), q_max(reading.max_window), q_st(steady);
  std::vector<double> e(2 * n);
  bool first = true;
  const double delta = s.encoder.resolution_um;
  const sim::RunResult run = sim::Simulator(s).run([&](const sim::Sample& smp) {
    if (first) {
      const double off = reading.init_zero ? -count_to_position(smp.count, delta) : 0.0;
      bank->init(smp.count, smp.a_m_mps2, off, 0.0);
      if (reading.first_reset_at_zero) bank->saturate_now();
      first = false;
    } else {
      bank->step(smp.count, smp.a_m_mps2);
    }
    // e = y - y_hat with y_hat = count * Delta + offset formed as the scalar objects' y_um() does.
    const double cd = static_cast<double>(bank->count()) * delta;
    const double* off = bank->y_offsets_um();
    for (std::size_t i = 0; i < 2 * n; ++i) e[i] = smp.y_um - (cd + off[i]);
    rms.add(smp.t_s, e.data());
    mx.add(smp.t_s, e.data());
    st.add(smp.t_s, e.data());
    const double eq = smp.y_um - smp.y_q_um;
    q_rms.add(smp.t_s, eq);
    q_max.add(smp.t_s, eq);
    q_st.add(smp.t_s, eq);
  });
  JobResult r;
  for (std::size_t i = 0; i < n; ++i) {
    r.rkse_rms.push_back(rms.stats(i));
    r.rkse_max.push_back(mx.stats(i));
    r.rkse_steady.push_back(st.stats(i));
    r.sse_rms.push_back(rms.stats(n + i));
    r.sse_max.push_back(mx.stats(n + i));
    r.sse_steady.push_back(st.stats(n + i));
  }
  r.q_rms = q_rms.stats();
  r.q_max = q_max.stats();
  r.q_steady = q_st.stats();
  r.clipped = run.accel_saturated_samples;
  r.ok = run.ok();
  return r;
}

// The curve of lanes [from, from + n) over the seeds' jobs.
Curve make_curve(const std::vector<const JobResult*>& jobs, bool rkse, std::size_t from, const std::vector<double>& grid,
                 bool steady) {
  Curve c;
  const std::size_t n = grid.size();
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<common::ErrorStats> a, m, st;
    for (const JobResult* j : jobs) {
      a.push_back((rkse ? j->rkse_rms : j->sse_rms)[from + i]);
      m.push_back((rkse ? j->rkse_max : j->sse_max)[from + i]);
      st.push_back((rkse ? j->rkse_steady : j->sse_steady)[from + i]);
    }
    c.rms.push_back(pool_stats(a));
    c.max.push_back(pool_stats(m));
    if (steady) c.steady.push_back(pool_stats(st));
  }
  auto argmin = [](const std::vector<Pooled>& v) {
    std::size_t b = 0;
    for (std::size_t i = 1; i < v.size(); ++i)
      if (v[i].rms < v[b].rms) b = i;
    return b;
  };
  c.best = argmin(c.rms);
  if (steady) c.best_steady = argmin(c.steady);
  for (const JobResult* j : jobs) {
    const std::vector<common::ErrorStats>& v = rkse ? j->rkse_rms : j->sse_rms;
    std::size_t b = 0;
    for (std::size_t i = 1; i < n; ++i)
      if (v[from + i].rms < v[from + b].rms) b = i;
    c.best_bw_per_seed.push_back(grid[b]);
  }
  return c;
}

}  // namespace

std::vector<RowResult> run_estimation_sweep(const SweepConfig& cfg, const Reading& reading) {
  if (cfg.bandwidths_hz.empty() || cfg.seeds < 1 || cfg.r_um.empty())
    throw std::invalid_argument("estimation sweep: empty bandwidth grid, seeds or amplitudes");
  const std::vector<EstimatorCoeffs<double>> bank =
      make_bank(job_scenario(cfg, reading, cfg.r_um[0], cfg.first_seed), cfg.bandwidths_hz, cfg.other_form);
  const common::TimeWindow steady = cfg.steady_window.value_or(common::TimeWindow{0, 0});
  const std::size_t seeds = static_cast<std::size_t>(cfg.seeds);
  const std::vector<JobResult> results =
      run_jobs(cfg.r_um.size() * seeds, cfg.run, "sweep " + reading.name(), [&](std::size_t j) {
        return run_job(job_scenario(cfg, reading, cfg.r_um[j / seeds], cfg.first_seed + j % seeds), bank, reading, steady);
      });
  const std::size_t nb = cfg.bandwidths_hz.size();
  const bool st = cfg.steady_window.has_value();
  std::vector<RowResult> rows;
  for (std::size_t ri = 0; ri < cfg.r_um.size(); ++ri) {
    RowResult row;
    row.r_um = cfg.r_um[ri];
    std::vector<const JobResult*> jobs;
    std::vector<common::ErrorStats> q, qm, qs;
    for (std::size_t k = 0; k < seeds; ++k) {
      const JobResult& j = results[ri * seeds + k];
      jobs.push_back(&j);
      q.push_back(j.q_rms);
      qm.push_back(j.q_max);
      qs.push_back(j.q_steady);
      row.clipped_samples.push_back(j.clipped);
      row.runs_ok = row.runs_ok && j.ok;
    }
    row.rkse = make_curve(jobs, true, 0, cfg.bandwidths_hz, st);
    row.sse = make_curve(jobs, false, 0, cfg.bandwidths_hz, st);
    if (cfg.other_form) {
      row.rkse_other = make_curve(jobs, true, nb, cfg.bandwidths_hz, st);
      row.sse_other = make_curve(jobs, false, nb, cfg.bandwidths_hz, st);
    }
    row.quantizer = pool_stats(q);
    row.quantizer_max = pool_stats(qm);
    row.quantizer_steady = pool_stats(qs);
    rows.push_back(std::move(row));
  }
  return rows;
}

std::vector<TraceRow> run_trace(const SweepConfig& cfg, const Reading& reading, double r_um, double rkse_bw_hz,
                                double sse_bw_hz, std::uint64_t seed) {
  const sim::Scenario s = job_scenario(cfg, reading, r_um, seed);
  const auto bank = make_bank(s, {rkse_bw_hz, sse_bw_hz}, false);
  KinematicEstimator<double> rk(bank[0], ResetMode::reset), ss(bank[1], ResetMode::none);
  std::vector<TraceRow> out;
  bool first = true;
  const double delta = s.encoder.resolution_um;
  sim::Simulator(s).run([&](const sim::Sample& smp) {
    Status st = Status::ok;
    if (first) {
      const double off = reading.init_zero ? -count_to_position(smp.count, delta) : 0.0;
      rk.init(smp.count, smp.a_m_mps2, off, 0.0);
      ss.init(smp.count, smp.a_m_mps2, off, 0.0);
      if (reading.first_reset_at_zero) st = rk.saturate_now();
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
