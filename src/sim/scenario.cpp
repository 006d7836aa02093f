#include "rkse/sim/scenario.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <toml++/toml.h>
#include <utility>
#include <vector>

#include "rkse/io/format.hpp"

namespace rkse::sim {
namespace {

enum class Check { finite, positive, non_negative };
enum class Kind { real, integer, boolean, choice, text, seed };

struct Field {
  Field(std::string sec, std::string k, Kind kd) : section(std::move(sec)), key(std::move(k)), kind(kd) {}
  std::string section, key;
  Kind kind;
  double* d = nullptr;
  int* i = nullptr;
  bool* b = nullptr;
  std::string* str = nullptr;
  std::uint64_t* u = nullptr;
  Check check = Check::finite;
  std::vector<std::string> choices;
  std::function<void(int)> set_choice;
  std::function<int()> get_choice;
  std::string dotted() const { return section + "." + key; }
};

template <class E>
Field choice(const std::string& sec, const std::string& key, E* e, std::vector<std::string> names) {
  Field f{sec, key, Kind::choice};
  f.choices = std::move(names);
  f.set_choice = [e](int k) { *e = static_cast<E>(k); };
  f.get_choice = [e]() { return static_cast<int>(*e); };
  return f;
}
Field real(const std::string& sec, const std::string& key, double* d, Check c) {
  Field f{sec, key, Kind::real};
  f.d = d;
  f.check = c;
  return f;
}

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
  auto& l = s.loop;
  v.push_back(real("loop", "step_s", &l.step_s, C::positive));
  v.push_back(real("loop", "estimator_period_s", &l.estimator_period_s, C::positive));
  v.push_back(real("loop", "controller_period_s", &l.controller_period_s, C::positive));
  v.push_back(real("loop", "duration_s", &l.duration_s, C::positive));
  v.push_back(real("loop", "dac_resolution_v", &l.dac_resolution_v, C::non_negative));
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
  // The names in the order of the enumerators (rkse::DiscreteForm, rkse::TransitionRule).
  v.push_back(choice("estimator", "discrete_form", &s.estimator.form, {"paper", "current"}));
  {
    Field f{"estimator", "transition_reset", Kind::choice};
    f.choices = {"form_default", "boundary", "if_outside"};  // 1 + the enumerator
    auto* t = &s.estimator.transition;
    f.set_choice = [t](int k) { *t = k == 0 ? std::nullopt : std::optional<TransitionRule>(static_cast<TransitionRule>(k - 1)); };
    f.get_choice = [t]() { return t->has_value() ? 1 + static_cast<int>(**t) : 0; };
    v.push_back(f);
  }
  return v;
}

std::string node_text(const toml::node& n) {
  if (n.is_table()) return "<table>";
  if (n.is_array()) return "<array>";
  if (auto x = n.as_floating_point()) return io::format_double(x->get());
  if (auto x = n.as_integer()) return std::to_string(x->get());
  if (auto x = n.as_boolean()) return x->get() ? "true" : "false";
  if (auto x = n.as_string()) {
    std::string t = "\"" + x->get() + "\"";
    for (char& ch : t)
      if (ch == '\n' || ch == '\r') ch = ' ';
    return t;
  }
  return "<date/time>";
}

const char* type_name(Kind k) {
  switch (k) {
    case Kind::real: return "a number";
    case Kind::integer: return "an integer";
    case Kind::boolean: return "a boolean";
    case Kind::choice: return "a string";
    case Kind::text: return "a string";
    case Kind::seed: return "an integer";
  }
  return "a value";
}

// The [[fault]] keys: the one value key of each kind (nullptr: none), and the field of every
// number-valued key ("counts" is the integer one).
const char* fault_value_key(FaultKind k) {
  switch (k) {
    case FaultKind::encoder_glitch:
    case FaultKind::encoder_lost_counts: return "counts";
    case FaultKind::accel_saturation: return "range_mps2";
    case FaultKind::accel_bias_step: return "bias_mps2";
    case FaultKind::late_sample: return "delay_s";
    case FaultKind::jitter: return "jitter_s";
    default: return nullptr;
  }
}
double FaultParams::*fault_real_field(const std::string& key) {
  static const std::pair<const char*, double FaultParams::*> fields[] = {
      {"start_s", &FaultParams::start_s},       {"duration_s", &FaultParams::duration_s},
      {"range_mps2", &FaultParams::range_mps2}, {"bias_mps2", &FaultParams::bias_mps2},
      {"delay_s", &FaultParams::delay_s},       {"jitter_s", &FaultParams::jitter_s}};
  for (const auto& [name, field] : fields)
    if (key == name) return field;
  return nullptr;
}

class Loader {
 public:
  explicit Loader(std::string source) : src_(std::move(source)) {}

  [[noreturn]] void fail(int line, const std::string& key, const std::string& value, const std::string& why) const {
    std::string msg = src_ + ":" + (line > 0 ? std::to_string(line) + ":" : std::string()) + " key '" + key + "'";
    if (!value.empty()) msg += " = " + value;
    msg += ": " + why;
    throw ScenarioError(msg, src_, line, key);
  }

  // TOML 1.0 forbids control characters other than tab (and CR/LF as line ends) everywhere.
  // toml++ 3.3 asserts on some control characters inside table headers and reaches
  // __builtin_unreachable on some non-ASCII text in bare keys and in strings (all found by
  // tests/fuzz; regression tests in tests/sim), so control characters are rejected everywhere and
  // non-ASCII text everywhere but in comments (where "um" may be written "\u00b5m"), with the
  // line, before the parser sees them. Scenario keys and values are ASCII.
  void reject_unsafe_bytes(std::string_view text) const {
    enum class In { code, comment, basic, literal, ml_basic, ml_literal } in = In::code;
    int line = 1;
    for (std::size_t i = 0; i < text.size(); ++i) {
      const auto b = static_cast<unsigned char>(text[i]);
      const bool multiline = in == In::ml_basic || in == In::ml_literal;
      if ((b < 0x20 && b != '\t' && b != '\r' && b != '\n') || b == 0x7f) {
        char hex[8];
        std::snprintf(hex, sizeof hex, "0x%02x", b);
        throw ScenarioError(src_ + ":" + std::to_string(line) + ": control character " + hex + " is not allowed in TOML", src_,
                            line, "");
      }
      if (b == '\n') {
        ++line;
        if (!multiline) in = In::code;
        continue;
      }
      const auto starts = [&](const char* tok) { return text.substr(i, std::strlen(tok)) == tok; };
      if (b >= 0x80 && in != In::comment)
        throw ScenarioError(src_ + ":" + std::to_string(line) + ": non-ASCII character outside a comment (scenario files are ASCII)",
                            src_, line, "");
      switch (in) {
        case In::code:
          if (b == '#') in = In::comment;
          else if (starts("\"\"\"")) { in = In::ml_basic; i += 2; }
          else if (starts("\'\'\'")) { in = In::ml_literal; i += 2; }
          else if (b == '"') in = In::basic;
          else if (b == '\'') in = In::literal;
          break;
        case In::comment: break;
        case In::basic:
          if (b == '\\') ++i;
          else if (b == '"') in = In::code;
          break;
        case In::literal:
          if (b == '\'') in = In::code;
          break;
        case In::ml_basic:
          if (b == '\\') ++i;
          else if (starts("\"\"\"")) { in = In::code; i += 2; }
          break;
        case In::ml_literal:
          if (starts("\'\'\'")) { in = In::code; i += 2; }
          break;
      }
    }
  }

  Scenario load(std::string_view text) {
    reject_unsafe_bytes(text);
    toml::table root;
    try {
      root = toml::parse(text, src_);
    } catch (const toml::parse_error& e) {
      const int line = static_cast<int>(e.source().begin.line);
      std::string desc(e.description());
      for (char& ch : desc)
        if (ch == '\n') ch = ' ';
      throw ScenarioError(src_ + ":" + std::to_string(line) + ": TOML parse error: " + desc, src_, line, "");
    }
    Scenario s;
    std::vector<Field> table = fields(s);
    std::map<std::string, const Field*> by_key;
    std::map<std::string, bool> sections;
    for (const Field& f : table) {
      by_key[f.dotted()] = &f;
      sections[f.section] = true;
    }
    std::map<std::string, int> noise_keys;
    for (auto&& [sec_key, sec_node] : root) {
      const std::string sec(sec_key.str());
      const int sec_line = static_cast<int>(sec_node.source().begin.line);
      if (sec == "fault") {
        load_faults(sec_node, s);
        continue;
      }
      if (!sections.count(sec)) fail(sec_line, sec, node_text(sec_node), "unknown section or key");
      const toml::table* tbl = sec_node.as_table();
      if (!tbl) fail(sec_line, sec, node_text(sec_node), "must be a table [" + sec + "]");
      for (auto&& [k, node] : *tbl) {
        const std::string dotted = sec + "." + std::string(k.str());
        const int line = static_cast<int>(node.source().begin.line);
        auto it = by_key.find(dotted);
        if (it == by_key.end()) fail(line, dotted, node_text(node), "unknown key");
        set(*it->second, node, dotted, line);
        lines_[dotted] = line;
        if (dotted == "accelerometer.noise_variance_mps2sq" || dotted == "accelerometer.noise_psd_mps2sq_per_hz" ||
            dotted == "accelerometer.noise_asd_umps2_per_rthz")
          noise_keys[dotted] = line;
      }
    }
    // The noise form is the one key given among the three.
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
      auto it = lines_.find(e.parameter());
      if (it == lines_.end() && e.parameter().rfind("fault[", 0) == 0) {
        // A [[fault]] key that was not given: report it at its table.
        auto tbl = lines_.find(e.parameter().substr(0, e.parameter().find(']') + 1));
        fail(tbl == lines_.end() ? 0 : tbl->second, e.parameter(), e.value() + " (not given)", e.reason());
      }
      if (it == lines_.end()) fail(0, e.parameter(), e.value() + " (default)", e.reason());
      fail(it->second, e.parameter(), e.value(), e.reason());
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
      lines_[name] = tline;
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
        lines_[dotted] = line;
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

  void set(const Field& f, const toml::node& node, const std::string& key, int line) const {
    const std::string text = node_text(node);
    const std::string wrong = std::string("must be ") + type_name(f.kind);
    switch (f.kind) {
      case Kind::real: {
        double x;
        if (auto fp = node.as_floating_point()) x = fp->get();
        else if (auto in = node.as_integer()) x = static_cast<double>(in->get());
        else fail(line, key, text, wrong);
        check(f, x, key, text, line);
        *f.d = x;
        break;
      }
      case Kind::integer: {
        auto in = node.as_integer();
        if (!in) fail(line, key, text, wrong);
        const std::int64_t x = in->get();
        if (x < -1000000 || x > 1000000) fail(line, key, text, "out of range");
        check(f, static_cast<double>(x), key, text, line);
        *f.i = static_cast<int>(x);
        break;
      }
      case Kind::seed: {
        auto in = node.as_integer();
        if (!in) fail(line, key, text, wrong);
        if (in->get() < 0) fail(line, key, text, "must be >= 0");
        *f.u = static_cast<std::uint64_t>(in->get());
        break;
      }
      case Kind::boolean: {
        auto b = node.as_boolean();
        if (!b) fail(line, key, text, wrong);
        *f.b = b->get();
        break;
      }
      case Kind::text: {
        auto t = node.as_string();
        if (!t) fail(line, key, text, wrong);
        *f.str = t->get();
        break;
      }
      case Kind::choice: {
        auto t = node.as_string();
        std::string list;
        for (const auto& c : f.choices) list += (list.empty() ? "" : ", ") + ("\"" + c + "\"");
        if (!t) fail(line, key, text, "must be one of " + list);
        for (std::size_t i = 0; i < f.choices.size(); ++i)
          if (f.choices[i] == t->get()) {
            f.set_choice(static_cast<int>(i));
            return;
          }
        fail(line, key, text, "must be one of " + list);
      }
    }
  }

  void check(const Field& f, double x, const std::string& key, const std::string& text, int line) const {
    if (!std::isfinite(x)) fail(line, key, text, "must be finite");
    if (f.check == Check::positive && !(x > 0)) fail(line, key, text, "must be > 0");
    if (f.check == Check::non_negative && !(x >= 0)) fail(line, key, text, "must be >= 0");
  }

  std::string src_;
  std::map<std::string, int> lines_;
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
