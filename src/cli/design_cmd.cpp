#include "design_cmd.hpp"

#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "rkse/design/control.hpp"
#include "rkse/design/kinematic.hpp"
#include "rkse/io/atomic_file.hpp"
#include "rkse/io/emit_c.hpp"
#include "rkse/io/errors.hpp"
#include "rkse/io/format.hpp"
#include "rkse/studies/replay.hpp"

namespace rkse::cli {

namespace {

struct EstimatorFlags {
  double bandwidth_hz = 30, zeta = 0.707, resolution_um = 10, ky = 1e6, reset_interval_s = 0;
  std::string direction = "paper";
  std::string form = "current", transition;  // transition empty: the form's default
};

void add_estimator_flags(CLI::App* cmd, EstimatorFlags& f) {
  cmd->add_option("--bandwidth-hz", f.bandwidth_hz, "Estimator bandwidth f_n of eq. (33), Hz")->check(PositiveFinite)->capture_default_str();
  cmd->add_option("--zeta", f.zeta, "Damping zeta of eq. (33)")->check(PositiveFinite)->capture_default_str();
  cmd->add_option("--resolution-um", f.resolution_um, "Encoder resolution Delta, um")->check(PositiveFinite)->capture_default_str();
  cmd->add_option("--ky", f.ky, "Position scale k_y, um per m")->check(PositiveFinite)->capture_default_str();
  cmd->add_option("--reset-interval-s", f.reset_interval_s, "RKSE saturation reset interval T, s (0: every sample)")
      ->check(NonNegativeFinite)->capture_default_str();
  cmd->add_option("--reset-direction", f.direction, "RKSE reset direction H: paper (eq. 17-18), balanced, position")
      ->check(CLI::IsMember({"paper", "balanced", "position"}))->capture_default_str();
  cmd->add_option("--discrete-form", f.form,
                  "current: predict with a_m, correct with the newest count (poles exp(lambda h)); paper: the "
                  "continuous estimator (15) over each period with the count held (docs/estimators.md)")
      ->check(CLI::IsMember({"current", "paper"}))->capture_default_str();
  cmd->add_option("--transition-reset", f.transition,
                  "RKSE transition reset (26): boundary (the paper's; default of the paper form) or if_outside (only an "
                  "estimate not yet in the new cell is moved; default of the current form)")
      ->check(CLI::IsMember({"boundary", "if_outside"}));
}

design::KinematicSpec spec_from(const EstimatorFlags& f, double step_s) {
  design::KinematicSpec s;
  s.bandwidth_hz = f.bandwidth_hz;
  s.zeta = f.zeta;
  s.resolution_um = f.resolution_um;
  s.ky = f.ky;
  s.step_s = step_s;
  s.reset_interval_s = f.reset_interval_s;
  s.direction = f.direction == "balanced"   ? design::ResetDirection::balanced_lyapunov
                : f.direction == "position" ? design::ResetDirection::position_only
                                            : design::ResetDirection::paper_lyapunov;
  s.form = design::parse_form("discrete_form", f.form);
  if (!f.transition.empty()) s.transition = design::parse_transition("transition_reset", f.transition);
  return s;
}

nlohmann::json matrix_json(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(row);
  }
  return rows;
}

// The paper form prints what it printed before the current form existed (byte for byte, tested);
// the current form adds its keys (discrete_form, K, eig(Phi), the transition rule).
void print_design(const design::KinematicDesign& d, bool json) {
  const bool current = d.spec.form == DiscreteForm::current;
  const bool extra = current || d.spec.transition != TransitionRule::boundary;  // (set by the design)
  if (json) {
    nlohmann::json j;
    j["equations"] = current ? "Zheng & Fu 2009: L eq. (33), H eq. (17) with P from Phi^T P Phi - P + I = 0 (discrete (18)); "
                               "current form: x-(k) = Phi_r x(k-1) + Gamma_r a_m(k-1), x(k) = x-(k) + K (y_q(k) - y-(k)), "
                               "eig((I - K C) Phi_r) = exp(lambda(A_e) h)"
                             : "Zheng & Fu 2009: L eq. (33), P eq. (18), H eq. (17), Phi/Gamma ZOH of eq. (15)";
    if (extra) {
      j["discrete_form"] = design::form_name(d.spec.form);
      j["transition_reset"] = design::transition_name(*d.spec.transition);
    }
    j["units"] = {{"y", "um"}, {"v", "m/s"}, {"a_m", "m/s^2"}, {"t", "s"}};
    j["bandwidth_hz"] = d.spec.bandwidth_hz;
    j["zeta"] = d.spec.zeta;
    j["resolution_um"] = d.spec.resolution_um;
    j["ky"] = d.spec.ky;
    j["step_s"] = d.spec.step_s;
    j["reset_interval_s"] = d.spec.reset_interval_s;
    j["L"] = {d.l(0), d.l(1)};
    j["P"] = matrix_json(d.p);
    j["H"] = {d.h(0), d.h(1)};
    j["Ae"] = matrix_json(d.a_e);
    nlohmann::json ev = nlohmann::json::array();
    for (const auto& l : d.ae_eigenvalues) ev.push_back({l.real(), l.imag()});
    j["Ae_eigenvalues"] = ev;
    j["Phi"] = matrix_json(d.phi);
    j["Gamma"] = matrix_json(d.gamma);
    if (current) {
      j["Gamma_inputs"] = {"a_m(k-1)", "y_q(k)"};
      j["K"] = {d.k(0), d.k(1)};
      nlohmann::json pe = nlohmann::json::array();
      for (const auto& l : d.phi_eigenvalues) pe.push_back({l.real(), l.imag()});
      j["Phi_eigenvalues"] = pe;
    } else {
      j["Gamma_inputs"] = {"a_m", "y_q"};
    }
    std::cout << std::setw(2) << j << '\n';
    return;
  }
  std::cout << std::setprecision(9);
  std::cout << "Kinematic estimator design (Zheng & Fu 2009, Section V)\n"
            << "  units: y [um], v [m/s], a_m [m/s^2]\n"
            << "  f_n = " << d.spec.bandwidth_hz << " Hz, zeta = " << d.spec.zeta << ", Delta = " << d.spec.resolution_um
            << " um, k_y = " << d.spec.ky << ", h = " << d.spec.step_s << " s\n"
            << "  L (33)      = [" << d.l(0) << ", " << d.l(1) << "]\n"
            << "  eig(A_e)    = ";
  for (const auto& l : d.ae_eigenvalues) std::cout << l.real() << (l.imag() < 0 ? " - " : " + ") << std::fabs(l.imag()) << "i  ";
  if (extra)
    std::cout << "\n  form        = " << design::form_name(d.spec.form) << ", transition reset "
              << design::transition_name(*d.spec.transition);
  std::cout << (current ? "\n  P (dlyap)   = [[" : "\n  P (18)      = [[") << d.p(0, 0) << ", " << d.p(0, 1) << "], [" << d.p(1, 0)
            << ", " << d.p(1, 1) << "]]\n"
            << "  H (17)      = [" << d.h(0) << ", " << d.h(1) << "]\n"
            << "  Phi         = [[" << d.phi(0, 0) << ", " << d.phi(0, 1) << "], [" << d.phi(1, 0) << ", " << d.phi(1, 1) << "]]\n"
            << "  Gamma       = [[" << d.gamma(0, 0) << ", " << d.gamma(0, 1) << "], [" << d.gamma(1, 0) << ", " << d.gamma(1, 1)
            << (current ? "]]  (columns: a_m(k-1), y_q(k))\n" : "]]  (columns: a_m, y_q)\n");
  if (current) {
    std::cout << "  K           = [" << d.k(0) << ", " << d.k(1) << "]\n  eig(Phi)    = ";
    for (const auto& l : d.phi_eigenvalues) std::cout << l.real() << (l.imag() < 0 ? " - " : " + ") << std::fabs(l.imag()) << "i  ";
    std::cout << "(= exp(eig(A_e) h))\n";
  }
}

}  // namespace

void add_design_command(CLI::App& app) {
  auto flags = std::make_shared<EstimatorFlags>();
  auto step_s = std::make_shared<double>(50e-6);
  auto json = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand("design", "Print the design of the kinematic estimator (L, P, H, Phi, Gamma)");
  add_estimator_flags(cmd, *flags);
  cmd->add_option("--step-s", *step_s, "Sample period h, s")->check(PositiveFinite)->capture_default_str();
  cmd->add_flag("--json", *json, "Print JSON instead of a table");
  // --emit-c: the composed servo's coefficients as a C header for include/rkse/rkse.h (docs/target.md).
  auto emit = std::make_shared<std::string>();
  auto use_float = std::make_shared<bool>(false);
  auto experiment = std::make_shared<std::string>("a");
  auto ratio = std::make_shared<int>(1);
  auto* emit_opt = cmd->add_option("--emit-c", *emit, "Write the servo's coefficients as a C header for firmware (T_s = --step-s x --estimator-ratio)");
  cmd->add_flag("--float", *use_float, "With --emit-c: float coefficients (rkse_f_servo_coeffs)")->needs(emit_opt);
  cmd->add_option("--experiment", *experiment, "With --emit-c: a (accel DOB + RKSE) or b (position DOB + SSE)")
      ->check(CLI::IsMember({"a", "b"}))->capture_default_str()->needs(emit_opt);
  cmd->add_option("--estimator-ratio", *ratio, "With --emit-c: estimator ticks per controller tick N")
      ->check(CLI::Range(1, 1000))->capture_default_str()->needs(emit_opt);
  cmd->callback([flags, step_s, json, emit, use_float, experiment, ratio] {
    if (emit->empty()) return print_design(design::design_kinematic(spec_from(*flags, *step_s)), *json);
    design::ServoSpec s;
    s.experiment = *experiment == "b" ? design::Experiment::b : design::Experiment::a;
    s.estimator = spec_from(*flags, *step_s);
    s.estimator_ratio = *ratio;
    s.step_s = *step_s * *ratio;
    io::AtomicFile out(*emit);
    io::emit_c_header(design::design_servo(s), *use_float, out.stream(), "rkse_design",
                      "rkse design --emit-c: experiment " + *experiment + ", --step-s " + io::format_double(*step_s) +
                          ", --estimator-ratio " + std::to_string(*ratio));
    out.commit();
  });
}

void add_replay_command(CLI::App& app) {
  auto flags = std::make_shared<EstimatorFlags>();
  auto opt = std::make_shared<studies::ReplayOptions>();
  auto input = std::make_shared<std::string>();
  auto output = std::make_shared<std::string>("-");
  auto step_s = std::make_shared<double>(0);
  auto init_y = std::make_shared<double>(0);
  auto init_v = std::make_shared<double>(0);
  CLI::App* cmd = app.add_subcommand("replay", "Run an estimator over a CSV log (t_s,y_q_um,a_m_mps2)");
  add_estimator_flags(cmd, *flags);
  cmd->add_option("--estimator", opt->estimator, "Estimator: sse, rkse, kkf, pll, diff, pf")
      ->check(CLI::IsMember({"sse", "rkse", "kkf", "pll", "diff", "pf"}))->capture_default_str();
  auto kalman_mode = std::make_shared<std::string>("steady");
  cmd->add_option("--accel-noise-psd", opt->kalman.accel_noise_psd_m2ps3,
                  "kkf/pf: accelerometer white-noise density q_a, (m/s^2)^2/Hz")->check(PositiveFinite)->capture_default_str();
  cmd->add_option("--kalman-mode", *kalman_mode, "kkf: steady (DARE gain) or time-varying")
      ->check(CLI::IsMember({"steady", "time-varying"}))->capture_default_str();
  cmd->add_flag("--bias-state", opt->kalman.bias_state, "kkf: estimate an accelerometer bias (3 states)");
  cmd->add_option("--particles", opt->particles, "pf: number of particles")->check(CLI::Range(1, 10000000))->capture_default_str();
  cmd->add_option("--seed", opt->seed, "pf: random seed")->capture_default_str();
  cmd->add_option("--input", *input, "Input CSV (- for stdin)")->required();
  cmd->add_option("--output", *output, "Output CSV t_s,y_hat_um,v_hat_mps (- for stdout)")->capture_default_str();
  cmd->add_option("--step-s", *step_s, "Nominal sample period, s (default: the log's first interval)")->check(PositiveFinite);
  auto* oy = cmd->add_option("--initial-y-um", *init_y, "Initial position estimate, um (default y_q(0))")->check(Finite);
  auto* ov = cmd->add_option("--initial-v-mps", *init_v, "Initial velocity estimate, m/s (default 0)")->check(Finite);
  cmd->add_flag("--skip-bad-rows", opt->skip_bad_rows, "Skip, count and report bad rows instead of stopping");
  auto guard = std::make_shared<bool>(false);
  auto guard_cfg = std::make_shared<GuardConfig<double>>();
  guard_cfg->glitch_threshold_um = 30;
  guard_cfg->reanchor_samples = 3;
  guard_cfg->stuck_travel_um = 30;
  guard_cfg->accel_range_mps2 = 39.2;
  guard_cfg->accel_stuck_samples = 20;
  guard_cfg->encoder_accel_hz = 250;
  guard_cfg->bias_tau_s = 0;
  cmd->add_flag("--guard", *guard, "Run the estimator behind the sensor guard (docs/estimators.md, sensor faults)");
  cmd->add_option("--guard-glitch-um", guard_cfg->glitch_threshold_um,
                  "guard: hold back a count this far beyond its cell from the prediction, um (0: off)")
      ->check(NonNegativeFinite)->capture_default_str();
  cmd->add_option("--guard-accel-range-mps2", guard_cfg->accel_range_mps2, "guard: the accelerometer's range, m/s^2 (0: off)")
      ->check(NonNegativeFinite)->capture_default_str();
  cmd->add_option("--guard-tracker-hz", guard_cfg->encoder_accel_hz,
                  "guard: encoder-only acceleration tracker, Hz (the accelerometer fallback; 0: off)")
      ->check(NonNegativeFinite)->capture_default_str();
  cmd->add_option("--guard-bias-tau-s", guard_cfg->bias_tau_s, "guard: accelerometer bias estimate time constant, s (0: off)")
      ->check(NonNegativeFinite)->capture_default_str();
  cmd->callback([=] {
    studies::ReplayOptions o = *opt;
    if (*guard) o.guard = *guard_cfg;
    o.kalman.mode = *kalman_mode == "time-varying" ? KalmanGainMode::time_varying : KalmanGainMode::steady_state;
    o.spec = spec_from(*flags, *step_s);
    if (oy->count()) o.initial_y_um = *init_y;
    if (ov->count()) o.initial_v_mps = *init_v;
    std::ifstream file;
    std::istream* in = &std::cin;
    if (*input != "-") {
      file.open(*input, std::ios::binary);
      if (!file) throw io::InputError("--input: cannot open '" + *input + "'");
      in = &file;
    }
    io::AtomicFile out(*output);
    const studies::ReplaySummary s = studies::replay(o, *in, *input == "-" ? "<stdin>" : *input, out.stream());
    out.commit();
    std::cerr << "rkse replay: " << s.rows << " rows, " << s.transition_resets << " transition resets, "
              << s.saturation_resets << " saturation resets, " << s.rediscretized << " off-nominal periods";
    if (s.bad_rows) std::cerr << ", " << s.bad_rows << " bad rows skipped (first: " << s.first_bad << ")";
    if (o.guard)
      std::cerr << "; guard: " << s.encoder_glitches << " glitches held back, " << s.encoder_reanchors << " re-anchors, "
                << s.encoder_stuck << " stuck-encoder samples, " << s.accel_saturated << " saturated and " << s.accel_stuck
                << " dropout samples";
    std::cerr << '\n';
  });
}

}  // namespace rkse::cli
