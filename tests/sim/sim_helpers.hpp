// Helpers shared by the simulator's tests.
#pragma once
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "rkse/sim/scenario.hpp"
#include "rkse/sim/simulator.hpp"

namespace rkse::sim::test_util {

/// Every estimator sample of a run (the run must succeed).
inline std::vector<Sample> estimator_samples(const Scenario& s) {
  std::vector<Sample> v;
  const RunResult r = Simulator(s).run([&](const Sample& smp) { v.push_back(smp); });
  EXPECT_TRUE(r.ok());
  return v;
}

/// The ScenarioError message of loading `text` as file `source` ("accepted" if it loads).
inline std::string scenario_error(const std::string& text, const std::string& source) {
  try {
    load_scenario_string(text, source);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "accepted";
}

}  // namespace rkse::sim::test_util
