// Fault injection of the simulator (Scenario::faults, docs/simulator.md "Faults"): what the
// sensors report and when the estimator samples arrive, changed as the [[fault]] tables say.
// The plant and the true values are not affected. All state is per run.
#pragma once
#include <cstdint>
#include <vector>

#include "rkse/quantizer.hpp"
#include "rkse/sim/params.hpp"
#include "rkse/sim/random.hpp"

namespace rkse::sim {

class FaultInjector {
 public:
  /// `s` must have passed validate().
  explicit FaultInjector(const Scenario& s);

  bool empty() const noexcept { return faults_.empty(); }

  /// Rewrites a sensor reading taken at t_s (count and a_m); returns the Sample::faults bits
  /// of the encoder and accelerometer faults active at t_s.
  std::uint32_t apply_sensors(double t_s, Count& count, double& a_m_mps2) noexcept;

  /// When the m-th estimator sample (nominally at step m * n_est) is taken: its step, or -1 when
  /// it is not delivered. `bits` receives the timing faults that acted on it.
  std::int64_t estimator_tick(std::int64_t m, std::uint32_t& bits) noexcept;

  /// Whether the edge capture misses a crossing at t_s (an edge_missed fault active then).
  bool capture_missed(double t_s) const noexcept;

 private:
  struct Active {
    FaultParams p;
    double end_s;      // window end (infinite for permanent faults)
    bool captured = false;
    Count count = 0;
    double a = 0;
    std::uint64_t n = 0;  // samples seen in the window (accel_nonfinite pattern)
  };
  bool in_window(const Active& f, double t) const noexcept { return t >= f.p.start_s - eps_ && t < f.end_s - eps_; }

  std::vector<Active> faults_;
  double h_, T_, eps_;
  std::int64_t n_est_;
  common::Xoshiro256ss rng_;
};

}  // namespace rkse::sim
