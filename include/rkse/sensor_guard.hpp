// Sensor-fault handling in front of any estimator of the core (SSE, RKSE, kkf, pll, diff): the
// guard inspects each sample before the estimator sees it and reports what it did in the Status.
//
//  * encoder glitch / lost counts: a count whose cell lies farther than glitch_threshold_um from
//    the position the estimator predicts for this sample is held back (the previous count is
//    used, Status::encoder_glitch). If the disagreement persists for reanchor_samples samples it
//    is taken as real (a miscount, or a stage that really moved): the estimator is re-anchored to
//    the new count with its velocity kept (Status::encoder_reanchored).
//  * stuck encoder: no count change while the estimate has travelled stuck_travel_um or more
//    since the last one (Status::encoder_stuck). Only reported: without the encoder the estimate
//    drifts, and the saturation reset keeps it within the stuck cell.
//  * accelerometer saturation: |a_m| >= accel_range_mps2: the value is only a bound on the true
//    acceleration; it is passed on and Status::accel_saturated is set.
//  * accelerometer dropout: a_m repeated bit for bit for accel_stuck_samples samples while the
//    count moved (an ADC with real noise does not repeat itself): a_m is replaced by 0, so the
//    estimator runs on the encoder alone, until a_m changes (Status::accel_stuck).
//  * non-finite a_m and bad periods are the estimator's own (Status::input_rejected,
//    Status::step_rejected).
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
  int reanchor_samples = 3;      // consecutive inconsistent samples before re-anchoring
  S stuck_travel_um = 0;         // > 0: flag a count that has not moved over this estimated travel
  S accel_range_mps2 = S(39.2);  // sensor range (Section II.B); 0: no check
  int accel_stuck_samples = 0;   // > 0: identical a_m samples (with the count moving) = dropout
};

template <class Estimator, class S>
class SensorGuard {
 public:
  SensorGuard() noexcept = default;
  SensorGuard(const Estimator& est, const GuardConfig<S>& cfg) noexcept : est_(est), cfg_(cfg) {}

  Status init(Count count, S a_m, S y_offset_um = 0, S v_mps = 0) noexcept {
    accepted_ = count;
    last_change_y_ = 0;
    bad_run_ = 0;
    same_run_ = 0;
    moved_in_run_ = false;
    last_a_ = a_m;
    return est_.init(count, a_m, y_offset_um, v_mps);
  }
  Status step(Count count, S a_m) noexcept { return guarded(count, a_m, cfg_.step_s, false); }
  Status step(Count count, S a_m, S h_s) noexcept { return guarded(count, a_m, h_s, true); }

  double y_um() const noexcept { return est_.y_um(); }
  S v_mps() const noexcept { return est_.v_mps(); }
  const Estimator& estimator() const noexcept { return est_; }
  Estimator& estimator() noexcept { return est_; }
  /// The count the estimator last used (differs from the sensor's while a glitch is held back).
  Count accepted_count() const noexcept { return accepted_; }

 private:
  Status guarded(Count count, S a_m, S h, bool explicit_h) noexcept {
    Status st = Status::ok;
    if (!(std::isfinite(h) && h > 0)) return Status::step_rejected;
    // Accelerometer.
    S a = a_m;
    if (std::isfinite(a_m)) {
      if (cfg_.accel_range_mps2 > 0 && std::fabs(a_m) >= cfg_.accel_range_mps2 * S(1 - 1e-6)) st |= Status::accel_saturated;
      if (cfg_.accel_stuck_samples > 0) {
        if (std::memcmp(&a_m, &last_a_, sizeof(S)) == 0) {
          ++same_run_;
          moved_in_run_ = moved_in_run_ || count != accepted_;
        } else {
          same_run_ = 0;
          moved_in_run_ = false;
        }
        last_a_ = a_m;
        if (same_run_ >= cfg_.accel_stuck_samples && moved_in_run_) {
          a = 0;
          st |= Status::accel_stuck;
        }
      }
    }
    // Encoder: compare the new cell with the position predicted for this sample.
    Count use = count;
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
          const S v = est_.v_mps();
          accepted_ = count;
          last_change_y_ = 0;
          return st | est_.init(count, a, 0, v);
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
    // Stuck encoder: travel of the estimate since the last count change.
    if (use != before) {
      last_change_y_ = 0;
    } else if (cfg_.stuck_travel_um > 0) {
      last_change_y_ += std::fabs(est_.v_mps() * cfg_.ky * h);
      if (last_change_y_ >= cfg_.stuck_travel_um) st |= Status::encoder_stuck;
    }
    return st;
  }

  Estimator est_{};
  GuardConfig<S> cfg_{};
  Count accepted_ = 0;
  S last_change_y_ = 0, last_a_ = 0;
  int bad_run_ = 0, same_run_ = 0;
  bool moved_in_run_ = false;
};

}  // namespace rkse
