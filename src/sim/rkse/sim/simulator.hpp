// Multi-rate closed loop (docs/simulator.md): plant and sensors at h_sim = loop.step_s, the
// estimator / reset clock every T = loop.estimator_period_s, the controller every
// T_s = loop.controller_period_s with its output held (ZOH DAC, optional quantisation, then the
// amplifier's saturation). All periods are integer multiples of h_sim (ConfigError otherwise).
//
// At a tick k (t = k h_sim) the sensors are read first, then the estimator callback runs (on
// estimator ticks), then the controller callback (on controller ticks) sets u for [t, t + T_s).
// Ticks cover t in [0, duration). Callbacks at these rates are std::function; the 1 us inner
// loop calls none.
#pragma once
#include <cstdint>
#include <functional>
#include <limits>

#include "rkse/quantizer.hpp"
#include "rkse/sim/compliance.hpp"
#include "rkse/sim/disturbance.hpp"
#include "rkse/sim/faults.hpp"
#include "rkse/sim/params.hpp"
#include "rkse/sim/pid.hpp"
#include "rkse/sim/plant.hpp"
#include "rkse/sim/reference.hpp"
#include "rkse/sim/sensors.hpp"

namespace rkse::sim {

/// What the loop knows at a tick. True values are for evaluation (and the Section V.C PID).
struct Sample {
  std::int64_t step = 0;    // k, t = k h_sim
  double t_s = 0;
  double y_um = 0;          // true position y in the encoder's frame (y + encoder.offset_um)
  double v_mps = 0;         // true velocity
  double a_mps2 = 0;        // true acceleration at t- (with the input held before this tick)
                            // (with [compliance]: of body 1, the encoder's; a_m is body 2's)
  Count count = 0;          // encoder count, eq. (3)
  double y_q_um = 0;        // y_q = count * Delta
  double a_m_mps2 = 0;      // accelerometer output a_m
  double u_v = 0;           // applied input held before this tick (after DAC and saturation)
  double d_n = 0;           // disturbance over the last step
  ReferenceSample ref;      // y_r and its derivatives
  bool stuck = false;       // plant at rest in the stick band
  bool estimator_tick = false;
  bool controller_tick = false;
  double h_s = 0;           // estimator ticks: time since the previous estimator sample (the
                            // nominal T at the first); other ticks: 0
  std::uint32_t faults = 0; // fault_bit() of every [[fault]] that acted on this sample
  /// encoder.edge_capture: the captured time of the latest count change at or before t_s (NaN
  /// before the first, or with the capture off). A capture later than t_s (latency) is not yet
  /// readable: the previous one is reported.
  double t_edge_s = std::numeric_limits<double>::quiet_NaN();
};

struct RunResult {
  std::int64_t steps = 0;                 // plant steps taken
  double end_time_s = 0;
  bool completed = false;                 // ran for the whole duration
  bool travel_limit_exceeded = false;     // the stage left the travel: run stopped (an error)
  double travel_limit_time_s = std::numeric_limits<double>::quiet_NaN();
  bool nonfinite_control = false;         // a controller returned NaN/Inf (0 V applied instead)
  std::int64_t estimator_samples = 0;
  std::int64_t estimator_samples_dropped = 0;  // [[fault]] kind = "missing_samples"
  std::int64_t controller_updates = 0;
  std::int64_t amplifier_saturations = 0; // controller updates clipped at +-amplifier_limit_v
  std::int64_t accel_saturated_samples = 0;
  bool ok() const noexcept { return completed && !travel_limit_exceeded && !nonfinite_control; }
};

using EstimatorCallback = std::function<void(const Sample&)>;
/// Returns the commanded voltage u (V) for the next T_s.
using ControllerCallback = std::function<double(const Sample&)>;

class Simulator {
 public:
  /// Validates the scenario (ConfigError naming the parameter and value).
  explicit Simulator(const Scenario& s);

  /// One run from the scenario's initial state; const and self-contained (all state is local), so
  /// runs may go on in parallel threads. Without a controller callback the scenario's
  /// own controller ([controller]: PID on the true position, or none = 0 V) is used.
  RunResult run(const EstimatorCallback& on_estimator, const ControllerCallback& on_controller = {}) const;

  const Scenario& scenario() const noexcept { return s_; }
  std::int64_t total_steps() const noexcept { return total_steps_; }
  std::int64_t estimator_steps() const noexcept { return n_est_; }
  std::int64_t controller_steps() const noexcept { return n_ctl_; }

 private:
  template <bool Extended>
  RunResult run_loop(const EstimatorCallback& on_estimator, const ControllerCallback& on_controller) const;

  Scenario s_;
  std::int64_t total_steps_, n_est_, n_ctl_;
};

}  // namespace rkse::sim
