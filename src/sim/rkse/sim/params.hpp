// Parameters of the simulated linear-motor stage (Zheng & Fu 2009, Fig. 2, Tables I-II), its
// sensors, the multi-rate loop and the reference. Plain structs with units in every name; the
// defaults are the paper's values. validate() checks a whole Scenario and throws ConfigError.
//
// Conventions (docs/simulator.md):
//  - plant position y in metres inside the simulator, reported in um (k_y = 1e6 um/m, eq. (12));
//    y = 0 is the centre of the travel, the travel is [travel_min_m, travel_max_m] = +-0.25 m.
//  - net force F_n = k_f sat(u) - g(v) - d (eq. (7) with F_d = 0); a = (1 - Delta_m) F_n / M,
//    i.e. the payload m_p adds to the moving mass: M / (1 - Delta_m) = M + m_p.
//  - accelerometer a_m = a - n_a (eq. (13)).
#pragma once
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "rkse/constants.hpp"
#include "rkse/kinematic_estimator.hpp"  // DiscreteForm, TransitionRule

namespace rkse::sim {

using rkse::kPi;  // rkse/constants.hpp
using rkse::kTwoPi;

/// A parameter that is out of range or inconsistent; what() names the parameter and its value.
class ConfigError : public std::invalid_argument {
 public:
  ConfigError(std::string parameter, std::string value, std::string reason)
      : std::invalid_argument("parameter '" + parameter + "' = " + value + ": " + reason),
        parameter_(std::move(parameter)),
        value_(std::move(value)),
        reason_(std::move(reason)) {}
  /// Dotted name of the offending parameter, e.g. "loop.estimator_period_s" (as in the TOML file).
  const std::string& parameter() const noexcept { return parameter_; }
  const std::string& value() const noexcept { return value_; }
  const std::string& reason() const noexcept { return reason_; }

 private:
  std::string parameter_, value_, reason_;
};

struct PlantParams {
  double mass_kg = 3.31;                  // M, Table II
  double force_constant_n_per_v = 50.0;   // k_f, Table II
  double payload_kg = 0.0;                // m_p; Delta_m = m_p / (M + m_p)
  double amplifier_limit_v = 10.0;        // |u| saturation of the power amplifier
  double travel_min_m = -0.25;            // travel limits (0.5 m range centred on y = 0)
  double travel_max_m = 0.25;
  double initial_position_um = 0.0;       // y(0)
  double initial_velocity_mps = 0.0;      // v(0)

  /// Delta_m of Fig. 2 from the payload.
  double delta_m() const noexcept { return payload_kg / (mass_kg + payload_kg); }
  /// Effective moving mass M / (1 - Delta_m) = M + m_p.
  double effective_mass_kg() const noexcept { return mass_kg + payload_kg; }
};

/// Friction g(v) of eq. (1) with a Karnopp stick band; Delta_f is a position-periodic ripple.
struct FrictionParams {
  bool enabled = true;
  double viscous_n_s_per_m = 8.6;       // k_vf
  double coulomb_n = 11.5;              // k_cf
  double static_n = 3.3;                // k_sf (breakaway force is k_cf + k_sf)
  double stribeck_velocity_mps = 0.023; // sigma
  double stick_band_mps = 1e-6;         // Karnopp band: |v| below it counts as rest
  double ripple_amplitude_n = 0.0;      // Delta_f(y) = A sin(2 pi y / period + phase)
  double ripple_period_m = 0.01;
  double ripple_phase_rad = 0.0;

  double breakaway_n() const noexcept { return coulomb_n + static_n; }
};

enum class DisturbanceKind : std::uint8_t { none, step, sinusoid, noise };

/// External force d(t), N, entering as F_n = k_f u - g(v) - d.
struct DisturbanceParams {
  DisturbanceKind kind = DisturbanceKind::none;
  double amplitude_n = 0.0;     // step height, sinusoid amplitude, or noise RMS (stationary std)
  double start_time_s = 0.0;    // step: d = amplitude for t >= start; others: zero before start
  double frequency_hz = 1.0;    // sinusoid frequency
  double phase_rad = 0.0;       // sinusoid phase
  double bandwidth_hz = 100.0;  // noise: first-order (Gauss-Markov) corner frequency
};

struct EncoderParams {
  double resolution_um = 10.0;  // Delta, eq. (3) and (6)
  /// Where the encoder's grid sits against the plant: it counts y_E = y + offset_um, so a
  /// reversal at a given plant position falls elsewhere in its cell. Every Sample position (y_um,
  /// y_q_um) is in this encoder frame; references, the plant's state and the travel are not.
  double offset_um = 0.0;
  /// Edge timestamps (a timer capture of the last count change, issue 17): Sample::t_edge_s is
  /// the capture of the latest count change, the crossing instant (interpolated within the 1 us
  /// plant step) rounded up to the capture clock's period and delayed by the latency.
  bool edge_capture = false;
  double edge_resolution_s = 1e-6;  // capture clock period; 0 = the exact crossing instant
  double edge_latency_s = 0.0;      // constant delay of the capture
};

/// Compliance between the encoder's body (1: the motor, driven by the force, measured by the
/// encoder) and the accelerometer's body (2), coupled by a spring-damper (docs/simulator.md
/// "Compliance"): z = x2 - x1 obeys z'' = -2 zeta w z' - w^2 z - a1, w = 2 pi frequency_hz, and
/// the accelerometer reads a2 = a1 + z''. With mass_ratio = m2 / m1 > 0 the spring's reaction acts
/// on body 1 (m1 + m2 = M + m_p), so a closed loop sees the resonance; 0: base excitation only.
struct ComplianceParams {
  bool enabled = false;
  double frequency_hz = 100.0;  // body 2's natural frequency on body 1 held fixed, sqrt(k / m2) / 2 pi
  double damping_ratio = 0.05;  // c / (2 sqrt(k m2))
  double mass_ratio = 0.0;      // m2 / m1
};

/// How the accelerometer's white noise is specified; all three map to (variance, noise period).
enum class NoiseForm : std::uint8_t {
  variance_per_sample,  // independent N(0, variance) samples drawn every noise_period_s, held
  psd,                  // one-sided PSD S, (m/s^2)^2/Hz: variance = S / (2 noise_period_s)
  asd_um,               // one-sided amplitude density, um/s^2/sqrt(Hz): S = (asd * 1e-6)^2
};

struct AccelerometerParams {
  NoiseForm noise_form = NoiseForm::variance_per_sample;
  double noise_variance_mps2sq = 7.3;   // variance_per_sample: sigma^2, (m/s^2)^2 (Section V.C)
  double noise_psd_mps2sq_per_hz = 0.0; // psd form
  double noise_asd_umps2_per_rthz = 0.0;// asd_um form
  double noise_period_s = 1e-6;         // draw period T_n (integer multiple of loop.step_s)
  // Coloured (low-frequency weighted, Fig. 5) component: white noise of one-sided PSD
  // colored_psd through a first-order low-pass at colored_corner_hz. 0 = off.
  double colored_psd_mps2sq_per_hz = 0.0;
  double colored_corner_hz = 1.0;
  int filter_order = 1;                 // sensor bandwidth: 0 = off, 1 or 2 (Butterworth)
  bool noise_through_filter = false;    // false: n_a added at the output (after the bandwidth);
                                        // true: at the sensing element, band-limited by H
  double bandwidth_hz = 100.0;          // DC-100 Hz (Section II.B)
  double range_mps2 = 39.2;             // output saturation +-range
  double bias_mps2 = 0.0;
  double scale_factor_error = 0.0;      // output = (1 + error) * filtered a
  double adc_resolution_mps2 = 0.0;     // quantisation step of a_m; 0 = off
  // Bias instability as a random walk b(t) = bias_mps2 + K W(t) (W a Wiener process), as
  // datasheets give the "acceleration random walk" K: Var b(t) = K^2 t. 0 = off.
  double bias_walk_mps2_per_sqrt_s = 0.0;
  // A digital sensor's output data rate and group delay: a_m is converted at the first plant step
  // at or after each j / output_rate_hz and read by the loop latency_s later, held between
  // conversions (sample-and-hold). output_rate_hz = 0: converted every plant step (continuous).
  double output_rate_hz = 0.0;
  double latency_s = 0.0;               // a multiple of loop.step_s, <= 0.1 s

  /// Variance of one noise draw, (m/s^2)^2, whatever the form.
  double white_variance_mps2sq() const noexcept {
    switch (noise_form) {
      case NoiseForm::psd: return noise_psd_mps2sq_per_hz / (2 * noise_period_s);
      case NoiseForm::asd_um: {
        const double a = noise_asd_umps2_per_rthz * 1e-6;
        return a * a / (2 * noise_period_s);
      }
      case NoiseForm::variance_per_sample: break;
    }
    return noise_variance_mps2sq;
  }
  /// One-sided PSD of the white component below 1/(2 T_n), (m/s^2)^2/Hz: S = 2 sigma^2 T_n.
  double white_psd_mps2sq_per_hz() const noexcept { return 2 * white_variance_mps2sq() * noise_period_s; }
};

enum class JitterDistribution : std::uint8_t { uniform, gaussian };

struct LoopParams {
  double step_s = 1e-6;               // h_sim, plant integrator step
  double estimator_period_s = 50e-6;  // T: estimator and reset clock (Section V.C)
  double controller_period_s = 2e-4;  // T_s: controller and DAC update (Section VII)
  double duration_s = 0.2;            // simulated time
  double dac_resolution_v = 0.0;      // DAC quantisation step; 0 = ideal DAC
  // Permanent timing jitter of the estimator's samples (the firmware's clock, not a fault):
  // sample m >= 1 is taken at m T + j_m, j_m a whole number of step_s drawn independently.
  // uniform: j_m uniform in [-jitter, jitter] (a multiple of step_s); gaussian: jitter is the
  // standard deviation, the normal truncated at +-4 sigma then rounded to step_s. 0 = off.
  double estimator_jitter_s = 0.0;
  JitterDistribution estimator_jitter_distribution = JitterDistribution::uniform;
};

enum class ReferenceKind : std::uint8_t { none, sinusoid, step, point_to_point };

/// Reference y_r in um (relative to offset_um).
struct ReferenceParams {
  ReferenceKind kind = ReferenceKind::sinusoid;
  double offset_um = 0.0;              // y_r = offset + ...
  double amplitude_um = 50.0;          // r of eq. (35)
  double frequency_hz = 10.0;          // f0 of eq. (35)
  double phase_rad = 0.0;
  double step_um = 0.0;                // step: height at start_time_s
  double start_time_s = 0.0;           // step time / start of the point-to-point move
  double target_um = 0.0;              // point-to-point: from offset_um to target_um
  double max_velocity_mps = 0.1;
  double max_acceleration_mps2 = 1.0;
  double max_jerk_mps3 = 100.0;
  // sinusoid: a second component amplitude2 sin(2 pi frequency2 t + phase2) added (0: none).
  double amplitude2_um = 0.0;
  double frequency2_hz = 0.0;
  double phase2_rad = 0.0;
  // point_to_point: with reciprocate, the move goes back and forth between offset_um and
  // target_um for ever, resting dwell_s at each end.
  bool reciprocate = false;
  double dwell_s = 0.0;
};

enum class ControllerKind : std::uint8_t { none, pid };

/// The simulator's own controller (a PID on the true position, as in Section V.C), used when
/// the caller supplies no controller callback.
struct ControllerParams {
  ControllerKind kind = ControllerKind::pid;
  double bandwidth_hz = 50.0;              // triple closed-loop pole at -2 pi bandwidth
  double derivative_filter_hz = 2000.0;    // first-order filter on the derivative term
  bool acceleration_feedforward = true;    // u += M_nominal a_r / k_f
};

/// Plain data for the studies' estimators (designed by rkse::design); the simulator itself does
/// not use it. The reset clock of RKSE is loop.estimator_period_s.
struct EstimatorParams {
  double bandwidth_hz = 30.0;  // f_n of eq. (33)
  double zeta = 0.707;         // zeta of eq. (33)
  /// How the studies discretise the SSE/RKSE (docs/estimators.md, "Discrete-time forms"). The
  /// paper setup keeps the paper's form; rkse::design's own default (for users) is current.
  DiscreteForm form = DiscreteForm::paper;
  /// The RKSE's transition reset (26); empty ("form_default" in a scenario file): the form's
  /// default (rkse::design::default_transition: boundary for paper, if_outside for current).
  std::optional<TransitionRule> transition;
};

/// Sensor and timing faults injected by the simulator (docs/simulator.md, "Faults"). Each acts
/// over the window [start_s, start_s + duration_s); duration_s = 0 means one estimator period
/// (a single sample) for encoder_glitch and late_sample, and the rest of the run for
/// encoder_lost_counts, accel_bias_step and accel_bias_drift. Encoder and accelerometer faults change what every
/// Sample reports (estimator and controller ticks alike); timing faults move or drop estimator
/// ticks only. The true values of a Sample are never touched.
enum class FaultKind : std::uint8_t {
  encoder_glitch,       // count += counts on the samples in the window
  encoder_lost_counts,  // count += counts from start_s on (a miscount that persists)
  encoder_stuck,        // count frozen at its value on the first sample in the window
  accel_saturation,     // a_m clipped to +-range_mps2 in the window
  accel_stuck,          // a_m frozen at its value on the first sample in the window (dropout)
  accel_zero,           // a_m = 0 in the window (dropout)
  accel_nonfinite,      // a_m = NaN, +Inf, -Inf, NaN, ... in the window
  accel_bias_step,      // a_m += bias_mps2 in the window
  late_sample,          // estimator samples in the window are taken delay_s late
  missing_samples,      // estimator samples in the window are not delivered
  jitter,               // estimator samples in the window moved by a uniform whole number of
                        // loop.step_s in [-jitter_s, jitter_s] (seeded, Stream::fault_timing)
  edge_missed,          // the edge capture latches no crossing in the window: Sample::t_edge_s
                        // keeps the capture before it (needs encoder.edge_capture)
  accel_bias_drift,     // a_m += drift_mps2_per_s (t - start_s) in the window (a bias that
                        // drifts, e.g. with temperature)
};
inline constexpr int kFaultKinds = 13;

struct FaultParams {
  FaultKind kind = FaultKind::encoder_glitch;
  double start_s = 0.0;
  double duration_s = 0.0;
  std::int64_t counts = 0;   // encoder_glitch, encoder_lost_counts: counts added (!= 0)
  double range_mps2 = 0.0;   // accel_saturation: the clipping level (> 0)
  double bias_mps2 = 0.0;    // accel_bias_step: the step (finite, != 0)
  double drift_mps2_per_s = 0.0;  // accel_bias_drift: the bias's rate (finite, != 0)
  double delay_s = 0.0;      // late_sample: 0 < delay < estimator period, multiple of loop.step_s
  double jitter_s = 0.0;     // jitter: 0 < jitter < estimator period / 2, multiple of loop.step_s
};

/// The name used in scenario files and reports ("encoder_glitch", ...).
const char* fault_name(FaultKind k) noexcept;
/// Bit of `k` in Sample::faults.
constexpr std::uint32_t fault_bit(FaultKind k) noexcept { return 1u << static_cast<unsigned>(k); }

struct Scenario {
  std::string name = "paper";
  std::uint64_t seed = 1;
  PlantParams plant;
  FrictionParams friction;
  DisturbanceParams disturbance;
  EncoderParams encoder;
  AccelerometerParams accelerometer;
  ComplianceParams compliance;
  LoopParams loop;
  ReferenceParams reference;
  ControllerParams controller;
  EstimatorParams estimator;
  std::vector<FaultParams> faults;  // [[fault]] tables, in file order
};

/// Number of simulation steps in `period_s`; throws ConfigError naming `parameter` unless the
/// period is a positive integer multiple of step_s (relative tolerance 1e-9).
std::int64_t steps_per(double period_s, double step_s, const std::string& parameter);

/// Checks every parameter (finite, in range, rates integer multiples of loop.step_s, ...);
/// throws ConfigError with the dotted parameter name and value.
void validate(const Scenario& s);

}  // namespace rkse::sim
