// The report of Table III: table3.json, fig8.csv, fig9.csv and the markdown section.
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "rkse/design/kinematic.hpp"
#include "rkse/studies/report_kit.hpp"
#include "rkse/estimators/registry.hpp"
#include "rkse/studies/table3.hpp"

namespace rkse::studies {

namespace {

using nlohmann::json;
using report::fmt;
using report::num;
using report::pct;

// The issue's targets for the reading (faithful-studies issue): RKSE RMS within 15 % of Table III,
// SSE within 10 %, quantizer within 3 %, RKSE best bandwidth within 30 %.
constexpr double kRkseTol = 0.15, kSseTol = 0.10, kQTol = 0.03, kBwTol = 0.30;

json reading_json(const Reading& r, double noise_variance_mps2sq) {
  return {{"name", r.name()},
          {"noise_variance_mps2sq", noise_variance_mps2sq},
          {"noise_period_s", r.noise_period_s},
          {"accel_filter_order", r.accel_filter_order},
          {"accel_bandwidth_hz", r.accel_filter_order ? 100.0 : 0.0},
          {"accel_clip", r.accel_clip},
          {"pid_bandwidth_hz", r.pid_bandwidth_hz},
          {"pid_period_s", r.pid_period_s},
          {"pid_feedforward", r.feedforward},
          {"friction", r.friction},
          {"first_saturation_reset", r.first_reset_at_zero ? "t = 0" : "t = T"},
          {"estimator_initial_state", r.init_zero ? "zero" : "y_q(0), v = 0"},
          {"rms_window_s", {r.rms_window.begin_s, r.rms_window.end_s}},
          {"max_window_s", {r.max_window.begin_s, r.max_window.end_s}},
          {"reset_interval_s", kPaperResetIntervalS},
          {"estimator_period_s", r.estimator_period_s},
          {"zeta", 0.707}};
}

json paper_json() {
  json rows = json::array();
  for (const PaperRow& p : paper_table3())
    rows.push_back({{"r_um", p.r},
                    {"rkse", {{"rms_um", p.rkse_rms}, {"bandwidth_hz", p.rkse_bw}, {"max_um", p.rkse_max}}},
                    {"sse", {{"rms_um", p.sse_rms}, {"bandwidth_hz", p.sse_bw}, {"max_um", p.sse_max}}},
                    {"quantizer", {{"rms_um", p.q_rms}, {"max_um", p.q_max}}}});
  return {{"rows", rows}};
}

// An estimator's cell: RMS at its best bandwidth (pooled, with the per-seed spread) and max|e_y| at
// that bandwidth as the mean of the per-seed maxima.
json est_json(const Curve& c, const std::vector<double>& g, int seeds) {
  const Pooled& p = c.rms[c.best];
  const Pooled& m = c.max[c.best];
  const SeedSpread bw = spread_of(c.best_bw_per_seed);
  json j = {{"rms_um", p.rms},
            {"rms_um_std", p.rms_seeds.std},
            {"rms_um_over_seeds", report::spread_json(p.rms_seeds)},
            {"rms_um_std_over_seeds", p.rms_seeds.std},
            {"bandwidth_hz", g[c.best]},
            {"max_um", m.max_seeds.mean},
            {"max_um_std", m.max_seeds.std},
            {"max_um_over_seeds", report::spread_json(m.max_seeds)},
            {"max_um_largest_seed", m.max},
            {"seeds", seeds},
            {"best_bandwidth_per_seed_hz", report::spread_json(bw)}};
  if (!c.steady.empty()) {
    const Pooled& s = c.steady[c.best_steady];
    j["steady"] = {{"rms_um", s.rms}, {"rms_um_std", s.rms_seeds.std}, {"bandwidth_hz", g[c.best_steady]},
                   {"rms_um_over_seeds", report::spread_json(s.rms_seeds)}};
  }
  return j;
}

std::int64_t total(const std::vector<std::int64_t>& v) {
  std::int64_t s = 0;
  for (std::int64_t x : v) s += x;
  return s;
}

}  // namespace

int write_table3_outputs(const Table3Result& res, const std::filesystem::path& dir, std::ostream& md) {
  const Table3Config& cfg = res.cfg;
  const Reading& reading = cfg.reading.reading;
  const std::vector<double>& g = cfg.sweep.bandwidths_hz;
  const std::vector<RowResult>& rows = res.rows;
  const auto& paper = paper_table3();
  const int seeds = cfg.sweep.seeds;
  const DiscreteForm form = cfg.sweep.base.estimator.form;
  const DiscreteForm other_form = form == DiscreteForm::paper ? DiscreteForm::current : DiscreteForm::paper;
  const char* other = design::form_name(other_form);
  // The estimators' names are the registry's rows for the form (rkse_paper, sse_paper in the
  // paper's form: Table III's RKSE and SSE; rkse, sse in the current form).
  const std::string rk = estimators::kinematic_kind(form, ResetMode::reset).name, ss = estimators::kinematic_kind(form, ResetMode::none).name;
  const std::string rk_o = estimators::kinematic_kind(other_form, ResetMode::reset).name,
                    ss_o = estimators::kinematic_kind(other_form, ResetMode::none).name;
  auto paper_row = [&](double r) -> const PaperRow& {
    for (const PaperRow& p : paper)
      if (p.r == r) return p;
    throw std::invalid_argument("table III: no paper row for r = " + fmt(r, 0));
  };

  // ---- table3.json ----
  json jrows = json::array();
  for (const RowResult& r : rows) {
    jrows.push_back({{"r_um", r.r_um},
                     {rk, est_json(r.rkse, g, seeds)},
                     {ss, est_json(r.sse, g, seeds)},
                     {"quantizer", {{"rms_um", r.quantizer.rms},
                                    {"rms_um_std", r.quantizer.rms_seeds.std},
                                    {"max_um", r.quantizer_max.max_seeds.mean},
                                    {"max_um_std", r.quantizer_max.max_seeds.std},
                                    {"steady_rms_um", r.quantizer_steady.rms}}},
                     {"clipped_samples", total(r.clipped_samples)},
                     {"clipped_samples_per_seed", r.clipped_samples},
                     {"simulation_ok", r.runs_ok},
                     {"other_form", {{"discrete_form", other}, {rk_o, est_json(r.rkse_other, g, seeds)},
                                     {ss_o, est_json(r.sse_other, g, seeds)}}}});
  }

  // ---- claims and targets ----
  std::vector<report::Claim> claims;
  {
    bool ordered = true, bw_below = true, max_ok = true, rising = true, q_ok = true, rk_ok = true, ss_ok = true, bw_ok = true,
         clip_ok = true;
    std::string d_order, d_bw, d_max, d_q, d_rk, d_ss, d_bwt, d_clip;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const RowResult& r = rows[i];
      const PaperRow& p = paper_row(r.r_um);
      const double rk = r.rkse.rms_um(), ss = r.sse.rms_um();
      const double rk_max = r.rkse.max[r.rkse.best].max_seeds.mean, ss_max = r.sse.max[r.sse.best].max_seeds.mean;
      const std::string at = "r = " + fmt(r.r_um, 0);
      if (!(rk < ss && ss < r.quantizer.rms)) { ordered = false; d_order += at + "; "; }
      if (!(g[r.rkse.best] < g[r.sse.best])) { bw_below = false; d_bw += at + "; "; }
      if (!(rk_max < ss_max && rk_max < 0.5 * cfg.sweep.base.encoder.resolution_um)) {
        max_ok = false;
        d_max += at + " (" + fmt(rk_max, 2) + " vs " + fmt(ss_max, 2) + "); ";
      }
      if (i > 0 && g[r.sse.best] < g[rows[i - 1].sse.best]) rising = false;
      if (std::fabs(r.quantizer.rms / p.q_rms - 1) > kQTol) { q_ok = false; d_q += at + " " + pct(r.quantizer.rms, p.q_rms) + "; "; }
      if (std::fabs(rk / p.rkse_rms - 1) > kRkseTol) { rk_ok = false; d_rk += at + " " + pct(rk, p.rkse_rms) + "; "; }
      if (std::fabs(ss / p.sse_rms - 1) > kSseTol) { ss_ok = false; d_ss += at + " " + pct(ss, p.sse_rms) + "; "; }
      if (std::fabs(g[r.rkse.best] / p.rkse_bw - 1) > kBwTol) { bw_ok = false; d_bwt += at + " " + pct(g[r.rkse.best], p.rkse_bw) + "; "; }
      if (total(r.clipped_samples) > 0) { clip_ok = false; d_clip += at + " " + std::to_string(total(r.clipped_samples)) + "; "; }
    }
    claims.push_back({"RKSE RMS < SSE RMS < quantizer RMS at every r", ordered, d_order});
    claims.push_back({"RKSE's best bandwidth below SSE's at every r", bw_below, d_bw});
    claims.push_back({"RKSE max|e_y| (mean over seeds) below SSE's and below Delta/2 at every r", max_ok, d_max});
    claims.push_back({"SSE's best bandwidth rises with r", rising, ""});
    claims.push_back({"quantizer RMS within 3% of the paper at every r", q_ok, d_q});
    claims.push_back({"RKSE best RMS within 15% of the paper at every r", rk_ok, d_rk});
    claims.push_back({"SSE best RMS within 10% of the paper at every r", ss_ok, d_ss});
    claims.push_back({"RKSE best bandwidth within 30% of the paper at every r", bw_ok, d_bwt});
    claims.push_back({"no accelerometer sample clipped (Section V.C models no range)", clip_ok, d_clip});
  }
  json table3 = {{"rows", jrows},
                 {"paper", paper_json()},
                 {"reading", reading_json(reading, cfg.sweep.base.accelerometer.white_variance_mps2sq())},
                 {"reading_score", cfg.reading.score},
                 {"leave_one_out", cfg.reading.leave_one_out},
                 {"bandwidth_grid_hz", {{"min", g.front()}, {"max", g.back()}, {"points", g.size()}}},
                 {"steady_window_s", {cfg.steady.begin_s, cfg.steady.end_s}},
                 {"discrete_form", design::form_name(form)},
                 {"scenario", cfg.scenario_name},
                 {"first_seed", cfg.sweep.first_seed},
                 {"seeds", seeds},
                 {"quick", cfg.quick},
                 {"claims", report::claims_json(claims)}};

  // ---- fig8.csv, fig9.csv ----
  std::ostringstream f8;
  f8 << "bandwidth_hz," << rk << "_rms_um," << ss << "_rms_um,quantizer_rms_um\n";
  for (std::size_t i = 0; i < g.size(); ++i)
    f8 << g[i] << ',' << rows[0].rkse.rms[i].rms << ',' << rows[0].sse.rms[i].rms << ',' << rows[0].quantizer.rms << '\n';
  std::ostringstream f9;
  f9 << std::setprecision(10) << "t_s,y_um,y_q_um," << rk << "_y_hat_um," << ss << "_y_hat_um,transition_reset,saturation_reset\n";
  for (const TraceRow& t : res.trace)
    f9 << t.t_s << ',' << t.y_um << ',' << t.y_q_um << ',' << t.rkse_um << ',' << t.sse_um << ',' << t.transition_reset << ','
       << t.saturation_reset << '\n';

  // ---- markdown ----
  md << "# Reproduction of Zheng & Fu (2009), Section V.C: Fig. 8, Fig. 9 and Table III\n\n"
     << "Generated by `" << cfg.command << "` from `" << cfg.scenario_name << "`; " << seeds
     << " noise seeds per amplitude (seeds " << cfg.sweep.first_seed << ".."
     << cfg.sweep.first_seed + static_cast<std::uint64_t>(seeds) - 1 << "), bandwidth grid " << fmt(g.front(), 0) << "-"
     << fmt(g.back(), 0) << " Hz, " << g.size() << " log-spaced points, estimators in the **" << design::form_name(form)
     << "** discrete form. The reading (what the paper leaves open) is the stored one, **" << reading.name()
     << "** (scenarios/paper.reading.json; chosen by `rkse reproduce --calibrate` over " << cfg.reading.candidates
     << " candidates against all five rows, score " << fmt(cfg.reading.score, 4) << "; \"The reading\" below).\n\n";
  md << "## Table III, paper vs rkse\n\n"
     << "RMS(e_y) in um over the paper's run [" << reading.rms_window.begin_s << ", " << reading.rms_window.end_s
     << ") s at the best bandwidth (Hz), pooled over the seeds, ± the standard deviation of the per-seed RMS; max|e_y| in "
     << "um over [" << reading.max_window.begin_s << ", " << reading.max_window.end_s << ") s (the run after its transient: "
     << "the RKSE at 30 Hz has a time constant 1/(zeta w_n) = 7.5 ms, so the window opens after 6.7 of them), the mean ± "
     << "standard deviation of the per-seed maxima. Relative difference to the paper in brackets; the targets are 15 % (RKSE "
     << "RMS), 10 % (SSE RMS), 3 % (quantizer), 30 % (RKSE bandwidth). Clipped: accelerometer samples at the sensor's range "
     << "(the Section V.C reading models none).\n\n"
     << "| r (um) | RKSE RMS@bw | SSE RMS@bw | quantizer RMS | RKSE max | SSE max | quantizer max | clipped |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  for (const RowResult& r : rows) {
    const PaperRow& p = paper_row(r.r_um);
    const Pooled& rk = r.rkse.rms[r.rkse.best];
    const Pooled& ss = r.sse.rms[r.sse.best];
    const SeedSpread& rkm = r.rkse.max[r.rkse.best].max_seeds;
    const SeedSpread& ssm = r.sse.max[r.sse.best].max_seeds;
    md << "| " << fmt(r.r_um, 0) << " | " << fmt(rk.rms) << " ± " << fmt(rk.rms_seeds.std) << "@" << fmt(g[r.rkse.best], 0) << " ("
       << pct(rk.rms, p.rkse_rms) << ", " << pct(g[r.rkse.best], p.rkse_bw) << ") | " << fmt(ss.rms) << " ± " << fmt(ss.rms_seeds.std)
       << "@" << fmt(g[r.sse.best], 0) << " (" << pct(ss.rms, p.sse_rms) << ", " << pct(g[r.sse.best], p.sse_bw) << ") | "
       << fmt(r.quantizer.rms) << " (" << pct(r.quantizer.rms, p.q_rms) << ") | " << report::pm(rkm, 2) << " ("
       << pct(rkm.mean, p.rkse_max) << ") | " << report::pm(ssm, 2) << " (" << pct(ssm.mean, p.sse_max) << ") | "
       << report::pm(r.quantizer_max.max_seeds, 2) << " (" << pct(r.quantizer_max.max_seeds.mean, p.q_max) << ") | "
       << total(r.clipped_samples) << " |\n";
    md << "| paper | " << p.rkse_rms << "@" << p.rkse_bw << " | " << p.sse_rms << "@" << p.sse_bw << " | " << p.q_rms << " | "
       << p.rkse_max << " | " << p.sse_max << " | " << p.q_max << " | |\n";
  }
  md << "\n### Stability over noise seeds\n\n| r (um) | RKSE best bw per seed: mean ± std (min-max) Hz | SSE best bw per seed |\n|---|---|---|\n";
  for (const RowResult& r : rows) {
    auto bw = [](const Curve& c) {
      const SeedSpread s = spread_of(c.best_bw_per_seed);
      return fmt(s.mean, 1) + " ± " + fmt(s.std, 1) + " (" + fmt(s.min, 0) + "-" + fmt(s.max, 0) + ")";
    };
    md << "| " << fmt(r.r_um, 0) << " | " << bw(r.rkse) << " | " << bw(r.sse) << " |\n";
  }
  md << "\n### Steady state: t in [" << cfg.steady.begin_s << ", " << cfg.steady.end_s << ") s\n\n"
     << "The same runs continued past the paper's 0.1 s, each estimator at its own best bandwidth over this window, "
     << seeds << " seeds (RMS pooled; ± the std of the per-seed RMS). Table III's window starts from the estimators' zero "
     << "initial state, so part of RKSE's advantage there is its faster convergence (Fig. 9); this is what remains in "
     << "operation.\n\n| r (um) | RKSE RMS@bw | SSE RMS@bw | SSE / RKSE | quantizer |\n|---|---|---|---|---|\n";
  for (const RowResult& r : rows) {
    const Pooled& rk = r.rkse.steady[r.rkse.best_steady];
    const Pooled& ss = r.sse.steady[r.sse.best_steady];
    md << "| " << fmt(r.r_um, 0) << " | " << fmt(rk.rms) << " ± " << fmt(rk.rms_seeds.std) << "@" << fmt(g[r.rkse.best_steady], 0)
       << " | " << fmt(ss.rms) << " ± " << fmt(ss.rms_seeds.std) << "@" << fmt(g[r.sse.best_steady], 0) << " | "
       << fmt(ss.rms / rk.rms, 2) << " | " << fmt(r.quantizer_steady.rms) << " |\n";
  }
  md << "\n### The other discrete form on the same data\n\nTable III uses the **" << design::form_name(form)
     << "** form (docs/estimators.md, \"Discrete-time forms\"). The **" << other << "** form run on the same simulations "
     << "(estimators every " << fmt(reading.estimator_period_s * 1e6, 0) << " us); at the paper's 1 us the two forms differ "
     << "by O(h) and must agree within the seed spread (the standard error of the mean, std / sqrt(seeds)):\n\n"
     << "| r (um) | RKSE " << design::form_name(form) << " | RKSE " << other << " | SSE " << design::form_name(form) << " | SSE "
     << other << " | standard error RKSE / SSE |\n|---|---|---|---|---|---|\n";
  for (const RowResult& r : rows)
    md << "| " << fmt(r.r_um, 0) << " | " << fmt(r.rkse.rms_um()) << "@" << fmt(g[r.rkse.best], 0) << " | "
       << fmt(r.rkse_other.rms_um()) << "@" << fmt(g[r.rkse_other.best], 0) << " | " << fmt(r.sse.rms_um()) << "@"
       << fmt(g[r.sse.best], 0) << " | " << fmt(r.sse_other.rms_um()) << "@" << fmt(g[r.sse_other.best], 0) << " | "
       << fmt(r.rkse.rms[r.rkse.best].rms_seeds.sem()) << " / " << fmt(r.sse.rms[r.sse.best].rms_seeds.sem()) << " |\n";
  md << "\n## The paper's claims and the targets\n\n";
  report::claims_table(md, claims);
  md << "\n## Figures\n\n![Fig. 8](fig8.png)\n\n*Fig. 8: RMS(e_y) against estimator bandwidth, r = 50 um (data: fig8.csv).*\n\n"
     << "![Fig. 9](fig9.png)\n\n*Fig. 9: position estimates at the best bandwidths, r = 50 um, seed " << cfg.sweep.first_seed
     << " (data: fig9.csv).*\n\n";
  md << "## The reading\n\nThe paper leaves open what the noise variance applies to, whether the accelerometer's 100 Hz "
     << "bandwidth is modelled, the PID (its pole, its feed-forward), whether the friction of Table II is in the Section V.C "
     << "plant, and whether the first saturation reset falls at t = 0 (eq. (27) with k = 0) or at T. The estimators start "
     << "at zero (starting them at y_q(0) breaks the SSE column), RMS is over the paper's 0.1 s run and the accelerometer "
     << "is not clipped (Section V.C models acceleration plus white noise; the +-39.2 m/s^2 range is the hardware of Section "
     << "VI, and with a 23 um start any PID above ~100 Hz demands 58-107 m/s^2 in the first milliseconds). `rkse reproduce "
     << "--calibrate` runs every combination at all five amplitudes, scores it by the mean over the rows of the mean "
     << "squared log-ratio of its five numbers (RKSE, SSE and quantizer RMS; RKSE and SSE best bandwidth) to the paper's, "
     << "runs the best again with more seeds and a finer grid, and stores the winner in scenarios/paper.reading.json with "
     << "its score; calibration.json (written by --calibrate) lists every candidate.\n\n**" << reading.name()
     << "**: estimators stepped every " << fmt(reading.estimator_period_s * 1e6, 0) << " us with saturation resets every "
     << fmt(kPaperResetIntervalS * 1e6, 0) << " us" << (reading.first_reset_at_zero ? " (the first at t = 0)" : " (the first at T)")
     << "; white noise of variance " << report::fmt_g(cfg.sweep.base.accelerometer.white_variance_mps2sq()) << " (m/s^2)^2 "
     << "drawn every " << fmt(reading.noise_period_s * 1e6, 0) << " us"
     << (reading.accel_filter_order ? ", through a first-order 100 Hz sensor filter" : ", sensor bandwidth not modelled")
     << "; PID (triple pole at " << fmt(reading.pid_bandwidth_hz, 0) << " Hz, period " << fmt(reading.pid_period_s * 1e6, 0)
     << " us" << (reading.feedforward ? ", with acceleration feed-forward" : ", no feed-forward") << ") on the true position; "
     << (reading.friction ? "Table II friction in the plant" : "no friction in the plant") << ".\n\n";
  if (cfg.reading.leave_one_out.is_array() && !cfg.reading.leave_one_out.empty()) {
    md << "**How much the reading predicts (leave-one-out).** For each amplitude, the reading chosen on the other four "
       << "rows alone, and its numbers on the row left out (paper in brackets):\n\n"
       << "| r left out | reading chosen without it | RKSE RMS@bw | SSE RMS@bw | quantizer RMS | score on the row |\n"
       << "|---|---|---|---|---|---|\n";
    for (const json& l : cfg.reading.leave_one_out) {
      const double r = l.value("r_um", 0.0);
      const PaperRow& p = paper_row(r);
      md << "| " << fmt(r, 0) << " | " << l.value("reading", std::string()) << " | " << fmt(l.value("rkse_rms_um", 0.0)) << "@"
         << fmt(l.value("rkse_bandwidth_hz", 0.0), 0) << " (" << pct(l.value("rkse_rms_um", 0.0), p.rkse_rms) << ") | "
         << fmt(l.value("sse_rms_um", 0.0)) << "@" << fmt(l.value("sse_bandwidth_hz", 0.0), 0) << " ("
         << pct(l.value("sse_rms_um", 0.0), p.sse_rms) << ") | " << fmt(l.value("quantizer_rms_um", 0.0)) << " ("
         << pct(l.value("quantizer_rms_um", 0.0), p.q_rms) << ") | " << fmt(l.value("score_on_this_row", 0.0), 4) << " |\n";
    }
  }

  report::write_file(dir / "table3.json", table3.dump(2) + "\n");
  report::write_file(dir / "fig8.csv", f8.str());
  report::write_file(dir / "fig9.csv", f9.str());
  return report::failed_claims(claims);
}

}  // namespace rkse::studies
