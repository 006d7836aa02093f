// Run any estimator of the project over a log of samples (rkse replay). Streams: constant memory
// for any log size.
#pragma once
#include <cstdint>
#include <istream>
#include <optional>
#include <ostream>
#include <string>

#include "rkse/design/baselines.hpp"
#include "rkse/design/kinematic.hpp"
#include "rkse/sensor_guard.hpp"

namespace rkse::studies {

inline constexpr const char* kEstimateHeader = "t_s,y_hat_um,v_hat_mps";

struct ReplayOptions {
  std::string estimator = "rkse";   // sse | rkse | kkf | pll | diff | pf
  design::KinematicSpec spec;       // sse/rkse; bandwidth_hz is also the pll bandwidth and the
                                    // diff cutoff; spec.step_s <= 0: the log's first interval
  design::KalmanSpec kalman;        // kkf and pf (process noise); step and resolution from spec
  std::int64_t particles = 1000;    // pf
  std::uint64_t seed = 1;           // pf
  std::optional<double> initial_y_um, initial_v_mps;
  bool skip_bad_rows = false;
  // Set: the estimator runs behind rkse::SensorGuard with these settings (k_y, Delta and the
  // nominal period are filled in from spec).
  std::optional<GuardConfig<double>> guard;
};

struct ReplaySummary {
  std::uint64_t rows = 0, bad_rows = 0, transition_resets = 0, saturation_resets = 0, rediscretized = 0,
                rejected_inputs = 0;
  // Samples on which the guard acted (0 without --guard).
  std::uint64_t encoder_glitches = 0, encoder_reanchors = 0, encoder_stuck = 0, accel_saturated = 0, accel_stuck = 0;
  std::string first_bad;
  double step_s = 0;
};

/// Reads samples from `in` (named `in_name` in messages), writes one estimate row per sample.
/// Throws io::InputError (bad data or estimator name) or design::DesignError (bad parameters).
ReplaySummary replay(const ReplayOptions& options, std::istream& in, const std::string& in_name, std::ostream& out);

}  // namespace rkse::studies
