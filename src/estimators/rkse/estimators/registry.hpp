// The one registry of the estimators: one table, one row per estimator (kind.hpp: its name,
// family, discrete form, what it reads, its settings, whether it is real-time, the surfaces it is
// on) and one table of the settings (name, unit, range, default, help). Every surface takes its
// estimators from here: the choices, flags and help of `rkse replay` / `rkse tune` / `rkse design`,
// the check that a setting applies to the estimator, the Python keywords and classes, the
// comparison's candidates, the fault study's set, the benchmarks. make() is the one factory.
// docs/architecture.md "Adding an estimator" says what to touch for a new one.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "rkse/design/baselines.hpp"
#include "rkse/design/bias.hpp"
#include "rkse/design/crossing.hpp"
#include "rkse/design/kinematic.hpp"
#include "rkse/estimators/any_estimator.hpp"
#include "rkse/estimators/kind.hpp"

namespace rkse::estimators {

/// Every estimator, in the order of the comparison's rows.
const std::vector<Kind>& kinds();
/// The kind called `name`, or nullptr.
const Kind* find(std::string_view name);
/// The kind called `name`; SettingError (an std::invalid_argument) listing the names otherwise,
/// under the label `label` ("--estimator", "estimator").
const Kind& kind(std::string_view name, const std::string& label = "estimator");
/// The names of the kinds on `surface` (all kinds for 0), comma-separated, for messages.
std::string names(unsigned surface = 0);
/// The names of the kinds on `surface`, in table order.
std::vector<std::string> name_list(unsigned surface);

// ---- settings ------------------------------------------------------------------------------

/// A setting's value as a surface hands it in (a flag's text is parsed into one of these).
using Value = std::variant<bool, std::int64_t, std::uint64_t, double, std::string>;

/// How a setting is checked and held: a number (> 0, >= 0, any finite), a choice of names, a
/// boolean, an integer in [min, max], an unsigned 64-bit seed.
enum class SettingType : std::uint8_t { positive, non_negative, finite, choice, flag, integer, seed };

/// A bad setting: what() is "LABEL: ..." naming the flag or keyword.
class SettingError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// One setting of the table: everything a surface needs to offer it. The flag is
/// "--" + name with '-' for '_' (--accel-noise-psd), the Python keyword and the JSON key the name.
struct SettingInfo {
  const char* name;
  const char* unit;   // for help ("Hz", "(m/s^2)^2/Hz", "" for choices)
  SettingType type;
  double min, max;    // integer: inclusive range
  const char* help;
  std::vector<std::string> (*choices)();  // choice: the names
  Value (*get)(const Settings&);
  void (*set)(Settings&, const Value&);   // the value already checked
  /// Set: another unit of the setting called `alias_of` (the datasheet density
  /// accel_noise_density_ug for accel_noise_psd); taken by the same estimators, exclusive with it.
  const char* alias_of = nullptr;
};

/// Every setting, in the order of the flags' help.
const std::vector<SettingInfo>& setting_table();
/// The setting called `name`, or nullptr.
const SettingInfo* find_setting(std::string_view name);
/// The kinds that take setting `name` ("sse, rkse, ..."), for messages.
std::string setting_users(std::string_view name);
/// The row's defaults (Settings{} with the row's reset direction and transition reset).
Settings defaults(const Kind& k);

/// Checks `value` against setting `info` and returns it as the setting's type: a number finite
/// and > 0 (>= 0), a choice one of its names, an integer in range. A string is parsed (a flag's
/// text). Throws SettingError "LABEL: value V ..." (CLI11's wording).
Value check_setting(const SettingInfo& info, const Value& value, const std::string& label);

/// Applies named values to `s` for estimator `k`: each name must be a setting (else "LABEL: not a
/// setting"), taken by k (else "LABEL: estimator K does not use it (a setting of ...)"), and
/// valid; an alias and its setting not both. label(name) names a setting in messages (a flag or a
/// keyword).
void apply_settings(const Kind& k, Settings& s, const std::vector<std::pair<std::string, Value>>& values,
                    const std::function<std::string(const std::string&)>& label, std::string_view estimator_label);

/// Setting `name` of `s` as JSON-ready text or number (for summaries and tune's output).
Value setting_value(const Settings& s, const std::string& name);

// ---- design and make -------------------------------------------------------------------------

/// The design specs of row k from its settings and the scales (the one translation).
design::KinematicSpec kinematic_spec(const Kind& k, const Settings& s, const Scales& sc);
design::KalmanSpec kalman_spec(const Kind& k, const Settings& s, const Scales& sc);
design::CrossingSpec crossing_spec(const Kind& k, const Settings& s, const Scales& sc);
design::BiasSpec bias_spec(const Kind& k, const Settings& s, const Scales& sc);
design::PllSpec pll_spec(const Settings& s, const Scales& sc);
design::DiffSpec diff_spec(const Settings& s, const Scales& sc);

/// The estimator of row k designed from its settings (the one factory). Design errors name the
/// setting (DesignError("accel_noise_psd", ...), not the spec's field); std::invalid_argument for
/// an offline row (Family::bayes).
AnyEstimator<double> make(const Kind& k, const Settings& s, const Scales& sc);

/// The row of a kinematic design made elsewhere (Python's rkse.Rkse(design)): sse / sse_paper /
/// rkse / rkse_paper by its form and the reset mode.
const Kind& kinematic_kind(DiscreteForm form, ResetMode mode);

}  // namespace rkse::estimators
