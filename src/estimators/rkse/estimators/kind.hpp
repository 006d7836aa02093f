// The rows of the estimator registry (registry.hpp): what an estimator is, what it reads, which
// settings it takes and which surfaces it is on. Its own header so that AnyEstimator, which
// carries its row, can name it without the registry's tables.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "rkse/design/crossing.hpp"
#include "rkse/design/kinematic.hpp"
#include "rkse/kalman_estimator.hpp"

namespace rkse::estimators {

/// The design and the core class an estimator comes from. bayes: offline over a whole log
/// (run_bayes), not a step object.
enum class Family : std::uint8_t { kinematic, crossing, bias, kalman, pll, diff, pf, bayes };

/// The surfaces an estimator is on; tests/python/test_registry.py walks the registry and
/// checks every one it claims (and that the real-time ones claim the real-time surfaces).
enum Surface : unsigned {
  kReplay = 1u << 0,       // rkse replay, rkse tune, rkse.replay, rkse.tune
  kPythonClass = 1u << 1,  // rkse.<python_class> with init / step / run
  kCapi = 1u << 2,         // rkse_{f,d}_<c_name>_* in rkse.h
  kEmitC = 1u << 3,        // rkse design --emit-c --estimator <name>
  kComparison = 1u << 4,   // rkse reproduce --only estimators (estimators.json rows)
  kFaultStudy = 1u << 5,   // rkse reproduce --only faults
  kBench = 1u << 6,        // rkse_bench and scripts/callgrind-steps.sh
};

/// Every setting of every estimator, in one struct: what make() designs from (units in the
/// names; registry.cpp's setting table documents each, with its range and which estimators take
/// it). The defaults are the user-facing defaults of `rkse replay`; a row may override the
/// reset choices (Kind::direction, Kind::transition).
struct Settings {
  double bandwidth_hz = 30;              // f_n of eq. (33): sse, rkse*, rkse_bias
  double zeta = 0.707;                   // eq. (33)
  double reset_interval_s = 0;           // T of eq. (22); 0: every sample
  design::ResetDirection reset_direction = design::ResetDirection::paper_lyapunov;
  std::optional<TransitionRule> transition_reset;  // empty: the form's default
  double bias_bandwidth_hz = 10;         // rkse_bias: its third pole
  double accel_noise_psd = 1.25e-7;      // q_a, (m/s^2)^2/Hz two-sided: kkf*, rkse_ct*, pf
  double bias_walk_psd = 1e-6;           // q_b, (m/s^3)^2/Hz: kkf_bias
  CrossingInput input_hold = CrossingInput::foh;  // rkse_ct*
  double edge_resolution_s = 1e-6;       // rkse_ct_edge: the edge capture clock's period
  double pll_bandwidth_hz = 30;          // pll: w / (2 pi)
  double diff_cutoff_hz = 500;           // diff: the velocity low-pass
  std::int64_t particles = 1000;         // pf
  std::uint64_t seed = 1;                // pf
};

/// The scales every estimator shares: the encoder's resolution, the nominal period, k_y.
struct Scales {
  double resolution_um = 10;
  double step_s = 50e-6;
  double ky = 1e6;
};

/// One estimator of the registry.
struct Kind {
  const char* name;        // "rkse": the current form; variants carry their qualifier (rkse_paper)
  Family family;
  ResetMode mode;          // kinematic: SSE (none) or RKSE (reset); bias, crossing: reset
  DiscreteForm form;       // kinematic (bias and crossing: current)
  std::optional<TransitionRule> transition;  // the row's default transition reset; empty: the form's
  design::ResetDirection direction;          // the row's default reset direction
  KalmanGainMode gain;     // kalman
  bool bias_state;         // kalman: the third state
  bool edge;               // steps with the encoder's edge times (step_edge)
  bool realtime;           // a core step object (include/rkse/), firmware-ready
  unsigned surfaces;       // Surface bits
  std::vector<std::string> settings;  // the settings it takes (names of setting_table())
  std::vector<std::string> tuned;     // what `rkse tune` chooses, jointly (a subset of settings)
  const char* python_class;           // rkse.<this> (nullptr: none)
  const char* c_name;                 // rkse_f_<this>_* (nullptr: none)
  const char* what;                   // a line for reports and help
  /// Whether the row takes setting `s`.
  bool takes(const std::string& s) const;
  bool on(Surface s) const noexcept { return (surfaces & s) != 0; }
};

}  // namespace rkse::estimators
