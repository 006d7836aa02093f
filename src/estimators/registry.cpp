#include "rkse/estimators/registry.hpp"

#include <stdexcept>

#include "rkse/estimators/pf_design.hpp"

namespace rkse::estimators {

namespace {
using design::ResetDirection;
constexpr auto kPaperH = ResetDirection::paper_lyapunov;
constexpr auto kBalancedH = ResetDirection::balanced_lyapunov;
constexpr auto kSteady = KalmanGainMode::steady_state;
constexpr auto kNone = ResetMode::none;
constexpr auto kReset = ResetMode::reset;
constexpr auto kPaper = DiscreteForm::paper;
constexpr auto kCurrent = DiscreteForm::current;
const std::optional<TransitionRule> kByForm;
}  // namespace

const std::vector<Kind>& kinds() {
  static const std::vector<Kind> k = {
      {"sse", Family::kinematic, kNone, kPaper, kByForm, kPaperH, kSteady, false, "SSE (15), the paper's discrete form"},
      {"sse_current", Family::kinematic, kNone, kCurrent, kByForm, kPaperH, kSteady, false, "SSE, the current form"},
      {"rkse", Family::kinematic, kReset, kPaper, kByForm, kPaperH, kSteady, false, "RKSE (25)-(28), the paper's form and H"},
      {"rkse_current", Family::kinematic, kReset, kCurrent, kByForm, kPaperH, kSteady, false,
       "RKSE, the current form (transition reset if_outside)"},
      {"rkse_current_boundary", Family::kinematic, kReset, kCurrent, TransitionRule::boundary, kPaperH, kSteady, false,
       "RKSE, the current form with the paper's transition reset (26)"},
      {"rkse_balanced", Family::kinematic, kReset, kPaper, kByForm, kBalancedH, kSteady, false, "RKSE, the paper's form, balanced H"},
      {"rkse_balanced_current", Family::kinematic, kReset, kCurrent, kByForm, kBalancedH, kSteady, false,
       "RKSE, the current form, balanced H"},
      {"rkse_edge", Family::kinematic, kReset, kCurrent, kByForm, kPaperH, kSteady, true,
       "RKSE, the current form, transition reset to the boundary propagated from the edge time"},
      {"rkse_ct", Family::crossing, kReset, kCurrent, kByForm, kPaperH, kSteady, false,
       "crossing-time RKSE: resets by the covariance, the crossing as a measurement"},
      {"rkse_ct_edge", Family::crossing, kReset, kCurrent, kByForm, kPaperH, kSteady, true,
       "crossing-time RKSE with the edge times: the crossing as a measurement at the edge instant"},
      {"rkse_bias", Family::bias, kReset, kCurrent, kByForm, kPaperH, kSteady, false,
       "RKSE with an accelerometer-bias state, the current form"},
      {"kkf", Family::kalman, kNone, kPaper, kByForm, kPaperH, kSteady, false, "kinematic Kalman filter, steady-state gain"},
      {"kkf_tv", Family::kalman, kNone, kPaper, kByForm, kPaperH, KalmanGainMode::time_varying, false,
       "kinematic Kalman filter, time-varying gain"},
      {"pll", Family::pll, kNone, kPaper, kByForm, kPaperH, kSteady, false, "encoder tracking loop"},
      {"diff", Family::diff, kNone, kPaper, kByForm, kPaperH, kSteady, false, "finite difference with a low-pass"},
      {"pf", Family::pf, kNone, kPaper, kByForm, kPaperH, kSteady, false, "particle filter (reference, not real-time)"},
      {"bayes", Family::bayes, kNone, kPaper, kByForm, kPaperH, kSteady, false,
       "converged Bayesian filter over the whole log (offline reference)"},
      {"bayes_smoother", Family::bayes, kNone, kPaper, kByForm, kPaperH, kSteady, false,
       "fixed-lag smoother of the same model (the offline bound)"},
  };
  return k;
}

const Kind* find(std::string_view name) {
  for (const Kind& k : kinds())
    if (name == k.name) return &k;
  return nullptr;
}

std::string names() {
  std::string s;
  for (const Kind& k : kinds()) s += (s.empty() ? "" : ", ") + std::string(k.name);
  return s;
}

const Kind& kind(std::string_view name) {
  if (const Kind* k = find(name)) return *k;
  throw std::invalid_argument("estimator '" + std::string(name) + "' is not one of " + names());
}

design::KinematicSpec kinematic_spec(const Kind& k, design::KinematicSpec s) {
  s.form = k.form;
  s.transition = k.transition;
  s.direction = k.direction;
  return s;
}

design::KalmanSpec kalman_spec(const Kind& k, design::KalmanSpec s) {
  s.mode = k.gain;
  return s;
}

design::BiasSpec bias_spec(const Kind& k, design::BiasSpec s) {
  if (k.transition) s.transition = k.transition;
  s.direction = k.direction;
  return s;
}

estimators::AnyEstimator<double> make(const Kind& k, const Spec& spec) {
  switch (k.family) {
    case Family::kinematic: {
      const auto c = design::design_kinematic(kinematic_spec(k, spec.kinematic)).coeffs;
      return k.mode == ResetMode::reset ? estimators::AnyEstimator<double>::rkse(c) : estimators::AnyEstimator<double>::sse(c);
    }
    case Family::kalman: {
      const design::KalmanSpec ks = kalman_spec(k, spec.kalman);
      return estimators::AnyEstimator<double>::kkf(design::design_kalman(ks).coeffs, ks.bias_state);
    }
    case Family::pll: return estimators::AnyEstimator<double>::pll(design::design_pll(spec.pll).coeffs);
    case Family::diff: return estimators::AnyEstimator<double>::diff(design::design_diff(spec.diff).coeffs);
    case Family::bias: return estimators::AnyEstimator<double>::rkse_bias(design::design_bias(bias_spec(k, spec.bias)).coeffs);
    case Family::crossing: return estimators::AnyEstimator<double>::crossing(design::design_crossing(spec.crossing).coeffs);
    case Family::pf: {
      design::KalmanSpec ks = spec.kalman;
      ks.bias_state = false;
      ks.mode = KalmanGainMode::steady_state;
      return estimators::AnyEstimator<double>::pf(estimators::pf_coeffs(design::design_kalman(ks), spec.particles, spec.seed));
    }
    case Family::bayes:
      throw std::invalid_argument(std::string("estimator '") + k.name +
                                  "' runs offline over a whole log (rkse::estimators::run_bayes), not sample by sample");
  }
  throw std::invalid_argument(std::string("estimator '") + k.name + "': unknown family");
}

}  // namespace rkse::estimators
