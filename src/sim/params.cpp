#include "rkse/sim/params.hpp"

#include "rkse/io/format.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace rkse::sim {

namespace {

[[noreturn]] void fail(const std::string& name, double value, const std::string& what) {
  throw ConfigError(name, io::format_double(value), what);
}

void finite(const std::string& n, double x) {
  if (!std::isfinite(x)) fail(n, x, "must be finite");
}
void positive(const std::string& n, double x) {
  finite(n, x);
  if (!(x > 0)) fail(n, x, "must be > 0");
}
void non_negative(const std::string& n, double x) {
  finite(n, x);
  if (!(x >= 0)) fail(n, x, "must be >= 0");
}

// The coupled mode's rate times the plant step, at most (compliance with a reaction).
constexpr double kComplianceRateLimit = 0.01;

// A uniform jitter of +-jitter_s (the fault's or the clock's): whole steps, and shorter than T / 2
// so that the jittered samples keep their order.
void uniform_jitter(const std::string& n, double jitter_s, const LoopParams& l) {
  const std::int64_t j = steps_per(jitter_s, l.step_s, n);
  if (2 * j >= steps_per(l.estimator_period_s, l.step_s, "loop.estimator_period_s"))
    fail(n, jitter_s, "must be shorter than half of loop.estimator_period_s = " + io::format_double(l.estimator_period_s));
}

}  // namespace

const char* fault_name(FaultKind k) noexcept {
  switch (k) {
    case FaultKind::encoder_glitch: return "encoder_glitch";
    case FaultKind::encoder_lost_counts: return "encoder_lost_counts";
    case FaultKind::encoder_stuck: return "encoder_stuck";
    case FaultKind::accel_saturation: return "accel_saturation";
    case FaultKind::accel_stuck: return "accel_stuck";
    case FaultKind::accel_zero: return "accel_zero";
    case FaultKind::accel_nonfinite: return "accel_nonfinite";
    case FaultKind::accel_bias_step: return "accel_bias_step";
    case FaultKind::late_sample: return "late_sample";
    case FaultKind::missing_samples: return "missing_samples";
    case FaultKind::jitter: return "jitter";
    case FaultKind::edge_missed: return "edge_missed";
    case FaultKind::accel_bias_drift: return "accel_bias_drift";
  }
  return "unknown";
}

std::int64_t steps_per(double period_s, double step_s, const std::string& parameter) {
  positive(parameter, period_s);
  positive("loop.step_s", step_s);
  const double ratio = period_s / step_s;
  if (ratio > 9e15) fail(parameter, period_s, "too many steps of loop.step_s = " + io::format_double(step_s));
  const double n = std::round(ratio);
  if (n < 1 || std::fabs(ratio - n) > 1e-9 * ratio)
    fail(parameter, period_s, "must be an integer multiple of loop.step_s = " + io::format_double(step_s) + " (ratio " + io::format_double(ratio) + ")");
  return static_cast<std::int64_t>(n);
}

void validate(const Scenario& s) {
  const auto& p = s.plant;
  positive("plant.mass_kg", p.mass_kg);
  positive("plant.force_constant_n_per_v", p.force_constant_n_per_v);
  non_negative("plant.payload_kg", p.payload_kg);
  positive("plant.amplifier_limit_v", p.amplifier_limit_v);
  finite("plant.travel_min_m", p.travel_min_m);
  finite("plant.travel_max_m", p.travel_max_m);
  if (!(p.travel_max_m > p.travel_min_m))
    fail("plant.travel_max_m", p.travel_max_m, "must be > plant.travel_min_m = " + io::format_double(p.travel_min_m));
  finite("plant.initial_position_um", p.initial_position_um);
  const double y0_m = p.initial_position_um * 1e-6;
  if (y0_m < p.travel_min_m || y0_m > p.travel_max_m)
    fail("plant.initial_position_um", p.initial_position_um, "must lie within the travel limits");
  finite("plant.initial_velocity_mps", p.initial_velocity_mps);

  const auto& f = s.friction;
  non_negative("friction.viscous_n_s_per_m", f.viscous_n_s_per_m);
  non_negative("friction.coulomb_n", f.coulomb_n);
  non_negative("friction.static_n", f.static_n);
  positive("friction.stribeck_velocity_mps", f.stribeck_velocity_mps);
  positive("friction.stick_band_mps", f.stick_band_mps);
  if (f.stick_band_mps > 1e-3) fail("friction.stick_band_mps", f.stick_band_mps, "must be <= 1e-3 (a wider band makes the stage stick while moving)");
  non_negative("friction.ripple_amplitude_n", f.ripple_amplitude_n);
  positive("friction.ripple_period_m", f.ripple_period_m);
  finite("friction.ripple_phase_rad", f.ripple_phase_rad);

  const auto& d = s.disturbance;
  finite("disturbance.amplitude_n", d.amplitude_n);
  if (d.kind == DisturbanceKind::noise) non_negative("disturbance.amplitude_n", d.amplitude_n);
  non_negative("disturbance.start_time_s", d.start_time_s);
  positive("disturbance.frequency_hz", d.frequency_hz);
  finite("disturbance.phase_rad", d.phase_rad);
  positive("disturbance.bandwidth_hz", d.bandwidth_hz);

  positive("encoder.resolution_um", s.encoder.resolution_um);
  finite("encoder.offset_um", s.encoder.offset_um);
  non_negative("encoder.edge_resolution_s", s.encoder.edge_resolution_s);
  non_negative("encoder.edge_latency_s", s.encoder.edge_latency_s);

  const auto& l = s.loop;
  positive("loop.step_s", l.step_s);
  if (l.step_s > 1e-3) fail("loop.step_s", l.step_s, "must be <= 1e-3 s");
  steps_per(l.estimator_period_s, l.step_s, "loop.estimator_period_s");
  steps_per(l.controller_period_s, l.step_s, "loop.controller_period_s");
  positive("loop.duration_s", l.duration_s);
  if (l.duration_s / l.step_s > 1e13) fail("loop.duration_s", l.duration_s, "too many steps");
  non_negative("loop.dac_resolution_v", l.dac_resolution_v);
  non_negative("loop.estimator_jitter_s", l.estimator_jitter_s);
  if (l.estimator_jitter_s > 0) {
    if (l.estimator_jitter_distribution == JitterDistribution::uniform) {
      uniform_jitter("loop.estimator_jitter_s", l.estimator_jitter_s, l);
    } else if (2 * std::round(4 * l.estimator_jitter_s / l.step_s) >=
               static_cast<double>(steps_per(l.estimator_period_s, l.step_s, "loop.estimator_period_s"))) {
      fail("loop.estimator_jitter_s", l.estimator_jitter_s,
           "4 standard deviations must be shorter than half of loop.estimator_period_s = " +
               io::format_double(l.estimator_period_s) + " (the normal is truncated there)");
    }
  }

  const auto& a = s.accelerometer;
  non_negative("accelerometer.noise_variance_mps2sq", a.noise_variance_mps2sq);
  non_negative("accelerometer.noise_psd_mps2sq_per_hz", a.noise_psd_mps2sq_per_hz);
  non_negative("accelerometer.noise_asd_umps2_per_rthz", a.noise_asd_umps2_per_rthz);
  steps_per(a.noise_period_s, l.step_s, "accelerometer.noise_period_s");
  non_negative("accelerometer.colored_psd_mps2sq_per_hz", a.colored_psd_mps2sq_per_hz);
  positive("accelerometer.colored_corner_hz", a.colored_corner_hz);
  if (a.filter_order < 0 || a.filter_order > 2)
    fail("accelerometer.filter_order", a.filter_order, "must be 0 (off), 1 or 2");
  positive("accelerometer.bandwidth_hz", a.bandwidth_hz);
  if (a.filter_order > 0 && a.bandwidth_hz * l.step_s > 0.1)
    fail("accelerometer.bandwidth_hz", a.bandwidth_hz, "must be below 0.1 / loop.step_s");
  positive("accelerometer.range_mps2", a.range_mps2);
  finite("accelerometer.bias_mps2", a.bias_mps2);
  finite("accelerometer.scale_factor_error", a.scale_factor_error);
  if (!(a.scale_factor_error > -1)) fail("accelerometer.scale_factor_error", a.scale_factor_error, "must be > -1");
  non_negative("accelerometer.adc_resolution_mps2", a.adc_resolution_mps2);
  non_negative("accelerometer.bias_walk_mps2_per_sqrt_s", a.bias_walk_mps2_per_sqrt_s);
  non_negative("accelerometer.output_rate_hz", a.output_rate_hz);
  if (a.output_rate_hz * l.step_s > 1)
    fail("accelerometer.output_rate_hz", a.output_rate_hz,
         "must be <= 1 / loop.step_s = " + io::format_double(1 / l.step_s) + " (one conversion a plant step at most)");
  non_negative("accelerometer.latency_s", a.latency_s);
  if (a.latency_s > 0.1) fail("accelerometer.latency_s", a.latency_s, "must be <= 0.1 s");
  if (a.latency_s > 0) steps_per(a.latency_s, l.step_s, "accelerometer.latency_s");

  const auto& cp = s.compliance;
  positive("compliance.frequency_hz", cp.frequency_hz);
  non_negative("compliance.damping_ratio", cp.damping_ratio);
  if (cp.damping_ratio > 10) fail("compliance.damping_ratio", cp.damping_ratio, "must be <= 10");
  non_negative("compliance.mass_ratio", cp.mass_ratio);
  if (cp.mass_ratio > 100) fail("compliance.mass_ratio", cp.mass_ratio, "must be <= 100");
  if (cp.enabled) {
    // The coupled mode's fastest rate (natural frequency w sqrt(1 + mu), damping zeta sqrt(1 + mu))
    // resolved by the plant step: the reaction's half-step prediction is explicit. Without a
    // reaction z is exact; the bound then only keeps the held input's error small, as for the
    // sensor's bandwidth.
    const double k = std::sqrt(1 + cp.mass_ratio);
    const double per_hz = cp.mass_ratio > 0 ? k * std::fmax(1.0, 2 * cp.damping_ratio * k) : std::fmax(1.0, 2 * cp.damping_ratio);
    const double limit = cp.mass_ratio > 0 ? kComplianceRateLimit : 0.1;
    if (cp.frequency_hz * per_hz * l.step_s > limit) {
      char max_hz[32];
      std::snprintf(max_hz, sizeof max_hz, "%.6g", limit / (per_hz * l.step_s));
      fail("compliance.frequency_hz", cp.frequency_hz,
           std::string("must be <= ") + max_hz +
               (cp.mass_ratio > 0 ? " (the coupled mode, frequency_hz sqrt(1 + mass_ratio) max(1, 2 damping_ratio sqrt(1 + "
                                    "mass_ratio)), below " + io::format_double(limit) + " / loop.step_s)"
                                  : " (frequency_hz max(1, 2 damping_ratio) below 0.1 / loop.step_s)"));
    }
  }

  const auto& r = s.reference;
  finite("reference.offset_um", r.offset_um);
  finite("reference.amplitude_um", r.amplitude_um);
  non_negative("reference.frequency_hz", r.frequency_hz);
  finite("reference.phase_rad", r.phase_rad);
  finite("reference.step_um", r.step_um);
  non_negative("reference.start_time_s", r.start_time_s);
  finite("reference.target_um", r.target_um);
  positive("reference.max_velocity_mps", r.max_velocity_mps);
  positive("reference.max_acceleration_mps2", r.max_acceleration_mps2);
  positive("reference.max_jerk_mps3", r.max_jerk_mps3);

  const auto& c = s.controller;
  positive("controller.bandwidth_hz", c.bandwidth_hz);
  positive("controller.derivative_filter_hz", c.derivative_filter_hz);
  positive("estimator.bandwidth_hz", s.estimator.bandwidth_hz);
  positive("estimator.zeta", s.estimator.zeta);
  if (c.kind == ControllerKind::pid && c.bandwidth_hz * l.controller_period_s > 0.1)
    fail("controller.bandwidth_hz", c.bandwidth_hz, "must be below 0.1 / loop.controller_period_s");

  for (std::size_t i = 0; i < s.faults.size(); ++i) {
    const FaultParams& ft = s.faults[i];
    const std::string n = "fault[" + std::to_string(i + 1) + "].";
    non_negative(n + "start_s", ft.start_s);
    non_negative(n + "duration_s", ft.duration_s);
    const bool window_needed = ft.kind == FaultKind::encoder_stuck || ft.kind == FaultKind::accel_saturation ||
                               ft.kind == FaultKind::accel_stuck || ft.kind == FaultKind::accel_zero ||
                               ft.kind == FaultKind::accel_nonfinite || ft.kind == FaultKind::missing_samples ||
                               ft.kind == FaultKind::jitter || ft.kind == FaultKind::edge_missed;
    if (window_needed && !(ft.duration_s > 0))
      fail(n + "duration_s", ft.duration_s, std::string("must be > 0 for kind \"") + fault_name(ft.kind) + "\"");
    switch (ft.kind) {
      case FaultKind::encoder_glitch:
      case FaultKind::encoder_lost_counts:
        if (ft.counts == 0 || ft.counts < -1000000000 || ft.counts > 1000000000)
          fail(n + "counts", static_cast<double>(ft.counts), "must be a non-zero whole number of counts within +-1e9");
        break;
      case FaultKind::accel_saturation: positive(n + "range_mps2", ft.range_mps2); break;
      case FaultKind::accel_bias_step:
        finite(n + "bias_mps2", ft.bias_mps2);
        if (ft.bias_mps2 == 0) fail(n + "bias_mps2", ft.bias_mps2, "must be non-zero");
        break;
      case FaultKind::accel_bias_drift:
        finite(n + "drift_mps2_per_s", ft.drift_mps2_per_s);
        if (ft.drift_mps2_per_s == 0) fail(n + "drift_mps2_per_s", ft.drift_mps2_per_s, "must be non-zero");
        break;
      case FaultKind::late_sample: {
        const std::int64_t d = steps_per(ft.delay_s, l.step_s, n + "delay_s");
        if (d >= steps_per(l.estimator_period_s, l.step_s, "loop.estimator_period_s"))
          fail(n + "delay_s", ft.delay_s, "must be shorter than loop.estimator_period_s = " + io::format_double(l.estimator_period_s));
        break;
      }
      case FaultKind::jitter: uniform_jitter(n + "jitter_s", ft.jitter_s, l); break;
      case FaultKind::edge_missed:
        if (!s.encoder.edge_capture)
          throw ConfigError(n + "kind", "\"edge_missed\"", "needs encoder.edge_capture = true (there is no capture to miss)");
        break;
      default: break;
    }
  }
}

}  // namespace rkse::sim
