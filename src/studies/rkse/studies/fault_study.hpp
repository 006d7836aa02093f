// Sensor faults and what the estimators do with them (rkse reproduce --only faults): the Section
// V.C setup (r = 100 um, estimators at 50 us) simulated once clean and once per fault, each fault
// injected by the simulator from a [[fault]] table (sim::FaultParams); every estimator runs in
// the same simulation, and its error is compared with its own error in the clean one. One more
// case runs a fast move through the accelerometer's range (saturation as a drive meets it).
#pragma once
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "rkse/design/guard.hpp"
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
  // The guard (rkse::SensorGuard) of the *_guarded estimators:
  double encoder_accel_hz = 250;   // encoder-only acceleration tracker (fallback); 0 = off
  double bias_tau_s = 0.1;         // bias estimate of the extra rkse_guarded_bias estimator
};

std::vector<FaultRow> run_fault_study(const FaultStudyConfig& cfg);

/// What the guard of the study knows (rkse::design::design_guard designs each guard from it for
/// its estimator): the simulated accelerometer's noise per sample, ADC step and bias, the range
/// `range_mps2`, the initial velocity error (the estimators start at rest, the reference at up to
/// v_peak_mps), cfg's tracker and bias estimate.
design::GuardSpec guard_spec(const FaultStudyConfig& cfg, const sim::Scenario& s, double range_mps2, double v_peak_mps);

/// DIR/faults.json {"rows": [...]} and a markdown section.
void write_fault_outputs(const std::vector<FaultRow>& rows, const FaultStudyConfig& cfg, const std::string& dir,
                         std::ostream& md);

}  // namespace rkse::studies
