// The report of the closed-loop study: closed_loop.json, fig10-12.csv and the markdown section.
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>

#include "rkse/design/kinematic.hpp"
#include "rkse/studies/closed_loop.hpp"
#include "rkse/studies/report_kit.hpp"

namespace rkse::studies {

namespace {
using report::fmt;
using report::write_file;
using Claim = report::Claim;
const char* exp_name(design::Experiment e) { return e == design::Experiment::a ? "A" : "B"; }
}  // namespace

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
  // The reading's accelerometer noise as a one-sided density (closed_loop_scenario).
  const double density = 2 * cfg.base.accelerometer.white_variance_mps2sq() * cfg.noise_period_s;
  const double bw_max_b = cfg.bw_max_hz_b > 0 ? cfg.bw_max_hz_b : 0.5 / t_est * 0.999;

  // ---- claims ----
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
      if (!(a->best.rms_et_um() < b->best.rms_et_um())) here += "RMS(e_t) " + fmt(a->best.rms_et_um()) + " vs " + fmt(b->best.rms_et_um()) + "; ";
      if (!(a->best.max_et_um() < b->best.max_et_um())) here += "max|e_t| " + fmt(a->best.max_et_um()) + " vs " + fmt(b->best.max_et_um()) + "; ";
      if (!(a->best.rms_u_v() < b->best.rms_u_v())) here += "RMS(u) " + fmt(a->best.rms_u_v()) + " vs " + fmt(b->best.rms_u_v()) + "; ";
      if (!(a->best.max_u_v() < b->best.max_u_v())) here += "max|u| " + fmt(a->best.max_u_v()) + " vs " + fmt(b->best.max_u_v()) + "; ";
      if (!here.empty()) {
        ok = false;
        d += at + here;
      }
      if (!(a->best.rms_du_v() < b->best.rms_du_v())) {
        du_ok = false;
        ddu += at + fmt(a->best.rms_du_v(), 4) + " vs " + fmt(b->best.rms_du_v(), 4) + "; ";
      }
      const Tuned* a1 = find(rr, m1, A);
      const Tuned* b1 = find(rr, m1, B);
      if (has_payload && a1 && b1) {
        const double da = std::fabs(a1->best.rms_et_um() - a->best.rms_et_um()), db = std::fabs(b1->best.rms_et_um() - b->best.rms_et_um());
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
  for (const ResolutionEquivalence& eq : r.equivalence) claims.push_back(eq_claim(eq));
  const int failed = report::failed_claims(claims);
  const json jclaims = report::claims_json(claims);

  // ---- closed_loop.json ----
  // Every index pooled over the seeds (each with its own encoder alignment): RMS the root of the
  // mean of the seeds' mean squares, max the mean of the per-seed maxima; *_std over the seeds.
  auto index_json = [&](const Tuned& t) {
    const Indices& b = t.best;
    return json{{"r_um", t.problem.r_um},
                {"payload_kg", t.problem.payload_kg},
                {"exp", exp_name(t.problem.exp)},
                {"rms_et_um", num(b.rms_et_um())},
                {"rms_et_um_std", num(b.et.rms_seeds.std)},
                {"max_et_um", num(b.max_et_um())},
                {"max_et_um_std", num(b.et.max_seeds.std)},
                {"max_et_um_largest_seed", num(b.et.max)},
                {"rms_u_v", num(b.rms_u_v())},
                {"rms_u_v_std", num(b.u.rms_seeds.std)},
                {"max_u_v", num(b.max_u_v())},
                {"max_u_v_std", num(b.u.max_seeds.std)},
                {"rms_du_v", num(b.rms_du_v())},
                {"rms_du_v_std", num(b.du.rms_seeds.std)},
                {"bandwidth_hz", t.bandwidth_hz},
                {"seeds", b.seeds},
                {"u_limited_samples", b.u_limited_samples},
                {"simulation_ok", b.ok}};
  };
  json rows = json::array();
  for (const Tuned& t : r.rows)
    rows.push_back(index_json(t));
  auto tuned_json = [&](const Tuned& t) {
    json ev = json::array();
    for (const auto& [bw, rms] : t.evaluated) ev.push_back({bw, num(rms)});
    json j = index_json(t);
    j["resolution_um"] = t.problem.resolution_um;
    j["variant"] = t.problem.variant.name;
    j["position_dob_tau_s"] = t.problem.variant.position_dob_tau_s;
    j["evaluated_bandwidth_rms"] = ev;
    return j;
  };
  auto eq_json = [&](const ResolutionEquivalence& eq) {
    json lv = json::array();
    for (const Level& l : eq.levels) {
      json per_tau = json::array();
      for (const Tuned& t : l.all)
        per_tau.push_back({{"position_dob_tau_s", t.problem.variant.position_dob_tau_s},
                           {"bandwidth_hz", t.bandwidth_hz},
                           {"rms_et_um", num(t.best.rms_et_um())},
                           {"rms_et_um_std", num(t.best.et.rms_seeds.std)},
                           {"rms_du_v", num(t.best.rms_du_v())}});
      lv.push_back({{"resolution_um", l.resolution_um},
                    {"rms_et_um", num(l.best.best.rms_et_um())},
                    {"rms_et_um_std", num(l.best.best.et.rms_seeds.std)},
                    {"rms_du_v", num(l.best.best.rms_du_v())},
                    {"bandwidth_hz", l.best.bandwidth_hz},
                    {"position_dob_tau_s", l.tau_s},
                    {"within_cap", l.within_cap},
                    {"per_tau", per_tau}});
    }
    return json{{"r_um", eq.r_um},
                {"rule", eq.key},
                {"exp_a_resolution_um", eq.exp_a_resolution_um},
                {"exp_b_resolution_um", eq.reached ? num(eq.exp_b_resolution_um) : json(nullptr)},
                {"ratio", eq.reached ? num(eq.ratio) : json(nullptr)},
                {"reached", eq.reached},
                {"bound_um", num(eq.bound_um)},
                {"what", eq.name},
                {"target_rms_et_um", eq.target_rms_et_um},
                {"du_cap_v", eq.rule == TauRule::chatter_capped ? num(eq.du_cap_v) : json(nullptr)},
                {"levels", lv}};
  };
  auto by_rule = [&](TauRule rule) -> json {
    for (const ResolutionEquivalence& eq : r.equivalence)
      if (eq.rule == rule) return eq_json(eq);
    return nullptr;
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
                 {"amplifier_limit_v", cfg.base.plant.amplifier_limit_v}, {"h_sim_s", cfg.plant_step_s}}},
      {"encoder_resolution_um", cfg.base.encoder.resolution_um},
      {"encoder_alignment", cfg.random_alignment ? "offset uniform in [0, Delta) per seed, known to the servo (homing)" : "none"},
      {"accelerometer", {{"noise_model", v.noise == AccelNoiseModel::density ? "density: one draw per estimator period" : "raw 1 us draws"},
                         {"noise_density_mps2sq_per_hz", density * v.noise_scale},
                         {"noise_variance_per_sample_mps2sq", density * v.noise_scale / (2 * t_est)},
                         {"noise_period_s", t_est},
                         {"filter_order", v.accel_filter_order},
                         {"filter_bandwidth_hz", v.accel_filter_order ? json(v.accel_bandwidth_hz) : json(nullptr)},
                         {"range_mps2", cfg.base.accelerometer.range_mps2}}},
      {"accel_dob_bandwidth_hz", cfg.accel_dob_bandwidth_hz},
      {"position_dob_tau_s", v.position_dob_tau_s},
      {"imp_poles_rad_s", "-88.8 +- 88.9i, -107 +- 107i (exact_poles at T_s)"},
      {"u_limit_v", cfg.base.plant.amplifier_limit_v},
      {"estimator_zeta", cfg.base.estimator.zeta},
      {"bandwidth_search", {{"exp_a_min_hz", cfg.bw_min_hz_a}, {"exp_b_min_hz", cfg.bw_min_hz_b},
                            {"exp_a_max_hz", cfg.bw_max_hz_a}, {"exp_b_max_hz", bw_max_b},
                            {"grid_per_decade", cfg.grid_per_decade}, {"golden_section_evaluations", cfg.refine_iterations},
                            {"objective", "RMS(e_t) pooled over the seeds"}}},
      {"seeds", cfg.seeds},
      {"first_seed", cfg.first_seed},
      {"wall_s", r.wall_s}};
  json j = {{"rows", rows},
            {"resolution_equivalence", by_rule(TauRule::chatter_capped)},
            {"resolution_equivalence_tau_fixed", by_rule(TauRule::fixed)},
            {"resolution_equivalence_sqrt_rule", by_rule(TauRule::sqrt_rule)},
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
        f << ',' << t->best.rms_et_um() << ',' << t->best.max_et_um() << ',' << t->best.rms_u_v() << ',' << t->best.max_u_v() << ','
          << t->best.rms_du_v() << ',' << t->bandwidth_hz;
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
      f << rr << ',' << a->best.rms_et_um() << ',' << a1->best.rms_et_um() << ',' << b->best.rms_et_um() << ',' << b1->best.rms_et_um() << ',' << m1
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
     << "-per-decade log grid over " << fmt(cfg.bw_min_hz_a, 0) << "-" << fmt(cfg.bw_max_hz_a, 0) << " Hz (Exp A) or " << fmt(cfg.bw_min_hz_b, 0)
     << "-" << fmt(bw_max_b, 0) << " Hz (Exp B: up to Nyquist), then " << cfg.refine_iterations
     << " golden-section evaluations on log f_n between the best grid point's neighbours. **Every index is a mean over " << cfg.seeds
     << " seeds** (seeds " << cfg.first_seed << ".." << cfg.first_seed + static_cast<std::uint64_t>(cfg.seeds) - 1
     << ", the same for every row), each with its own accelerometer noise and its own **encoder alignment**: the encoder counts "
     << "y + offset with the offset uniform in [0, Delta) per seed (known to the servo, as after homing), so a reversal at +-r "
     << "falls anywhere in its cell (with no offset, at r = 50 um and every Delta dividing 50 it falls on a cell centre, which "
     << "favours the cell-centre pull of Exp B's estimator). RMS is pooled (root of the mean of the seeds' mean squares) with "
     << "the std of the per-seed RMS; max|e_t| and max|u| are the mean of the per-seed maxima ± their std. The plant is "
     << "integrated at " << fmt(cfg.plant_step_s * 1e6, 0) << " us (tests/studies/closed_loop_test.cpp: the indices equal those "
     << "at the scenario's 1 us within the seed spread). Wall time " << fmt(r.wall_s, 1) << " s.\n\n";
  md << "## Settings and why\n\n"
     << "- **Estimator rate: "
     << (v.estimator_ratio == 1 ? std::string("at T_s (N = 1), as on the paper's DSP") : "T_s / " + std::to_string(v.estimator_ratio))
     << ".** Section VII runs the whole controller at 0.2 ms; the 50 us estimator of Section V.C simulated the estimator alone. "
     << "The sensitivity table repeats r = " << fmt(cfg.r_um.front(), 0) << " um with the estimator at 50 us (N = 4).\n"
     << "- **Accelerometer noise: the calibrated density.** The estimation study's reading (docs/reproduction.md, \"The reading\") is "
     << report::fmt_g(cfg.base.accelerometer.white_variance_mps2sq()) << " (m/s^2)^2 per " << fmt(cfg.noise_period_s * 1e6, 0)
     << " us draw, i.e. a white density S = 2 x variance x period = " << report::fmt_g(density)
     << " (m/s^2)^2/Hz seen by an estimator that integrates continuously. A loop sampling at T sees that density only behind an "
     << "anti-aliasing (integrating) ADC, so the simulation draws one independent sample per estimator period with variance S/(2T) = "
     << fmt(density / (2 * t_est), 4) << " (m/s^2)^2. Sampling the raw draws instead (their variance per "
     << "sample) would alias the sensor's whole band into the loop, " << fmt(t_est / cfg.noise_period_s, 0) << " times the density (sensitivity table).\n"
     << "- **Sensor bandwidth (DC-100 Hz): not modelled in the main table.** A 600 Hz DOB closes its loop through the sensor; a "
     << "100 Hz lag inside it costs phase where the DOB loop crosses over. The paper's 600 Hz DOB worked on the real sensor, so the "
     << "acceleration reaching it cannot have lagged like a sharp 100 Hz filter; the sensitivity table runs Exp A with a first-order "
     << "and a second-order (Butterworth) 100 Hz sensor model (noise added at the output, same density)";
  if (const Tuned* l1 = sens("sensor DC-100 Hz, first")) md << ": first order RMS(e_t) " << fmt(l1->best.rms_et_um()) << " um";
  if (const Tuned* l2 = sens("sensor DC-100 Hz, second"))
    md << ", second order " << fmt(l2->best.rms_et_um()) << " um (max|u| " << fmt(l2->best.max_u_v(), 2) << " V"
       << (l2->best.max_u_v() >= 0.999 * cfg.base.plant.amplifier_limit_v ? ": the DOB loop oscillates at the drive limit" : "") << ")";
  md << ".\n- **Position DOB of Exp B: tau = " << fmt(v.position_dob_tau_s * 1e3, 1) << " ms as the paper.** The paper keeps tau "
     << "\"for suppressing the quantization noise\", i.e. tau goes with Delta; the resolution equivalence is therefore given three "
     << "ways (below).\n"
     << "- The DOBs use the applied u(k-1); Exp A's DOB averages the a_m samples of the last controller period (N = 1: the one sample); "
     << "the estimator callback calls `estimator_step` only between controller ticks, the controller callback `step` and returns `u()`.\n\n";

  md << "## Results (Fig. 11 and Fig. 12 data)\n\n"
     << "| r (um) | payload (kg) | exp | f_n (Hz) | RMS(e_t) (um) | max|e_t| (um) | RMS(u) (V) | max|u| (V) | RMS(du) (V) | ok |\n"
     << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Tuned& t : r.rows)
    md << "| " << fmt(t.problem.r_um, 0) << " | " << fmt(t.problem.payload_kg, 0) << " | " << exp_name(t.problem.exp) << " | "
       << fmt(t.bandwidth_hz, 1) << " | " << fmt(t.best.rms_et_um()) << " | " << fmt(t.best.max_et_um()) << " | " << fmt(t.best.rms_u_v())
       << " | " << fmt(t.best.max_u_v()) << " | " << fmt(t.best.rms_du_v(), 4) << " | " << (t.best.ok ? "yes" : "**no**") << " |\n";
  if (has_payload) {
    md << "\n| r (um) | A: RMS(e_t) 0 kg / " << fmt(m1, 0) << " kg (change) | B: RMS(e_t) 0 kg / " << fmt(m1, 0)
       << " kg (change) |\n|---|---|---|\n";
    for (double rr : cfg.r_um) {
      const Tuned *a = find(rr, 0, A), *b = find(rr, 0, B), *a1 = find(rr, m1, A), *b1 = find(rr, m1, B);
      if (!a || !b || !a1 || !b1) continue;
      md << "| " << fmt(rr, 0) << " | " << fmt(a->best.rms_et_um()) << " / " << fmt(a1->best.rms_et_um()) << " ("
         << fmt(a1->best.rms_et_um() - a->best.rms_et_um()) << ") | " << fmt(b->best.rms_et_um()) << " / " << fmt(b1->best.rms_et_um()) << " ("
         << fmt(b1->best.rms_et_um() - b->best.rms_et_um()) << ") |\n";
    }
  }
  if (!r.equivalence.empty()) {
    const ResolutionEquivalence& e0 = r.equivalence.front();
    md << "\n## Encoder resolution equivalent to the accelerometer (Section VII)\n\n"
       << "Target: Exp A's RMS(e_t) at r = " << fmt(e0.r_um, 0) << " um with the " << fmt(e0.exp_a_resolution_um, 0) << " um encoder, "
       << fmt(e0.target_rms_et_um) << " um (mean over the alignments). Exp B is tuned at each resolution of the scan, f_n up to "
       << "Nyquist, every point averaged over the same " << cfg.seeds << " encoder alignments; the crossing is the largest Delta "
       << "at which Exp B meets the target, interpolated log-log between the scan's neighbours. Three ways of setting Exp B's "
       << "position-DOB tau: fixed at 1.6 ms (then Exp B is friction-limited at any Delta); re-tuned with f_n among";
    for (double tau : cfg.tau_choices_s) md << " " << fmt(tau * 1e3, 2);
    md << " ms under the cap RMS(du) <= Exp B's own at Delta0 with tau 1.6 ms (" << report::fmt_g(r.equivalence.size() > 1 ? r.equivalence[1].du_cap_v : 0.0)
       << " V: no more control chatter than the paper's Exp B; without a cap a fast DOB matches at 10 um with 100x the chatter); "
       << "and tau = 1.6 ms sqrt(Delta / Delta0), the same jump of u per count. `resolution_equivalence` in closed_loop.json is "
       << "the capped scan.\n";
    for (const ResolutionEquivalence& eq : r.equivalence) {
      md << "\n**" << eq.name << "**\n\n| Delta (um) | tau (ms) | Exp B f_n (Hz) | Exp B RMS(e_t) (um) | RMS(du) (V) |"
         << (eq.rule == TauRule::chatter_capped ? " within the cap |" : "") << "\n|---|---|---|---|---|" << (eq.rule == TauRule::chatter_capped ? "---|" : "") << "\n";
      for (const Level& l : eq.levels) {
        md << "| " << fmt(l.resolution_um, 2) << " | " << fmt(l.tau_s * 1e3, 2) << " | " << fmt(l.best.bandwidth_hz, 1) << " | "
           << report::pm(l.best.best.et.rms_seeds) << " (pooled " << fmt(l.best.best.rms_et_um()) << ") | " << fmt(l.best.best.rms_du_v(), 4) << " |";
        if (eq.rule == TauRule::chatter_capped) md << (l.within_cap ? " yes" : " **no**") << " |";
        md << "\n";
      }
      if (eq.reached && eq.levels.size() > 0 && eq.exp_b_resolution_um >= eq.levels.front().resolution_um)
        md << "\nExp B meets the target already at the coarsest Delta tried, " << fmt(eq.exp_b_resolution_um, 2) << " um: ratio <= "
           << fmt(eq.ratio, 2) << ".\n";
      else if (eq.reached)
        md << "\nExp B matches Exp A at Delta = " << fmt(eq.exp_b_resolution_um, 3) << " um: ratio **" << fmt(eq.ratio, 2) << "**.\n";
      else
        md << "\nNot reached down to " << fmt(eq.bound_um, 2) << " um: ratio > " << fmt(eq.exp_a_resolution_um / eq.bound_um, 1) << ".\n";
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
         << " | " << fmt(t->best.rms_et_um()) << " | " << fmt(t->best.max_et_um()) << " | " << fmt(t->best.rms_u_v()) << " | "
         << fmt(t->best.max_u_v()) << " | " << fmt(t->best.rms_du_v(), 4) << " | " << t->best.u_limited_samples << " | "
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
         << " | " << fmt(t.best.rms_et_um()) << " | " << fmt(t.best.max_et_um()) << " | " << fmt(t.best.rms_u_v()) << " | "
         << fmt(t.best.rms_du_v(), 4) << " | " << (t.best.ok ? "yes" : "**no**") << " |\n";
  }
  md << "\n## The paper's claims (closed loop)\n\n";
  report::claims_table(md, claims);
  // Why a claim does not hold, from the sensitivity runs.
  auto sens_of = [&](const std::string& prefix, design::Experiment e) -> const Tuned* {
    for (const Tuned& t : r.sensitivity)
      if (t.problem.variant.name.rfind(prefix, 0) == 0 && t.problem.exp == e) return &t;
    return nullptr;
  };
  auto rm = [](const Tuned* t) { return t ? "RMS(e_t) " + fmt(t->best.rms_et_um()) + " um, max|e_t| " + fmt(t->best.max_et_um()) + " um" : std::string("n/a"); };
  bool any_fail = false;
  for (const Claim& c : claims) any_fail = any_fail || !c.holds;
  if (any_fail || !r.equivalence.empty()) md << "\n### Where a claim does not hold, and why\n\n";
  if (!claims.empty() && !claims[0].holds)
    md << "- **Exp A vs Exp B on every index** (" << claims[0].detail << "): Exp A's tracking error is dominated by the accelerometer "
       << "noise, not by the encoder. Inside the 600 Hz DOB the noise reaches the stage's acceleration all-pass below the DOB bandwidth "
       << "(eq. (9): the n_a term has gain k_f/(tau s + k_f) ~ 1), i.e. it is a real force on the stage, and the IMP loop rejects it only "
       << "below its ~20 Hz bandwidth; the low-frequency wander it leaves gives Exp A a long-tailed error (max/RMS "
       << (find(cfg.r_um.front(), 0, A) ? fmt(find(cfg.r_um.front(), 0, A)->best.max_et_um() / find(cfg.r_um.front(), 0, A)->best.rms_et_um(), 1) : std::string("n/a"))
       << "). Exp A at r = "
       << fmt(cfg.r_um.front(), 0) << " um: calibrated density " << rm(find(cfg.r_um.front(), 0, A)) << "; density / 10 "
       << rm(sens_of("accelerometer noise density / 10", A)) << "; no noise " << rm(sens_of("no accelerometer noise", A))
       << ". The calibrated density (fitted to Table III through the estimation study) is therefore the setting that decides this "
       << "index; a sensor whose noise is band-limited (its DC-100 Hz bandwidth, an anti-aliasing filter) puts less of it into the DOB.\n";
  for (const ResolutionEquivalence& eq : r.equivalence) {
    if (eq.rule != TauRule::fixed || eq.levels.empty()) continue;
    const Tuned* bn = sens_of("no friction", B);
    const Level& coarse = eq.levels.front();
    const Level& fine = eq.levels.back();
    md << "- **Exp B with tau fixed at 1.6 ms:** RMS(e_t) " << fmt(coarse.best.best.rms_et_um()) << " um at " << fmt(coarse.resolution_um, 1)
       << " um and " << fmt(fine.best.best.rms_et_um()) << " um at " << fmt(fine.resolution_um, 2) << " um: with the DOB's tau held, "
       << "the 100 Hz position DOB leaves the friction reversals (Coulomb + Stribeck, about 30 N of step at each velocity reversal) "
       << "largely to the IMP loop, and a finer encoder does not remove that floor; without friction Exp B gives " << rm(bn)
       << " at " << fmt(cfg.base.encoder.resolution_um, 0) << " um. The paper keeps tau for the quantisation noise, i.e. tau goes "
       << "with Delta: the capped and the sqrt-rule scans let it.\n";
  }
  md << "\n## Figures\n\n![Fig. 10](fig10.png)\n\n*Fig. 10: y_r, y, e_t and u over the measurement window, r = " << fmt(cfg.r_um.front(), 0)
     << " um, seed " << cfg.first_seed << ": (a) Exp A, (b) Exp B (data: fig10.csv).*\n\n"
     << "![Fig. 11](fig11.png)\n\n*Fig. 11: the indices against r, Exp A and Exp B, no payload (data: fig11.csv).*\n\n";
  if (has_payload) md << "![Fig. 12](fig12.png)\n\n*Fig. 12: RMS(e_t) with and without the " << fmt(m1, 0) << " kg payload (data: fig12.csv).*\n";
  return failed;
}

}  // namespace rkse::studies
