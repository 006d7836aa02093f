// The one registry of the estimators the studies compare: every name, what it is (family, reset
// mode, discrete form, transition rule, reset direction, Kalman gain mode), and how to make one
// from the design specs. The comparison, the fault study and the replay take their names and
// their objects from here; below the studies, above the core, the design math and the particle
// filter.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rkse/design/baselines.hpp"
#include "rkse/design/bias.hpp"
#include "rkse/design/crossing.hpp"
#include "rkse/design/kinematic.hpp"
#include "rkse/estimators/any_estimator.hpp"

namespace rkse::estimators {

/// bayes: offline over a whole log (estimators::run_bayes), not a step object; make() refuses it.
enum class Family : std::uint8_t { kinematic, kalman, pll, diff, pf, crossing, bias, bayes };

/// One estimator of the registry.
struct Kind {
  const char* name;
  Family family;
  ResetMode mode;                            // kinematic: SSE (none) or RKSE (reset)
  DiscreteForm form;                         // kinematic
  std::optional<TransitionRule> transition;  // kinematic RKSE, bias; empty: the form's default
  design::ResetDirection direction;          // kinematic RKSE, bias
  KalmanGainMode gain;                       // kalman
  bool edge;                                 // kinematic, crossing: steps with the encoder's edge times
  const char* what;                          // a line for reports
};

/// Every estimator, in the order of the comparison's rows.
const std::vector<Kind>& kinds();
/// The kind called `name`, or nullptr.
const Kind* find(std::string_view name);
/// The kind called `name`; std::invalid_argument listing the names otherwise.
const Kind& kind(std::string_view name);
/// "sse, sse_current, ..." for messages.
std::string names();

/// The kinematic spec with the kind's mode-independent choices applied (form, transition rule,
/// reset direction); the caller sets the rest (bandwidth, resolution, period, reset interval).
design::KinematicSpec kinematic_spec(const Kind& k, design::KinematicSpec s);
/// The Kalman spec with the kind's gain mode applied.
design::KalmanSpec kalman_spec(const Kind& k, design::KalmanSpec s);
/// The bias-state spec with the kind's transition rule (when set) and reset direction applied.
design::BiasSpec bias_spec(const Kind& k, design::BiasSpec s);

/// What make() designs from; the kind's family decides which part is read.
struct Spec {
  design::KinematicSpec kinematic;
  design::KalmanSpec kalman;
  design::PllSpec pll;
  design::DiffSpec diff;
  design::CrossingSpec crossing;
  design::BiasSpec bias;  // rkse_bias
  std::int64_t particles = 1000;  // pf
  std::uint64_t seed = 1;         // pf
};

/// The estimator of kind k designed from spec (throws DesignError naming the parameter;
/// std::invalid_argument for an offline kind, Family::bayes).
estimators::AnyEstimator<double> make(const Kind& k, const Spec& spec);

}  // namespace rkse::estimators
