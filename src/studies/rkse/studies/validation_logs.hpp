// The validation logs of rkse tune and the sensor guard (docs/estimators.md "Tuning", "Sensor
// faults"): simulated clean logs with the truth, from the scenario files of scenarios/validation/
// (accelerometers as they are: filtered, coloured, biased, scaled, quantised, compliant, sampled at
// their own rate; 0.05-8 cells per sample; 1-20 kHz). Each runs at several seeds, each seed with
// its own noise and its own encoder grid offset (uniform over a cell: the paper does not fix it).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "rkse/io/sample_csv.hpp"
#include "rkse/sim/scenario.hpp"

namespace rkse::studies {

/// The scenarios of `dir` (every *.toml, by name). Throws ScenarioError for a bad file.
std::vector<sim::Scenario> load_validation_scenarios(const std::string& dir);

/// The scenario at `seed`: the seed's noise and an encoder grid offset drawn from it.
sim::Scenario validation_instance(const sim::Scenario& s, std::uint64_t seed);

/// The run's samples as a log has them, with the truth and the edge capture's times.
std::vector<io::Sample> simulate_log(const sim::Scenario& s);

/// The CSV of such rows: t_s, y_q_um, a_m_mps2, y_true_um, v_true_mps and t_edge_s (empty before
/// the first edge).
std::string log_csv(const std::vector<io::Sample>& rows);

}  // namespace rkse::studies
