// Sensor-fault handling in front of any estimator of the core (SSE, RKSE, kkf, pll, diff) and the
// particle filter: the guard inspects each sample before the estimator sees it and reports what
// it did in the Status. docs/estimators.md "Sensor faults" derives every threshold; the numbers
// are precomputed by rkse::design::design_guard (GuardConfig below: no design math here). The
// resolution Delta, the period h and k_y are the guarded estimator's (Estimator::coeffs()).
//
//  * encoder (glitch, lost counts, stuck): the guard keeps the interval [lo, hi] of positions
//    consistent with every reading so far and with the motion. Each sample it is moved by two
//    predictions of the displacement, each widened by the bound of its error, and the two are
//    intersected:
//      (1) the reference predictor's: a kinematic filter in the guard (x- = [y + k_y h v +
//          k_y h^2 a/2; v + h a], x = x- + K (y_q - y-), K the steady-state Kalman gain for the
//          sensors' noise, fed the accepted counts and the acceleration the estimator gets):
//          d1 = k_y (v_ref h + a(k-1) h^2 / 2),
//          E1 = k_y h ev + k_y h^2 (5/6 (z sigma + b) + |a(k) - a(k-1)| / 6), where ev bounds the
//          reference's velocity error: v_error (quantisation, noise, bias) + c0 |a(k-1)| +
//          c sum_i rho^i |a(k-1-i)| (the change of a within a period) + the start's decaying
//          bound. It is the guard's and not the estimator's: the estimator may lag (a slow pll),
//          reset (the RKSE) or sample (the pf), and none of that is a sensor fault;
//      (2) dead reckoning since the last count change, v_dr = v_ref(then) + trapezoid of a:
//          d2 = k_y (v_dr h + h^2 (a(k-1)/3 + a(k)/6)), E2 = k_y h (ev(then) + z sigma h sqrt(n)
//          + b h n) + k_y h^2 (z sigma + b)/2 after n periods: it does not follow a count that
//          stopped, as a filter does;
//    then intersected with the reading's cell (widened by edge_allowance_um). On clean data the
//    true position never leaves the interval (by construction, with probability 1 - p per sample
//    for the Gaussian noise terms), so an empty intersection is a fault:
//      - a new count: held back (the previous count is used, Status::encoder_glitch); if it
//        persists for reanchor_samples samples it is taken as real: the estimator's anchor count
//        is moved by the miscount (Estimator::shift_count), its other state kept
//        (Status::encoder_reanchored);
//      - the same count: the encoder should have moved (Status::encoder_stuck; reported only).
//    The accelerometer bias b is accel_bias_mps2 plus the magnitude of the guard's own bias
//    estimate when that is on. A stuck or non-finite a_m (replaced) adds its possible error
//    (|a_fed| + range) through the velocity's response to the start's bound; after a saturated
//    a_m the prediction has no bound: the check is off for suspend_samples samples (the
//    reference's settling time) and restarts from the cell.
//  * accelerometer saturation: |a_m| >= accel_range_mps2 (Status::accel_saturated).
//  * accelerometer dropout: a_m repeated bit for bit for accel_stuck_samples samples while the
//    count moved (the count is derived from the noise and the ADC step so that a clean sensor
//    repeats itself that often with probability < p; Status::accel_stuck), until a_m changes.
//    Saturated samples (which repeat the full-scale value) do not count.
//  * non-finite a_m (Status::input_rejected) and bad periods (Status::step_rejected).
//
// Fallback for the accelerometer (saturated, stuck, non-finite). With tracker_alpha > 0 the guard
// runs an encoder-only acceleration tracker beside the estimator: an alpha-beta-gamma filter on
// the accepted count with gains K = [alpha, beta/T, gamma/T^2] (design: triple pole at
// exp(-2 pi f T)); tracker_accel_noise_mps2 is its acceleration's std from quantisation alone.
// While the accelerometer is faulty the estimator is fed
//    saturated:        a = sign(a_m) max(range, sign(a_m) a_enc - 2 sigma_enc)
//    stuck / non-finite: a = a_enc                                  (encoder-only)
// Without the tracker: saturated a_m is passed on (the bound), stuck a_m is replaced by 0, non-finite
// a_m is the estimator's own (it holds the last valid input).
// Bias: with bias_rate_per_s = 1/tau > 0 (needs the tracker) the guard estimates the bias as the
// first-order low-pass of a_m - a_enc over healthy samples and subtracts it.
// No heap, no exceptions, every call noexcept; an invalid configuration (non-finite, negative,
// a pole outside [0, 1)) makes every step return Status::invalid_config.
#pragma once
#include <cmath>
#include <cstring>

#include "rkse/detail/count_delta.hpp"
#include "rkse/guard_fields.h"
#include "rkse/quantizer.hpp"
#include "rkse/status.hpp"

namespace rkse {

/// The guard's precomputed configuration: the fields of rkse/guard_fields.h.
template <class S>
struct GuardConfig {
#define RKSE_FIELD_SCALAR(name, def, doc) S name = S(def);
#define RKSE_FIELD_INTEGER(name, def, doc) int name = def;
  RKSE_GUARD_CONFIG_FIELDS(RKSE_FIELD_SCALAR, RKSE_FIELD_INTEGER)
#undef RKSE_FIELD_SCALAR
#undef RKSE_FIELD_INTEGER
};

/// Copies every field of `from` into `to` (C and C++ structs, double and float).
template <class To, class From, class ToScalar>
void copy_guard_fields(To& to, const From& from) noexcept {
#define RKSE_FIELD_SCALAR(name, def, doc) to.name = static_cast<ToScalar>(from.name);
#define RKSE_FIELD_INTEGER(name, def, doc) to.name = static_cast<decltype(to.name)>(from.name);
  RKSE_GUARD_CONFIG_FIELDS(RKSE_FIELD_SCALAR, RKSE_FIELD_INTEGER)
#undef RKSE_FIELD_SCALAR
#undef RKSE_FIELD_INTEGER
}
/// The same into a GuardConfig<S> (the overloaded name of detail/field_list.hpp).
template <class S, class From>
void copy_fields(GuardConfig<S>& to, const From& from) noexcept {
  copy_guard_fields<GuardConfig<S>, From, S>(to, from);
}

/// Every scalar finite and >= 0, the poles in [0, 1), the integers >= 0 (encoder_check 0 or 1).
template <class S>
inline bool guard_config_valid(const GuardConfig<S>& c) noexcept {
  bool ok = true;
#define RKSE_FIELD_SCALAR(name, def, doc) ok = ok && std::isfinite(c.name) && c.name >= 0;
#define RKSE_FIELD_INTEGER(name, def, doc) ok = ok && c.name >= 0;
  RKSE_GUARD_CONFIG_FIELDS(RKSE_FIELD_SCALAR, RKSE_FIELD_INTEGER)
#undef RKSE_FIELD_SCALAR
#undef RKSE_FIELD_INTEGER
  return ok && c.motion_pole < 1 && c.initial_pole < 1 && c.encoder_check <= 1;
}

template <class Estimator, class S>
class SensorGuard {
 public:
  SensorGuard() noexcept = default;
  SensorGuard(const Estimator& est, const GuardConfig<S>& cfg) noexcept : est_(est), cfg_(cfg) {
    const auto& ec = est_.coeffs();
    inv_ky_ = static_cast<S>(1 / static_cast<double>(ec.ky));
    config_ok_ = guard_config_valid(cfg_) && std::isfinite(inv_ky_) && inv_ky_ > 0;
  }

  /// Sets the state from a sample (as the estimator's init). A step before any init does this
  /// with the step's sample and reports Status::not_initialized.
  Status init(Count count, S a_m, S y_offset_um = 0, S v_mps = 0) noexcept {
    if (!config_ok_) return Status::invalid_config;
    initialized_ = true;
    accepted_ = count;
    track_anchor_ = count;
    track_p_ = y_offset_um;
    track_v_ = v_mps * est_.coeffs().ky;
    track_a_ = 0;
    bias_ = 0;
    bad_run_ = 0;
    same_run_ = 0;
    moved_in_run_ = false;
    last_a_ = a_m;
    held_a_ = std::isfinite(a_m) ? a_m : S(0);
    encoder_suspect_ = false;
    suspend_ = cfg_.initial_suspend_samples;
    motion_ = std::fabs(held_a_);
    start_ = cfg_.initial_v_error_mps;
    ref_y_ = std::isfinite(y_offset_um) ? y_offset_um : S(0);
    ref_v_ = std::isfinite(v_mps) ? v_mps : S(0);
    reset_interval();
    update_velocity_bound();
    restart_dead_reckoning();
    return est_.init(count, a_m, y_offset_um, v_mps);
  }
  Status step(Count count, S a_m) noexcept { return guarded(count, a_m, est_.coeffs().step_s, false); }
  Status step(Count count, S a_m, S h_s) noexcept { return guarded(count, a_m, h_s, true); }

  double y_um() const noexcept { return est_.y_um(); }
  S v_mps() const noexcept { return est_.v_mps(); }
  const Estimator& estimator() const noexcept { return est_; }
  Estimator& estimator() noexcept { return est_; }
  const GuardConfig<S>& config() const noexcept { return cfg_; }
  /// The estimator's and the configuration's validity.
  bool valid() const noexcept { return config_ok_ && est_.valid(); }
  /// The count the estimator last used (differs from the sensor's while a glitch is held back).
  Count accepted_count() const noexcept { return accepted_; }
  /// The interval of positions consistent with the readings and the motion (um, absolute): the
  /// true position lies in it on clean data. Equal to the accepted count's cell while the check
  /// is off or suspended.
  double lower_bound_um() const noexcept { return bound(lo_); }
  double upper_bound_um() const noexcept { return bound(hi_); }
  /// The reference predictor's position (um, absolute) and velocity (m/s), and the bound of its
  /// velocity error now (m/s), docs/estimators.md "Sensor faults".
  double reference_y_um() const noexcept { return bound(ref_y_); }
  S reference_v_mps() const noexcept { return ref_v_; }
  S velocity_error_bound_mps() const noexcept { return ev_; }
  /// The encoder-only tracker's acceleration (m/s^2); 0 when the tracker is off.
  S encoder_accel_mps2() const noexcept { return track_a_ * inv_ky_; }
  /// Standard deviation (m/s^2) of the tracker's acceleration due to encoder quantisation alone.
  S encoder_accel_noise_mps2() const noexcept { return cfg_.tracker_accel_noise_mps2; }
  /// The estimated accelerometer bias (m/s^2) subtracted from a_m; 0 when off.
  S accel_bias_mps2() const noexcept { return bias_; }

 private:
  double bound(S rel) const noexcept {
    return absolute_position(accepted_, rel, static_cast<double>(est_.coeffs().delta_um));
  }
  // The interval back to the accepted count's cell (widened by the edge allowance).
  void reset_interval() noexcept {
    hi_ = S(0.5) * est_.coeffs().delta_um + cfg_.edge_allowance_um;
    lo_ = -hi_;
  }

  // ev_: the bound of the reference's velocity error now (docs/estimators.md "Sensor faults").
  void update_velocity_bound() noexcept {
    ev_ = cfg_.v_error_mps + cfg_.motion_spike_s * std::fabs(held_a_) + cfg_.motion_gain_s * motion_ + start_ +
          cfg_.accel_error_gain_s * std::fabs(bias_);
    if (!std::isfinite(ev_)) ev_ = 0;
  }
  // The dead reckoning starts again from the reference's velocity and its bound.
  void restart_dead_reckoning() noexcept {
    v_dr_ = ref_v_;
    e_dr0_ = ev_;
    n_dr_ = 0;
  }

  Status guarded(Count count, S a_m, S h, bool explicit_h) noexcept {
    if (!config_ok_) return Status::invalid_config;
    if (!initialized_) return init(count, std::isfinite(a_m) ? a_m : S(0)) | Status::not_initialized;
    if (!(std::isfinite(h) && h > 0)) return Status::step_rejected;
    Status st = Status::ok;
    const S ky = est_.coeffs().ky, delta = est_.coeffs().delta_um;
    const bool tracker = cfg_.tracker_alpha > 0;
    // Accelerometer.
    S a = a_m;
    bool healthy = std::isfinite(a_m);
    if (!healthy && tracker) {
      a = track_a_ * inv_ky_;  // encoder-only while a_m is unusable
      st |= Status::input_rejected;
    }
    if (std::isfinite(a_m)) {
      if (cfg_.accel_range_mps2 > 0 && std::fabs(a_m) >= cfg_.accel_range_mps2 * S(1 - 1e-6)) {
        st |= Status::accel_saturated;
        healthy = false;
        if (tracker) {
          const S sg = a_m > 0 ? S(1) : S(-1), ae = track_a_ * inv_ky_;
          a = sg * std::fmax(cfg_.accel_range_mps2, sg * ae - 2 * cfg_.tracker_accel_noise_mps2);
        }
      }
      if (cfg_.accel_stuck_samples > 0 && !has(st, Status::accel_saturated)) {  // full scale repeats legitimately
        if (std::memcmp(&a_m, &last_a_, sizeof(S)) == 0) {
          if (same_run_ < cfg_.accel_stuck_samples) ++same_run_;  // capped: no overflow in months
          moved_in_run_ = moved_in_run_ || count != accepted_;
        } else {
          same_run_ = 0;
          moved_in_run_ = false;
        }
        last_a_ = a_m;
        // same_run_ counts repeats: accel_stuck_samples identical samples are that many - 1 repeats.
        if (same_run_ >= cfg_.accel_stuck_samples - 1 && same_run_ > 0 && moved_in_run_) {
          a = tracker ? track_a_ * inv_ky_ : S(0);
          st |= Status::accel_stuck;
          healthy = false;
        }
      }
      if (healthy && tracker && cfg_.bias_rate_per_s > 0) {
        // Paused while a count is held back (the tracker does not see it then).
        if (!encoder_suspect_) {
          bias_ += std::fmin(S(1), h * cfg_.bias_rate_per_s) * ((a_m - track_a_ * inv_ky_) - bias_);
          if (!std::isfinite(bias_)) bias_ = 0;  // an overflowing a_m must not poison the estimate
        }
        a = a_m - bias_;
        if (!std::isfinite(a)) a = a_m;
      }
    }
    // What the estimator will hold over the next period: a if finite, else its last valid input.
    const S fed = std::isfinite(a) ? a : held_a_;
    // A saturated a_m only bounds |a| from below: no bound on the prediction, the check is off.
    // A stuck or non-finite one (replaced by fed) is off by at most |fed| + range, if the true
    // |a| is within the range: the start's bound grows by its effect on the velocity.
    S fault_kick = 0;  // added to the start's bound after this step (it acts from the next period on)
    if (has(st, Status::accel_saturated)) suspend_ = cfg_.suspend_samples + 1;
    else if (!healthy) fault_kick = cfg_.accel_fault_gain_s * (std::fabs(fed) + cfg_.accel_range_mps2);
    // Encoder: the reading against the interval of positions the motion allows.
    Count use = count;
    const S off = detail::count_delta<S>(count, accepted_) * delta;  // the reading against the accepted count
    bool tracked = false;   // the tracker has already taken this sample (re-anchor)
    bool reseed = false;    // the dead reckoning restarts from the estimator after this step
    S lo = lo_, hi = hi_;   // the interval for this sample, relative to accepted_
    bool checked = false;
    if (cfg_.encoder_check != 0 && suspend_ == 0) {
      checked = true;
      const S zs = cfg_.accel_noise_mps2, b = cfg_.accel_bias_mps2 + std::fabs(bias_);
      const S da = std::fabs(fed - held_a_);
      const S kh = ky * h, kh2 = kh * h, sixth = S(1.0 / 6);
      // (1) The reference's prediction: its velocity within ev_, the held a_m within its noise
      // and bias, the change of a within the period (h^2 |a(k) - a(k-1)| / 6 for a linear change).
      const S d1 = kh * ref_v_ + S(0.5) * kh2 * held_a_;
      const S e1 = kh * ev_ + kh2 * (S(5.0 / 6) * (zs + b) + sixth * da);
      // (2) Dead reckoning since the last count change: v_dr_ integrates a (trapezoid) from the
      // estimator's velocity then, so its error is that velocity's bound, the integrated noise
      // (z sigma h sqrt(n)) and the bias (b h n); it does not follow a count that stopped.
      const S n = static_cast<S>(n_dr_);
      const S d2 = kh * v_dr_ + kh2 * sixth * (2 * held_a_ + fed);
      const S e2 = kh * (e_dr0_ + h * (zs * std::sqrt(n) + b * n)) + S(0.5) * kh2 * (zs + b);
      const S lo1 = lo_ + d1 - e1, lo2 = lo_ + d2 - e2, hi1 = hi_ + d1 + e1, hi2 = hi_ + d2 + e2;
      lo = lo1 > lo2 ? lo1 : lo2;
      hi = hi1 < hi2 ? hi1 : hi2;
      if (!(lo <= hi)) {  // the two disagree: the reference has followed a bad reading; trust (2)
        lo = lo2;
        hi = hi2;
      }
      const S half = S(0.5) * delta + cfg_.edge_allowance_um;
      const S cl = off - half, ch = off + half;
      if (cl - hi > 0 || lo - ch > 0 || !std::isfinite(lo + hi)) {
        if (!std::isfinite(lo + hi)) {
          lo = cl;  // an absurd period or state: restart from the cell
          hi = ch;
          reseed = true;
        } else if (count == accepted_) {
          st |= Status::encoder_stuck;  // reported only: the estimator keeps the reading
          bad_run_ = 0;
        } else if (++bad_run_ < cfg_.reanchor_samples) {
          use = accepted_;
          st |= Status::encoder_glitch;
        } else {
          bad_run_ = 0;
          st |= Status::encoder_reanchored;
          reseed = true;
          // The miscount: the new count against the count of the position the estimator
          // predicts (an estimator that follows good counts predicts the reading: no shift).
          // The estimator's anchor moves by it, all other state kept (velocity, a Kalman filter's
          // bias and covariance, the reset clock); this sample is then an ordinary one. If the
          // shift cannot be formed (corrupt counts) the estimator restarts at the count with its
          // velocity.
          Count dc = 0;
          const double pred = est_.y_um() + static_cast<double>(ky * (est_.v_mps() * h + S(0.5) * held_a_ * h * h));
          const Count expected = quantize_count(pred, static_cast<double>(delta));
          if (__builtin_sub_overflow(count, expected, &dc) || is_error(est_.shift_count(dc))) {
            const S v = est_.v_mps();
            accepted_ = count;
            if (tracker) {
              track_anchor_ = count;
              track_p_ = 0;
            }
            start_ = cfg_.initial_v_error_mps;
            reset_interval();
            held_a_ = fed;
            ref_y_ = 0;
            ref_v_ = v;
            update_velocity_bound();
            restart_dead_reckoning();
            return st | est_.init(count, a, 0, v);
          }
          // Positions read in the new count frame are dc cells further on.
          const S shift = static_cast<S>(dc) * delta;
          ref_y_ += shift;
          lo = lo + shift > cl ? lo + shift : cl;
          hi = hi + shift < ch ? hi + shift : ch;
          if (!(lo <= hi)) {
            lo = cl;
            hi = ch;
          }
          if (tracker) {  // the tracker jumps to the reading (this sample), keeping v and a
            track_anchor_ = count;
            track_p_ = 0;
            track_v_ += h * track_a_;
            tracked = true;
          }
        }
      } else {
        lo = lo > cl ? lo : cl;
        hi = hi < ch ? hi : ch;
        bad_run_ = 0;
        reseed = count != accepted_;
      }
    } else {
      bad_run_ = 0;
      reseed = true;
      if (suspend_ > 0) --suspend_;
    }
    st |= explicit_h ? est_.step(use, a, h) : est_.step(use, a);
    // The interval and the reference relative to the count now accepted; the reference's step
    // (prediction with the held a, correction by the accepted count).
    const S rebase = use == accepted_ ? S(0) : off;  // use is the reading or the accepted count
    accepted_ = use;
    {
      const S kh = ky * h;
      const S yp = ref_y_ + kh * (ref_v_ + S(0.5) * h * held_a_) - rebase;
      const S vp = ref_v_ + h * held_a_;
      const S innovation = -yp;  // the accepted reading is the origin
      ref_y_ = yp + cfg_.ref_gain_y * innovation;
      ref_v_ = vp + cfg_.ref_gain_v_per_um * innovation;
      if (!std::isfinite(ref_y_ + ref_v_) || std::fabs(ref_y_) > S(1e9) * delta) {
        ref_y_ = 0;  // an absurd period or input: restart at the reading, at rest
        ref_v_ = 0;
        start_ = cfg_.initial_v_error_mps;
        suspend_ = cfg_.suspend_samples + 1;
      }
    }
    if (checked) {
      lo_ = lo - rebase;
      hi_ = hi - rebase;
      if (!std::isfinite(lo_ + hi_) || std::fabs(lo_) + std::fabs(hi_) > S(1e9) * delta) {
        reset_interval();
        reseed = true;
      }
    } else {
      reset_interval();
    }
    // The bounds for the next sample.
    v_dr_ += S(0.5) * (held_a_ + fed) * h;
    if (n_dr_ < (1 << 30)) ++n_dr_;
    held_a_ = fed;
    motion_ = cfg_.motion_pole * motion_ + std::fabs(held_a_);
    if (!std::isfinite(motion_)) {
      motion_ = 0;
      suspend_ = cfg_.suspend_samples + 1;
    }
    start_ = start_ * cfg_.initial_pole + fault_kick;
    update_velocity_bound();
    // The dead reckoning restarts after a count change, and after a replaced a_m (which it would
    // integrate with no bound).
    if (reseed || !healthy) restart_dead_reckoning();
    if (tracker && !tracked) track(use, h);
    // The bias estimate pauses while a count is held back (the tracker does not see it then).
    encoder_suspect_ = has(st, Status::encoder_glitch);
    return st;
  }

  // One alpha-beta-gamma step on the accepted count: position relative to track_anchor_ (um),
  // velocity um/s, acceleration um/s^2; gains for the nominal period, h used in the prediction.
  void track(Count count, S h) noexcept {
    // An off-nominal h (late, missing samples) is used in the prediction; the gains stay those
    // of the nominal period. (Taking the position from the count after a gap instead was tried:
    // worse in the fault study's 1 ms gap, 2.70 against 2.62 um.)
    const S delta = est_.coeffs().delta_um;
    const S meas = detail::count_delta<S>(count, track_anchor_) * delta;
    const S p = track_p_ + h * track_v_ + S(0.5) * h * h * track_a_;
    const S v = track_v_ + h * track_a_;
    const S r = meas - p;
    track_p_ = p + cfg_.tracker_alpha * r;
    track_v_ = v + cfg_.tracker_beta_per_s * r;
    track_a_ = track_a_ + cfg_.tracker_gamma_per_s2 * r;
    if (!std::isfinite(track_p_ + track_v_ + track_a_)) {  // also catches an overflowing sum: reset
      track_p_ = 0;
      track_v_ = 0;
      track_a_ = 0;
      track_anchor_ = count;
    } else if (std::fabs(track_p_) > S(64) * delta) {
      // Move the anchor to `count`, keeping the position (float stays exact near zero).
      track_p_ -= detail::count_delta<S>(count, track_anchor_) * delta;
      track_anchor_ = count;
      if (!std::isfinite(track_p_) || std::fabs(track_p_) > S(1e6) * delta) track_p_ = 0;
    }
  }

  Estimator est_{};
  GuardConfig<S> cfg_{};
  bool config_ok_ = false;
  S inv_ky_ = 0;  // 1 / k_y of the estimator
  Count track_anchor_ = 0;
  S track_p_ = 0, track_v_ = 0, track_a_ = 0, bias_ = 0;
  Count accepted_ = 0;
  S lo_ = 0, hi_ = 0;        // the consistent interval, relative to accepted_ * Delta
  S motion_ = 0, start_ = 0; // the motion filter sum rho^i |a| (m/s^2) and the start's bound (m/s)
  S ref_y_ = 0, ref_v_ = 0;  // the reference predictor: position relative to accepted_ (um), velocity
  S ev_ = 0;                 // the bound of the reference's velocity error, m/s
  S v_dr_ = 0, e_dr0_ = 0;   // dead reckoning since the last count change: velocity, its bound then
  int n_dr_ = 0;             // periods since then
  S last_a_ = 0, held_a_ = 0;
  int bad_run_ = 0, same_run_ = 0, suspend_ = 0;
  bool moved_in_run_ = false, encoder_suspect_ = false, initialized_ = false;
};

}  // namespace rkse
