// The names of the baselines' design choices, as the command line (`--kalman-mode steady`), the
// Python module (`mode="steady"`) and reports spell them: one table per choice. (The kinematic
// estimator's are elsewhere: design::parse_form / parse_transition, studies::parse_reset_direction.)
#pragma once
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rkse/design/baselines.hpp"

namespace rkse::design {

template <class E>
struct NamedChoice {
  const char* name;
  E value;
};

inline constexpr NamedChoice<KalmanGainMode> kKalmanModeNames[] = {
    {"steady", KalmanGainMode::steady_state},
    {"time-varying", KalmanGainMode::time_varying},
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

}  // namespace rkse::design
