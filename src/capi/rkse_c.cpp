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

#include "rkse/crossing_estimator.hpp"
#include "rkse/disturbance_observer.hpp"
#include "rkse/imp_controller.hpp"
#include "rkse/kinematic_estimator.hpp"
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

// ---- coefficients, field by field ----------------------------------------------------------
template <class S, class C>
rkse::EstimatorCoeffs<S> estimator_coeffs(const C& c) noexcept {
  rkse::EstimatorCoeffs<S> r;
  rkse::copy_coeff_fields<rkse::EstimatorCoeffs<S>, C, S>(r, c);  // the field list of estimator_fields.h
  return r;
}
template <class S, class C>
rkse::CrossingCoeffs<S> crossing_coeffs(const C& c) noexcept {
  rkse::CrossingCoeffs<S> r;
  rkse::copy_crossing_fields<rkse::CrossingCoeffs<S>, C, S>(r, c);  // RKSE_CROSSING_COEFF_FIELDS
  return r;
}
template <class S, class C>
rkse::AccelDobCoeffs<S> accel_dob_coeffs(const C& c) noexcept {
  rkse::AccelDobCoeffs<S> r;
  r.kf_n_per_v = c.kf_n_per_v;
  r.mass_kg = c.mass_kg;
  r.tau = c.tau;
  r.gamma = c.gamma;
  r.step_s = c.step_s;
  return r;
}
template <class S, class C>
rkse::PositionDobCoeffs<S> position_dob_coeffs(const C& c) noexcept {
  rkse::PositionDobCoeffs<S> r;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r.phi[i][j] = c.phi[i][j];
    r.gamma_u[i] = c.gamma_u[i];
    r.s_y[i] = c.s_y[i];
    r.c[i] = c.c[i];
  }
  r.delta_um = c.delta_um;
  r.step_s = c.step_s;
  return r;
}
template <class S, class C>
rkse::ImpCoeffs<S> imp_coeffs(const C& c) noexcept {
  rkse::ImpCoeffs<S> r;
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) r.e_im[i][j] = c.e_im[i][j];
    r.gamma_im[i] = c.gamma_im[i];
    r.kq[i] = c.kq[i];
    r.kx[i] = c.kx[i];
  }
  r.u_limit_v = c.u_limit_v;
  r.w0_rad_s = c.w0_rad_s;
  r.step_s = c.step_s;
  return r;
}
// An enumeration value outside the core's set is kept out of range so that configure() refuses it
// (casting an arbitrary byte to the enum would be valid C++, but the core compares with its values).
template <class S, class C>
rkse::ServoCoeffs<S> servo_coeffs(const C& c) noexcept {
  rkse::ServoCoeffs<S> r;
  r.dob = static_cast<rkse::DobKind>(c.dob);
  r.accel_dob = accel_dob_coeffs<S>(c.accel_dob);
  r.position_dob = position_dob_coeffs<S>(c.position_dob);
  r.estimator = estimator_coeffs<S>(c.estimator);
  r.reset_mode = static_cast<rkse::ResetMode>(c.reset_mode);
  r.estimator_input = static_cast<rkse::EstimatorInput>(c.estimator_input);
  r.imp = imp_coeffs<S>(c.imp);
  r.step_s = c.step_s;
  r.estimator_ratio = static_cast<int>(c.estimator_ratio);
  r.encoder_offset_um = c.encoder_offset_um;
  return r;
}

// ---- bodies shared by the float and double entry points -----------------------------------
template <class S, class H, class C>
rkse_status_t estimator_configure(H* h, const C* c, std::uint8_t mode) noexcept {
  if (h == nullptr) return kInvalid;
  auto* e = construct<rkse::KinematicEstimator<S>>(h);
  if (c == nullptr) return kInvalid;  // constructed but invalid: every step refuses
  if (mode != RKSE_RESET_NONE && mode != RKSE_RESET) return kInvalid;  // stays unconfigured (valid() false)
  return rkse::bits(e->configure(estimator_coeffs<S>(*c), static_cast<rkse::ResetMode>(mode)));
}
// Any estimator with count(), y_offset_um(), v_mps(), y_um(), initialized() (kinematic, crossing).
template <class S, class Est, class E>
void fill_estimate(const Est* e, E* out) noexcept {
  if (e == nullptr) {
    out->count = 0;
    out->y_offset_um = 0;
    out->v_mps = 0;
    out->y_um = 0;
    out->initialized = 0;
    return;
  }
  out->count = e->count();
  out->y_offset_um = e->y_offset_um();
  out->v_mps = e->v_mps();
  out->y_um = e->y_um();
  out->initialized = e->initialized() ? 1 : 0;
}
template <class S, class H, class C>
rkse_status_t crossing_configure(H* h, const C* c) noexcept {
  if (h == nullptr) return kInvalid;
  auto* e = construct<rkse::CrossingEstimator<S>>(h);
  return c ? rkse::bits(e->configure(crossing_coeffs<S>(*c))) : kInvalid;  // without c: refuses every step
}
template <class S, class H>
rkse_status_t crossing_reset(H* h) noexcept {
  auto* e = object<rkse::CrossingEstimator<S>>(h);
  if (e == nullptr) return kInvalid;
  const rkse::CrossingCoeffs<S> c = e->coeffs();
  return rkse::bits(e->configure(c));
}
template <class S, class H>
rkse_status_t estimator_reset(H* h) noexcept {
  auto* e = object<rkse::KinematicEstimator<S>>(h);
  if (e == nullptr) return kInvalid;
  const rkse::EstimatorCoeffs<S> c = e->coeffs();
  return rkse::bits(e->configure(c, e->mode()));
}
template <class S>
using Guarded = rkse::SensorGuard<rkse::KinematicEstimator<S>, S>;
template <class S, class H, class C, class G>
rkse_status_t guard_configure(H* h, const C* c, std::uint8_t mode, const G* g) noexcept {
  if (h == nullptr) return kInvalid;
  rkse::KinematicEstimator<S> est;
  rkse_status_t st = kInvalid;
  if (c != nullptr && (mode == RKSE_RESET_NONE || mode == RKSE_RESET))
    st = rkse::bits(est.configure(estimator_coeffs<S>(*c), static_cast<rkse::ResetMode>(mode)));
  rkse::GuardConfig<S> cfg;
  if (g != nullptr) {
    rkse::copy_guard_fields<rkse::GuardConfig<S>, G, S>(cfg, *g);
    if (!rkse::guard_config_valid(cfg)) st = kInvalid;
  } else {
    st = kInvalid;
  }
  if (st == kInvalid) est = rkse::KinematicEstimator<S>();  // constructed but invalid: every step refuses
  ::new (static_cast<void*>(h->storage.bytes)) Guarded<S>(est, cfg);
  h->magic = kMagic;
  return st;
}

template <class S, class H>
rkse_status_t position_dob_reset(H* h) noexcept {
  auto* d = object<rkse::PositionDob<S>>(h);
  if (d == nullptr) return kInvalid;
  const rkse::PositionDobCoeffs<S> c = d->coeffs();
  return rkse::bits(d->configure(c));
}

}  // namespace

// The entry points of one scalar: P is the prefix letter (f, d), S the scalar.
#define RKSE_C_ENTRY_POINTS(P, S)                                                                          \
  static_assert(fits<rkse::KinematicEstimator<S>, rkse_##P##_estimator>(), "estimator storage");           \
  static_assert(fits<rkse::AccelDob<S>, rkse_##P##_accel_dob>(), "accel DOB storage");                     \
  static_assert(fits<rkse::PositionDob<S>, rkse_##P##_position_dob>(), "position DOB storage");            \
  static_assert(fits<rkse::ImpController<S>, rkse_##P##_imp>(), "IMP storage");                            \
  static_assert(fits<rkse::Servo<S>, rkse_##P##_servo>(), "servo storage");                                \
  static_assert(fits<Guarded<S>, rkse_##P##_guard>(), "guard storage");                                    \
  static_assert(fits<rkse::CrossingEstimator<S>, rkse_##P##_crossing>(), "crossing storage");              \
  extern "C" {                                                                                             \
  rkse_status_t rkse_##P##_crossing_configure(rkse_##P##_crossing* e, const rkse_##P##_crossing_coeffs* c) { \
    return crossing_configure<S>(e, c);                                                                    \
  }                                                                                                        \
  rkse_status_t rkse_##P##_crossing_init(rkse_##P##_crossing* e, int64_t count, S a_m0, S y_offset_um, S v_mps) { \
    auto* o = object<rkse::CrossingEstimator<S>>(e);                                                       \
    return o ? rkse::bits(o->init(count, a_m0, y_offset_um, v_mps)) : kInvalid;                            \
  }                                                                                                        \
  rkse_status_t rkse_##P##_crossing_step(rkse_##P##_crossing* e, int64_t count, S a_m_mps2) {              \
    auto* o = object<rkse::CrossingEstimator<S>>(e);                                                       \
    return o ? rkse::bits(o->step(count, a_m_mps2)) : kInvalid;                                            \
  }                                                                                                        \
  rkse_status_t rkse_##P##_crossing_step_h(rkse_##P##_crossing* e, int64_t count, S a_m_mps2, S h_s) {     \
    auto* o = object<rkse::CrossingEstimator<S>>(e);                                                       \
    return o ? rkse::bits(o->step(count, a_m_mps2, h_s)) : kInvalid;                                       \
  }                                                                                                        \
  rkse_status_t rkse_##P##_crossing_step_edge(rkse_##P##_crossing* e, int64_t count, S a_m_mps2, S age_s) { \
    auto* o = object<rkse::CrossingEstimator<S>>(e);                                                       \
    return o ? rkse::bits(o->step_edge(count, a_m_mps2, age_s)) : kInvalid;                                \
  }                                                                                                        \
  rkse_status_t rkse_##P##_crossing_step_edge_h(rkse_##P##_crossing* e, int64_t count, S a_m_mps2, S age_s, \
                                                S h_s) {                                                   \
    auto* o = object<rkse::CrossingEstimator<S>>(e);                                                       \
    return o ? rkse::bits(o->step_edge(count, a_m_mps2, age_s, h_s)) : kInvalid;                           \
  }                                                                                                        \
  rkse_status_t rkse_##P##_crossing_reset(rkse_##P##_crossing* e) { return crossing_reset<S>(e); }         \
  rkse_status_t rkse_##P##_crossing_get(const rkse_##P##_crossing* e, rkse_##P##_estimate* out) {          \
    if (out == nullptr) return kInvalid;                                                                   \
    const auto* o = object<rkse::CrossingEstimator<S>>(e);                                                 \
    fill_estimate<S>(o, out);                                                                              \
    return o && o->valid() ? RKSE_STATUS_OK : kInvalid;                                                    \
  }                                                                                                        \
  S rkse_##P##_crossing_covariance(const rkse_##P##_crossing* e, int i) {                                  \
    const auto* o = object<rkse::CrossingEstimator<S>>(e);                                                 \
    return o && i >= 0 && i < 3 ? o->p(i) : S(0);                                                          \
  }                                                                                                        \
  rkse_status_t rkse_##P##_guard_configure(rkse_##P##_guard* e, const rkse_##P##_estimator_coeffs* c,      \
                                           uint8_t mode, const rkse_##P##_guard_config* g) {               \
    return guard_configure<S>(e, c, mode, g);                                                              \
  }                                                                                                        \
  rkse_status_t rkse_##P##_guard_init(rkse_##P##_guard* e, int64_t count, S a_m_mps2, S y_offset_um,       \
                                      S v_mps) {                                                           \
    auto* o = object<Guarded<S>>(e);                                                                       \
    return o && o->estimator().valid() ? rkse::bits(o->init(count, a_m_mps2, y_offset_um, v_mps)) : kInvalid; \
  }                                                                                                        \
  rkse_status_t rkse_##P##_guard_step(rkse_##P##_guard* e, int64_t count, S a_m_mps2) {                    \
    auto* o = object<Guarded<S>>(e);                                                                       \
    return o && o->estimator().valid() ? rkse::bits(o->step(count, a_m_mps2)) : kInvalid;                  \
  }                                                                                                        \
  rkse_status_t rkse_##P##_guard_step_h(rkse_##P##_guard* e, int64_t count, S a_m_mps2, S h_s) {           \
    auto* o = object<Guarded<S>>(e);                                                                       \
    return o && o->estimator().valid() ? rkse::bits(o->step(count, a_m_mps2, h_s)) : kInvalid;             \
  }                                                                                                        \
  rkse_status_t rkse_##P##_guard_get(const rkse_##P##_guard* e, rkse_##P##_estimate* out) {                \
    if (out == nullptr) return kInvalid;                                                                   \
    const auto* o = object<Guarded<S>>(e);                                                                 \
    fill_estimate<S>(o ? &o->estimator() : nullptr, out);                                                  \
    return o && o->estimator().valid() ? RKSE_STATUS_OK : kInvalid;                                        \
  }                                                                                                        \
  int64_t rkse_##P##_guard_accepted_count(const rkse_##P##_guard* e) {                                     \
    const auto* o = object<Guarded<S>>(e);                                                                 \
    return o ? o->accepted_count() : 0;                                                                    \
  }                                                                                                        \
  S rkse_##P##_guard_encoder_accel(const rkse_##P##_guard* e) {                                            \
    const auto* o = object<Guarded<S>>(e);                                                                 \
    return o ? o->encoder_accel_mps2() : S(0);                                                             \
  }                                                                                                        \
  S rkse_##P##_guard_accel_bias(const rkse_##P##_guard* e) {                                               \
    const auto* o = object<Guarded<S>>(e);                                                                 \
    return o ? o->accel_bias_mps2() : S(0);                                                                \
  }                                                                                                        \
  rkse_status_t rkse_##P##_estimator_configure(rkse_##P##_estimator* e, const rkse_##P##_estimator_coeffs* c, \
                                               uint8_t mode) {                                             \
    return estimator_configure<S>(e, c, mode);                                                             \
  }                                                                                                        \
  rkse_status_t rkse_##P##_estimator_init(rkse_##P##_estimator* e, int64_t count, S u0, S y_offset_um,     \
                                          S v_mps) {                                                       \
    auto* o = object<rkse::KinematicEstimator<S>>(e);                                                      \
    return o ? rkse::bits(o->init(count, u0, y_offset_um, v_mps)) : kInvalid;                              \
  }                                                                                                        \
  rkse_status_t rkse_##P##_estimator_step(rkse_##P##_estimator* e, int64_t count, S u) {                   \
    auto* o = object<rkse::KinematicEstimator<S>>(e);                                                      \
    return o ? rkse::bits(o->step(count, u)) : kInvalid;                                                   \
  }                                                                                                        \
  rkse_status_t rkse_##P##_estimator_step_h(rkse_##P##_estimator* e, int64_t count, S u, S h_s) {          \
    auto* o = object<rkse::KinematicEstimator<S>>(e);                                                      \
    return o ? rkse::bits(o->step(count, u, h_s)) : kInvalid;                                              \
  }                                                                                                        \
  rkse_status_t rkse_##P##_estimator_step_edge(rkse_##P##_estimator* e, int64_t count, S u, S age_s) {    \
    auto* o = object<rkse::KinematicEstimator<S>>(e);                                                      \
    return o ? rkse::bits(o->step_edge(count, u, age_s)) : kInvalid;                                       \
  }                                                                                                        \
  rkse_status_t rkse_##P##_estimator_step_edge_h(rkse_##P##_estimator* e, int64_t count, S u, S age_s,     \
                                                 S h_s) {                                                  \
    auto* o = object<rkse::KinematicEstimator<S>>(e);                                                      \
    return o ? rkse::bits(o->step_edge(count, u, age_s, h_s)) : kInvalid;                                  \
  }                                                                                                        \
  rkse_status_t rkse_##P##_estimator_hold_input(rkse_##P##_estimator* e, S u) {                            \
    auto* o = object<rkse::KinematicEstimator<S>>(e);                                                      \
    return o ? rkse::bits(o->hold_input(u)) : kInvalid;                                                    \
  }                                                                                                        \
  rkse_status_t rkse_##P##_estimator_reset(rkse_##P##_estimator* e) { return estimator_reset<S>(e); }      \
  rkse_status_t rkse_##P##_estimator_get(const rkse_##P##_estimator* e, rkse_##P##_estimate* out) {        \
    if (out == nullptr) return kInvalid;                                                                   \
    const auto* o = object<rkse::KinematicEstimator<S>>(e);                                                \
    fill_estimate<S>(o, out);                                                                              \
    return o && o->valid() ? RKSE_STATUS_OK : kInvalid;                                                    \
  }                                                                                                        \
  rkse_status_t rkse_##P##_accel_dob_configure(rkse_##P##_accel_dob* d, const rkse_##P##_accel_dob_coeffs* c) { \
    if (d == nullptr) return kInvalid;                                                                     \
    auto* o = construct<rkse::AccelDob<S>>(d);                                                             \
    return c ? rkse::bits(o->configure(accel_dob_coeffs<S>(*c))) : kInvalid;                               \
  }                                                                                                        \
  rkse_status_t rkse_##P##_accel_dob_step(rkse_##P##_accel_dob* d, S a_m_mps2, S u_prev_v) {               \
    auto* o = object<rkse::AccelDob<S>>(d);                                                                \
    return o ? rkse::bits(o->step(a_m_mps2, u_prev_v)) : kInvalid;                                         \
  }                                                                                                        \
  rkse_status_t rkse_##P##_accel_dob_reset(rkse_##P##_accel_dob* d) {                                      \
    auto* o = object<rkse::AccelDob<S>>(d);                                                                \
    if (o == nullptr) return kInvalid;                                                                     \
    o->reset();                                                                                            \
    return o->valid() ? RKSE_STATUS_OK : kInvalid;                                                         \
  }                                                                                                        \
  S rkse_##P##_accel_dob_u_d(const rkse_##P##_accel_dob* d) {                                              \
    const auto* o = object<rkse::AccelDob<S>>(d);                                                          \
    return o ? o->u_d() : S(0);                                                                            \
  }                                                                                                        \
  S rkse_##P##_accel_dob_force_n(const rkse_##P##_accel_dob* d) {                                          \
    const auto* o = object<rkse::AccelDob<S>>(d);                                                          \
    return o ? o->force_estimate_n() : S(0);                                                               \
  }                                                                                                        \
  rkse_status_t rkse_##P##_position_dob_configure(rkse_##P##_position_dob* d,                              \
                                                  const rkse_##P##_position_dob_coeffs* c) {               \
    if (d == nullptr) return kInvalid;                                                                     \
    auto* o = construct<rkse::PositionDob<S>>(d);                                                          \
    return c ? rkse::bits(o->configure(position_dob_coeffs<S>(*c))) : kInvalid;                            \
  }                                                                                                        \
  rkse_status_t rkse_##P##_position_dob_init(rkse_##P##_position_dob* d, int64_t count) {                  \
    auto* o = object<rkse::PositionDob<S>>(d);                                                             \
    return o ? rkse::bits(o->init(count)) : kInvalid;                                                      \
  }                                                                                                        \
  rkse_status_t rkse_##P##_position_dob_step(rkse_##P##_position_dob* d, int64_t count, S u_prev_v) {      \
    auto* o = object<rkse::PositionDob<S>>(d);                                                             \
    return o ? rkse::bits(o->step(count, u_prev_v)) : kInvalid;                                            \
  }                                                                                                        \
  rkse_status_t rkse_##P##_position_dob_reset(rkse_##P##_position_dob* d) { return position_dob_reset<S>(d); } \
  S rkse_##P##_position_dob_d_hat(const rkse_##P##_position_dob* d) {                                      \
    const auto* o = object<rkse::PositionDob<S>>(d);                                                       \
    return o ? o->d_hat() : S(0);                                                                          \
  }                                                                                                        \
  rkse_status_t rkse_##P##_imp_configure(rkse_##P##_imp* m, const rkse_##P##_imp_coeffs* c) {              \
    if (m == nullptr) return kInvalid;                                                                     \
    auto* o = construct<rkse::ImpController<S>>(m);                                                        \
    return c ? rkse::bits(o->configure(imp_coeffs<S>(*c))) : kInvalid;                                     \
  }                                                                                                        \
  rkse_status_t rkse_##P##_imp_step(rkse_##P##_imp* m, S y_hat_um, S v_hat_mps, S y_r_um, S u_other_v) {   \
    auto* o = object<rkse::ImpController<S>>(m);                                                           \
    return o ? rkse::bits(o->step(y_hat_um, v_hat_mps, y_r_um, u_other_v)) : kInvalid;                     \
  }                                                                                                        \
  rkse_status_t rkse_##P##_imp_reset(rkse_##P##_imp* m) {                                                  \
    auto* o = object<rkse::ImpController<S>>(m);                                                           \
    if (o == nullptr) return kInvalid;                                                                     \
    o->reset();                                                                                            \
    return o->valid() ? RKSE_STATUS_OK : kInvalid;                                                         \
  }                                                                                                        \
  S rkse_##P##_imp_u_c(const rkse_##P##_imp* m) {                                                          \
    const auto* o = object<rkse::ImpController<S>>(m);                                                     \
    return o ? o->u_c() : S(0);                                                                            \
  }                                                                                                        \
  rkse_status_t rkse_##P##_servo_configure(rkse_##P##_servo* s, const rkse_##P##_servo_coeffs* c) {        \
    if (s == nullptr) return kInvalid;                                                                     \
    auto* o = construct<rkse::Servo<S>>(s);                                                                \
    return c ? rkse::bits(o->configure(servo_coeffs<S>(*c))) : kInvalid;                                   \
  }                                                                                                        \
  rkse_status_t rkse_##P##_servo_step(rkse_##P##_servo* s, int64_t count, S a_m_mps2, S y_r_um) {          \
    auto* o = object<rkse::Servo<S>>(s);                                                                   \
    return o ? rkse::bits(o->step(count, a_m_mps2, y_r_um)) : kInvalid;                                    \
  }                                                                                                        \
  rkse_status_t rkse_##P##_servo_estimator_step(rkse_##P##_servo* s, int64_t count, S a_m_mps2) {          \
    auto* o = object<rkse::Servo<S>>(s);                                                                   \
    return o ? rkse::bits(o->estimator_step(count, a_m_mps2)) : kInvalid;                                  \
  }                                                                                                        \
  rkse_status_t rkse_##P##_servo_reset(rkse_##P##_servo* s) {                                              \
    auto* o = object<rkse::Servo<S>>(s);                                                                   \
    if (o == nullptr) return kInvalid;                                                                     \
    o->reset();                                                                                            \
    return o->valid() ? RKSE_STATUS_OK : kInvalid;                                                         \
  }                                                                                                        \
  S rkse_##P##_servo_u(const rkse_##P##_servo* s) {                                                        \
    const auto* o = object<rkse::Servo<S>>(s);                                                             \
    return o ? o->u() : S(0);                                                                              \
  }                                                                                                        \
  S rkse_##P##_servo_u_c(const rkse_##P##_servo* s) {                                                      \
    const auto* o = object<rkse::Servo<S>>(s);                                                             \
    return o ? o->u_c() : S(0);                                                                            \
  }                                                                                                        \
  S rkse_##P##_servo_u_d(const rkse_##P##_servo* s) {                                                      \
    const auto* o = object<rkse::Servo<S>>(s);                                                             \
    return o ? o->u_d() : S(0);                                                                            \
  }                                                                                                        \
  rkse_status_t rkse_##P##_servo_estimate(const rkse_##P##_servo* s, rkse_##P##_estimate* out) {           \
    if (out == nullptr) return kInvalid;                                                                   \
    const auto* o = object<rkse::Servo<S>>(s);                                                             \
    fill_estimate<S>(o ? &o->estimator() : nullptr, out);                                                  \
    return o && o->valid() ? RKSE_STATUS_OK : kInvalid;                                                    \
  }                                                                                                        \
  } /* extern "C" */

RKSE_C_ENTRY_POINTS(f, float)
#if !defined(RKSE_CAPI_NO_DOUBLE)
RKSE_C_ENTRY_POINTS(d, double)
#endif
