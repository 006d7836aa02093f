// Fault injection of the simulator (Scenario::faults, docs/simulator.md "Faults"): what the
// sensors report and when the estimator samples arrive, changed as the [[fault]] tables say, and
// the estimator clock's permanent jitter (loop.estimator_jitter_s), which moves the samples as the
// jitter fault does but for the whole run. The plant and the true values are not affected. All
// state is per run.
#pragma once
#include <cstdint>
#include <vector>

#include "rkse/quantizer.hpp"
#include "rkse/sim/params.hpp"
#include "rkse/sim/random.hpp"

namespace rkse::sim {

/// A uniform whole number in [-j, j]: the top 53 bits of one draw scaled, exact for any j < 2^52.
std::int64_t uniform_offset(common::Xoshiro256ss& rng, std::int64_t j) noexcept;

class FaultInjector {
 public:
  /// `s` must have passed validate().
  explicit FaultInjector(const Scenario& s);

  /// No fault and no permanent jitter: the injector changes nothing.
  bool empty() const noexcept { return faults_.empty() && !jitter_on_; }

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

  /// The permanent jitter of sample m >= 1, in plant steps.
  std::int64_t clock_jitter() noexcept;

  std::vector<Active> faults_;
  double h_, T_, eps_;
  std::int64_t n_est_;
  common::Xoshiro256ss rng_;
  // Permanent jitter: its own stream (estimator_jitter), so faults never shift its draws.
  bool jitter_on_;
  JitterDistribution jitter_dist_;
  std::int64_t jitter_steps_;     // uniform: the half-width in steps
  double jitter_sigma_steps_;     // gaussian: the standard deviation in steps
  common::NormalGenerator jitter_gen_;
};

}  // namespace rkse::sim
