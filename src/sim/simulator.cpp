#include "rkse/sim/simulator.hpp"

#include <cmath>
#include <limits>

namespace rkse::sim {

Simulator::Simulator(const Scenario& s) : s_(s) {
  validate(s_);
  total_steps_ = steps_per(s_.loop.duration_s, s_.loop.step_s, "loop.duration_s");
  n_est_ = steps_per(s_.loop.estimator_period_s, s_.loop.step_s, "loop.estimator_period_s");
  n_ctl_ = steps_per(s_.loop.controller_period_s, s_.loop.step_s, "loop.controller_period_s");
}

// Two copies of the loop: the plain one, as it always was, and one with compliance or an output
// register, whose plant step is a call out of line. A call in the plain copy, or a second copy of
// Plant::step and the sensors' steps in one function, would keep the compiler from holding the
// plain loop's state in registers and from inlining its steps (+15 % instructions per step).
RunResult Simulator::run(const EstimatorCallback& on_estimator, const ControllerCallback& on_controller) const {
  const bool extended = s_.compliance.enabled || OutputRegister::used(s_.accelerometer);
  return extended ? run_loop<true>(on_estimator, on_controller) : run_loop<false>(on_estimator, on_controller);
}

template <bool Extended>
RunResult Simulator::run_loop(const EstimatorCallback& on_estimator, const ControllerCallback& on_controller) const {
  const double h = s_.loop.step_s;
  // With compliance the Plant is body 1 (the encoder's) and the accelerometer rides on body 2.
  Plant plant(s_.compliance.enabled ? Compliance::body1(s_.plant, s_.compliance) : s_.plant, s_.friction);
  Compliance body2(s_.compliance, s_.plant.effective_mass_kg(), h);
  const bool reacts = Extended && body2.reacts();
  Encoder encoder(s_.encoder);
  Accelerometer accel(s_.accelerometer, h, s_.seed);
  OutputRegister accel_reg(s_.accelerometer, h);  // the loop reads through it when it is active
  const bool held = Extended && accel_reg.active();
  if (held) accel_reg.sample(0, accel);
  Disturbance dist(s_.disturbance, h, s_.seed);
  const Reference reference(s_.reference);
  Pid pid(s_.controller, s_.plant, s_.loop.controller_period_s);
  const bool use_pid = !on_controller && s_.controller.kind == ControllerKind::pid;
  const double dac = s_.loop.dac_resolution_v;
  const double y_lo = s_.plant.travel_min_m, y_hi = s_.plant.travel_max_m;

  FaultInjector faults(s_);
  RunResult res;
  double u_applied = 0, f_amp = 0, d = 0;
  std::int64_t next_ctl = 0, last_est = -1;
  std::int64_t m = 0;  // index of the next estimator sample (nominally at m * n_est_)
  std::uint32_t timing_bits = 0;
  // The step of estimator sample m (timing faults may move it or drop it: then m advances).
  const auto schedule = [&]() -> std::int64_t {
    if (faults.empty()) return m * n_est_;
    for (; m * n_est_ < total_steps_; ++m) {
      timing_bits = 0;
      std::int64_t tick = faults.estimator_tick(m, timing_bits);
      if (tick < 0) {
        ++res.estimator_samples_dropped;
        continue;
      }
      return tick > last_est ? tick : last_est + 1;
    }
    return total_steps_;
  };
  std::int64_t next_est = schedule();
  // Edge capture: a second encoder follows the position every plant step; at a count change the
  // crossing instant of the last boundary crossed is interpolated within the step (the position
  // is linear over 1 us to well below a nanometre), rounded up to the capture clock, delayed.
  const bool edges = s_.encoder.edge_capture;
  const double off = s_.encoder.offset_um, delta = s_.encoder.resolution_um;
  const double cap_res = s_.encoder.edge_resolution_s, cap_lat = s_.encoder.edge_latency_s;
  Encoder edge_encoder(s_.encoder);
  double y_prev = plant.y_um() + off;
  Count edge_count = edge_encoder.count(y_prev);
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double edge_new = kNaN, edge_old = kNaN;  // the latest capture and the one before it
  auto edge_at = [&](double t_s) { return edge_new <= t_s ? edge_new : edge_old; };
  std::uint32_t edge_missed_bits = 0;  // a capture missed since the last sample (fault edge_missed)
  std::int64_t k = 0;
  while (k < total_steps_) {
    const bool est = k == next_est, ctl = k == next_ctl;
    if (est || ctl) {
      Sample smp;
      smp.step = k;
      smp.t_s = static_cast<double>(k) * h;
      smp.y_um = plant.y_um() + s_.encoder.offset_um;  // in the encoder's frame
      smp.v_mps = plant.v_mps();
      smp.a_mps2 = plant.acceleration_mps2(reacts ? f_amp - d + body2.reaction_n() : f_amp - d);  // body 1's
      smp.count = encoder.count(smp.y_um);
      smp.y_q_um = encoder.position_um(smp.count);
      const OutputRegister::Reading a_m = held ? accel_reg.read(k) : OutputRegister::Reading{accel.output(), false};
      smp.a_m_mps2 = a_m.a_mps2;
      if (!faults.empty()) {
        smp.faults = faults.apply_sensors(smp.t_s, smp.count, smp.a_m_mps2) | (est ? timing_bits : 0u);
        smp.y_q_um = encoder.position_um(smp.count);
      }
      smp.u_v = u_applied;
      smp.d_n = d;
      smp.ref = reference.at(smp.t_s);
      smp.stuck = plant.stuck();
      smp.estimator_tick = est;
      smp.controller_tick = ctl;
      if (edges) {
        smp.t_edge_s = edge_at(smp.t_s);
        smp.faults |= edge_missed_bits;
        edge_missed_bits = 0;
      }
      if (est) {
        smp.h_s = last_est < 0 ? static_cast<double>(n_est_) * h : static_cast<double>(k - last_est) * h;
        if (held ? a_m.saturated : accel.saturated()) ++res.accel_saturated_samples;
        ++res.estimator_samples;
        if (on_estimator) on_estimator(smp);
        last_est = k;
        ++m;
        next_est = schedule();
      }
      if (ctl) {
        double u = 0;
        if (on_controller) u = on_controller(smp);
        else if (use_pid) u = pid.update(smp.ref.y_um, plant.y_um(), smp.ref.a_mps2);  // plant frame, as y_r
        if (!std::isfinite(u)) {
          res.nonfinite_control = true;
          u = 0;
        }
        if (dac > 0) u = std::floor(u / dac + 0.5) * dac;  // ZOH DAC quantisation
        bool sat = false;
        f_amp = plant.amplifier_force_n(u, &sat);
        u_applied = f_amp / s_.plant.force_constant_n_per_v;
        if (sat) ++res.amplifier_saturations;
        ++res.controller_updates;
        next_ctl += n_ctl_;
      }
    }
    // Tight inner loop up to the next tick: no callbacks, no virtual calls.
    std::int64_t end = next_est < next_ctl ? next_est : next_ctl;
    if (end > total_steps_) end = total_steps_;
    for (; k < end; ++k) {
      d = dist.next(static_cast<double>(k) * h);
      if constexpr (Extended) {  // compliance, output register: out of line (see run())
        step_bodies_and_sensor(plant, body2, accel, accel_reg, f_amp - d, h, k + 1);
      } else {
        plant.step(f_amp - d, h);
        accel.step(plant.mean_a_mps2());
      }
      if (edges) {
        const double y1 = plant.y_um() + off;
        const Count c1 = edge_encoder.count(y1);
        if (c1 != edge_count) {
          const double b = (static_cast<double>(c1) + (y1 > y_prev ? -0.5 : 0.5)) * delta;
          const double f = y1 != y_prev ? std::fmin(1.0, std::fmax(0.0, (b - y_prev) / (y1 - y_prev))) : 1.0;
          const double t = (static_cast<double>(k) + f) * h;
          if (!faults.empty() && faults.capture_missed(t)) {
            edge_missed_bits = fault_bit(FaultKind::edge_missed);  // the register keeps its old capture
          } else {
            edge_old = edge_at(static_cast<double>(k + 1) * h);
            edge_new = (cap_res > 0 ? std::ceil(t / cap_res) * cap_res : t) + cap_lat;
          }
          edge_count = c1;
        }
        y_prev = y1;
      }
      const double y = plant.y_m();
      if (!(y >= y_lo && y <= y_hi)) {  // leaving the travel is an error, never a clamp
        res.travel_limit_exceeded = true;
        res.travel_limit_time_s = static_cast<double>(k + 1) * h;
        res.steps = k + 1;
        res.end_time_s = res.travel_limit_time_s;
        return res;
      }
    }
  }
  res.steps = k;
  res.end_time_s = static_cast<double>(k) * h;
  res.completed = true;
  return res;
}

}  // namespace rkse::sim
