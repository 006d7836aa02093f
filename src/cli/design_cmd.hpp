#pragma once
#include <CLI/CLI.hpp>
#include <string>

#include "rkse/design/guard.hpp"
#include "rkse/design/kinematic.hpp"
#include "rkse/tools/replay.hpp"

#include <fstream>
#include <istream>
#include <vector>

namespace rkse::cli {
/// Adds `rkse design`, `rkse replay`, `rkse tune` and `rkse reproduce` to the app; the callbacks run the commands.
void add_design_command(CLI::App& app);
void add_replay_command(CLI::App& app);
void add_reproduce_command(CLI::App& app);
void add_tune_command(CLI::App& app);

/// The kinematic estimator's flags of `rkse design`.
struct EstimatorFlags {
  double bandwidth_hz = 30, zeta = 0.707, resolution_um = 10, ky = 1e6, reset_interval_s = 0;
  std::string direction = "paper";
  std::string form = "current", transition;  // transition empty: the form's default
};
void add_estimator_flags(CLI::App* cmd, EstimatorFlags& f);
design::KinematicSpec spec_from(const EstimatorFlags& f, double step_s);

/// The sensor guard's flags (--guard and --guard-*), shared by `rkse design --emit-c` and
/// `rkse replay`: what the guard is told of the sensors (docs/estimators.md "Sensor faults").
struct GuardFlags {
  bool on = false;
  design::GuardSpec spec;
  // Given on the command line (else: the log's estimate, the default): count() > 0 of the option.
  CLI::Option *noise = nullptr, *adc = nullptr, *edge = nullptr, *tracker = nullptr, *dropout = nullptr;
  double noise_mps2 = 0, adc_mps2 = 0, edge_um = 0, tracker_hz = 0;
  int dropout_samples = 0;
};
/// Adds the flags; `what` is the --guard flag's help.
void add_guard_flags(CLI::App* cmd, GuardFlags& f, const std::string& what);
/// The spec with the flags given (noise, ADC step, tracker: only when given); throws
/// io::InputError for a dropout run of 1.
design::GuardSpec guard_spec_from(const GuardFlags& f);
}  // namespace rkse::cli
