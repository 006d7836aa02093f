#pragma once
#include <CLI/CLI.hpp>

namespace rkse::cli {
/// Adds `rkse design` (and `rkse replay`) to the app; the callbacks run the commands.
void add_design_command(CLI::App& app);
void add_replay_command(CLI::App& app);
void add_reproduce_command(CLI::App& app);
}  // namespace rkse::cli
