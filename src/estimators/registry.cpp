#include "rkse/estimators/registry.hpp"

#include <algorithm>
#include <charconv>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "rkse/design/errors.hpp"
#include "rkse/design/names.hpp"
#include "rkse/estimators/pf_design.hpp"

namespace rkse::estimators {

namespace {

using design::ResetDirection;
using S = std::vector<std::string>;
constexpr auto kPaperH = ResetDirection::paper_lyapunov;
constexpr auto kBalancedH = ResetDirection::balanced_lyapunov;
constexpr auto kSteady = KalmanGainMode::steady_state;
constexpr auto kNone = ResetMode::none;
constexpr auto kReset = ResetMode::reset;
constexpr auto kPaper = DiscreteForm::paper;
constexpr auto kCurrent = DiscreteForm::current;
const std::optional<TransitionRule> kByForm;

// The settings each family takes (names of the setting table).
const S kSse{"bandwidth_hz", "zeta"};
const S kRkse{"bandwidth_hz", "zeta", "reset_interval_s", "reset_direction", "transition_reset"};
const S kBias{"bandwidth_hz", "zeta", "bias_bandwidth_hz", "reset_interval_s", "reset_direction", "transition_reset"};
const S kNoise{"accel_noise_psd", "accel_noise_density_ug"};
const S kCrossing{"accel_noise_psd", "accel_noise_density_ug", "input_hold"};
const S kCrossingEdge{"accel_noise_psd", "accel_noise_density_ug", "input_hold", "edge_resolution_s"};
const S kKalmanBias{"accel_noise_psd", "accel_noise_density_ug", "bias_walk_psd"};
const S kPf{"accel_noise_psd", "accel_noise_density_ug", "particles", "seed"};

// The surfaces of a real-time row: every real-time row is replayed, tuned, a Python class,
// compared, benchmarked, in the C API and written by rkse design --emit-c --estimator.
constexpr unsigned kRealtime = kReplay | kPythonClass | kComparison | kBench | kCapi | kEmitC;

// Python class names and C API prefixes.
constexpr const char* kNoC = nullptr;

}  // namespace

bool Kind::takes(const std::string& s) const { return std::find(settings.begin(), settings.end(), s) != settings.end(); }

const std::vector<Kind>& kinds() {
  // name, family, mode, form, transition, direction, gain, bias state, edge, real-time, surfaces,
  // settings, tuned, Python class, C name, what.
  static const std::vector<Kind> k = {
      {"sse_paper", Family::kinematic, kNone, kPaper, kByForm, kPaperH, kSteady, false, false, true,
       kRealtime | kCapi | kFaultStudy, kSse, {"bandwidth_hz"}, "SsePaper", "estimator", "SSE (15), the paper's discrete form"},
      {"sse", Family::kinematic, kNone, kCurrent, kByForm, kPaperH, kSteady, false, false, true,
       kRealtime | kCapi, kSse, {"bandwidth_hz"}, "Sse", "estimator", "SSE (15), the current form"},
      {"rkse_paper", Family::kinematic, kReset, kPaper, kByForm, kPaperH, kSteady, false, false, true,
       kRealtime | kCapi | kEmitC | kFaultStudy, kRkse, {"bandwidth_hz"}, "RksePaper", "estimator",
       "RKSE (25)-(28), the paper's discrete form and H"},
      {"rkse", Family::kinematic, kReset, kCurrent, kByForm, kPaperH, kSteady, false, false, true,
       kRealtime | kCapi | kEmitC | kFaultStudy, kRkse, {"bandwidth_hz"}, "Rkse", "estimator",
       "RKSE (25)-(28), the current form (transition reset if_outside)"},
      {"rkse_boundary", Family::kinematic, kReset, kCurrent, TransitionRule::boundary, kPaperH, kSteady, false, false, true,
       kRealtime | kCapi, kRkse, {"bandwidth_hz"}, "RkseBoundary", "estimator",
       "RKSE, the current form with the paper's transition reset (26)"},
      {"rkse_paper_balanced", Family::kinematic, kReset, kPaper, kByForm, kBalancedH, kSteady, false, false, true,
       kRealtime | kCapi, kRkse, {"bandwidth_hz"}, "RksePaperBalanced", "estimator", "RKSE, the paper's form, balanced H"},
      {"rkse_balanced", Family::kinematic, kReset, kCurrent, kByForm, kBalancedH, kSteady, false, false, true,
       kRealtime | kCapi, kRkse, {"bandwidth_hz"}, "RkseBalanced", "estimator", "RKSE, the current form, balanced H"},
      {"rkse_edge", Family::kinematic, kReset, kCurrent, kByForm, kPaperH, kSteady, false, true, true,
       kRealtime | kCapi | kFaultStudy, kRkse, {"bandwidth_hz"}, "RkseEdge", "estimator",
       "RKSE, the current form, transition reset to the boundary propagated from the edge time"},
      {"rkse_ct", Family::crossing, kReset, kCurrent, kByForm, kPaperH, kSteady, false, false, true,
       kRealtime | kCapi, kCrossing, {"accel_noise_psd", "input_hold"}, "RkseCt", "crossing",
       "crossing-time RKSE: resets by the covariance, the crossing as a measurement"},
      {"rkse_ct_edge", Family::crossing, kReset, kCurrent, kByForm, kPaperH, kSteady, false, true, true,
       kRealtime | kCapi | kFaultStudy, kCrossingEdge, {"accel_noise_psd", "input_hold"}, "RkseCtEdge", "crossing",
       "crossing-time RKSE with the edge times: the crossing as a measurement at the edge instant"},
      {"rkse_bias", Family::bias, kReset, kCurrent, kByForm, kPaperH, kSteady, false, false, true,
       kRealtime | kFaultStudy, kBias, {"bandwidth_hz", "bias_bandwidth_hz"}, "RkseBias", "bias",
       "RKSE with an accelerometer-bias state, the current form"},
      {"kkf", Family::kalman, kNone, kPaper, kByForm, kPaperH, kSteady, false, false, true,
       kRealtime | kFaultStudy, kNoise, {"accel_noise_psd"}, "Kkf", "kkf", "kinematic Kalman filter, steady-state gain"},
      {"kkf_tv", Family::kalman, kNone, kPaper, kByForm, kPaperH, KalmanGainMode::time_varying, false, false, true,
       kRealtime, kNoise, {"accel_noise_psd"}, "KkfTv", "kkf", "kinematic Kalman filter, time-varying gain"},
      // Not in the comparison: without a bias it is kkf with a slower start; the fault study and
      // the drift scenarios compare it.
      {"kkf_bias", Family::kalman, kNone, kPaper, kByForm, kPaperH, kSteady, true, false, true,
       kReplay | kPythonClass | kBench | kCapi | kEmitC | kFaultStudy, kKalmanBias, {"accel_noise_psd", "bias_walk_psd"}, "KkfBias",
       "kkf_bias",
       "kinematic Kalman filter with an accelerometer-bias state"},
      {"pll", Family::pll, kNone, kPaper, kByForm, kPaperH, kSteady, false, false, true, kRealtime, {"pll_bandwidth_hz"},
       {"pll_bandwidth_hz"}, "Pll", "pll", "encoder tracking loop"},
      {"diff", Family::diff, kNone, kPaper, kByForm, kPaperH, kSteady, false, false, true, kRealtime, {"diff_cutoff_hz"},
       {"diff_cutoff_hz"}, "Diff", "diff", "finite difference with a low-pass"},
      {"pf", Family::pf, kNone, kPaper, kByForm, kPaperH, kSteady, false, false, false, kReplay | kPythonClass | kComparison,
       kPf, {}, "Pf", kNoC, "particle filter (reference, not real-time)"},
      {"bayes", Family::bayes, kNone, kPaper, kByForm, kPaperH, kSteady, false, false, false, kComparison, {}, {}, nullptr, kNoC,
       "converged Bayesian filter over the whole log (offline reference)"},
      {"bayes_smoother", Family::bayes, kNone, kPaper, kByForm, kPaperH, kSteady, false, false, false, kComparison, {}, {},
       nullptr, kNoC, "fixed-lag smoother of the same model (the offline bound)"},
  };
  return k;
}

const Kind* find(std::string_view name) {
  for (const Kind& k : kinds())
    if (name == k.name) return &k;
  return nullptr;
}

std::vector<std::string> name_list(unsigned surface) {
  std::vector<std::string> v;
  for (const Kind& k : kinds())
    if (surface == 0 || (k.surfaces & surface) == surface) v.emplace_back(k.name);
  return v;
}

std::string names(unsigned surface) {
  std::string s;
  for (const std::string& n : name_list(surface)) s += (s.empty() ? "" : ", ") + n;
  return s;
}

const Kind& kind(std::string_view name, const std::string& label) {
  if (const Kind* k = find(name)) return *k;
  throw SettingError(label + ": '" + std::string(name) + "' is not one of " + names());
}

const Kind& kinematic_kind(DiscreteForm form, ResetMode mode) {
  const bool paper = form == DiscreteForm::paper;
  return kind(mode == ResetMode::reset ? (paper ? "rkse_paper" : "rkse") : (paper ? "sse_paper" : "sse"));
}

// ---- the setting table -----------------------------------------------------------------------

namespace {

double number(const Value& v) { return std::get<double>(v); }

template <class E, std::size_t N>
std::string choice_of(const design::NamedChoice<E> (&table)[N], E value) {
  return design::choice_name(table, value);
}

}  // namespace

const std::vector<SettingInfo>& setting_table() {
  using T = SettingType;
  static const std::vector<SettingInfo> t = {
      {"bandwidth_hz", "Hz", T::positive, 0, 0, "sse/rkse*/rkse_bias: estimator bandwidth f_n of eq. (33)", nullptr,
       [](const Settings& s) { return Value(s.bandwidth_hz); }, [](Settings& s, const Value& v) { s.bandwidth_hz = number(v); }},
      {"zeta", "", T::positive, 0, 0, "sse/rkse*/rkse_bias: damping zeta of eq. (33)", nullptr,
       [](const Settings& s) { return Value(s.zeta); }, [](Settings& s, const Value& v) { s.zeta = number(v); }},
      {"reset_interval_s", "s", T::non_negative, 0, 0, "rkse*/rkse_bias: saturation reset interval T of eq. (22) (0: every sample)",
       nullptr, [](const Settings& s) { return Value(s.reset_interval_s); },
       [](Settings& s, const Value& v) { s.reset_interval_s = number(v); }},
      {"reset_direction", "", T::choice, 0, 0, "rkse*/rkse_bias: reset direction H: paper (eq. 17-18), balanced, position",
       [] { return design::choice_names(design::kResetDirectionNames); },
       [](const Settings& s) { return Value(choice_of(design::kResetDirectionNames, s.reset_direction)); },
       [](Settings& s, const Value& v) {
         s.reset_direction = *design::parse_choice(design::kResetDirectionNames, std::get<std::string>(v));
       }},
      {"transition_reset", "", T::choice, 0, 0,
       "rkse*/rkse_bias: transition reset (26): boundary (the paper's) or if_outside (only an estimate not yet in the new "
       "cell is moved; the current form's default)",
       [] { return design::choice_names(design::kTransitionRuleNames); },
       [](const Settings& s) {
         return s.transition_reset ? Value(choice_of(design::kTransitionRuleNames, *s.transition_reset)) : Value(std::string());
       },
       [](Settings& s, const Value& v) {
         s.transition_reset = *design::parse_choice(design::kTransitionRuleNames, std::get<std::string>(v));
       }},
      {"bias_bandwidth_hz", "Hz", T::positive, 0, 0, "rkse_bias: the real pole of its bias state (how fast a bias is learnt)",
       nullptr, [](const Settings& s) { return Value(s.bias_bandwidth_hz); },
       [](Settings& s, const Value& v) { s.bias_bandwidth_hz = number(v); }},
      {"accel_noise_psd", "(m/s^2)^2/Hz", T::positive, 0, 0,
       "kkf*/rkse_ct*/pf: accelerometer white-noise density q_a, two-sided (= (n ug/sqrt(Hz) * 9.80665e-6)^2 / 2)", nullptr,
       [](const Settings& s) { return Value(s.accel_noise_psd); }, [](Settings& s, const Value& v) { s.accel_noise_psd = number(v); }},
      {"accel_noise_density_ug", "ug/sqrt(Hz)", T::positive, 0, 0,
       "the same density as a datasheet prints it (one-sided, ug/sqrt(Hz)); instead of --accel-noise-psd", nullptr,
       [](const Settings& s) { return Value(design::accel_density_ug_from_psd(s.accel_noise_psd)); },
       [](Settings& s, const Value& v) { s.accel_noise_psd = design::accel_psd_from_density_ug(number(v)); }, "accel_noise_psd"},
      {"bias_walk_psd", "(m/s^3)^2/Hz", T::positive, 0, 0, "kkf_bias: density q_b of the bias random walk", nullptr,
       [](const Settings& s) { return Value(s.bias_walk_psd); }, [](Settings& s, const Value& v) { s.bias_walk_psd = number(v); }},
      {"input_hold", "", T::choice, 0, 0,
       "rkse_ct*: the accelerometer between samples: zoh (a_m(k-1) held), foh (linear), newest (a_m(k) held)",
       [] { return design::choice_names(design::kInputHoldNames); },
       [](const Settings& s) { return Value(choice_of(design::kInputHoldNames, s.input_hold)); },
       [](Settings& s, const Value& v) { s.input_hold = *design::parse_choice(design::kInputHoldNames, std::get<std::string>(v)); }},
      {"edge_resolution_s", "s", T::non_negative, 0, 0,
       "rkse_ct_edge: period of the clock that timestamps the encoder edges (column t_edge_<unit>)", nullptr,
       [](const Settings& s) { return Value(s.edge_resolution_s); },
       [](Settings& s, const Value& v) { s.edge_resolution_s = number(v); }},
      {"pll_bandwidth_hz", "Hz", T::positive, 0, 0, "pll: loop bandwidth w/(2 pi) (its -3 dB point is 2.48 times this)", nullptr,
       [](const Settings& s) { return Value(s.pll_bandwidth_hz); }, [](Settings& s, const Value& v) { s.pll_bandwidth_hz = number(v); }},
      {"diff_cutoff_hz", "Hz", T::positive, 0, 0, "diff: corner of the velocity low-pass", nullptr,
       [](const Settings& s) { return Value(s.diff_cutoff_hz); }, [](Settings& s, const Value& v) { s.diff_cutoff_hz = number(v); }},
      {"particles", "", T::integer, 1, 10000000, "pf: number of particles", nullptr,
       [](const Settings& s) { return Value(s.particles); },
       [](Settings& s, const Value& v) { s.particles = std::get<std::int64_t>(v); }},
      {"seed", "", T::seed, 0, 0, "pf: random seed, 0 to 2^64 - 1", nullptr, [](const Settings& s) { return Value(s.seed); },
       [](Settings& s, const Value& v) { s.seed = std::get<std::uint64_t>(v); }},
  };
  return t;
}

const SettingInfo* find_setting(std::string_view name) {
  for (const SettingInfo& s : setting_table())
    if (name == s.name) return &s;
  return nullptr;
}

std::string setting_users(std::string_view name) {
  std::string users;
  for (const Kind& k : kinds())
    if (k.on(kReplay) && k.takes(std::string(name))) users += (users.empty() ? "" : ", ") + std::string(k.name);
  return users;
}

Settings defaults(const Kind& k) {
  Settings s;
  s.reset_direction = k.direction;
  // Explicit, so that a summary names the rule in force (the design takes the same default).
  if (k.takes("transition_reset")) s.transition_reset = k.transition.value_or(design::default_transition(k.form));
  return s;
}

Value check_setting(const SettingInfo& info, const Value& value, const std::string& label) {
  const auto* text = std::get_if<std::string>(&value);
  const auto* flag = std::get_if<bool>(&value);
  const auto* i64 = std::get_if<std::int64_t>(&value);
  const auto* u64 = std::get_if<std::uint64_t>(&value);
  const auto* real = std::get_if<double>(&value);
  std::string shown;
  if (text) shown = "'" + *text + "'";
  else if (flag) shown = *flag ? "true" : "false";
  else if (i64) shown = std::to_string(*i64);
  else if (u64) shown = std::to_string(*u64);
  else {
    char buf[32];  // shortest round-trip form, as the command line prints numbers
    const auto r = std::to_chars(buf, buf + sizeof buf, *real);
    shown.assign(buf, r.ptr);
  }
  auto fail = [&](const std::string& why) -> Value { throw SettingError(label + ": value " + shown + " " + why); };
  switch (info.type) {
    case SettingType::positive:
    case SettingType::non_negative:
    case SettingType::finite: {
      double x = 0;
      if (text) {
        char* end = nullptr;
        errno = 0;
        x = std::strtod(text->c_str(), &end);
        if (text->empty() || end != text->c_str() + text->size() || errno == ERANGE) return fail("is not a number");
        shown = *text;  // a number: as written
      } else if (i64 || u64 || real) {
        x = i64 ? static_cast<double>(*i64) : u64 ? static_cast<double>(*u64) : *real;
      } else {
        return fail("is not a number");
      }
      if (!std::isfinite(x)) return fail("must be a finite number");
      if (info.type == SettingType::positive && !(x > 0)) return fail("must be a finite number > 0");
      if (info.type == SettingType::non_negative && !(x >= 0)) return fail("must be a finite number >= 0");
      return Value(x);
    }
    case SettingType::choice: {
      const std::vector<std::string> names = info.choices();
      std::string list;
      for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
      if (!text || std::find(names.begin(), names.end(), *text) == names.end()) return fail("is not one of " + list);
      return Value(*text);
    }
    case SettingType::flag:
      if (!flag) return fail("is not a boolean");
      return value;
    case SettingType::integer:
    case SettingType::seed: {
      std::uint64_t u = 0;
      bool negative = false;
      if (text) {
        const bool digits = !text->empty() && text->find_first_not_of("0123456789") == std::string::npos;
        negative = !text->empty() && (*text)[0] == '-';
        errno = 0;
        if (digits) u = std::strtoull(text->c_str(), nullptr, 10);
        if (digits || negative) shown = *text;  // a number: as written
        if (!digits || errno == ERANGE) {
          if (info.type == SettingType::seed) return fail("must be an integer from 0 to 2^64 - 1");
          return fail(negative ? "must be >= 0" : "is not an integer");
        }
      } else if (i64) {
        if (*i64 < 0) return fail(info.type == SettingType::seed ? "must be an integer from 0 to 2^64 - 1" : "must be >= 0");
        u = static_cast<std::uint64_t>(*i64);
      } else if (u64) {
        u = *u64;
      } else {
        return fail("is not an integer");
      }
      if (info.type == SettingType::seed) return Value(u);
      if (!(static_cast<double>(u) >= info.min && static_cast<double>(u) <= info.max)) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "not in [%.0f - %.0f]", info.min, info.max);
        return fail(buf);
      }
      return Value(static_cast<std::int64_t>(u));
    }
  }
  return fail("has an unknown type");
}

void apply_settings(const Kind& k, Settings& s, const std::vector<std::pair<std::string, Value>>& values,
                    const std::function<std::string(const std::string&)>& label, std::string_view estimator_label) {
  for (const auto& [name, value] : values) {
    const SettingInfo* info = find_setting(name);
    if (!info) throw SettingError(label(name) + ": not a setting of any estimator");
    if (!k.takes(name))
      throw SettingError(label(name) + ": " + std::string(estimator_label) + " " + k.name +
                         " does not use it (a setting of " + setting_users(name) + ")");
    if (info->alias_of)
      for (const auto& other : values)
        if (other.first == info->alias_of)
          throw SettingError(label(name) + ": give it or " + label(info->alias_of) + ", not both (the same density)");
    info->set(s, check_setting(*info, value, label(name)));
  }
}

Value setting_value(const Settings& s, const std::string& name) {
  const SettingInfo* info = find_setting(name);
  if (!info) throw SettingError(name + ": not a setting of any estimator");
  return info->get(s);
}

// ---- design and make -------------------------------------------------------------------------

design::KinematicSpec kinematic_spec(const Kind& k, const Settings& s, const Scales& sc) {
  design::KinematicSpec d;
  d.bandwidth_hz = s.bandwidth_hz;
  d.zeta = s.zeta;
  d.ky = sc.ky;
  d.resolution_um = sc.resolution_um;
  d.step_s = sc.step_s;
  d.reset_interval_s = s.reset_interval_s;
  d.direction = s.reset_direction;
  d.form = k.form;
  d.transition = s.transition_reset;
  return d;
}

design::KalmanSpec kalman_spec(const Kind& k, const Settings& s, const Scales& sc) {
  design::KalmanSpec d;
  d.accel_noise_psd_m2ps3 = s.accel_noise_psd;
  d.bias_state = k.bias_state;
  d.bias_walk_psd_m2ps5 = s.bias_walk_psd;
  d.resolution_um = sc.resolution_um;
  d.step_s = sc.step_s;
  d.ky = sc.ky;
  d.mode = k.gain;
  return d;
}

design::CrossingSpec crossing_spec(const Kind& k, const Settings& s, const Scales& sc) {
  design::CrossingSpec d;
  d.accel_noise_psd_m2ps3 = s.accel_noise_psd;
  d.input_hold = s.input_hold;
  d.resolution_um = sc.resolution_um;
  d.step_s = sc.step_s;
  d.ky = sc.ky;
  d.edge_resolution_s = k.edge ? s.edge_resolution_s : 0.0;
  return d;
}

design::BiasSpec bias_spec(const Kind&, const Settings& s, const Scales& sc) {
  design::BiasSpec d;
  d.bandwidth_hz = s.bandwidth_hz;
  d.zeta = s.zeta;
  d.bias_bandwidth_hz = s.bias_bandwidth_hz;
  d.ky = sc.ky;
  d.resolution_um = sc.resolution_um;
  d.step_s = sc.step_s;
  d.reset_interval_s = s.reset_interval_s;
  d.transition = s.transition_reset;
  d.direction = s.reset_direction;
  return d;
}

design::PllSpec pll_spec(const Settings& s, const Scales& sc) {
  design::PllSpec d;
  d.bandwidth_hz = s.pll_bandwidth_hz;
  d.resolution_um = sc.resolution_um;
  d.step_s = sc.step_s;
  d.ky = sc.ky;
  return d;
}

design::DiffSpec diff_spec(const Settings& s, const Scales& sc) {
  design::DiffSpec d;
  d.cutoff_hz = s.diff_cutoff_hz;
  d.resolution_um = sc.resolution_um;
  d.step_s = sc.step_s;
  d.ky = sc.ky;
  return d;
}

namespace {

// A design error under the setting's name (pll's spec field "bandwidth_hz" is the setting
// pll_bandwidth_hz).
template <class F>
auto named(F&& design, const char* field, const char* setting) {
  try {
    return design();
  } catch (const design::DesignError& e) {
    if (e.parameter() != field) throw;
    throw design::DesignError(setting, std::string(e.what()).substr(e.parameter().size() + 2));
  }
}

}  // namespace

AnyEstimator<double> make(const Kind& k, const Settings& s, const Scales& sc) {
  using A = AnyEstimator<double>;
  using V = A::Variant;
  const char* q = "accel_noise_psd_m2ps3";
  switch (k.family) {
    case Family::kinematic: {
      const auto c = design::design_kinematic(kinematic_spec(k, s, sc)).coeffs;
      return A(k, V(std::in_place_index<0>, c, k.mode));
    }
    case Family::kalman: {
      const design::KalmanDesign d = named([&] { return design::design_kalman(kalman_spec(k, s, sc)); }, q, "accel_noise_psd");
      if (k.bias_state) return A(k, V(std::in_place_index<2>, d.coeffs));
      return A(k, V(std::in_place_index<1>, d.coeffs));
    }
    case Family::pll:
      return A(k, V(std::in_place_index<3>,
                    named([&] { return design::design_pll(pll_spec(s, sc)); }, "bandwidth_hz", "pll_bandwidth_hz").coeffs));
    case Family::diff:
      return A(k, V(std::in_place_index<4>,
                    named([&] { return design::design_diff(diff_spec(s, sc)); }, "cutoff_hz", "diff_cutoff_hz").coeffs));
    case Family::pf: {  // the kkf's noise model (its row: 2 states, steady gain)
      const design::KalmanDesign d = named([&] { return design::design_kalman(kalman_spec(k, s, sc)); }, q, "accel_noise_psd");
      return A(k, V(std::in_place_index<5>, pf_coeffs(d, s.particles, s.seed)));
    }
    case Family::crossing:
      return A(k, V(std::in_place_index<6>,
                    named([&] { return design::design_crossing(crossing_spec(k, s, sc)); }, q, "accel_noise_psd").coeffs));
    case Family::bias: return A(k, V(std::in_place_index<7>, design::design_bias(bias_spec(k, s, sc)).coeffs));
    case Family::bayes:
      throw std::invalid_argument(std::string("estimator '") + k.name +
                                  "' runs offline over a whole log (rkse::estimators::run_bayes), not sample by sample");
  }
  throw std::invalid_argument(std::string("estimator '") + k.name + "': unknown family");
}

}  // namespace rkse::estimators
