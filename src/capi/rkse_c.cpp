// The C API of include/rkse/rkse.h over the header-only core. Compiles with -fno-exceptions
// -fno-rtti and links without the C++ runtime: objects are constructed with placement new in the
// caller's storage, there are no globals (so no static constructors), nothing allocates, and every
// entry point is noexcept. Coefficients are copied field by field, so the C structs need not share
// the C++ layout.
#include "rkse/rkse.h"

#include <cstddef>
#include <cstdint>
#include <new>
#include <type_traits>
#include <utility>

#include "rkse/bias_estimator.hpp"
#include "rkse/crossing_estimator.hpp"
#include "rkse/diff_estimator.hpp"
#include "rkse/disturbance_observer.hpp"
#include "rkse/imp_controller.hpp"
#include "rkse/kalman_estimator.hpp"
#include "rkse/kinematic_estimator.hpp"
#include "rkse/pll_estimator.hpp"
#include "rkse/sensor_guard.hpp"
#include "rkse/servo.hpp"
#include "rkse/status.hpp"

namespace {

using rkse::Status;

// The C flags are the core's bits.
static_assert(RKSE_STATUS_TRANSITION_RESET == rkse::bits(Status::transition_reset), "status bits");
static_assert(RKSE_STATUS_SATURATION_RESET == rkse::bits(Status::saturation_reset), "status bits");
static_assert(RKSE_STATUS_MULTI_LEVEL_JUMP == rkse::bits(Status::multi_level_jump), "status bits");
static_assert(RKSE_STATUS_INPUT_REJECTED == rkse::bits(Status::input_rejected), "status bits");
static_assert(RKSE_STATUS_STEP_REJECTED == rkse::bits(Status::step_rejected), "status bits");
static_assert(RKSE_STATUS_REDISCRETIZED == rkse::bits(Status::rediscretized), "status bits");
static_assert(RKSE_STATUS_NOT_INITIALIZED == rkse::bits(Status::not_initialized), "status bits");
static_assert(RKSE_STATUS_OUTPUT_CLAMPED == rkse::bits(Status::output_clamped), "status bits");
static_assert(RKSE_STATUS_INVALID_CONFIG == rkse::bits(Status::invalid_config), "status bits");
static_assert(RKSE_STATUS_ENCODER_GLITCH == rkse::bits(Status::encoder_glitch), "status bits");
static_assert(RKSE_STATUS_ENCODER_REANCHORED == rkse::bits(Status::encoder_reanchored), "status bits");
static_assert(RKSE_STATUS_ENCODER_STUCK == rkse::bits(Status::encoder_stuck), "status bits");
static_assert(RKSE_STATUS_ACCEL_SATURATED == rkse::bits(Status::accel_saturated), "status bits");
static_assert(RKSE_STATUS_ACCEL_STUCK == rkse::bits(Status::accel_stuck), "status bits");
static_assert(RKSE_STATUS_STATE_FALLBACK == rkse::bits(Status::state_fallback), "status bits");
static_assert(RKSE_RESET_NONE == static_cast<unsigned>(rkse::ResetMode::none) &&
                  RKSE_RESET == static_cast<unsigned>(rkse::ResetMode::reset),
              "reset modes");
static_assert(RKSE_DOB_NONE == static_cast<unsigned>(rkse::DobKind::none) &&
                  RKSE_DOB_ACCELERATION == static_cast<unsigned>(rkse::DobKind::acceleration) &&
                  RKSE_DOB_POSITION == static_cast<unsigned>(rkse::DobKind::position),
              "DOB kinds");
static_assert(RKSE_INPUT_HOLD_ZOH == static_cast<unsigned>(rkse::CrossingInput::zoh) &&
                  RKSE_INPUT_HOLD_FOH == static_cast<unsigned>(rkse::CrossingInput::foh) &&
                  RKSE_INPUT_HOLD_NEWEST == static_cast<unsigned>(rkse::CrossingInput::newest),
              "input holds");
static_assert(RKSE_GAIN_STEADY_STATE == static_cast<unsigned>(rkse::KalmanGainMode::steady_state) &&
                  RKSE_GAIN_TIME_VARYING == static_cast<unsigned>(rkse::KalmanGainMode::time_varying),
              "Kalman gain modes");
static_assert(RKSE_INPUT_ACCELERATION == static_cast<unsigned>(rkse::EstimatorInput::acceleration) &&
                  RKSE_INPUT_CONTROL == static_cast<unsigned>(rkse::EstimatorInput::control),
              "estimator inputs");

constexpr rkse_status_t kInvalid = RKSE_STATUS_INVALID_CONFIG;
// Marks a configured object ("rkse" in ASCII); zeroed or foreign memory is refused.
constexpr std::uint32_t kMagic = 0x726b7365u;

// The C++ object of a C handle, in the handle's storage.
template <class T, class H>
constexpr bool fits() {
  return sizeof(T) <= sizeof(H::storage.bytes) && alignof(T) <= alignof(decltype(H::storage)) &&
         std::is_trivially_destructible<T>::value && std::is_trivially_copyable<T>::value;
}
template <class T, class H>
T* object(H* h) noexcept {
  return (h != nullptr && h->magic == kMagic) ? std::launder(reinterpret_cast<T*>(h->storage.bytes)) : nullptr;
}
template <class T, class H>
const T* object(const H* h) noexcept {
  return (h != nullptr && h->magic == kMagic) ? std::launder(reinterpret_cast<const T*>(h->storage.bytes)) : nullptr;
}
template <class T, class H>
T* construct(H* h) noexcept {
  T* t = ::new (static_cast<void*>(h->storage.bytes)) T();
  h->magic = kMagic;
  return t;
}

// ---- coefficients, field by field: every list's copy_fields (rkse/detail/field_list.hpp) -------
template <class X, class C>
void copy_in(X& to, const C& from) noexcept {
  rkse::copy_fields(to, from);
}
// An enumeration value outside the core's set is kept out of range so that configure() refuses it
// (casting an arbitrary byte to the enum would be valid C++, but the core compares with its values).
template <class S, class Est, class C>
void copy_in(rkse::ServoCoeffs<S, Est>& r, const C& c) noexcept {
  r.dob = static_cast<rkse::DobKind>(c.dob);
  copy_in(r.accel_dob, c.accel_dob);
  copy_in(r.position_dob, c.position_dob);
  copy_in(r.estimator, c.estimator);
  r.reset_mode = static_cast<rkse::ResetMode>(c.reset_mode);
  r.estimator_input = static_cast<rkse::EstimatorInput>(c.estimator_input);
  copy_in(r.imp, c.imp);
  r.step_s = c.step_s;
  r.estimator_ratio = static_cast<int>(c.estimator_ratio);
  r.encoder_offset_um = c.encoder_offset_um;
}
template <class T>
using CoeffsOf = std::decay_t<decltype(std::declval<const T&>().coeffs())>;
template <class T, class C>
CoeffsOf<T> coeffs_from(const C& c) noexcept {
  CoeffsOf<T> r;
  copy_in(r, c);
  return r;
}

// ---- bodies shared by every object and both scalars (T the core class, H its C handle) ----
// The call f(object) on a configured handle; RKSE_STATUS_INVALID_CONFIG for NULL or unconfigured.
template <class T, class H, class F>
rkse_status_t with(H* h, F&& f) noexcept {
  T* o = object<T>(h);
  return o ? rkse::bits(f(*o)) : kInvalid;
}
// A getter's value, 0 for NULL or unconfigured.
template <class T, class H, class F>
auto value(const H* h, F&& f) noexcept {
  const T* o = object<T>(h);
  return o ? f(*o) : decltype(f(*o))(0);
}
template <class T, class H, class C>
rkse_status_t configure(H* h, const C* c) noexcept {
  if (h == nullptr) return kInvalid;
  T* o = construct<T>(h);
  return c ? rkse::bits(o->configure(coeffs_from<T>(*c))) : kInvalid;  // without c: refuses every step
}
template <class S, class H, class C>
rkse_status_t estimator_configure(H* h, const C* c, std::uint8_t mode) noexcept {
  if (h == nullptr) return kInvalid;
  auto* e = construct<rkse::KinematicEstimator<S>>(h);
  if (c == nullptr) return kInvalid;  // constructed but invalid: every step refuses
  if (mode != RKSE_RESET_NONE && mode != RKSE_RESET) return kInvalid;  // stays unconfigured (valid() false)
  return rkse::bits(e->configure(coeffs_from<rkse::KinematicEstimator<S>>(*c), static_cast<rkse::ResetMode>(mode)));
}
// Back to not initialised: the object configured again with its own coefficients.
template <class E>
Status reconfigure(E& e) noexcept {
  const CoeffsOf<E> c = e.coeffs();
  return e.configure(c);
}
template <class S>
Status reconfigure(rkse::KinematicEstimator<S>& e) noexcept {
  const rkse::EstimatorCoeffs<S> c = e.coeffs();
  return e.configure(c, e.mode());
}
template <class T, class H>
rkse_status_t reset(H* h) noexcept {
  return with<T>(h, [](T& o) { return reconfigure(o); });
}
// The estimate of any estimator (count(), y_offset_um(), v_mps(), y_um(), initialized()).
template <class Est, class E>
rkse_status_t fill_estimate(const Est* e, E* out) noexcept {
  if (out == nullptr) return kInvalid;
  out->count = e ? e->count() : 0;
  out->y_offset_um = e ? e->y_offset_um() : 0;
  out->v_mps = e ? e->v_mps() : 0;
  out->y_um = e ? e->y_um() : 0;
  out->initialized = e && e->initialized() ? 1 : 0;
  return e && e->valid() ? RKSE_STATUS_OK : kInvalid;
}
template <class T, class H, class E>
rkse_status_t get(const H* h, E* out) noexcept {
  return fill_estimate(object<T>(h), out);
}
// The objects the two resettable-in-place parts keep (DOB, IMP, servo: reset() keeps the coefficients).
template <class T, class H>
rkse_status_t reset_in_place(H* h) noexcept {
  return with<T>(h, [](T& o) {
    o.reset();
    return o.valid() ? Status::ok : Status::invalid_config;
  });
}
template <class S>
using Guarded = rkse::SensorGuard<rkse::KinematicEstimator<S>, S>;
// The servo with estimator Est (one template argument: the entry-point macros take it as one).
template <class Est>
using ServoOf = rkse::Servo<typename Est::Scalar, Est>;
template <class S, class H, class C, class G>
rkse_status_t guard_configure(H* h, const C* c, std::uint8_t mode, const G* g) noexcept {
  if (h == nullptr) return kInvalid;
  rkse::KinematicEstimator<S> est;
  rkse_status_t st = kInvalid;
  if (c != nullptr && (mode == RKSE_RESET_NONE || mode == RKSE_RESET))
    st = rkse::bits(est.configure(coeffs_from<rkse::KinematicEstimator<S>>(*c), static_cast<rkse::ResetMode>(mode)));
  rkse::GuardConfig<S> cfg;
  if (g != nullptr) {
    copy_in(cfg, *g);
    if (!rkse::guard_config_valid(cfg)) st = kInvalid;
  } else {
    st = kInvalid;
  }
  if (st == kInvalid) est = rkse::KinematicEstimator<S>();  // constructed but invalid: every step refuses
  ::new (static_cast<void*>(h->storage.bytes)) Guarded<S>(est, cfg);
  h->magic = kMagic;
  return st;
}
// The guard's calls go to a guard whose estimator is valid.
template <class S, class H, class F>
rkse_status_t with_guard(H* h, F&& f) noexcept {
  Guarded<S>* o = object<Guarded<S>>(h);
  return o && o->estimator().valid() ? rkse::bits(f(*o)) : kInvalid;
}

}  // namespace

// The per-sample entry points (the steps at the nominal period, with or without edge times, of
// every estimator and servo) are flattened: each is one function, the core's step inlined into
// it however many entry points share that step, so that on the target (-Os, which outlines a
// function with several callers) a step costs what it costs alone (a servo step 13 and an
// estimator step 2-3 instructions less on the Cortex-M4F). The off-nominal steps are not (rare,
// and their expm is large).
#if defined(__GNUC__)
#define RKSE_C_PER_SAMPLE __attribute__((flatten))
#else
#define RKSE_C_PER_SAMPLE
#endif

// The calls every estimator has (rkse.h): P the prefix letter (f, d), S the scalar, name its C
// name, T its core class. step, step_h, reset and get; _EDGE: step_edge, step_edge_h.
#define RKSE_C_ESTIMATOR_CALLS(P, S, name, T)                                                              \
  RKSE_C_PER_SAMPLE rkse_status_t rkse_##P##_##name##_step(rkse_##P##_##name* e, int64_t count, S a_m_mps2) { \
    return with<T>(e, [&](T& o) { return o.step(count, a_m_mps2); });                                      \
  }                                                                                                        \
  rkse_status_t rkse_##P##_##name##_step_h(rkse_##P##_##name* e, int64_t count, S a_m_mps2, S h_s) {       \
    return with<T>(e, [&](T& o) { return o.step(count, a_m_mps2, h_s); });                                 \
  }                                                                                                        \
  rkse_status_t rkse_##P##_##name##_reset(rkse_##P##_##name* e) { return reset<T>(e); }                    \
  rkse_status_t rkse_##P##_##name##_get(const rkse_##P##_##name* e, rkse_##P##_estimate* out) {            \
    return get<T>(e, out);                                                                                 \
  }
#define RKSE_C_EDGE_CALLS(P, S, name, T)                                                                   \
  RKSE_C_PER_SAMPLE rkse_status_t rkse_##P##_##name##_step_edge(rkse_##P##_##name* e, int64_t count, S a_m_mps2, \
                                                                S age_s) {                                 \
    return with<T>(e, [&](T& o) { return o.step_edge(count, a_m_mps2, age_s); });                          \
  }                                                                                                        \
  rkse_status_t rkse_##P##_##name##_step_edge_h(rkse_##P##_##name* e, int64_t count, S a_m_mps2, S age_s,  \
                                                S h_s) {                                                   \
    return with<T>(e, [&](T& o) { return o.step_edge(count, a_m_mps2, age_s, h_s); });                     \
  }
// configure from the coefficient struct rkse_P_<coeffs>; init with the (count, a_m, offset, v) of
// every estimator, or with the bias estimate too (_BIAS).
#define RKSE_C_CONFIGURE_INIT(P, S, name, T, coeffs)                                                       \
  rkse_status_t rkse_##P##_##name##_configure(rkse_##P##_##name* e, const rkse_##P##_##coeffs* c) {        \
    return configure<T>(e, c);                                                                             \
  }                                                                                                        \
  rkse_status_t rkse_##P##_##name##_init(rkse_##P##_##name* e, int64_t count, S a_m0, S y_offset_um, S v_mps) { \
    return with<T>(e, [&](T& o) { return o.init(count, a_m0, y_offset_um, v_mps); });                      \
  }
#define RKSE_C_CONFIGURE_INIT_BIAS(P, S, name, T, coeffs)                                                  \
  rkse_status_t rkse_##P##_##name##_configure(rkse_##P##_##name* e, const rkse_##P##_##coeffs* c) {        \
    return configure<T>(e, c);                                                                             \
  }                                                                                                        \
  rkse_status_t rkse_##P##_##name##_init(rkse_##P##_##name* e, int64_t count, S a_m0, S y_offset_um, S v_mps, \
                                         S bias_mps2) {                                                    \
    return with<T>(e, [&](T& o) { return o.init(count, a_m0, y_offset_um, v_mps, bias_mps2); });          \
  }                                                                                                        \
  S rkse_##P##_##name##_accel_bias(const rkse_##P##_##name* e) {                                           \
    return value<T>(e, [](const T& o) { return o.bias_mps2(); });                                          \
  }
#define RKSE_C_KALMAN_COVARIANCE(P, S, name, T)                                                            \
  S rkse_##P##_##name##_covariance(const rkse_##P##_##name* e, int i, int j) {                             \
    const int n = T::kStates;                                                                              \
    return value<T>(e, [&](const T& o) { return i >= 0 && i < n && j >= 0 && j < n ? o.p(i, j) : S(0); });  \
  }

// The servo's calls (rkse.h), for the servo with the kinematic estimator and with each other one:
// T the core class rkse::Servo<S, Est>, coeffs its C coefficient struct.
#define RKSE_C_SERVO_CALLS(P, S, name, T, coeffs)                                                          \
  rkse_status_t rkse_##P##_##name##_configure(rkse_##P##_##name* s, const rkse_##P##_##coeffs* c) {        \
    return configure<T>(s, c);                                                                             \
  }                                                                                                        \
  RKSE_C_PER_SAMPLE rkse_status_t rkse_##P##_##name##_step(rkse_##P##_##name* s, int64_t count, S a_m_mps2,  \
                                                           S y_r_um) {                                     \
    return with<T>(s, [&](T& o) { return o.step(count, a_m_mps2, y_r_um); });                              \
  }                                                                                                        \
  RKSE_C_PER_SAMPLE rkse_status_t rkse_##P##_##name##_estimator_step(rkse_##P##_##name* s, int64_t count,    \
                                                                     S a_m_mps2) {                         \
    return with<T>(s, [&](T& o) { return o.estimator_step(count, a_m_mps2); });                            \
  }                                                                                                        \
  rkse_status_t rkse_##P##_##name##_reset(rkse_##P##_##name* s) { return reset_in_place<T>(s); }           \
  S rkse_##P##_##name##_u(const rkse_##P##_##name* s) {                                                    \
    return value<T>(s, [](const T& o) { return o.u(); });                                                  \
  }                                                                                                        \
  S rkse_##P##_##name##_u_c(const rkse_##P##_##name* s) {                                                  \
    return value<T>(s, [](const T& o) { return o.u_c(); });                                                \
  }                                                                                                        \
  S rkse_##P##_##name##_u_d(const rkse_##P##_##name* s) {                                                  \
    return value<T>(s, [](const T& o) { return o.u_d(); });                                                \
  }                                                                                                        \
  rkse_status_t rkse_##P##_##name##_estimate(const rkse_##P##_##name* s, rkse_##P##_estimate* out) {       \
    const T* o = object<T>(s);                                                                             \
    const rkse_status_t st = fill_estimate(o ? &o->estimator() : nullptr, out);                            \
    return o && o->valid() ? st : kInvalid;                                                                \
  }
#define RKSE_C_SERVO_EDGE_CALLS(P, S, name, T)                                                             \
  RKSE_C_PER_SAMPLE rkse_status_t rkse_##P##_##name##_step_edge(rkse_##P##_##name* s, int64_t count, S age_s, \
                                                                S a_m_mps2, S y_r_um) {                    \
    return with<T>(s, [&](T& o) { return o.step_edge(count, age_s, a_m_mps2, y_r_um); });                  \
  }                                                                                                        \
  RKSE_C_PER_SAMPLE rkse_status_t rkse_##P##_##name##_estimator_step_edge(rkse_##P##_##name* s, int64_t count, \
                                                                          S age_s, S a_m_mps2) {           \
    return with<T>(s, [&](T& o) { return o.estimator_step_edge(count, age_s, a_m_mps2); });                \
  }

// The entry points of one scalar: P is the prefix letter (f, d), S the scalar.
#define RKSE_C_ENTRY_POINTS(P, S)                                                                          \
  static_assert(fits<rkse::KinematicEstimator<S>, rkse_##P##_estimator>(), "estimator storage");           \
  static_assert(fits<rkse::CrossingEstimator<S>, rkse_##P##_crossing>(), "crossing storage");              \
  static_assert(fits<rkse::BiasEstimator<S>, rkse_##P##_bias>(), "bias storage");                          \
  static_assert(fits<rkse::Kkf<S>, rkse_##P##_kkf>(), "kkf storage");                                      \
  static_assert(fits<rkse::KkfBias<S>, rkse_##P##_kkf_bias>(), "kkf_bias storage");                        \
  static_assert(fits<rkse::PllEstimator<S>, rkse_##P##_pll>(), "pll storage");                             \
  static_assert(fits<rkse::DiffEstimator<S>, rkse_##P##_diff>(), "diff storage");                          \
  static_assert(fits<rkse::AccelDob<S>, rkse_##P##_accel_dob>(), "accel DOB storage");                     \
  static_assert(fits<rkse::PositionDob<S>, rkse_##P##_position_dob>(), "position DOB storage");            \
  static_assert(fits<rkse::ImpController<S>, rkse_##P##_imp>(), "IMP storage");                            \
  static_assert(fits<rkse::Servo<S>, rkse_##P##_servo>(), "servo storage");                                \
  static_assert(fits<ServoOf<rkse::CrossingEstimator<S>>, rkse_##P##_servo_crossing>(), "servo storage");  \
  static_assert(fits<ServoOf<rkse::BiasEstimator<S>>, rkse_##P##_servo_bias>(), "servo storage");          \
  static_assert(fits<ServoOf<rkse::Kkf<S>>, rkse_##P##_servo_kkf>(), "servo storage");                     \
  static_assert(fits<ServoOf<rkse::KkfBias<S>>, rkse_##P##_servo_kkf_bias>(), "servo storage");            \
  static_assert(fits<ServoOf<rkse::PllEstimator<S>>, rkse_##P##_servo_pll>(), "servo storage");            \
  static_assert(fits<ServoOf<rkse::DiffEstimator<S>>, rkse_##P##_servo_diff>(), "servo storage");          \
  static_assert(fits<Guarded<S>, rkse_##P##_guard>(), "guard storage");                                    \
  extern "C" {                                                                                             \
  rkse_status_t rkse_##P##_estimator_configure(rkse_##P##_estimator* e, const rkse_##P##_estimator_coeffs* c, \
                                               uint8_t mode) {                                             \
    return estimator_configure<S>(e, c, mode);                                                             \
  }                                                                                                        \
  rkse_status_t rkse_##P##_estimator_init(rkse_##P##_estimator* e, int64_t count, S u0, S y_offset_um,     \
                                          S v_mps) {                                                       \
    return with<rkse::KinematicEstimator<S>>(e, [&](auto& o) { return o.init(count, u0, y_offset_um, v_mps); }); \
  }                                                                                                        \
  RKSE_C_ESTIMATOR_CALLS(P, S, estimator, rkse::KinematicEstimator<S>)                                     \
  RKSE_C_EDGE_CALLS(P, S, estimator, rkse::KinematicEstimator<S>)                                          \
  rkse_status_t rkse_##P##_estimator_hold_input(rkse_##P##_estimator* e, S u) {                            \
    return with<rkse::KinematicEstimator<S>>(e, [&](auto& o) { return o.hold_input(u); });                 \
  }                                                                                                        \
  RKSE_C_CONFIGURE_INIT(P, S, crossing, rkse::CrossingEstimator<S>, crossing_coeffs)                       \
  RKSE_C_ESTIMATOR_CALLS(P, S, crossing, rkse::CrossingEstimator<S>)                                       \
  RKSE_C_EDGE_CALLS(P, S, crossing, rkse::CrossingEstimator<S>)                                            \
  S rkse_##P##_crossing_covariance(const rkse_##P##_crossing* e, int i) {                                  \
    return value<rkse::CrossingEstimator<S>>(e, [&](const auto& o) { return i >= 0 && i < 3 ? o.p(i) : S(0); }); \
  }                                                                                                        \
  RKSE_C_CONFIGURE_INIT_BIAS(P, S, bias, rkse::BiasEstimator<S>, bias_coeffs)                              \
  RKSE_C_ESTIMATOR_CALLS(P, S, bias, rkse::BiasEstimator<S>)                                               \
  RKSE_C_CONFIGURE_INIT(P, S, kkf, rkse::Kkf<S>, kalman_coeffs)                                            \
  RKSE_C_ESTIMATOR_CALLS(P, S, kkf, rkse::Kkf<S>)                                                          \
  RKSE_C_KALMAN_COVARIANCE(P, S, kkf, rkse::Kkf<S>)                                                        \
  RKSE_C_CONFIGURE_INIT_BIAS(P, S, kkf_bias, rkse::KkfBias<S>, kalman_coeffs)                              \
  RKSE_C_ESTIMATOR_CALLS(P, S, kkf_bias, rkse::KkfBias<S>)                                                 \
  RKSE_C_KALMAN_COVARIANCE(P, S, kkf_bias, rkse::KkfBias<S>)                                               \
  RKSE_C_CONFIGURE_INIT(P, S, pll, rkse::PllEstimator<S>, pll_coeffs)                                      \
  RKSE_C_ESTIMATOR_CALLS(P, S, pll, rkse::PllEstimator<S>)                                                 \
  RKSE_C_CONFIGURE_INIT(P, S, diff, rkse::DiffEstimator<S>, diff_coeffs)                                   \
  RKSE_C_ESTIMATOR_CALLS(P, S, diff, rkse::DiffEstimator<S>)                                               \
  rkse_status_t rkse_##P##_guard_configure(rkse_##P##_guard* e, const rkse_##P##_estimator_coeffs* c,      \
                                           uint8_t mode, const rkse_##P##_guard_config* g) {               \
    return guard_configure<S>(e, c, mode, g);                                                              \
  }                                                                                                        \
  rkse_status_t rkse_##P##_guard_init(rkse_##P##_guard* e, int64_t count, S a_m_mps2, S y_offset_um,       \
                                      S v_mps) {                                                           \
    return with_guard<S>(e, [&](auto& o) { return o.init(count, a_m_mps2, y_offset_um, v_mps); });         \
  }                                                                                                        \
  RKSE_C_PER_SAMPLE rkse_status_t rkse_##P##_guard_step(rkse_##P##_guard* e, int64_t count, S a_m_mps2) {  \
    return with_guard<S>(e, [&](auto& o) { return o.step(count, a_m_mps2); });                             \
  }                                                                                                        \
  rkse_status_t rkse_##P##_guard_step_h(rkse_##P##_guard* e, int64_t count, S a_m_mps2, S h_s) {           \
    return with_guard<S>(e, [&](auto& o) { return o.step(count, a_m_mps2, h_s); });                        \
  }                                                                                                        \
  rkse_status_t rkse_##P##_guard_get(const rkse_##P##_guard* e, rkse_##P##_estimate* out) {                \
    const auto* o = object<Guarded<S>>(e);                                                                 \
    const rkse_status_t st = fill_estimate(o ? &o->estimator() : nullptr, out);                            \
    return o && o->estimator().valid() ? st : kInvalid;                                                    \
  }                                                                                                        \
  int64_t rkse_##P##_guard_accepted_count(const rkse_##P##_guard* e) {                                     \
    return value<Guarded<S>>(e, [](const auto& o) { return o.accepted_count(); });                         \
  }                                                                                                        \
  S rkse_##P##_guard_encoder_accel(const rkse_##P##_guard* e) {                                            \
    return value<Guarded<S>>(e, [](const auto& o) { return o.encoder_accel_mps2(); });                     \
  }                                                                                                        \
  S rkse_##P##_guard_accel_bias(const rkse_##P##_guard* e) {                                               \
    return value<Guarded<S>>(e, [](const auto& o) { return o.accel_bias_mps2(); });                        \
  }                                                                                                        \
  rkse_status_t rkse_##P##_accel_dob_configure(rkse_##P##_accel_dob* d, const rkse_##P##_accel_dob_coeffs* c) { \
    return configure<rkse::AccelDob<S>>(d, c);                                                             \
  }                                                                                                        \
  rkse_status_t rkse_##P##_accel_dob_step(rkse_##P##_accel_dob* d, S a_m_mps2, S u_prev_v) {               \
    return with<rkse::AccelDob<S>>(d, [&](auto& o) { return o.step(a_m_mps2, u_prev_v); });                \
  }                                                                                                        \
  rkse_status_t rkse_##P##_accel_dob_reset(rkse_##P##_accel_dob* d) { return reset_in_place<rkse::AccelDob<S>>(d); } \
  S rkse_##P##_accel_dob_u_d(const rkse_##P##_accel_dob* d) {                                              \
    return value<rkse::AccelDob<S>>(d, [](const auto& o) { return o.u_d(); });                             \
  }                                                                                                        \
  S rkse_##P##_accel_dob_force_n(const rkse_##P##_accel_dob* d) {                                          \
    return value<rkse::AccelDob<S>>(d, [](const auto& o) { return o.force_estimate_n(); });                \
  }                                                                                                        \
  rkse_status_t rkse_##P##_position_dob_configure(rkse_##P##_position_dob* d,                              \
                                                  const rkse_##P##_position_dob_coeffs* c) {               \
    return configure<rkse::PositionDob<S>>(d, c);                                                          \
  }                                                                                                        \
  rkse_status_t rkse_##P##_position_dob_init(rkse_##P##_position_dob* d, int64_t count) {                  \
    return with<rkse::PositionDob<S>>(d, [&](auto& o) { return o.init(count); });                          \
  }                                                                                                        \
  rkse_status_t rkse_##P##_position_dob_step(rkse_##P##_position_dob* d, int64_t count, S u_prev_v) {      \
    return with<rkse::PositionDob<S>>(d, [&](auto& o) { return o.step(count, u_prev_v); });                \
  }                                                                                                        \
  rkse_status_t rkse_##P##_position_dob_reset(rkse_##P##_position_dob* d) { return reset<rkse::PositionDob<S>>(d); } \
  S rkse_##P##_position_dob_d_hat(const rkse_##P##_position_dob* d) {                                      \
    return value<rkse::PositionDob<S>>(d, [](const auto& o) { return o.d_hat(); });                        \
  }                                                                                                        \
  rkse_status_t rkse_##P##_imp_configure(rkse_##P##_imp* m, const rkse_##P##_imp_coeffs* c) {              \
    return configure<rkse::ImpController<S>>(m, c);                                                        \
  }                                                                                                        \
  rkse_status_t rkse_##P##_imp_step(rkse_##P##_imp* m, S y_hat_um, S v_hat_mps, S y_r_um, S u_other_v) {   \
    return with<rkse::ImpController<S>>(m, [&](auto& o) { return o.step(y_hat_um, v_hat_mps, y_r_um, u_other_v); }); \
  }                                                                                                        \
  rkse_status_t rkse_##P##_imp_reset(rkse_##P##_imp* m) { return reset_in_place<rkse::ImpController<S>>(m); } \
  S rkse_##P##_imp_u_c(const rkse_##P##_imp* m) {                                                          \
    return value<rkse::ImpController<S>>(m, [](const auto& o) { return o.u_c(); });                        \
  }                                                                                                        \
  RKSE_C_SERVO_CALLS(P, S, servo, rkse::Servo<S>, servo_coeffs)                                                    \
  RKSE_C_SERVO_EDGE_CALLS(P, S, servo, rkse::Servo<S>)                                                            \
  RKSE_C_SERVO_CALLS(P, S, servo_crossing, ServoOf<rkse::CrossingEstimator<S>>, servo_crossing_coeffs)     \
  RKSE_C_SERVO_EDGE_CALLS(P, S, servo_crossing, ServoOf<rkse::CrossingEstimator<S>>)                      \
  RKSE_C_SERVO_CALLS(P, S, servo_bias, ServoOf<rkse::BiasEstimator<S>>, servo_bias_coeffs)                 \
  RKSE_C_SERVO_CALLS(P, S, servo_kkf, ServoOf<rkse::Kkf<S>>, servo_kalman_coeffs)                          \
  RKSE_C_SERVO_CALLS(P, S, servo_kkf_bias, ServoOf<rkse::KkfBias<S>>, servo_kalman_coeffs)                 \
  RKSE_C_SERVO_CALLS(P, S, servo_pll, ServoOf<rkse::PllEstimator<S>>, servo_pll_coeffs)                    \
  RKSE_C_SERVO_CALLS(P, S, servo_diff, ServoOf<rkse::DiffEstimator<S>>, servo_diff_coeffs)                 \
  } /* extern "C" */

RKSE_C_ENTRY_POINTS(f, float)
#if !defined(RKSE_CAPI_NO_DOUBLE)
RKSE_C_ENTRY_POINTS(d, double)
#endif
