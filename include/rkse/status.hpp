// Status flags returned by every real-time step. A step never throws and never returns NaN/Inf;
// what happened is reported here. Flags combine with |.
#pragma once
#include <cstdint>

namespace rkse {

enum class Status : std::uint32_t {
  ok = 0,
  transition_reset = 1u << 0,   // eq. (26): the count changed, estimate reset to the crossed boundary
  saturation_reset = 1u << 1,   // eq. (27): |y_hat - y_q| > Delta/2, estimate clamped to the cell
  multi_level_jump = 1u << 2,   // the count moved by more than one level since the previous sample
  input_rejected = 1u << 3,     // a non-finite input was ignored (the last valid value is held)
  step_rejected = 1u << 4,      // h was not finite and positive: the whole sample was ignored
  rediscretized = 1u << 5,      // h differed from the nominal period: Phi, Gamma recomputed
  not_initialized = 1u << 6,    // step called before init(): the sample initialised the state
  output_clamped = 1u << 7,     // an output hit its configured limit (controller/DOB)
  invalid_config = 1u << 8,     // coefficients were non-finite or inconsistent: object refuses to run
  // Sensor-fault flags (sensor_guard.hpp):
  encoder_glitch = 1u << 9,     // a count change inconsistent with the estimated motion was held back
  encoder_reanchored = 1u << 10,// an inconsistent count persisted: the estimate was re-anchored to it
  encoder_stuck = 1u << 11,     // the count has not moved although the estimate crossed cells
  accel_saturated = 1u << 12,   // |a_m| at or beyond the sensor's range: the value is a bound only
  accel_stuck = 1u << 13,       // a_m repeated bit for bit while the stage moved: treated as dropout
  state_fallback = 1u << 14,    // the state overflowed (only absurd inputs get there): restarted at
                                // the encoder reading at rest (covariance at its prior)
};

/// Every flag and its name as spelled above, lowest bit first (the Python module's rkse.Status
/// is built from this table).
struct StatusFlagName {
  Status flag;
  const char* name;
};
inline constexpr StatusFlagName kStatusFlagNames[] = {
    {Status::transition_reset, "transition_reset"},     {Status::saturation_reset, "saturation_reset"},
    {Status::multi_level_jump, "multi_level_jump"},     {Status::input_rejected, "input_rejected"},
    {Status::step_rejected, "step_rejected"},           {Status::rediscretized, "rediscretized"},
    {Status::not_initialized, "not_initialized"},       {Status::output_clamped, "output_clamped"},
    {Status::invalid_config, "invalid_config"},         {Status::encoder_glitch, "encoder_glitch"},
    {Status::encoder_reanchored, "encoder_reanchored"}, {Status::encoder_stuck, "encoder_stuck"},
    {Status::accel_saturated, "accel_saturated"},       {Status::accel_stuck, "accel_stuck"},
    {Status::state_fallback, "state_fallback"},
};
namespace detail {
constexpr bool status_table_is_bit_order() noexcept {
  unsigned i = 0;
  for (const StatusFlagName& f : kStatusFlagNames)
    if (static_cast<std::uint32_t>(f.flag) != (1u << i++)) return false;
  return true;
}
}  // namespace detail
static_assert(detail::status_table_is_bit_order(), "kStatusFlagNames: one entry per bit, lowest first");

constexpr Status operator|(Status a, Status b) noexcept {
  return static_cast<Status>(static_cast<std::uint32_t>(a) | static_cast<std::uint32_t>(b));
}
constexpr Status& operator|=(Status& a, Status b) noexcept { return a = a | b; }
constexpr Status operator&(Status a, Status b) noexcept {
  return static_cast<Status>(static_cast<std::uint32_t>(a) & static_cast<std::uint32_t>(b));
}
/// True when every flag of `flag` is set in `s`.
constexpr bool has(Status s, Status flag) noexcept {
  return (static_cast<std::uint32_t>(s) & static_cast<std::uint32_t>(flag)) ==
             static_cast<std::uint32_t>(flag) &&
         static_cast<std::uint32_t>(flag) != 0;
}
/// True when the sample was not (fully) used: an input or the whole step was refused.
constexpr bool is_error(Status s) noexcept {
  return (static_cast<std::uint32_t>(s) &
          static_cast<std::uint32_t>(Status::input_rejected | Status::step_rejected |
                                     Status::invalid_config)) != 0;
}
constexpr std::uint32_t bits(Status s) noexcept { return static_cast<std::uint32_t>(s); }

}  // namespace rkse
