// Run an estimator over a log of samples (rkse replay). Streams: constant memory for any size.
#pragma once
#include <cstdint>
#include <istream>
#include <optional>
#include <ostream>
#include <string>

#include "rkse/design/kinematic.hpp"

namespace rkse::io {

inline constexpr const char* kEstimateHeader = "t_s,y_hat_um,v_hat_mps";

struct ReplayOptions {
  std::string estimator = "rkse";   // sse | rkse
  design::KinematicSpec spec;       // spec.step_s <= 0: take the first sample interval
  std::optional<double> initial_y_um, initial_v_mps;
  bool skip_bad_rows = false;
};

struct ReplaySummary {
  std::uint64_t rows = 0, bad_rows = 0, transition_resets = 0, saturation_resets = 0, rediscretized = 0,
                rejected_inputs = 0;
  std::string first_bad;
  double step_s = 0;
};

/// Reads samples from `in` (named `in_name` in messages), writes one estimate row per sample.
/// Throws InputError (bad data) or design::DesignError (bad parameters).
ReplaySummary replay(const ReplayOptions& options, std::istream& in, const std::string& in_name, std::ostream& out);

/// Shortest round-trip decimal text of a double (std::to_chars), identical on any platform.
std::string format_double(double v);

}  // namespace rkse::io
