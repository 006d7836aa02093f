// Acceleration DOB, eq. (7)-(10): the sampled loop against eq. (9) (its exact discrete form and the
// continuous formula at low frequency), and rejection of a step force, a sinusoidal force and
// friction by a fine-step continuous plant. Float and double.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <type_traits>
#include <vector>

#include "../core/alloc_guard.hpp"
#include "rkse/design/control.hpp"
#include "rkse/disturbance_observer.hpp"

namespace {

namespace design = rkse::design;
using cd = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;
constexpr double kKf = 50, kM = 3.31, kTs = 2e-4;

// eq. (9), written out here independently of the design layer: a = g/(tau s + k_f g) [...].
struct Eq9 {
  cd uc, w, na;
};
Eq9 eq9(cd tau_s, double delta_m) {  // tau_s = tau * s
  const double g = 1 - delta_m;
  const cd den = tau_s + kKf * g;
  return {g / den * (tau_s + kKf) * (kKf / kM), -g / den * tau_s / kM, g / den * kKf};
}

design::AccelDobDesign make(double bw_hz, design::AccelDobDiscretisation m) {
  design::AccelDobSpec s;
  s.bandwidth_hz = bw_hz;
  s.step_s = kTs;
  s.method = m;
  return design::design_accel_dob(s);
}

template <class S>
rkse::AccelDobCoeffs<S> as(const rkse::AccelDobCoeffs<double>& c) {
  if constexpr (std::is_same<S, float>::value) return design::to_float(c);
  else return c;
}

// Sampled loop with a plant whose acceleration is constant over each interval (ZOH drive, force
// held): a_k = g (k_f u_k - w_k)/M on [t_k, t_{k+1}), measured at t_{k+1} as a_k - n_k.
// Returns the response of a (interval sequence) to the sinusoid on the chosen channel.
enum class Channel { uc, w, na };
template <class S>
cd sampled_response(const rkse::AccelDobCoeffs<S>& c, double delta_m, double f_hz, Channel ch) {
  rkse::AccelDob<S> dob(c);
  const double g = 1 - delta_m, wT = 2 * kPi * f_hz * kTs;
  const int warm = 2000, n = 5000;  // 5000 samples = 1 s: an integer number of periods for integer Hz
  double u_prev = 0, a_prev = 0, n_prev = 0;
  cd num = 0, den = 0;
  for (int k = 0; k < warm + n; ++k) {
    const double x = std::sin(wT * k);
    const double uc = ch == Channel::uc ? x : 0, w = ch == Channel::w ? x : 0, na = ch == Channel::na ? x : 0;
    if (k > 0) dob.step(static_cast<S>(a_prev - n_prev), static_cast<S>(u_prev));
    const double u = uc + static_cast<double>(dob.u_d());
    const double a = g * (kKf * u - w) / kM;
    if (k >= warm) {
      const cd e = std::exp(cd(0, -wT * k));
      num += a * e;
      den += x * e;
    }
    u_prev = u;
    a_prev = a;
    n_prev = na;
  }
  return num / den;
}

template <class S>
void check_discrete_eq9(design::AccelDobDiscretisation m, double tol) {
  const auto d = make(600, m);
  const rkse::AccelDobCoeffs<S> cs = as<S>(d.coeffs);
  for (double delta_m : {0.0, 1.0 / (3.31 + 1)}) {
    for (double f : {5.0, 20.0, 100.0, 300.0, 600.0, 1500.0}) {
      const cd z = std::exp(cd(0, 2 * kPi * f * kTs));
      // Discrete eq. (9): tau s -> (z - 1)/gamma (docs/control.md).
      const Eq9 want = eq9((z - 1.0) / d.coeffs.gamma, delta_m);
      const cd got_uc = sampled_response(cs, delta_m, f, Channel::uc);
      const cd got_w = sampled_response(cs, delta_m, f, Channel::w);
      const cd got_na = sampled_response(cs, delta_m, f, Channel::na);
      EXPECT_LT(std::abs(got_uc - want.uc), tol * std::abs(want.uc)) << "f = " << f << " delta_m = " << delta_m;
      EXPECT_LT(std::abs(got_w - want.w), tol * std::abs(want.w)) << "f = " << f << " delta_m = " << delta_m;
      EXPECT_LT(std::abs(got_na - want.na), tol * std::abs(want.na)) << "f = " << f << " delta_m = " << delta_m;
    }
  }
}

TEST(AccelDob, SampledLoopIsEq9WithTauSReplacedByZMinusOneOverGamma) {
  check_discrete_eq9<double>(design::AccelDobDiscretisation::integrator_zoh, 1e-9);
  check_discrete_eq9<double>(design::AccelDobDiscretisation::pole_matched, 1e-9);
  check_discrete_eq9<float>(design::AccelDobDiscretisation::integrator_zoh, 1e-4);
}

TEST(AccelDob, IntegratorZohMatchesContinuousEq9BelowTheBandwidth) {
  const auto d = make(600, design::AccelDobDiscretisation::integrator_zoh);
  EXPECT_NEAR(d.tau, kKf / (2 * kPi * 600), 1e-15);  // k_f/(2 pi tau) = 600 Hz
  for (double f : {2.0, 10.0, 50.0}) {
    const double w = 2 * kPi * f;
    const Eq9 want = eq9(cd(0, d.tau * w), 0.0);
    const cd got = sampled_response(d.coeffs, 0.0, f, Channel::w);
    // (e^{jwT} - 1)/T = jw (1 + jwT/2 + ...): relative deviation ~ wT/2.
    EXPECT_LT(std::abs(got - want.w), 0.6 * w * kTs * std::abs(want.w)) << f;
    // Rejection below the bandwidth: |M a / w| ~ f / 600.
    EXPECT_NEAR(std::abs(got) * kM, f / 600, 0.01 * f / 600 + 0.6 * w * kTs * f / 600);
  }
}

TEST(AccelDob, PoleMatchedPlacesTheLoopPoleAtExpAndWeakensLowFrequencyRejection) {
  const auto d = make(600, design::AccelDobDiscretisation::pole_matched);
  const double wbT = 2 * kPi * 600 * kTs;
  EXPECT_NEAR(d.loop_pole, std::exp(-wbT), 1e-15);
  const auto e = make(600, design::AccelDobDiscretisation::integrator_zoh);
  EXPECT_NEAR(e.loop_pole, 1 - wbT, 1e-15);
  // Low-frequency rejection scales with 1/gamma: pole matching rejects wbT/(1 - e^-wbT) = 1.42x less.
  const cd a_pm = sampled_response(d.coeffs, 0.0, 2.0, Channel::w);
  const cd a_iz = sampled_response(e.coeffs, 0.0, 2.0, Channel::w);
  EXPECT_NEAR(std::abs(a_pm) / std::abs(a_iz), wbT / -std::expm1(-wbT), 2e-3);
}

// Fine-step continuous plant M dv/dt = g (k_f u - d - F_f(v)); the accelerometer reads the
// instantaneous acceleration at t_k^- (the end of the interval).
struct FinePlant {
  double g = 1, v = 0;
  double kvf = 0, kcf = 0;  // viscous and (smoothed) Coulomb friction
  double friction(double vel) const { return kvf * vel + kcf * std::tanh(vel / 1e-3); }
  double accel(double u, double d, double vel) const { return g * (kKf * u - d - friction(vel)) / kM; }
  // RK4 over one controller period with u held and d(t) given.
  template <class D>
  double advance(double u, double t0, D dist, int sub = 100) {
    const double h = kTs / sub;
    for (int i = 0; i < sub; ++i) {
      const double t = t0 + i * h;
      const double k1 = accel(u, dist(t), v);
      const double k2 = accel(u, dist(t + h / 2), v + h / 2 * k1);
      const double k3 = accel(u, dist(t + h / 2), v + h / 2 * k2);
      const double k4 = accel(u, dist(t + h), v + h * k3);
      v += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    return accel(u, dist(t0 + kTs), v);
  }
};

template <class S, class D, class U>
std::vector<double> run_fine(const rkse::AccelDobCoeffs<S>* c, FinePlant p, D dist, U uc_of_t, int n,
                             std::vector<double>* uc_out = nullptr) {
  rkse::AccelDob<S> dob;
  if (c) dob.configure(*c);
  std::vector<double> a(n);
  double a_m = p.accel(0, dist(0), p.v), u_prev = 0;
  for (int k = 0; k < n; ++k) {
    const double t = k * kTs;
    double u_d = 0;
    if (c) {
      if (k > 0) dob.step(static_cast<S>(a_m), static_cast<S>(u_prev));
      u_d = static_cast<double>(dob.u_d());
    }
    const double uc = uc_of_t(t);
    const double u = uc + u_d;
    a_m = p.advance(u, t, dist);
    a[k] = a_m;
    if (uc_out) uc_out->push_back(uc);
    u_prev = u;
  }
  return a;
}

template <class S>
void check_rejection() {
  const auto d = make(600, design::AccelDobDiscretisation::integrator_zoh);
  const rkse::AccelDobCoeffs<S> c = as<S>(d.coeffs);
  const double tol = std::is_same<S, float>::value ? 1e-5 : 1e-10;
  auto zero = [](double) { return 0.0; };
  {  // step force of 5 N: the acceleration returns to zero with the DOB (it stays -d/M without).
    auto step = [](double) { return 5.0; };
    const auto a = run_fine<S>(&c, FinePlant{}, step, zero, 500);
    EXPECT_LT(std::fabs(a.back()), tol * 5 / kM + 1e-12);
    EXPECT_NEAR(a[0], -5 / kM, 1e-12);  // the first interval is uncompensated
  }
  {  // 10 Hz force: attenuation per eq. (9), |tau jw/(tau jw + k_f)| = 0.0167.
    const double w = 2 * kPi * 10;
    auto sine = [w](double t) { return 5.0 * std::sin(w * t); };
    const int n = 15000;  // 3 s
    const auto a = run_fine<S>(&c, FinePlant{}, sine, zero, n);
    cd num = 0, den = 0;
    for (int k = 5000; k < n; ++k) {  // integer number of periods
      const double t = k * kTs + kTs;  // a[k] is read at t_{k+1}
      num += a[k] * std::exp(cd(0, -w * t));
      den += sine(t) * std::exp(cd(0, -w * t));
    }
    const cd h = num / den * kM;  // M a / d
    const Eq9 want = eq9(cd(0, d.tau * w), 0.0);
    EXPECT_LT(std::abs(h - want.w * kM), 0.02 * std::abs(want.w * kM));
    EXPECT_LT(std::abs(h), 0.02);
  }
  {  // friction (Table II viscous + Coulomb) while the drive reverses at 5 Hz: the residual
     // acceleration error a - k_f u_c / M with the DOB is a small fraction of the one without.
    FinePlant p;
    p.kvf = 8.6;
    p.kcf = 11.5;
    const double w = 2 * kPi * 5;
    auto uc = [w](double t) { return 0.4 * std::sin(w * t); };
    const int n = 10000;
    std::vector<double> uc_a, uc_b;
    const auto a_dob = run_fine<S>(&c, p, zero, uc, n, &uc_a);
    const auto a_raw = run_fine<S>(nullptr, p, zero, uc, n, &uc_b);
    double e_dob = 0, e_raw = 0;
    for (int k = 2500; k < n; ++k) {
      e_dob += std::pow(a_dob[k] - kKf * uc_a[k] / kM, 2);
      e_raw += std::pow(a_raw[k] - kKf * uc_b[k] / kM, 2);
    }
    EXPECT_LT(std::sqrt(e_dob / e_raw), 0.15);
  }
}

TEST(AccelDob, RejectsStepSinusoidalAndFrictionForcesBelowTheBandwidth) {
  check_rejection<double>();
  check_rejection<float>();
}

TEST(AccelDob, NonFiniteInputsHoldTheCompensationAndNeverAllocate) {
  const auto d = make(600, design::AccelDobDiscretisation::integrator_zoh);
  rkse::AccelDob<float> dob(design::to_float(d.coeffs));
  dob.step(-1.0f, 0.0f);
  const float before = dob.u_d();
  EXPECT_GT(before, 0.0f);
  EXPECT_TRUE(rkse::has(dob.step(NAN, 0.0f), rkse::Status::input_rejected));
  EXPECT_TRUE(rkse::has(dob.step(1.0f, INFINITY), rkse::Status::input_rejected));
  EXPECT_EQ(dob.u_d(), before);
  EXPECT_TRUE(rkse::has(dob.step(3e38f, 0.0f), rkse::Status::input_rejected));  // overflow
  EXPECT_TRUE(std::isfinite(dob.u_d()));
  EXPECT_EQ(rkse::test::allocations_during([&] {
              for (int i = 0; i < 100; ++i) dob.step(0.1f * static_cast<float>(i), 0.0f);
            }),
            0);
  rkse::AccelDobCoeffs<double> bad = d.coeffs;
  bad.gamma = 1;  // loop pole 1 - 50 = -49
  EXPECT_EQ(rkse::AccelDob<double>().configure(bad), rkse::Status::invalid_config);
}

}  // namespace
