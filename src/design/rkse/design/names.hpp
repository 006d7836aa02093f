// The names of the estimators' design choices, as the command line (`--kalman-mode steady`), the
// Python module (`mode="steady"`), JSON and reports spell them: one table per choice.
// (design::form_name / parse_form and the like in kinematic.hpp read these tables.)
#pragma once
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rkse/design/baselines.hpp"
#include "rkse/design/control.hpp"
#include "rkse/design/crossing.hpp"
#include "rkse/design/errors.hpp"
#include "rkse/design/kinematic.hpp"

namespace rkse::design {

template <class E>
struct NamedChoice {
  const char* name;
  E value;
};

inline constexpr NamedChoice<DiscreteForm> kDiscreteFormNames[] = {
    {"current", DiscreteForm::current},
    {"paper", DiscreteForm::paper},
};
inline constexpr NamedChoice<TransitionRule> kTransitionRuleNames[] = {
    {"boundary", TransitionRule::boundary},
    {"if_outside", TransitionRule::if_outside},
};
inline constexpr NamedChoice<ResetDirection> kResetDirectionNames[] = {
    {"paper", ResetDirection::paper_lyapunov},  // eq. (17)-(18)
    {"balanced", ResetDirection::balanced_lyapunov},
    {"position", ResetDirection::position_only},
};
inline constexpr NamedChoice<Experiment> kExperimentNames[] = {
    {"a", Experiment::a},  // acceleration DOB + RKSE on a_m
    {"b", Experiment::b},  // position DOB + SSE on u_c
};
inline constexpr NamedChoice<AccelDobDiscretisation> kAccelDobDiscretisationNames[] = {
    {"integrator_zoh", AccelDobDiscretisation::integrator_zoh},
    {"pole_matched", AccelDobDiscretisation::pole_matched},
};
inline constexpr NamedChoice<ImpDiscretisation> kImpDiscretisationNames[] = {
    {"exact_poles", ImpDiscretisation::exact_poles},
    {"emulation", ImpDiscretisation::emulation},
};
inline constexpr NamedChoice<KalmanGainMode> kKalmanModeNames[] = {
    {"steady", KalmanGainMode::steady_state},
    {"time-varying", KalmanGainMode::time_varying},
};
inline constexpr NamedChoice<CrossingInput> kInputHoldNames[] = {
    {"zoh", CrossingInput::zoh},  // a_m(k-1) held over the period
    {"foh", CrossingInput::foh},  // a_m linear between the samples
    {"newest", CrossingInput::newest},  // a_m(k) held over the period (a force held over it)
};
inline constexpr NamedChoice<AccelNoiseModel> kAccelNoiseModelNames[] = {
    {"held_per_sample", AccelNoiseModel::held_per_sample},
    {"white", AccelNoiseModel::white},
};

/// The value called `name` in `table`; nullopt if none is.
template <class E, std::size_t N>
std::optional<E> parse_choice(const NamedChoice<E> (&table)[N], std::string_view name) {
  for (const auto& c : table)
    if (name == c.name) return c.value;
  return std::nullopt;
}

/// The name of `value` in `table` ("" if it has none).
template <class E, std::size_t N>
const char* choice_name(const NamedChoice<E> (&table)[N], E value) {
  for (const auto& c : table)
    if (c.value == value) return c.name;
  return "";
}

/// The names in table order.
template <class E, std::size_t N>
std::vector<std::string> choice_names(const NamedChoice<E> (&table)[N]) {
  std::vector<std::string> v;
  for (const auto& c : table) v.emplace_back(c.name);
  return v;
}

/// "steady, time-varying": the names in table order, for messages.
template <class E, std::size_t N>
std::string choice_list(const NamedChoice<E> (&table)[N]) {
  std::string s;
  for (const auto& c : table) s += (s.empty() ? "" : ", ") + std::string(c.name);
  return s;
}

/// The value called `name` in `table`, else DesignError(parameter, "= 'name': must be a, b or c").
template <class E, std::size_t N>
E require_choice(const NamedChoice<E> (&table)[N], const std::string& parameter, const std::string& name) {
  if (auto v = parse_choice(table, name)) return *v;
  std::string names;
  for (std::size_t i = 0; i < N; ++i) names += (i == 0 ? "" : i + 1 == N ? " or " : ", ") + std::string(table[i].name);
  throw DesignError(parameter, "= '" + name + "': must be " + names);
}

}  // namespace rkse::design
