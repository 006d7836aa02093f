// Sensor faults and what the estimators do with them (rkse reproduce --only faults): one clean
// simulation of the Section V.C setup (r = 100 um, estimators at 50 us), its sample stream
// corrupted by one fault at a time, every estimator run over the corrupted stream, and its error
// compared with its own error on the clean stream.
#pragma once
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "rkse/sim/params.hpp"

namespace rkse::studies {

struct FaultRow {
  std::string fault, estimator;
  double peak_error_um = 0;   // max |y_hat - y| from the fault's onset to the end of the run
  double clean_error_um = 0;  // max |y_hat - y| of the same estimator on the clean stream, same span
  double recovery_ms = 0;     // from the end of the fault until |e| stays within clean_error_um (+0.1 um)
  bool recovered = true;      // false: still outside at the end of the run
  bool nan_seen = false;      // any non-finite estimate
  std::uint32_t status_bits = 0;  // union of the Status flags reported during the run
};

struct FaultStudyConfig {
  sim::Scenario base;           // the paper's setup; r and the estimator period are set inside
  double r_um = 100;
  double duration_s = 0.4;
  double fault_time_s = 0.2;    // onset of every fault
  std::uint64_t seed = 1;
};

std::vector<FaultRow> run_fault_study(const FaultStudyConfig& cfg);

/// DIR/faults.json {"rows": [...]} and a markdown section.
void write_fault_outputs(const std::vector<FaultRow>& rows, const FaultStudyConfig& cfg, const std::string& dir,
                         std::ostream& md);

}  // namespace rkse::studies
