#pragma once
#include <CLI/CLI.hpp>
#include <string>

#include "rkse/design/kinematic.hpp"

namespace rkse::cli {
/// Adds `rkse design`, `rkse replay` and `rkse reproduce` to the app; the callbacks run the commands.
void add_design_command(CLI::App& app);
void add_replay_command(CLI::App& app);
void add_reproduce_command(CLI::App& app);

/// The kinematic estimator's flags, shared by `rkse design` and `rkse replay`.
struct EstimatorFlags {
  double bandwidth_hz = 30, zeta = 0.707, resolution_um = 10, ky = 1e6, reset_interval_s = 0;
  std::string direction = "paper";
  std::string form = "current", transition;  // transition empty: the form's default
};
void add_estimator_flags(CLI::App* cmd, EstimatorFlags& f);
design::KinematicSpec spec_from(const EstimatorFlags& f, double step_s);
}  // namespace rkse::cli
