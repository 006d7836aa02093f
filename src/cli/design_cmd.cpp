#include "design_cmd.hpp"

#include <fstream>
#include <iomanip>
#include <iterator>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <map>
#include <optional>
#include <type_traits>
#include <variant>
#include <vector>

#include "cli_common.hpp"
#include "rkse/design/control.hpp"
#include "rkse/design/kinematic.hpp"
#include "rkse/design/names.hpp"
#include "rkse/io/atomic_file.hpp"
#include "rkse/io/emit_c.hpp"
#include "rkse/io/errors.hpp"
#include "rkse/io/format.hpp"
#include "rkse/estimators/registry.hpp"
#include "rkse/sim/stage.hpp"

namespace rkse::cli {

void add_estimator_flags(CLI::App* cmd, EstimatorFlags& f) {
  cmd->add_option("--bandwidth-hz", f.bandwidth_hz, "sse/rkse: estimator bandwidth f_n of eq. (33), Hz")->check(PositiveFinite)->capture_default_str();
  cmd->add_option("--zeta", f.zeta, "sse/rkse: damping zeta of eq. (33)")->check(PositiveFinite)->capture_default_str();
  cmd->add_option("--resolution-um", f.resolution_um, "Encoder resolution Delta, um")->check(PositiveFinite)->capture_default_str();
  cmd->add_option("--ky", f.ky, "Position scale k_y, um per m")->check(PositiveFinite)->capture_default_str();
  cmd->add_option("--reset-interval-s", f.reset_interval_s, "rkse: saturation reset interval T, s (0: every sample)")
      ->check(NonNegativeFinite)->capture_default_str();
  cmd->add_option("--reset-direction", f.direction, "rkse: reset direction H: paper (eq. 17-18), balanced, position")
      ->check(CLI::IsMember(design::choice_names(design::kResetDirectionNames)))
      ->capture_default_str();
  cmd->add_option("--discrete-form", f.form,
                  "sse/rkse: current: predict with a_m, correct with the newest count (poles exp(lambda h)); paper: the "
                  "continuous estimator (15) over each period with the count held (docs/estimators.md)")
      ->check(CLI::IsMember(design::choice_names(design::kDiscreteFormNames)))->capture_default_str();
  cmd->add_option("--transition-reset", f.transition,
                  "rkse: transition reset (26): boundary (the paper's; default of the paper form) or if_outside (only an "
                  "estimate not yet in the new cell is moved; default of the current form)")
      ->check(CLI::IsMember(design::choice_names(design::kTransitionRuleNames)));
}

design::KinematicSpec spec_from(const EstimatorFlags& f, double step_s) {
  design::KinematicSpec s;
  s.bandwidth_hz = f.bandwidth_hz;
  s.zeta = f.zeta;
  s.resolution_um = f.resolution_um;
  s.ky = f.ky;
  s.step_s = step_s;
  s.reset_interval_s = f.reset_interval_s;
  s.direction = design::parse_reset_direction("reset_direction", f.direction);
  s.form = design::parse_form("discrete_form", f.form);
  if (!f.transition.empty()) s.transition = design::parse_transition("transition_reset", f.transition);
  return s;
}

void add_guard_flags(CLI::App* cmd, GuardFlags& f, const std::string& what) {
  design::GuardSpec& gs = f.spec;
  CLI::Option* on = cmd->add_flag("--guard", f.on, what);
  f.edge = cmd->add_option("--guard-glitch-um", f.edge_um,
                           "guard: how far a count may lie beyond the positions the motion allows before it is a fault, um "
                           "(the encoder's edge error; default a quarter of the resolution)")
               ->check(NonNegativeFinite)->needs(on);
  f.noise = cmd->add_option("--guard-accel-noise-mps2", f.noise_mps2, "guard: std of one accelerometer sample's noise, m/s^2")
                ->check(NonNegativeFinite)->needs(on);
  f.adc = cmd->add_option("--guard-adc-step-mps2", f.adc_mps2, "guard: the accelerometer's quantisation step, m/s^2")
              ->check(NonNegativeFinite)->needs(on);
  cmd->add_option("--guard-accel-bias-mps2", gs.accel_bias_mps2, "guard: bound of the accelerometer's uncompensated bias, m/s^2")
      ->check(NonNegativeFinite)->capture_default_str()->needs(on);
  cmd->add_option("--guard-accel-range-mps2", gs.accel_range_mps2, "guard: the accelerometer's range, m/s^2 (0: off)")
      ->check(NonNegativeFinite)->capture_default_str()->needs(on);
  f.dropout = cmd->add_option("--guard-dropout-samples", f.dropout_samples,
                              "guard: identical a_m samples taken as a dropout (default: derived from the noise and the ADC "
                              "step; 0: off)")
                  ->check(CLI::Range(0, tools::kMaxDropoutSamples))->needs(on);
  f.tracker = cmd->add_option("--guard-tracker-hz", f.tracker_hz,
                              "guard: encoder-only acceleration tracker, Hz (the accelerometer fallback; default 250, at most "
                              "a quarter of the sample rate; 0: off)")
                  ->check(NonNegativeFinite)->needs(on);
  cmd->add_option("--guard-bias-tau-s", gs.bias_tau_s, "guard: accelerometer bias estimate time constant, s (0: off)")
      ->check(NonNegativeFinite)->capture_default_str()->needs(on);
}

design::GuardSpec guard_spec_from(const GuardFlags& f) {
  design::GuardSpec g = f.spec;
  if (f.noise->count()) g.accel_noise_mps2 = f.noise_mps2;
  if (f.adc->count()) g.adc_step_mps2 = f.adc_mps2;
  if (f.edge->count()) g.edge_allowance_um = f.edge_um;
  if (f.tracker->count()) g.tracker_hz = f.tracker_hz;
  if (f.dropout->count()) {
    if (f.dropout_samples == 1) throw io::InputError("--guard-dropout-samples: 1 is not a run (0: off, or at least 2)");
    g.accel_stuck_samples = f.dropout_samples;
  }
  return g;
}

namespace {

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

// "bandwidth_hz" -> "--bandwidth-hz": a registry setting's flag.
std::string flag_of(const std::string& setting) {
  std::string f = "--" + setting;
  for (char& c : f)
    if (c == '_') c = '-';
  return f;
}

// The registry's settings that `rkse design` has flags of its own for (EstimatorFlags: the servo's
// and the printed design's kinematic estimator); the other settings get text flags as rkse replay's.
constexpr const char* kKinematicSettings[] = {"bandwidth_hz", "zeta", "reset_interval_s", "reset_direction", "transition_reset"};
bool is_kinematic_setting(const std::string& name) {
  for (const char* k : kKinematicSettings)
    if (name == k) return true;
  return false;
}
// Whether a row on the emit-c surface takes setting `name` (the particle filter's do not: a
// setting no emitted estimator takes gets no flag).
bool emitted_setting(const std::string& name) {
  for (const estimators::Kind& k : estimators::kinds())
    if (k.on(estimators::kEmitC) && k.takes(name)) return true;
  return false;
}

// The coefficients of the estimator the registry designed for row k, as the emitter takes them.
io::EstimatorHeader estimator_header(const estimators::Kind& k, const estimators::AnyEstimator<double>& e) {
  io::EstimatorHeader h;
  h.estimator = k.name;
  h.what = k.what;
  h.edge = k.edge;
  std::visit(
      [&](const auto& x) {
        using E = std::decay_t<decltype(x)>;
        if constexpr (std::is_same<E, KinematicEstimator<double>>::value)
          h.coeffs = io::KinematicCoeffsAndMode{x.coeffs(), x.mode()};
        else if constexpr (std::is_same<E, Kkf<double>>::value)
          h.coeffs = io::KalmanCoeffsAndStates{x.coeffs(), false};
        else if constexpr (std::is_same<E, KkfBias<double>>::value)
          h.coeffs = io::KalmanCoeffsAndStates{x.coeffs(), true};
        else if constexpr (std::is_same<E, estimators::ParticleFilter<double>>::value)
          throw io::InputError(std::string("--estimator ") + k.name + ": not a real-time estimator");
        else
          h.coeffs = x.coeffs();
      },
      e.variant());
  return h;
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
      ->check(CLI::IsMember(design::choice_names(design::kExperimentNames)))->capture_default_str()->needs(emit_opt);
  cmd->add_option("--estimator-ratio", *ratio, "With --emit-c: estimator ticks per controller tick N")
      ->check(CLI::Range(1, 1000))->capture_default_str()->needs(emit_opt);
  auto c_name = std::make_shared<std::string>("rkse_design");
  cmd->add_option("--c-name", *c_name,
                  "With --emit-c: the C name of the coefficients, NAME_servo, and the prefix of the macros (one per axis)")
      ->capture_default_str()->needs(emit_opt);
  auto stage = std::make_shared<std::string>();
  cmd->add_option("--stage", *stage,
                  "With --emit-c: the servo of your own stage from a TOML stage file (mass, force constant, resolution, "
                  "periods, IMP poles, DOB, estimator; docs/target.md) instead of the paper's with the flags")
      ->needs(emit_opt);
  // --estimator: one real-time estimator's coefficients instead of the servo's (docs/target.md),
  // a row of the registry on the emit-c surface, with its settings: the kinematic flags above and
  // the registry's other settings as text, checked by the registry for the row.
  auto estimator = std::make_shared<std::string>();
  auto settings = std::make_shared<std::map<std::string, std::string>>();
  cmd->add_option("--estimator", *estimator,
                  "With --emit-c: that estimator's coefficients alone (the C API's rkse_f_<object>_configure) instead of "
                  "the servo's, with its own settings: " + estimators::names(estimators::kEmitC))
      ->check(CLI::IsMember(estimators::name_list(estimators::kEmitC)))->needs(emit_opt);
  for (const estimators::SettingInfo& st : estimators::setting_table()) {
    if (is_kinematic_setting(st.name) || !emitted_setting(st.name)) continue;
    cmd->add_option(flag_of(st.name), (*settings)[st.name], std::string("With --estimator: ") + st.help +
                                                                (*st.unit ? ", " + std::string(st.unit) : std::string()))
        ->option_text(st.type == estimators::SettingType::choice ? "TEXT" : "NUMBER")->needs(emit_opt);
  }
  auto guard = std::make_shared<GuardFlags>();
  add_guard_flags(cmd, *guard,
                  "With --emit-c: also the sensor guard's configuration for the estimator (<name>_guard; needs "
                  "--guard-accel-noise-mps2; with --stage too; docs/estimators.md, sensor faults)");
  cmd->callback([cmd, flags, step_s, json, emit, use_float, experiment, ratio, c_name, stage, guard, estimator, settings] {
    // The registry's other settings are the chosen estimator's: without --estimator they are refused.
    if (estimator->empty())
      for (const estimators::SettingInfo& st : estimators::setting_table())
        if (!is_kinematic_setting(st.name) && emitted_setting(st.name) && cmd->get_option(flag_of(st.name))->count() > 0)
          throw io::InputError(flag_of(st.name) + ": needs --estimator (a setting of " + estimators::setting_users(st.name) + ")");
    if (guard->on && emit->empty()) throw io::InputError("--guard: needs --emit-c (the guard's configuration is emitted with the servo's)");
    if (emit->empty()) return print_design(design::design_kinematic(spec_from(*flags, *step_s)), *json);
    if (guard->on && !guard->noise->count())
      throw io::InputError("--guard-accel-noise-mps2: needed with --guard (the std of one accelerometer sample's noise, m/s^2)");
    if (!estimator->empty()) {
      for (const char* servo : {"stage", "experiment", "estimator-ratio", "discrete-form"})
        if (cmd->get_option(std::string("--") + servo)->count())
          throw io::InputError(std::string("--") + servo + ": not with --estimator (" +
                               (std::string(servo) == "discrete-form" ? "the row names its form: rkse, rkse_paper" : "a setting of the servo") + ")");
      const estimators::Kind& k = estimators::kind(*estimator, "--estimator");
      // Every setting given, checked by the registry for the row (one it does not take is an error).
      std::vector<std::pair<std::string, estimators::Value>> values;
      for (const estimators::SettingInfo& st : estimators::setting_table()) {
        if (!is_kinematic_setting(st.name) && !emitted_setting(st.name)) continue;
        const CLI::Option* op = cmd->get_option(flag_of(st.name));
        if (op->count() == 0) continue;
        values.emplace_back(st.name, estimators::Value(is_kinematic_setting(st.name) ? op->results().front() : settings->at(st.name)));
      }
      estimators::Settings set = estimators::defaults(k);
      try {
        estimators::apply_settings(k, set, values, flag_of, "--estimator");
      } catch (const estimators::SettingError& e) {
        throw io::InputError(e.what());
      }
      const estimators::AnyEstimator<double> e = estimators::make(k, set, {flags->resolution_um, *step_s, flags->ky});
      const io::EstimatorHeader h = estimator_header(k, e);
      std::string provenance = "rkse design --emit-c --estimator " + *estimator;
      for (const CLI::Option* op : cmd->get_options()) {
        if (op->count() == 0 || op->get_lnames().empty()) continue;
        const std::string n = op->get_lnames().front();
        if (n == "emit-c" || n == "estimator" || n == "c-name" || n == "float") continue;
        provenance += " --" + n;
        for (const std::string& r : op->results()) provenance += " " + r;
      }
      if (!io::is_c_identifier(*c_name)) throw io::InputError("--c-name: '" + *c_name + "' is not a C identifier");
      std::optional<design::GuardDesign> gd;
      if (guard->on) {
        const auto* kin = std::get_if<io::KinematicCoeffsAndMode>(&h.coeffs);
        if (kin == nullptr || h.edge)
          throw io::InputError("--guard: the C API guards the SSE/RKSE stepped without edge times, not " + *estimator);
        design::GuardSpec g = guard_spec_from(*guard);
        if (!guard->tracker->count()) g.tracker_hz = tools::default_tracker_hz(kin->coeffs.step_s);
        gd = tools::design_guard_flags(g, kin->coeffs);
      }
      io::AtomicFile out(*emit);
      io::emit_c_estimator_header(h, *use_float, out.stream(), *c_name, provenance, gd ? &gd->config : nullptr);
      out.commit();
      return;
    }
    std::string provenance;
    design::ServoDesign d;
    if (!stage->empty()) {
      // The stage file describes the whole servo: a flag beside it would be ignored. The guard's
      // flags describe the sensors, which the stage file does not: they go with it.
      for (const CLI::Option* op : cmd->get_options()) {
        if (op->count() == 0 || op->get_lnames().empty()) continue;
        const std::string& name = op->get_lnames().front();
        if (name != "emit-c" && name != "float" && name != "stage" && name != "c-name" && name.rfind("guard", 0) != 0)
          throw io::InputError("--" + name + ": not with --stage (the stage file sets the servo)");
      }
      d = sim::design_stage_file(*stage);
      provenance = "rkse design --emit-c --stage " + *stage;
    } else {
      design::ServoSpec s;
      s.experiment = design::require_choice(design::kExperimentNames, "experiment", *experiment);
      s.estimator = spec_from(*flags, *step_s);
      s.estimator_ratio = *ratio;
      s.step_s = *step_s * *ratio;
      try {
        d = design::design_servo(s);
      } catch (const design::DesignError& e) {  // the estimator's flags are its fields: --bandwidth-hz
        const std::string prefix = "estimator.";
        if (e.parameter().rfind(prefix, 0) != 0) throw;
        throw design::DesignError(e.parameter().substr(prefix.size()), std::string(e.what()).substr(e.parameter().size() + 2));
      }
      provenance = "rkse design --emit-c: experiment " + *experiment + ", --step-s " + io::format_double(*step_s) +
                   ", --estimator-ratio " + std::to_string(*ratio);
    }
    if (!io::is_c_identifier(*c_name)) throw io::InputError("--c-name: '" + *c_name + "' is not a C identifier");
    // The guard of the servo's estimator (its Delta, period and k_y), the tracker's default as
    // rkse replay's.
    std::optional<design::GuardDesign> gd;
    if (guard->on) {
      design::GuardSpec g = guard_spec_from(*guard);
      if (!guard->tracker->count()) g.tracker_hz = tools::default_tracker_hz(d.coeffs.estimator.step_s);
      gd = tools::design_guard_flags(g, d.coeffs.estimator);
      provenance += ", --guard";
    }
    io::AtomicFile out(*emit);
    io::emit_c_header(d, *use_float, out.stream(), *c_name, provenance, gd ? &gd->config : nullptr);
    out.commit();
  });
}

}  // namespace rkse::cli
