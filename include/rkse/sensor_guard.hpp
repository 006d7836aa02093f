// Sensor-fault handling in front of any estimator of the core (SSE, RKSE, kkf, pll, diff): the
// guard inspects each sample before the estimator sees it and reports what it did in the Status.
//
//  * encoder glitch / lost counts: a count whose cell lies farther than glitch_threshold_um from
//    the position the estimator predicts for this sample is held back (the previous count is
//    used, Status::encoder_glitch). If the disagreement persists for reanchor_samples samples it
//    is taken as real (a miscount, or a stage that really moved): the estimator's anchor count is
//    moved by the miscount (Estimator::shift_count), its other state kept, and the sample is then
//    used as an ordinary one (Status::encoder_reanchored). Every core estimator, the particle
//    filter and pf::AnyEstimator have shift_count.
//  * stuck encoder: no count change while the estimate has travelled stuck_travel_um or more
//    since the last one (Status::encoder_stuck). Only reported: without the encoder the estimate
//    drifts, and the saturation reset keeps it within the stuck cell.
//  * accelerometer saturation: |a_m| >= accel_range_mps2 (Status::accel_saturated): the value is
//    only a bound, the true |a| is at least the range.
//  * accelerometer dropout: a_m repeated bit for bit for accel_stuck_samples samples while the
//    count moved (an ADC with real noise does not repeat itself; Status::accel_stuck), until a_m
//    changes. Saturated samples (which repeat the full-scale value) do not count.
//  * non-finite a_m (Status::input_rejected) and bad periods (Status::step_rejected).
//
// Fallback for the accelerometer (saturated, stuck, non-finite). With encoder_accel_hz > 0 the
// guard runs an encoder-only acceleration tracker beside the estimator: an alpha-beta-gamma
// filter on the accepted count with its three closed-loop poles at z = exp(-2 pi f T)
// (closed-form gains below; tests/core/guard_test.cpp checks the characteristic polynomial).
// While the accelerometer is faulty the estimator is fed
//    saturated:        a = sign(a_m) max(range, sign(a_m) a_enc - 2 sigma_enc)  (the tracker's
//                      value where it lies beyond the bound by more than twice its own
//                      quantisation noise sigma_enc, computed at init from the tracker's impulse
//                      response to a uniform +-Delta/2 error; otherwise the bound itself)
//    stuck / non-finite: a = a_enc                                  (encoder-only)
// Without the tracker: saturated a_m is passed on (the bound), stuck a_m is replaced by 0 (the
// estimator then runs on the encoder alone), non-finite a_m is the estimator's own (it holds the
// last valid input).
// Bias: with bias_tau_s > 0 (needs the tracker) the guard estimates the accelerometer's bias as
// the first-order low-pass (time constant bias_tau_s) of a_m - a_enc over healthy samples and
// subtracts it: a = a_m - b, i.e. a complementary filter that takes the slow part of the
// acceleration from the encoder and the fast part from the accelerometer.
// A threshold of 0 switches that check off. No heap, no exceptions, every call noexcept.
#pragma once
#include <cmath>
#include <cstring>

#include "rkse/detail/count_delta.hpp"
#include "rkse/quantizer.hpp"
#include "rkse/status.hpp"

namespace rkse {

template <class S>
struct GuardConfig {
  S ky = S(1e6);                 // um per m
  S delta_um = 10;               // encoder resolution
  S step_s = S(50e-6);           // nominal sample period
  S glitch_threshold_um = 0;     // > 0: hold back counts this far (beyond their cell) from the prediction
  int reanchor_samples = 3;      // consecutive inconsistent samples before re-anchoring; values
                                 // below 1 act as 1 (re-anchor at once: no glitch is held back)
  S stuck_travel_um = 0;         // > 0: flag a count that has not moved over this estimated travel
  S accel_range_mps2 = S(39.2);  // sensor range (Section II.B); 0: no check
  int accel_stuck_samples = 0;   // > 0: identical a_m samples (with the count moving) = dropout
  S encoder_accel_hz = 0;        // > 0: encoder-only acceleration tracker (fallback), pole frequency
  S bias_tau_s = 0;              // > 0: accelerometer bias estimation time constant (needs the tracker)
};

/// The settings `rkse replay --guard` and the Python module's rkse.SensorGuard start from (the
/// fault study's at Delta = 10 um, docs/estimators.md): counts more than 30 um beyond their cell
/// held back, re-anchored after 3 samples, stuck after 30 um of travel, dropout after 20
/// identical a_m, a 39.2 m/s^2 sensor, the 250 Hz encoder tracker, no bias estimate. k_y, Delta
/// and the period are the caller's.
template <class S>
constexpr GuardConfig<S> standard_guard_config() noexcept {
  GuardConfig<S> g;
  g.glitch_threshold_um = 30;
  g.reanchor_samples = 3;
  g.stuck_travel_um = 30;
  g.accel_range_mps2 = S(39.2);
  g.accel_stuck_samples = 20;
  g.encoder_accel_hz = 250;
  g.bias_tau_s = 0;
  return g;
}

/// Gains (alpha, beta, gamma) of the alpha-beta-gamma tracker x = A x^- + K (y - x^-_p) with
/// K = [alpha, beta / T, gamma / T^2] whose three closed-loop poles are all at lambda:
/// from det(zI - (I - K C) A) = z^3 + (alpha + beta + gamma/2 - 3) z^2
///                              + (3 - 2 alpha - beta + gamma/2) z + (alpha - 1) = (z - lambda)^3.
template <class S>
struct AbgGains {
  S alpha, beta, gamma;
};
template <class S>
constexpr AbgGains<S> abg_gains(S lambda) noexcept {
  const S l3 = lambda * lambda * lambda, m = 1 - lambda;
  const S gamma = m * m * m;
  return {1 - l3, 2 - 3 * lambda + l3 - gamma / 2, gamma};
}

template <class Estimator, class S>
class SensorGuard {
 public:
  SensorGuard() noexcept = default;
  SensorGuard(const Estimator& est, const GuardConfig<S>& cfg) noexcept : est_(est), cfg_(cfg) { set_gains(); }

  /// Sets the state from a sample (as the estimator's init). A step before any init does this
  /// with the step's sample and reports Status::not_initialized.
  Status init(Count count, S a_m, S y_offset_um = 0, S v_mps = 0) noexcept {
    initialized_ = true;
    accepted_ = count;
    track_anchor_ = count;
    track_p_ = y_offset_um;
    track_v_ = v_mps * cfg_.ky;
    track_a_ = 0;
    bias_ = 0;
    last_change_y_ = 0;
    bad_run_ = 0;
    same_run_ = 0;
    moved_in_run_ = false;
    last_a_ = a_m;
    encoder_suspect_ = false;
    return est_.init(count, a_m, y_offset_um, v_mps);
  }
  Status step(Count count, S a_m) noexcept { return guarded(count, a_m, cfg_.step_s, false); }
  Status step(Count count, S a_m, S h_s) noexcept { return guarded(count, a_m, h_s, true); }

  double y_um() const noexcept { return est_.y_um(); }
  S v_mps() const noexcept { return est_.v_mps(); }
  const Estimator& estimator() const noexcept { return est_; }
  const GuardConfig<S>& config() const noexcept { return cfg_; }
  Estimator& estimator() noexcept { return est_; }
  /// The count the estimator last used (differs from the sensor's while a glitch is held back).
  Count accepted_count() const noexcept { return accepted_; }
  /// The encoder-only tracker's acceleration (m/s^2); 0 when the tracker is off.
  S encoder_accel_mps2() const noexcept { return track_a_ * inv_ky_; }
  /// Standard deviation (m/s^2) of the tracker's acceleration due to encoder quantisation alone.
  S encoder_accel_noise_mps2() const noexcept { return accel_noise_; }
  /// The estimated accelerometer bias (m/s^2) subtracted from a_m; 0 when off.
  S accel_bias_mps2() const noexcept { return bias_; }

 private:
  // The tracker's gains and noise level from the configuration (a bad one switches it off).
  void set_gains() noexcept {
    const double f = static_cast<double>(cfg_.encoder_accel_hz), T = static_cast<double>(cfg_.step_s);
    const bool usable = std::isfinite(f) && f > 0 && std::isfinite(T) && T > 0 && f * T < 0.5 &&
                        std::isfinite(static_cast<double>(cfg_.delta_um)) && cfg_.delta_um > 0 &&
                        std::isfinite(static_cast<double>(cfg_.ky)) && cfg_.ky > 0;
    if (!usable) {
      cfg_.encoder_accel_hz = 0;
      cfg_.bias_tau_s = 0;
      return;
    }
    if (!(std::isfinite(static_cast<double>(cfg_.bias_tau_s)) && cfg_.bias_tau_s > 0)) cfg_.bias_tau_s = 0;
    const AbgGains<S> g = abg_gains<S>(static_cast<S>(std::exp(-2 * 3.14159265358979323846 * f * T)));
    k1_ = g.alpha;
    k2_ = static_cast<S>(static_cast<double>(g.beta) / T);
    k3_ = static_cast<S>(static_cast<double>(g.gamma) / (T * T));
    inv_ky_ = static_cast<S>(1 / static_cast<double>(cfg_.ky));
    if (!std::isfinite(inv_ky_)) {  // a k_y too small for S: no tracker
      cfg_.encoder_accel_hz = 0;
      cfg_.bias_tau_s = 0;
      inv_ky_ = 0;
      return;
    }
    inv_tau_ = cfg_.bias_tau_s > 0 ? static_cast<S>(1 / static_cast<double>(cfg_.bias_tau_s)) : S(0);
    accel_noise_ = tracker_accel_noise();
  }

  Status guarded(Count count, S a_m, S h, bool explicit_h) noexcept {
    if (!initialized_) return init(count, std::isfinite(a_m) ? a_m : S(0)) | Status::not_initialized;
    Status st = Status::ok;
    if (!(std::isfinite(h) && h > 0)) return Status::step_rejected;
    const bool tracker = cfg_.encoder_accel_hz > 0;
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
          a = sg * std::fmax(cfg_.accel_range_mps2, sg * ae - 2 * accel_noise_);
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
        if (same_run_ >= cfg_.accel_stuck_samples && moved_in_run_) {
          a = tracker ? track_a_ * inv_ky_ : S(0);
          st |= Status::accel_stuck;
          healthy = false;
        }
      }
      if (healthy && tracker && cfg_.bias_tau_s > 0) {
        // Paused while a count is held back (the tracker does not see it then).
        if (!encoder_suspect_) {
          bias_ += std::fmin(S(1), h * inv_tau_) * ((a_m - track_a_ * inv_ky_) - bias_);
          if (!std::isfinite(bias_)) bias_ = 0;  // an overflowing a_m must not poison the estimate
        }
        a = a_m - bias_;
        if (!std::isfinite(a)) a = a_m;
      }
    }
    // Encoder: compare the new cell with the position predicted for this sample.
    Count use = count;
    bool tracked = false;  // the tracker has already taken this sample (re-anchor)
    if (cfg_.glitch_threshold_um > 0 && count != accepted_) {
      const double pred = est_.y_um() + static_cast<double>(est_.v_mps() * cfg_.ky * h);
      const double centre = count_to_position(count, static_cast<double>(cfg_.delta_um));
      const double beyond = std::fabs(pred - centre) - 0.5 * static_cast<double>(cfg_.delta_um);
      if (beyond > static_cast<double>(cfg_.glitch_threshold_um)) {
        if (++bad_run_ < cfg_.reanchor_samples) {
          use = accepted_;
          st |= Status::encoder_glitch;
        } else {
          bad_run_ = 0;
          st |= Status::encoder_reanchored;
          last_change_y_ = 0;
          // The miscount: the new count against the count of the predicted position. The
          // estimator's anchor moves by it, all other state kept (velocity,
          // a Kalman filter's bias and covariance, the reset clock); this sample is then an
          // ordinary one. If the shift cannot be formed (corrupt counts) the estimator restarts
          // at the count with its velocity.
          Count dc = 0;
          const Count expected = quantize_count(pred, static_cast<double>(cfg_.delta_um));
          if (__builtin_sub_overflow(count, expected, &dc) || is_error(est_.shift_count(dc))) {
            const S v = est_.v_mps();
            accepted_ = count;
            if (tracker) {
              track_anchor_ = count;
              track_p_ = 0;
            }
            return st | est_.init(count, a, 0, v);
          }
          if (tracker) {  // the tracker jumps to the reading (this sample), keeping v and a
            track_anchor_ = count;
            track_p_ = 0;
            track_v_ += h * track_a_;
            tracked = true;
          }
        }
      } else {
        bad_run_ = 0;
      }
    } else if (count == accepted_) {
      bad_run_ = 0;
    }
    const Count before = accepted_;
    st |= explicit_h ? est_.step(use, a, h) : est_.step(use, a);
    accepted_ = use;
    if (tracker && !tracked) track(use, h);
    // Stuck encoder: travel of the estimate since the last count change.
    if (use != before) {
      last_change_y_ = 0;
    } else if (cfg_.stuck_travel_um > 0) {
      last_change_y_ += std::fabs(est_.v_mps() * cfg_.ky * h);
      if (last_change_y_ >= cfg_.stuck_travel_um) st |= Status::encoder_stuck;
    }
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
    const S meas = detail::count_delta<S>(count, track_anchor_) * cfg_.delta_um;
    const S p = track_p_ + h * track_v_ + S(0.5) * h * h * track_a_;
    const S v = track_v_ + h * track_a_;
    const S r = meas - p;
    track_p_ = p + k1_ * r;
    track_v_ = v + k2_ * r;
    track_a_ = track_a_ + k3_ * r;
    if (!std::isfinite(track_p_ + track_v_ + track_a_)) {  // also catches an overflowing sum: reset
      track_p_ = 0;
      track_v_ = 0;
      track_a_ = 0;
      track_anchor_ = count;
    } else if (std::fabs(track_p_) > S(64) * cfg_.delta_um) {
      rebase_tracker(count);
    }
  }
  // sigma of the tracker's acceleration for white quantisation error of variance Delta^2 / 12:
  // sqrt(sum_k a_k^2) Delta / sqrt(12) over its impulse response (a bounded loop, no heap).
  S tracker_accel_noise() const noexcept {
    const double T = static_cast<double>(cfg_.step_s);
    const double k1 = static_cast<double>(k1_), k2 = static_cast<double>(k2_), k3 = static_cast<double>(k3_);
    double p = k1, v = k2, a = k3, sum = a * a;  // response to a unit measurement at k = 0
    for (int k = 0; k < 400000; ++k) {
      const double pp = p + T * v + 0.5 * T * T * a, vp = v + T * a;
      const double r = -pp;  // later measurements are 0
      p = pp + k1 * r;
      v = vp + k2 * r;
      a = a + k3 * r;
      sum += a * a;
      if (a * a < 1e-18 * sum && k > 64) break;
    }
    const double sigma = std::sqrt(sum) * static_cast<double>(cfg_.delta_um) / std::sqrt(12.0) / static_cast<double>(cfg_.ky);
    return std::isfinite(sigma) ? static_cast<S>(sigma) : S(0);
  }
  // Moves the tracker's anchor to `count`, keeping its position (float stays exact near zero).
  void rebase_tracker(Count count) noexcept {
    track_p_ -= detail::count_delta<S>(count, track_anchor_) * cfg_.delta_um;
    track_anchor_ = count;
    if (!std::isfinite(track_p_) || std::fabs(track_p_) > S(1e6) * cfg_.delta_um) track_p_ = 0;
  }

  Estimator est_{};
  GuardConfig<S> cfg_{};
  S k1_ = 0, k2_ = 0, k3_ = 0, inv_ky_ = 0, inv_tau_ = 0;  // tracker gains K, 1 / k_y, 1 / tau
  Count track_anchor_ = 0;
  S track_p_ = 0, track_v_ = 0, track_a_ = 0, bias_ = 0, accel_noise_ = 0;
  Count accepted_ = 0;
  S last_change_y_ = 0, last_a_ = 0;
  int bad_run_ = 0, same_run_ = 0;
  bool moved_in_run_ = false, encoder_suspect_ = false, initialized_ = false;
};

}  // namespace rkse
