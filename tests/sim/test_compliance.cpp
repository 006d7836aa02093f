// Compliance between the encoder's body and the accelerometer's body (compliance.hpp): the base
// excitation's transfer function a2 / a1 at and off resonance, the two-mass system with the
// spring's reaction against the exact (matrix-exponential) solution of the linear system and its
// convergence order, the steady state under a constant force, momentum and energy, and that the
// encoder's body is what the Sample reports.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <complex>
#include <vector>

#include "rkse/sim/compliance.hpp"
#include "rkse/sim/scenario.hpp"
#include "rkse/sim/simulator.hpp"
#include "sim_helpers.hpp"

using namespace rkse::sim;

namespace {

constexpr double kH = 1e-6;

// expm of an N x N matrix by scaling and squaring with a Taylor series of degree 20 (independent
// of the core's expm3).
template <std::size_t N>
using Mat = std::array<std::array<double, N>, N>;

template <std::size_t N>
Mat<N> mul(const Mat<N>& a, const Mat<N>& b) {
  Mat<N> r{};
  for (std::size_t i = 0; i < N; ++i)
    for (std::size_t j = 0; j < N; ++j)
      for (std::size_t k = 0; k < N; ++k) r[i][j] += a[i][k] * b[k][j];
  return r;
}

template <std::size_t N>
Mat<N> expm(Mat<N> a) {
  double norm = 0;
  for (const auto& row : a) {
    double s = 0;
    for (double x : row) s += std::fabs(x);
    norm = std::fmax(norm, s);
  }
  int sq = 0;
  for (; norm > 0.1; norm /= 2) ++sq;
  for (auto& row : a)
    for (double& x : row) x = std::ldexp(x, -sq);
  Mat<N> result{}, term{};
  for (std::size_t i = 0; i < N; ++i) result[i][i] = term[i][i] = 1;
  for (int k = 1; k <= 20; ++k) {
    term = mul(term, a);
    for (auto& row : term)
      for (double& x : row) x /= k;
    for (std::size_t i = 0; i < N; ++i)
      for (std::size_t j = 0; j < N; ++j) result[i][j] += term[i][j];
  }
  for (int s = 0; s < sq; ++s) result = mul(result, result);
  return result;
}

// The linear two-mass system, state (y1, v1, z, z'), force F on body 1 held over each step h:
//   m1 v1' = F + k z + c z',  z'' = -w^2 z - 2 zeta w z' - v1'  (k = m2 w^2, c = 2 zeta w m2),
// stepped by its exact ZOH transition (the 5 x 5 augmented matrix exponential).
struct TwoMass {
  TwoMass(double m_total, double f_hz, double zeta, double mu, double h) : h(h) {
    m1 = m_total / (1 + mu);
    m2 = mu * m1;
    const double w = kTwoPi * f_hz, k = m2 * w * w, c = 2 * zeta * w * m2;
    Mat<5> a{};
    a[0][1] = 1;
    a[1][2] = k / m1, a[1][3] = c / m1, a[1][4] = 1 / m1;
    a[2][3] = 1;
    a[3][2] = -w * w - k / m1, a[3][3] = -2 * zeta * w - c / m1, a[3][4] = -1 / m1;
    for (auto& row : a)
      for (double& x : row) x *= h;
    e = expm(a);
    k_ = k, c_ = c;
  }
  void step(double f) {
    std::array<double, 4> n{};
    for (std::size_t i = 0; i < 4; ++i) n[i] = e[i][0] * x[0] + e[i][1] * x[1] + e[i][2] * x[2] + e[i][3] * x[3] + e[i][4] * f;
    x = n;
  }
  double v2() const { return x[1] + x[3]; }
  double a1(double f) const { return (f + k_ * x[2] + c_ * x[3]) / m1; }
  double h, m1, m2, k_, c_;
  Mat<5> e;
  std::array<double, 4> x{};  // y1 (m), v1, z (m), z'
};

// A frictionless stage, no controller, a sinusoidal force (-d) on body 1, the accelerometer
// reading body 2's step-mean acceleration without noise or filter.
Scenario two_mass(double f_force_hz, double mu, double step_s = kH) {
  Scenario s;
  s.friction.enabled = false;
  s.controller.kind = ControllerKind::none;
  s.disturbance.kind = DisturbanceKind::sinusoid;
  s.disturbance.amplitude_n = 20;
  s.disturbance.frequency_hz = f_force_hz;
  s.accelerometer.noise_variance_mps2sq = 0;
  s.accelerometer.filter_order = 0;
  s.accelerometer.range_mps2 = 1e9;
  s.compliance.enabled = true;
  s.compliance.frequency_hz = 150;
  s.compliance.damping_ratio = 0.03;
  s.compliance.mass_ratio = mu;
  s.loop.step_s = step_s;
  s.loop.duration_s = 0.1;
  return s;
}

struct Errors {
  double y_um = 0, a_m = 0, a1 = 0;  // largest errors: position, accelerometer, body 1's acceleration
  double a_m_scale = 0;              // largest |a_m|
};

// Runs the scenario and the exact solution side by side; errors at every estimator sample.
Errors against_exact(const Scenario& s) {
  const double h = s.loop.step_s;
  TwoMass exact(s.plant.effective_mass_kg(), s.compliance.frequency_hz, s.compliance.damping_ratio,
                s.compliance.mass_ratio, h);
  std::int64_t k = 0;
  double v2_prev = 0, f_prev = 0;
  Errors e;
  const RunResult r = Simulator(s).run([&](const Sample& smp) {
    for (; k < smp.step; ++k) {
      v2_prev = exact.v2();
      f_prev = -s.disturbance.amplitude_n * std::sin(kTwoPi * s.disturbance.frequency_hz * static_cast<double>(k) * h);
      exact.step(f_prev);
    }
    if (smp.step == 0) return;
    e.y_um = std::fmax(e.y_um, std::fabs(smp.y_um - exact.x[0] * 1e6));
    e.a_m = std::fmax(e.a_m, std::fabs(smp.a_m_mps2 - (exact.v2() - v2_prev) / h));
    e.a1 = std::fmax(e.a1, std::fabs(smp.a_mps2 - exact.a1(f_prev)));
    e.a_m_scale = std::fmax(e.a_m_scale, std::fabs(smp.a_m_mps2));
  });
  EXPECT_TRUE(r.ok());
  return e;
}

// The paper's stage without friction carrying a 200 Hz mount of mass ratio 0.5, stepped by
// step_bodies as the simulator steps it.
struct Bodies {
  explicit Bodies(double zeta) : plant(Compliance::body1(PlantParams{}, params(zeta)), frictionless()),
                                 c(params(zeta), PlantParams{}.effective_mass_kg(), kH) {}
  static ComplianceParams params(double zeta) {
    ComplianceParams cp;
    cp.enabled = true;
    cp.frequency_hz = 200;
    cp.damping_ratio = zeta;
    cp.mass_ratio = 0.5;
    return cp;
  }
  static FrictionParams frictionless() {
    FrictionParams f;
    f.enabled = false;
    return f;
  }
  Plant plant;
  Compliance c;
};

}  // namespace

// Base excitation alone: body 1's acceleration sin(w t) (as step means, what the plant hands over)
// gives body 2 the step means of |G| sin(w t + arg G), G(jw) = (w_a^2 + 2 zeta w_a jw) / (w_a^2 -
// w^2 + 2 zeta w_a jw): gain and phase at 50 Hz, at the 125 Hz resonance (the peak: |G| =
// sqrt(1 + 4 zeta^2) / (2 zeta) = 16.7 at zeta = 0.03) and at 400 Hz (whole periods of 1 us steps).
TEST(Compliance, BaseExcitationIsTheResonantTransferFunction) {
  ComplianceParams p;
  p.enabled = true;
  p.frequency_hz = 125;
  p.damping_ratio = 0.03;
  const double wa = kTwoPi * 125;
  for (double f : {50.0, 125.0, 400.0}) {
    Compliance c(p, 3.31, kH);
    const double w = kTwoPi * f;
    const long per = std::lround(1 / (f * kH));
    auto mean_sin = [&](long k) { return (std::cos(w * k * kH) - std::cos(w * (k + 1) * kH)) / (w * kH); };
    long k = 0;
    for (; k < 1500000; ++k) c.step(mean_sin(k));  // 1.5 s: 35 time constants 1 / (zeta w_a)
    double a = 0, b = 0;
    const long n = per * 20;
    for (long i = 0; i < n; ++i, ++k) {
      const double y = c.step(mean_sin(k)), t = (static_cast<double>(k) + 0.5) * kH;  // a step mean: mid-step
      a += y * std::sin(w * t);
      b += y * std::cos(w * t);
    }
    const double sinc = std::sin(w * kH / 2) / (w * kH / 2);  // a step mean of a sinusoid
    const double gain = 2 * std::hypot(a, b) / n / sinc, phase = std::atan2(b, a);
    const std::complex<double> G = std::complex<double>(wa * wa, 2 * 0.03 * wa * w) /
                                   std::complex<double>(wa * wa - w * w, 2 * 0.03 * wa * w);
    EXPECT_NEAR(gain / std::abs(G), 1.0, 1e-6) << f;
    EXPECT_NEAR(phase, std::arg(G), 1e-6) << f;
    if (f == 125.0) {
      EXPECT_NEAR(std::abs(G), std::sqrt(1 + 4 * 0.03 * 0.03) / 0.06, 1e-9);
    }
  }
}

// Without a reaction (mass_ratio 0) the encoder's body is the rigid plant to the bit; only a_m
// changes, and it is body 2's step-mean acceleration of the exact solution (to rounding: the ZOH
// of the held force is exact for both).
TEST(Compliance, WithoutReactionTheEncodersBodyIsTheRigidPlant) {
  Scenario s = two_mass(150, 0.0);
  Scenario rigid = s;
  rigid.compliance.enabled = false;
  const auto v = test_util::estimator_samples(s), w = test_util::estimator_samples(rigid);
  ASSERT_EQ(v.size(), w.size());
  double differ = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    ASSERT_EQ(v[i].y_um, w[i].y_um);
    ASSERT_EQ(v[i].v_mps, w[i].v_mps);
    ASSERT_EQ(v[i].a_mps2, w[i].a_mps2);
    ASSERT_EQ(v[i].count, w[i].count);
    differ = std::fmax(differ, std::fabs(v[i].a_m_mps2 - w[i].a_m_mps2));
  }
  EXPECT_GT(differ, 50.0);  // at resonance body 2 moves 16.7 times as much as body 1
  const Errors e = against_exact(s);
  EXPECT_LT(e.a_m, 1e-10 * e.a_m_scale);
  EXPECT_LT(e.y_um, 1e-9);
}

// With the reaction (mass ratios 0.2 and 1): position, body 1's acceleration and a_m against the
// exact solution of the linear two-mass system at a third of the anti-resonance, at it (150 Hz),
// at the resonance 150 sqrt(1 + mu) Hz and beyond; the coupling is second order (the error at
// h = 0.5 us is a quarter of that at 1 us, within 10 %) and below 2e-6 of the signal at 1 us.
TEST(Compliance, TwoMassAgainstTheExactSolution) {
  for (double mu : {0.2, 1.0}) {
    const double fr = 150 * std::sqrt(1 + mu);
    for (double f : {50.0, 150.0, fr, 3 * fr}) {
      const Errors a = against_exact(two_mass(f, mu)), b = against_exact(two_mass(f, mu, kH / 2));
      EXPECT_LT(a.a_m, 2e-6 * a.a_m_scale) << mu << " " << f;
      EXPECT_LT(a.a1, 2e-6 * a.a_m_scale) << mu << " " << f;
      EXPECT_LT(a.y_um, 1e-4) << mu << " " << f;
      EXPECT_NEAR(a.a_m / b.a_m, 4.0, 0.4) << mu << " " << f;
      EXPECT_NEAR(a.y_um / b.y_um, 4.0, 0.4) << mu << " " << f;
    }
  }
}

// Under a constant force F the two bodies end up accelerating together at F / (m1 + m2) with the
// spring deflected by z = -a / w_a^2 (it pulls body 2 along): frictionless, zeta 0.2, 0.1 s (38
// time constants of the coupled mode).
TEST(Compliance, ConstantForceSteadyState) {
  Bodies b(0.2);
  Plant& plant = b.plant;
  Compliance& c = b.c;
  double a2 = 0;
  for (int k = 0; k < 100000; ++k) a2 = step_bodies(plant, c, 10.0, kH);
  const double a = 10.0 / PlantParams{}.effective_mass_kg(), wa = kTwoPi * 200;
  EXPECT_NEAR(plant.mean_a_mps2() / a, 1.0, 1e-9);
  EXPECT_NEAR(a2 / a, 1.0, 1e-9);
  EXPECT_NEAR(c.z_m() / (-a / (wa * wa)), 1.0, 1e-9);
  EXPECT_NEAR(c.dz_mps(), 0.0, 1e-12);
  EXPECT_NEAR(c.reaction_n(), -0.5 / 1.5 * 10.0, 1e-8);  // the spring drags body 1 with m2 a
}

// Undamped (zeta 0), an impulse of 10 N for 1 ms, then free for 1 s (245 cycles of the coupled
// mode): the momentum m1 v1 + m2 v2 stays the impulse 0.01 N s and the energy
// m1 v1^2 / 2 + m2 v2^2 / 2 + k z^2 / 2 stays its value at the release, both to 1e-6: no drift.
TEST(Compliance, MomentumAndEnergyAreKept) {
  Bodies b(0);
  Plant& plant = b.plant;
  Compliance& c = b.c;
  const double m1 = PlantParams{}.effective_mass_kg() / 1.5, m2 = 0.5 * m1, w = kTwoPi * 200;
  double e0 = 0, de = 0, dp = 0, zmax = 0;
  for (int k = 0; k < 1001000; ++k) {
    step_bodies(plant, c, k < 1000 ? 10.0 : 0.0, kH);
    const double v1 = plant.v_mps(), v2 = v1 + c.dz_mps();
    const double e = 0.5 * m1 * v1 * v1 + 0.5 * m2 * v2 * v2 + 0.5 * m2 * w * w * c.z_m() * c.z_m();
    if (k == 999) e0 = e;
    if (k < 999) continue;
    de = std::fmax(de, std::fabs(e / e0 - 1));
    dp = std::fmax(dp, std::fabs((m1 * v1 + m2 * v2) / 0.01 - 1));
    zmax = std::fmax(zmax, std::fabs(c.z_m()));
  }
  EXPECT_LT(de, 1e-6);
  EXPECT_LT(dp, 1e-6);
  EXPECT_GT(zmax, 1e-7);  // it did vibrate
}
