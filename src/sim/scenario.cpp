#include "rkse/sim/scenario.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <utility>
#include <vector>

#include "rkse/io/format.hpp"
#include "rkse/sim/toml_keys.hpp"

namespace rkse::sim {
namespace {

using namespace toml_keys;

std::vector<Field> fields(Scenario& s) {
  using C = Check;
  std::vector<Field> v;
  {
    Field f{"scenario", "name", Kind::text};
    f.str = &s.name;
    v.push_back(f);
    Field g{"seed", "value", Kind::seed};
    g.u = &s.seed;
    v.push_back(g);
  }
  auto& p = s.plant;
  v.push_back(real("plant", "mass_kg", &p.mass_kg, C::positive));
  v.push_back(real("plant", "force_constant_n_per_v", &p.force_constant_n_per_v, C::positive));
  v.push_back(real("plant", "payload_kg", &p.payload_kg, C::non_negative));
  v.push_back(real("plant", "amplifier_limit_v", &p.amplifier_limit_v, C::positive));
  v.push_back(real("plant", "travel_min_m", &p.travel_min_m, C::finite));
  v.push_back(real("plant", "travel_max_m", &p.travel_max_m, C::finite));
  v.push_back(real("plant", "initial_position_um", &p.initial_position_um, C::finite));
  v.push_back(real("plant", "initial_velocity_mps", &p.initial_velocity_mps, C::finite));
  auto& f = s.friction;
  {
    Field e{"friction", "enabled", Kind::boolean};
    e.b = &f.enabled;
    v.push_back(e);
  }
  v.push_back(real("friction", "viscous_n_s_per_m", &f.viscous_n_s_per_m, C::non_negative));
  v.push_back(real("friction", "coulomb_n", &f.coulomb_n, C::non_negative));
  v.push_back(real("friction", "static_n", &f.static_n, C::non_negative));
  v.push_back(real("friction", "stribeck_velocity_mps", &f.stribeck_velocity_mps, C::positive));
  v.push_back(real("friction", "stick_band_mps", &f.stick_band_mps, C::positive));
  v.push_back(real("friction", "ripple_amplitude_n", &f.ripple_amplitude_n, C::non_negative));
  v.push_back(real("friction", "ripple_period_m", &f.ripple_period_m, C::positive));
  v.push_back(real("friction", "ripple_phase_rad", &f.ripple_phase_rad, C::finite));
  auto& d = s.disturbance;
  v.push_back(choice("disturbance", "kind", &d.kind, {"none", "step", "sinusoid", "noise"}));
  v.push_back(real("disturbance", "amplitude_n", &d.amplitude_n, C::finite));
  v.push_back(real("disturbance", "start_time_s", &d.start_time_s, C::non_negative));
  v.push_back(real("disturbance", "frequency_hz", &d.frequency_hz, C::positive));
  v.push_back(real("disturbance", "phase_rad", &d.phase_rad, C::finite));
  v.push_back(real("disturbance", "bandwidth_hz", &d.bandwidth_hz, C::positive));
  v.push_back(real("encoder", "resolution_um", &s.encoder.resolution_um, C::positive));
  v.push_back(real("encoder", "offset_um", &s.encoder.offset_um, C::finite));
  {
    Field e{"encoder", "edge_capture", Kind::boolean};
    e.b = &s.encoder.edge_capture;
    v.push_back(e);
  }
  v.push_back(real("encoder", "edge_resolution_s", &s.encoder.edge_resolution_s, C::non_negative));
  v.push_back(real("encoder", "edge_latency_s", &s.encoder.edge_latency_s, C::non_negative));
  auto& a = s.accelerometer;
  v.push_back(real("accelerometer", "noise_variance_mps2sq", &a.noise_variance_mps2sq, C::non_negative));
  v.push_back(real("accelerometer", "noise_psd_mps2sq_per_hz", &a.noise_psd_mps2sq_per_hz, C::non_negative));
  v.push_back(real("accelerometer", "noise_asd_umps2_per_rthz", &a.noise_asd_umps2_per_rthz, C::non_negative));
  v.push_back(real("accelerometer", "noise_period_s", &a.noise_period_s, C::positive));
  v.push_back(real("accelerometer", "colored_psd_mps2sq_per_hz", &a.colored_psd_mps2sq_per_hz, C::non_negative));
  v.push_back(real("accelerometer", "colored_corner_hz", &a.colored_corner_hz, C::positive));
  {
    Field o{"accelerometer", "filter_order", Kind::integer};
    o.i = &a.filter_order;
    o.check = C::non_negative;
    v.push_back(o);
  }
  {
    Field t{"accelerometer", "noise_through_filter", Kind::boolean};
    t.b = &a.noise_through_filter;
    v.push_back(t);
  }
  v.push_back(real("accelerometer", "bandwidth_hz", &a.bandwidth_hz, C::positive));
  v.push_back(real("accelerometer", "range_mps2", &a.range_mps2, C::positive));
  v.push_back(real("accelerometer", "bias_mps2", &a.bias_mps2, C::finite));
  v.push_back(real("accelerometer", "scale_factor_error", &a.scale_factor_error, C::finite));
  v.push_back(real("accelerometer", "adc_resolution_mps2", &a.adc_resolution_mps2, C::non_negative));
  v.push_back(real("accelerometer", "bias_walk_mps2_per_sqrt_s", &a.bias_walk_mps2_per_sqrt_s, C::non_negative));
  v.push_back(real("accelerometer", "output_rate_hz", &a.output_rate_hz, C::non_negative));
  v.push_back(real("accelerometer", "latency_s", &a.latency_s, C::non_negative));
  {
    Field e{"compliance", "enabled", Kind::boolean};
    e.b = &s.compliance.enabled;
    v.push_back(e);
  }
  v.push_back(real("compliance", "frequency_hz", &s.compliance.frequency_hz, C::positive));
  v.push_back(real("compliance", "damping_ratio", &s.compliance.damping_ratio, C::non_negative));
  v.push_back(real("compliance", "mass_ratio", &s.compliance.mass_ratio, C::non_negative));
  auto& l = s.loop;
  v.push_back(real("loop", "step_s", &l.step_s, C::positive));
  v.push_back(real("loop", "estimator_period_s", &l.estimator_period_s, C::positive));
  v.push_back(real("loop", "controller_period_s", &l.controller_period_s, C::positive));
  v.push_back(real("loop", "duration_s", &l.duration_s, C::positive));
  v.push_back(real("loop", "dac_resolution_v", &l.dac_resolution_v, C::non_negative));
  v.push_back(real("loop", "estimator_jitter_s", &l.estimator_jitter_s, C::non_negative));
  v.push_back(choice("loop", "estimator_jitter_distribution", &l.estimator_jitter_distribution, {"uniform", "gaussian"}));
  auto& r = s.reference;
  v.push_back(choice("reference", "kind", &r.kind, {"none", "sinusoid", "step", "point_to_point"}));
  v.push_back(real("reference", "offset_um", &r.offset_um, C::finite));
  v.push_back(real("reference", "amplitude_um", &r.amplitude_um, C::finite));
  v.push_back(real("reference", "frequency_hz", &r.frequency_hz, C::non_negative));
  v.push_back(real("reference", "phase_rad", &r.phase_rad, C::finite));
  v.push_back(real("reference", "step_um", &r.step_um, C::finite));
  v.push_back(real("reference", "start_time_s", &r.start_time_s, C::non_negative));
  v.push_back(real("reference", "target_um", &r.target_um, C::finite));
  v.push_back(real("reference", "max_velocity_mps", &r.max_velocity_mps, C::positive));
  v.push_back(real("reference", "max_acceleration_mps2", &r.max_acceleration_mps2, C::positive));
  v.push_back(real("reference", "max_jerk_mps3", &r.max_jerk_mps3, C::positive));
  v.push_back(real("reference", "amplitude2_um", &r.amplitude2_um, C::finite));
  v.push_back(real("reference", "frequency2_hz", &r.frequency2_hz, C::non_negative));
  v.push_back(real("reference", "phase2_rad", &r.phase2_rad, C::finite));
  {
    Field f{"reference", "reciprocate", Kind::boolean};
    f.b = &r.reciprocate;
    v.push_back(f);
  }
  v.push_back(real("reference", "dwell_s", &r.dwell_s, C::non_negative));
  auto& c = s.controller;
  v.push_back(choice("controller", "kind", &c.kind, {"none", "pid"}));
  v.push_back(real("controller", "bandwidth_hz", &c.bandwidth_hz, C::positive));
  v.push_back(real("controller", "derivative_filter_hz", &c.derivative_filter_hz, C::positive));
  {
    Field ff{"controller", "acceleration_feedforward", Kind::boolean};
    ff.b = &c.acceleration_feedforward;
    v.push_back(ff);
  }
  v.push_back(real("estimator", "bandwidth_hz", &s.estimator.bandwidth_hz, C::positive));
  v.push_back(real("estimator", "zeta", &s.estimator.zeta, C::positive));
  v.push_back(choice("estimator", "discrete_form", &s.estimator.form, design::kDiscreteFormNames));
  {
    // "form_default" (the form's own), then the names of design::kTransitionRuleNames.
    Field f{"estimator", "transition_reset", Kind::choice};
    f.choices = design::choice_names(design::kTransitionRuleNames);
    f.choices.insert(f.choices.begin(), "form_default");
    auto* t = &s.estimator.transition;
    f.set_choice = [t](int k) {
      *t = k == 0 ? std::nullopt : std::optional<TransitionRule>(design::kTransitionRuleNames[k - 1].value);
    };
    f.get_choice = [t]() {
      for (std::size_t k = 0; t->has_value() && k < std::size(design::kTransitionRuleNames); ++k)
        if (design::kTransitionRuleNames[k].value == **t) return static_cast<int>(k + 1);
      return 0;
    };
    v.push_back(f);
  }
  return v;
}

// The [[fault]] keys: the one value key of each kind (nullptr: none), and the field of every
// number-valued key ("counts" is the integer one).
const char* fault_value_key(FaultKind k) {
  switch (k) {
    case FaultKind::encoder_glitch:
    case FaultKind::encoder_lost_counts: return "counts";
    case FaultKind::accel_saturation: return "range_mps2";
    case FaultKind::accel_bias_step: return "bias_mps2";
    case FaultKind::accel_bias_drift: return "drift_mps2_per_s";
    case FaultKind::late_sample: return "delay_s";
    case FaultKind::jitter: return "jitter_s";
    default: return nullptr;
  }
}
double FaultParams::*fault_real_field(const std::string& key) {
  static const std::pair<const char*, double FaultParams::*> fields[] = {
      {"start_s", &FaultParams::start_s},       {"duration_s", &FaultParams::duration_s},
      {"range_mps2", &FaultParams::range_mps2}, {"bias_mps2", &FaultParams::bias_mps2},
      {"drift_mps2_per_s", &FaultParams::drift_mps2_per_s},
      {"delay_s", &FaultParams::delay_s},       {"jitter_s", &FaultParams::jitter_s}};
  for (const auto& [name, field] : fields)
    if (key == name) return field;
  return nullptr;
}

class Loader : public KeyLoader {
 public:
  using KeyLoader::KeyLoader;

  Scenario load(std::string_view text) {
    const toml::table root = parse(text);
    Scenario s;
    KeyLoader::load(root, fields(s), [&](const std::string& sec, const toml::node& node) {
      if (sec != "fault") return false;
      load_faults(node, s);
      return true;
    });
    // The noise form is the one key given among the three.
    std::map<std::string, int> noise_keys;
    for (const char* k : {"accelerometer.noise_variance_mps2sq", "accelerometer.noise_psd_mps2sq_per_hz",
                          "accelerometer.noise_asd_umps2_per_rthz"})
      if (line(k) > 0) noise_keys[k] = line(k);
    if (noise_keys.size() > 1) {
      auto it = noise_keys.begin();
      for (auto j = noise_keys.begin(); j != noise_keys.end(); ++j)
        if (j->second > it->second) it = j;
      fail(it->second, it->first, "", "give only one of accelerometer.noise_variance_mps2sq, "
                                        "noise_psd_mps2sq_per_hz, noise_asd_umps2_per_rthz");
    }
    if (noise_keys.count("accelerometer.noise_psd_mps2sq_per_hz")) s.accelerometer.noise_form = NoiseForm::psd;
    else if (noise_keys.count("accelerometer.noise_asd_umps2_per_rthz")) s.accelerometer.noise_form = NoiseForm::asd_um;
    else s.accelerometer.noise_form = NoiseForm::variance_per_sample;
    try {
      validate(s);
    } catch (const ConfigError& e) {
      const int at = line(e.parameter());
      if (at == 0 && e.parameter().rfind("fault[", 0) == 0)  // a [[fault]] key that was not given: at its table
        fail(line(e.parameter().substr(0, e.parameter().find(']') + 1)), e.parameter(), e.value() + " (not given)", e.reason());
      if (at == 0) fail(0, e.parameter(), e.value() + " (default)", e.reason());
      fail(at, e.parameter(), e.value(), e.reason());
    }
    return s;
  }

 private:
  // [[fault]] tables: kind, start_s, duration_s and the one value key of the kind.
  void load_faults(const toml::node& node, Scenario& s) {
    const int line0 = static_cast<int>(node.source().begin.line);
    const toml::array* arr = node.as_array();
    if (!arr || !arr->is_array_of_tables()) fail(line0, "fault", node_text(node), "must be an array of tables [[fault]]");
    for (std::size_t i = 0; i < arr->size(); ++i) {
      const toml::table& t = *(*arr)[i].as_table();
      const std::string name = "fault[" + std::to_string(i + 1) + "]";
      const int tline = static_cast<int>(t.source().begin.line);
      record(name, tline);
      FaultParams f;
      const toml::node* kind = t.get("kind");
      std::string list;
      for (int k = 0; k < kKinds; ++k) list += (k ? ", \"" : "\"") + std::string(fault_name(static_cast<FaultKind>(k))) + "\"";
      if (!kind) fail(tline, name + ".kind", "", "missing: must be one of " + list);
      const int kline = static_cast<int>(kind->source().begin.line);
      bool known = false;
      if (auto str = kind->as_string())
        for (int k = 0; k < kKinds; ++k)
          if (str->get() == fault_name(static_cast<FaultKind>(k))) {
            f.kind = static_cast<FaultKind>(k);
            known = true;
          }
      if (!known) fail(kline, name + ".kind", node_text(*kind), "must be one of " + list);
      const char* value_key = fault_value_key(f.kind);
      for (auto&& [k, v] : t) {
        const std::string key(k.str());
        const std::string dotted = name + "." + key;
        const int line = static_cast<int>(v.source().begin.line);
        record(dotted, line);
        if (key == "kind") continue;
        const std::string text = node_text(v);
        double x = 0;
        const bool is_number = v.is_floating_point() || v.is_integer();
        if (auto fp = v.as_floating_point()) x = fp->get();
        else if (auto in = v.as_integer()) x = static_cast<double>(in->get());
        if (double FaultParams::*field = fault_real_field(key)) {
          if (key != "start_s" && key != "duration_s" && (!value_key || key != value_key))
            fail(line, dotted, text, std::string("does not apply to kind \"") + fault_name(f.kind) + "\"");
          if (!is_number) fail(line, dotted, text, "must be a number");
          if (!std::isfinite(x)) fail(line, dotted, text, "must be finite");
          f.*field = x;
        } else if (key == "counts") {
          if (!value_key || key != value_key)
            fail(line, dotted, text, std::string("does not apply to kind \"") + fault_name(f.kind) + "\"");
          auto in = v.as_integer();
          if (!in) fail(line, dotted, text, "must be an integer");
          f.counts = in->get();
        } else {
          fail(line, dotted, text, "unknown key (kind, start_s, duration_s" + (value_key ? ", " + std::string(value_key) : std::string()) + ")");
        }
      }
      s.faults.push_back(f);
    }
  }
  static constexpr int kKinds = kFaultKinds;
};

std::string quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

// A TOML float in shortest round-trip form.
std::string real_text(double x) {
  std::string t = io::format_double(x);
  if (t.find_first_of(".en") == std::string::npos) t += ".0";
  return t;
}

}  // namespace

Scenario load_scenario_string(std::string_view text, const std::string& source_name) {
  return Loader(source_name).load(text);
}

Scenario load_scenario_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(path + ": cannot open scenario file", path, 0, "");
  std::ostringstream ss;
  ss << in.rdbuf();
  return load_scenario_string(ss.str(), path);
}

std::string scenario_to_toml(const Scenario& s_in) {
  Scenario s = s_in;
  std::vector<Field> table = fields(s);
  const NoiseForm form = s.accelerometer.noise_form;
  std::ostringstream os;
  std::string section;
  for (const Field& f : table) {
    const std::string dk = f.dotted();
    if ((dk == "accelerometer.noise_variance_mps2sq" && form != NoiseForm::variance_per_sample) ||
        (dk == "accelerometer.noise_psd_mps2sq_per_hz" && form != NoiseForm::psd) ||
        (dk == "accelerometer.noise_asd_umps2_per_rthz" && form != NoiseForm::asd_um))
      continue;
    if (f.section != section) {
      os << (section.empty() ? "" : "\n") << "[" << f.section << "]\n";
      section = f.section;
    }
    os << f.key << " = ";
    switch (f.kind) {
      case Kind::real: os << real_text(*f.d); break;
      case Kind::integer: os << *f.i; break;
      case Kind::seed: os << static_cast<std::int64_t>(*f.u & 0x7fffffffffffffffull); break;
      case Kind::boolean: os << (*f.b ? "true" : "false"); break;
      case Kind::text: os << quote(*f.str); break;
      case Kind::choice: os << quote(f.choices.at(static_cast<std::size_t>(f.get_choice()))); break;
      case Kind::complex_list: break;  // (no scenario key is one)
    }
    os << "\n";
  }
  for (const FaultParams& f : s.faults) {
    os << "\n[[fault]]\nkind = " << quote(fault_name(f.kind)) << "\nstart_s = " << real_text(f.start_s)
       << "\nduration_s = " << real_text(f.duration_s) << "\n";
    if (const char* key = fault_value_key(f.kind)) {
      os << key << " = ";
      if (double FaultParams::*field = fault_real_field(key)) os << real_text(f.*field) << "\n";
      else os << f.counts << "\n";
    }
  }
  return os.str();
}

}  // namespace rkse::sim
