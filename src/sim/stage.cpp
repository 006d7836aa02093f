#include "rkse/sim/stage.hpp"

#include <fstream>
#include <sstream>
#include <utility>

#include "rkse/design/errors.hpp"
#include "rkse/design/names.hpp"
#include "rkse/io/format.hpp"
#include "rkse/sim/toml_keys.hpp"

namespace rkse::sim {

namespace {

using namespace toml_keys;

// A stage file's key and the ServoSpec field it sets, as design::design_servo's errors name it.
struct StageKey {
  Field field;
  std::string target;
};

// The one list of the stage file's keys. `reference_hz` holds imp.reference_frequency_hz (the
// spec has w0 in rad/s).
std::vector<StageKey> stage_table(design::ServoSpec& s, double& reference_hz) {
  using C = Check;
  std::vector<StageKey> v;
  v.push_back({choice("servo", "experiment", &s.experiment, design::kExperimentNames), "experiment"});
  v.push_back({real("servo", "step_s", &s.step_s, C::positive), "step_s"});
  v.push_back({integer("servo", "estimator_ratio", &s.estimator_ratio, C::positive), "estimator_ratio"});
  v.push_back({real("servo", "u_limit_v", &s.u_limit_v, C::positive), "u_limit_v"});
  v.push_back({real("plant", "mass_kg", &s.plant.mass_kg, C::positive), "plant.mass_kg"});
  v.push_back({real("plant", "force_constant_n_per_v", &s.plant.kf_n_per_v, C::positive), "plant.kf_n_per_v"});
  v.push_back({real("encoder", "resolution_um", &s.estimator.resolution_um, C::positive), "estimator.resolution_um"});
  v.push_back({real("encoder", "offset_um", &s.encoder_offset_um, C::finite), "encoder_offset_um"});
  auto& e = s.estimator;
  v.push_back({real("estimator", "bandwidth_hz", &e.bandwidth_hz, C::positive), "estimator.bandwidth_hz"});
  v.push_back({real("estimator", "zeta", &e.zeta, C::positive), "estimator.zeta"});
  v.push_back({choice("estimator", "discrete_form", &e.form, design::kDiscreteFormNames), "estimator.discrete_form"});
  {
    Field f{"estimator", "transition_reset", Kind::choice};  // optional: the form's default
    f.choices = design::choice_names(design::kTransitionRuleNames);
    f.set_choice = [&e](int k) { e.transition = design::kTransitionRuleNames[k].value; };
    f.get_choice = [&e] { return e.transition.value_or(design::default_transition(e.form)) == TransitionRule::boundary ? 0 : 1; };
    v.push_back({f, "estimator.transition_reset"});
  }
  v.push_back({real("estimator", "reset_interval_s", &e.reset_interval_s, C::non_negative), "estimator.reset_interval_s"});
  v.push_back({choice("estimator", "reset_direction", &e.direction, design::kResetDirectionNames), "estimator.reset_direction"});
  {
    Field f{"imp", "poles_rad_s", Kind::complex_list};
    f.z = &s.imp.poles;
    v.push_back({f, "imp.poles"});
  }
  v.push_back({real("imp", "reference_frequency_hz", &reference_hz, C::positive), "imp.w0_rad_s"});
  v.push_back({choice("imp", "discretisation", &s.imp.method, design::kImpDiscretisationNames), "imp.method"});
  v.push_back({real("accel_dob", "bandwidth_hz", &s.accel_dob.bandwidth_hz, C::positive), "accel_dob.bandwidth_hz"});
  v.push_back({choice("accel_dob", "discretisation", &s.accel_dob.method, design::kAccelDobDiscretisationNames),
               "accel_dob.method"});
  v.push_back({real("position_dob", "tau_s", &s.position_dob.tau_s, C::positive), "position_dob.tau_s"});
  return v;
}

// A value not given, as messages show it.
std::string default_text(const Field& f) {
  switch (f.kind) {
    case Kind::real: return io::format_double(*f.d);
    case Kind::integer: return std::to_string(*f.i);
    case Kind::choice: return "\"" + f.choices.at(static_cast<std::size_t>(f.get_choice())) + "\"";
    default: return "<array>";
  }
}

design::ServoDesign design_stage(std::string_view text, const std::string& source) {
  KeyLoader loader(source);
  const toml::table root = loader.parse(text);
  design::ServoSpec s;
  double reference_hz = s.imp.w0_rad_s / kTwoPi;
  const std::vector<StageKey> table = stage_table(s, reference_hz);
  std::vector<Field> fields;
  for (const StageKey& k : table) fields.push_back(k.field);
  loader.load(root, fields);
  if (loader.line("imp.reference_frequency_hz") > 0) s.imp.w0_rad_s = kTwoPi * reference_hz;
  // A DOB section of the other experiment would be silently ignored: refused.
  const char* other = s.experiment == design::Experiment::a ? "position_dob" : "accel_dob";
  for (const Field& f : fields)
    if (f.section == other && loader.line(f.dotted()) > 0)
      loader.fail(loader.line(f.dotted()), f.dotted(), loader.text(f.dotted()),
                  std::string("applies to experiment \"") + (s.experiment == design::Experiment::a ? "b" : "a") +
                      "\" only (servo.experiment = \"" + design::choice_name(design::kExperimentNames, s.experiment) + "\")");
  try {
    return design::design_servo(s);
  } catch (const design::DesignError& e) {
    // Under the key the value came from: "= 5000: bandwidth ..." -> value 5000, reason "bandwidth ...".
    std::string reason = std::string(e.what()).substr(e.parameter().size() + 2);
    if (reason.rfind("= ", 0) == 0 && reason.find(": ") != std::string::npos) reason = reason.substr(reason.find(": ") + 2);
    for (const StageKey& k : table)
      if (k.target == e.parameter()) {
        const std::string key = k.field.dotted();
        const int line = loader.line(key);
        loader.fail(line, key, line > 0 ? loader.text(key) : default_text(k.field) + " (default)", reason);
      }
    loader.fail(0, e.parameter(), "", reason);
  }
}

}  // namespace

design::ServoDesign design_stage_string(std::string_view text, const std::string& source_name) {
  return design_stage(text, source_name);
}

design::ServoDesign design_stage_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(path + ": cannot open stage file", path, 0, "");
  std::ostringstream ss;
  ss << in.rdbuf();
  return design_stage(ss.str(), path);
}

}  // namespace rkse::sim
