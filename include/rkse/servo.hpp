// The servo of Fig. 6, Zheng & Fu (2009): disturbance observer + state estimator + IMP
// controller composed into one real-time step object (no heap, no exceptions, noexcept steps).
//
//   Exp A: acceleration DOB (8) + RKSE (25)-(28) driven by a_m + IMP (48)
//   Exp B: position DOB (51) + model-based SSE (15) driven by u_c (B = [0; k_f/M], eq. (37)) + IMP
//
// Rates (docs/control.md, "Servo composition"): the controller runs at T_s, the estimator at
// T = T_s / N (N = estimator_ratio >= 1). Call estimator_step() on every estimator tick that is
// not a controller tick, and step() on every controller tick (it runs that tick's estimator
// step first). With N = 1 (the paper's DSP: everything at 0.2 ms) only step() is called.
//
// Sample k of step(count, a_m, y_r), at t_k:
//   1. estimator: propagate over the last estimator period with its held input, then the resets
//      of the count (kinematic_estimator.hpp semantics);
//   2. DOB from the measurements of [t_{k-1}, t_k) and the applied u(k-1): u_d(k) (Exp A: a_m
//      averaged over the N estimator ticks of the interval; Exp B: count increment);
//   3. IMP: u_c(k) from x_hat(k), y_r(k), limited so that |u_c + u_d| <= u_limit_v;
//   4. u(k) = u_c(k) + u_d(k), held by the DAC over [t_k, t_{k+1});
//   5. Exp B: u_c(k) becomes the estimator's held input for [t_k, t_{k+1}).
//
// The estimator is a template parameter (Servo<S, Est>, default the kinematic SSE/RKSE of the
// paper): any real-time estimator of the core with the shared block of detail/estimator_base.hpp
// -- KinematicEstimator (SSE/RKSE, either discrete form; rkse_edge through step_edge),
// CrossingEstimator (rkse_ct; rkse_ct_edge through step_edge), BiasEstimator (rkse_bias), Kkf and
// KkfBias (kkf), PllEstimator (pll), DiffEstimator (diff). The composition is the same for each;
// only the kinematic estimator takes the reset mode and can be driven by u_c (Exp B's model-based
// SSE). With edge times, step_edge(count, edge_age_s, a_m, y_r) passes the age of the latest count
// change (t_k - t_edge) with the count (KinematicEstimator and CrossingEstimator only).
#pragma once
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <utility>

#include "rkse/detail/estimator_base.hpp"
#include "rkse/disturbance_observer.hpp"
#include "rkse/imp_controller.hpp"
#include "rkse/kinematic_estimator.hpp"
#include "rkse/status.hpp"

namespace rkse {

enum class DobKind : std::uint8_t { none = 0, acceleration = 1, position = 2 };
/// What drives the estimator's B_r: the measured acceleration (kinematic, b = 1) or the control
/// u_c (model-based SSE of Exp B, b = k_f/M).
enum class EstimatorInput : std::uint8_t { acceleration = 0, control = 1 };

/// What a servo's coefficients hold besides the estimator's: the DOB, the controller, the periods.
template <class S>
struct ServoParts {
  DobKind dob = DobKind::acceleration;
  AccelDobCoeffs<S> accel_dob{};
  PositionDobCoeffs<S> position_dob{};
  ResetMode reset_mode = ResetMode::reset;  // the kinematic estimator's (SSE or RKSE); others ignore it
  EstimatorInput estimator_input = EstimatorInput::acceleration;  // control: the kinematic estimator only
  ImpCoeffs<S> imp{};
  S step_s = S(2e-4);         // controller period T_s
  int estimator_ratio = 1;    // N = T_s / T
  /// The encoder's reading of the reference frame's origin, um (a homing offset): the encoder
  /// counts y + encoder_offset_um, and the controller tracks y_r in the frame of y.
  S encoder_offset_um = 0;
};

template <class S, class Est = KinematicEstimator<S>>
struct ServoCoeffs : ServoParts<S> {
  typename Est::CoeffsType estimator{};
};

/// The servo coefficients c with another estimator (its coefficients e): the DOB, the controller,
/// the periods, the reset mode and the estimator input kept.
template <class Est, class S, class From>
ServoCoeffs<S, Est> with_estimator(const ServoCoeffs<S, From>& c, const typename Est::CoeffsType& e) noexcept {
  ServoCoeffs<S, Est> r;
  static_cast<ServoParts<S>&>(r) = c;
  r.estimator = e;
  return r;
}

namespace detail {
/// Whether Est has the edge-time step (KinematicEstimator, CrossingEstimator).
template <class Est, class = void>
struct has_step_edge : std::false_type {};
template <class Est>
struct has_step_edge<Est, std::void_t<decltype(std::declval<Est&>().step_edge(Count{}, typename Est::Scalar{},
                                                                                typename Est::Scalar{}))>>
    : std::true_type {};
}  // namespace detail

template <class S, class Est = KinematicEstimator<S>>
class Servo {
  static_assert(std::is_floating_point<S>::value, "Scalar must be float or double");
  static_assert(std::is_same<typename Est::Scalar, S>::value, "the estimator's scalar is the servo's");
  static constexpr bool kKinematic = std::is_same<Est, KinematicEstimator<S>>::value;

 public:
  using Coeffs = ServoCoeffs<S, Est>;
  Servo() noexcept = default;
  explicit Servo(const Coeffs& c) noexcept { configure(c); }

  /// Installs coefficients; invalid_config unless every part is valid, N >= 1, the estimator's
  /// period times N and each part's period equal T_s (relative 1e-6), and the estimator input is
  /// the acceleration unless the estimator is the kinematic one.
  Status configure(const Coeffs& c) noexcept {
    c_ = c;
    valid_ = std::isfinite(c.step_s) && c.step_s > 0 && c.estimator_ratio >= 1 && std::isfinite(c.encoder_offset_um);
    valid_ = valid_ && configure_estimator() == Status::ok;
    valid_ = valid_ && imp_.configure(c.imp) == Status::ok && same_period(c.imp.step_s, c.step_s);
    valid_ = valid_ && same_period(c.estimator.step_s * static_cast<S>(c.estimator_ratio), c.step_s);
    if (c.dob == DobKind::acceleration)
      valid_ = valid_ && accel_.configure(c.accel_dob) == Status::ok && same_period(c.accel_dob.step_s, c.step_s);
    else if (c.dob == DobKind::position)
      valid_ = valid_ && pos_.configure(c.position_dob) == Status::ok && same_period(c.position_dob.step_s, c.step_s);
    else
      valid_ = valid_ && c.dob == DobKind::none;
    valid_ = valid_ && (c.estimator_input == EstimatorInput::acceleration ||
                        (kKinematic && c.estimator_input == EstimatorInput::control));
    reset();
    return valid_ ? Status::ok : Status::invalid_config;
  }

  /// Back to the start: the next step initialises the estimator at its count, everything at rest.
  void reset() noexcept {
    configure_estimator();
    accel_.reset();
    pos_.configure(c_.position_dob);
    imp_.reset();
    u_ = u_c_ = u_d_ = 0;
    a_sum_ = 0;
    a_n_ = 0;
  }

  /// Estimator tick between controller ticks (multi-rate, N > 1).
  Status estimator_step(Count count, S a_m_mps2) noexcept {
    if (!valid_) return Status::invalid_config;
    Status st = accumulate(a_m_mps2);
    st |= est_.step(count, estimator_input(a_m_mps2));
    return st;
  }
  /// As estimator_step, with the age of the latest count change, edge_age_s = t_k - t_edge
  /// (KinematicEstimator::step_edge, CrossingEstimator::step_edge; only for those two).
  template <class E = Est, std::enable_if_t<detail::has_step_edge<E>::value, int> = 0>
  Status estimator_step_edge(Count count, S edge_age_s, S a_m_mps2) noexcept {
    if (!valid_) return Status::invalid_config;
    Status st = accumulate(a_m_mps2);
    st |= est_.step_edge(count, estimator_input(a_m_mps2), edge_age_s);
    return st;
  }

  /// Controller tick at t_k: encoder count, measured acceleration (m/s^2; ignored by Exp B
  /// except for the estimator's own use), reference y_r (um). u() is then the drive voltage.
  Status step(Count count, S a_m_mps2, S y_r_um) noexcept {
    if (!valid_) return Status::invalid_config;
    Status st = accumulate(a_m_mps2);
    st |= est_.step(count, estimator_input(a_m_mps2));
    return control(count, y_r_um, st);
  }
  /// As step, with the age of the latest count change, edge_age_s = t_k - t_edge, passed with the
  /// count (rkse_edge, rkse_ct_edge).
  template <class E = Est, std::enable_if_t<detail::has_step_edge<E>::value, int> = 0>
  Status step_edge(Count count, S edge_age_s, S a_m_mps2, S y_r_um) noexcept {
    if (!valid_) return Status::invalid_config;
    Status st = accumulate(a_m_mps2);
    st |= est_.step_edge(count, estimator_input(a_m_mps2), edge_age_s);
    return control(count, y_r_um, st);
  }

  S u() const noexcept { return u_; }             // drive voltage u(k), V
  S u_c() const noexcept { return u_c_; }         // controller output u_c(k), V
  S u_d() const noexcept { return u_d_; }         // DOB compensation u_d(k), V
  double y_hat_um() const noexcept { return est_.y_um(); }
  S v_hat_mps() const noexcept { return est_.v_mps(); }
  const Est& estimator() const noexcept { return est_; }
  const ImpController<S>& controller() const noexcept { return imp_; }
  const AccelDob<S>& accel_dob() const noexcept { return accel_; }
  const PositionDob<S>& position_dob() const noexcept { return pos_; }
  bool valid() const noexcept { return valid_; }
  const Coeffs& coeffs() const noexcept { return c_; }

 private:
  static bool same_period(S a, S b) noexcept { return detail::is_nominal_period(a, b); }

  Status configure_estimator() noexcept {
    if constexpr (kKinematic) return est_.configure(c_.estimator, c_.reset_mode);
    else return est_.configure(c_.estimator);
  }

  // Steps 2-5 of the file comment, after the estimator's step of this tick (status st).
  Status control(Count count, S y_r_um, Status st) noexcept {
    const S a_mean = a_n_ > 0 ? a_sum_ / static_cast<S>(a_n_) : std::numeric_limits<S>::quiet_NaN();
    a_sum_ = 0;
    a_n_ = 0;
    // DOB with the applied u(k-1) and the measurements of [t_{k-1}, t_k).
    Status sd = Status::ok;
    if (c_.dob == DobKind::acceleration) {
      sd = accel_.step(a_mean, u_);  // eq. (8)
      u_d_ = accel_.u_d();
    } else if (c_.dob == DobKind::position) {
      sd = pos_.step(count, u_);     // eq. (51)
      u_d_ = pos_.d_hat();
    } else {
      u_d_ = 0;
    }
    st |= static_cast<Status>(bits(sd) & ~bits(Status::not_initialized));  // the estimator reports it
    // eq. (48); y_hat = count * Delta + offset formed in S: no double arithmetic, which an FPU
    // without double (Cortex-M4F) would emulate in software at ~160 instructions.
    const S y_hat = static_cast<S>(est_.count()) * c_.estimator.delta_um + (est_.y_offset_um() - c_.encoder_offset_um);
    st |= imp_.step(y_hat, est_.v_mps(), y_r_um, u_d_);
    u_c_ = imp_.u_c();
    u_ = u_c_ + u_d_;
    if (!std::isfinite(u_)) {  // unreachable with finite parts; kept as the never-NaN guarantee
      u_ = 0;
      st |= Status::input_rejected;
    }
    if constexpr (kKinematic) {
      if (c_.estimator_input == EstimatorInput::control) {
        // Model-based SSE: u_c(k) is held over [t_k, t_{k+1}). The estimator takes its input at the
        // sample it is stepped, before u_c(k) exists, so the same state is re-installed with the
        // new held input (exact: init() copies count, offset and velocity; the SSE has no reset clock).
        est_.init(est_.count(), u_c_, est_.y_offset_um(), est_.v_mps());
      }
    }
    return st;
  }

  Status accumulate(S a) noexcept {
    if (!std::isfinite(a)) return c_.dob == DobKind::acceleration || c_.estimator_input == EstimatorInput::acceleration
                                      ? Status::input_rejected
                                      : Status::ok;
    a_sum_ += a;
    ++a_n_;
    return Status::ok;
  }
  S estimator_input(S a_m) const noexcept { return c_.estimator_input == EstimatorInput::control ? u_c_ : a_m; }

  Coeffs c_{};
  bool valid_ = false;
  Est est_{};
  AccelDob<S> accel_{};
  PositionDob<S> pos_{};
  ImpController<S> imp_{};
  S u_ = 0, u_c_ = 0, u_d_ = 0;
  S a_sum_ = 0;
  int a_n_ = 0;
};

}  // namespace rkse
