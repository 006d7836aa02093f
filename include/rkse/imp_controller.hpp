// State-feedback controller based on the internal model principle (IMP), Zheng & Fu (2009)
// Section VI, eq. (36)-(48), discrete at the controller period T_s.
//
// Control law (48): u_c = (k2 s + k1)/(s^2 + w0^2) (y_hat - y_r) - [k3 k4] x_hat.
// The internal-model filter is realised as dq/dt = A_im q + [0; 1] eps, A_im = [[0, 1], [-w0^2, 0]],
// eps = y_hat - y_r (um), and discretised by ZOH at T_s:
//   q(k+1) = Phi_im q(k) + Gamma_im eps(k),  eig(Phi_im) = exp(+-j w0 T_s) exactly,
//   u_c(k) = kq . q(k) - kx . [y_hat(k); v_hat(k)].
// With kq = [k1, k2], kx = [k3, k4] this is the emulation of (48); rkse::design::design_imp can
// instead choose kq, kx so that the sampled closed loop has its poles exactly at exp(p_i T_s)
// (docs/control.md). The filter is strictly proper, so u_c(k) does not depend on eps(k).
//
// Phi_im is stored as Phi_im - I: near 1 its entries would lose the frequency in float
// (cos(w0 T_s) = 0.99992 has a float spacing that moves w0 by 2e-4 relative), while the deltas
// keep it to float's relative precision.
//
// Saturation: the drive voltage u_c + u_other (u_other = DOB compensation added after the
// controller) is limited to +-u_limit_v; u_c is reduced accordingly and reported with
// Status::output_clamped. While clamped, eps is not injected into the internal model (conditional
// integration): q keeps rotating at w0 with constant energy, so nothing winds up.
#pragma once
#include <cmath>
#include <type_traits>

#include "rkse/control_fields.h"
#include "rkse/detail/field_list.hpp"
#include "rkse/status.hpp"

namespace rkse {

/// Coefficients of the IMP controller (rkse::design::design_imp); the fields are the one list
/// RKSE_IMP_COEFF_FIELDS of rkse/control_fields.h. Units: um, m/s, V, s.
template <class S>
struct ImpCoeffs {
  RKSE_DETAIL_FIELD_MEMBERS(RKSE_IMP_COEFF_FIELDS)
};

/// visit_fields(c, v) and copy_imp_fields<To, From, ToScalar>(to, from), over this list.
RKSE_DETAIL_FIELD_FUNCTIONS(RKSE_IMP_COEFF_FIELDS, ImpCoeffs, copy_imp_fields)

template <class S>
class ImpController {
  static_assert(std::is_floating_point<S>::value, "Scalar must be float or double");

 public:
  ImpController() noexcept = default;
  explicit ImpController(const ImpCoeffs<S>& c) noexcept { configure(c); }

  /// Installs coefficients; invalid_config if any is non-finite, u_limit_v <= 0 or T_s <= 0.
  Status configure(const ImpCoeffs<S>& c) noexcept {
    c_ = c;
    valid_ = detail::fields_finite(c) && c.u_limit_v > 0 && c.step_s > 0;
    reset();
    return valid_ ? Status::ok : Status::invalid_config;
  }
  /// Internal model at rest, held inputs zero.
  void reset() noexcept {
    q_[0] = q_[1] = 0;
    y_ = v_ = r_ = 0;
    u_c_ = 0;
  }

  /// Sample k: estimate x_hat(k) = [y_hat; v_hat] and reference y_r(k). u_other_v is added to u_c
  /// downstream (0 when used alone). Non-finite inputs are replaced by the last valid ones.
  Status step(S y_hat_um, S v_hat_mps, S y_r_um, S u_other_v = 0) noexcept {
    if (!valid_) return Status::invalid_config;
    Status st = Status::ok;
    if (std::isfinite(y_hat_um) && std::isfinite(v_hat_mps) && std::isfinite(y_r_um)) {
      y_ = y_hat_um;
      v_ = v_hat_mps;
      r_ = y_r_um;
    } else {
      st |= Status::input_rejected;
    }
    if (!std::isfinite(u_other_v)) {
      u_other_v = 0;
      st |= Status::input_rejected;
    }
    // eq. (48): internal-model output minus state feedback.
    S u = c_.kq[0] * q_[0] + c_.kq[1] * q_[1] - c_.kx[0] * y_ - c_.kx[1] * v_;
    bool clamped = false;
    const S hi = c_.u_limit_v - u_other_v, lo = -c_.u_limit_v - u_other_v;
    if (!std::isfinite(u)) {
      u = 0;
      st |= Status::input_rejected;
    }
    if (u > hi) {
      u = hi;
      clamped = true;
    } else if (u < lo) {
      u = lo;
      clamped = true;
    }
    if (clamped) st |= Status::output_clamped;
    const S eps = y_ - r_;
    const S in = clamped ? S(0) : eps;
    const S q0 = q_[0] + c_.e_im[0][0] * q_[0] + c_.e_im[0][1] * q_[1] + c_.gamma_im[0] * in;
    const S q1 = q_[1] + c_.e_im[1][0] * q_[0] + c_.e_im[1][1] * q_[1] + c_.gamma_im[1] * in;
    if (std::isfinite(q0) && std::isfinite(q1)) {
      q_[0] = q0;
      q_[1] = q1;
    } else {
      q_[0] = q_[1] = 0;  // overflow from absurd inputs: restart the internal model
      st |= Status::input_rejected;
    }
    u_c_ = u;
    return st;
  }

  /// u_c(k) of the last step, V.
  S u_c() const noexcept { return u_c_; }
  /// Internal-model state q(k+1) (after the last step).
  S q(int i) const noexcept { return q_[i & 1]; }
  bool valid() const noexcept { return valid_; }
  const ImpCoeffs<S>& coeffs() const noexcept { return c_; }

 private:
  ImpCoeffs<S> c_{};
  bool valid_ = false;
  S q_[2] = {0, 0};
  S y_ = 0, v_ = 0, r_ = 0;
  S u_c_ = 0;
};

}  // namespace rkse
