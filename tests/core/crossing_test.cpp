// The crossing-time estimator (include/rkse/crossing_estimator.hpp), each property against an
// independent result: the design's input columns and Q against their closed forms and against the
// semigroup of the exact discretisation, the step object against a matrix implementation of the
// same filter in Eigen (Joseph form), the first-order hold's order of accuracy on an analytic
// trajectory, the transition reset against eq. (26) in the limit h -> 0, the speed learnt from the
// crossings of a constant-velocity run, the cell invariant, the caps, float against double, and
// the refusal of bad coefficients and inputs.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "rkse/crossing_estimator.hpp"
#include "rkse/design/crossing.hpp"
#include "rkse/design/errors.hpp"

namespace {

using rkse::Count;
using rkse::CrossingEstimator;
using rkse::CrossingInput;
using rkse::Status;
namespace design = rkse::design;
constexpr double kKy = 1e6;
constexpr double kPi = 3.14159265358979323846;

// A portable generator for test data (the same numbers on every compiler): splitmix64.
struct Rng {
  std::uint64_t s;
  double uniform() {  // [-1, 1)
    std::uint64_t z = (s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    z ^= z >> 31;
    return static_cast<double>(z >> 11) * 0x1.0p-52 - 1.0;
  }
};

design::CrossingDesign make(double h, double delta, CrossingInput in = CrossingInput::foh, double qa = 7.3e-6,
                            design::AccelNoiseModel nm = design::AccelNoiseModel::held_per_sample) {
  design::CrossingSpec s;
  s.step_s = h;
  s.resolution_um = delta;
  s.input_hold = in;
  s.accel_noise_psd_m2ps3 = qa;
  s.noise_model = nm;
  return design::design_crossing(s);
}

TEST(CrossingDesign, InputColumnsAndNoiseMatchTheirClosedForms) {
  const double h = 50e-6;
  const design::CrossingDesign d = make(h, 10);
  // FOH: a(t) = a0 + (a1 - a0) t / h integrated twice over [0, h].
  EXPECT_NEAR(d.coeffs.gamma_prev[0], kKy * h * h / 3, 1e-12 * kKy * h * h);
  EXPECT_NEAR(d.coeffs.gamma_new[0], kKy * h * h / 6, 1e-12 * kKy * h * h);
  EXPECT_NEAR(d.coeffs.gamma_prev[1], kKy * h / 2, 1e-12 * kKy * h);
  EXPECT_NEAR(d.coeffs.gamma_new[1], kKy * h / 2, 1e-12 * kKy * h);
  // The core's own closed forms (used for an off-nominal period) agree with the design's expm.
  const auto p = rkse::detail::crossing_period<double>(h, kKy, d.coeffs.q_w, true, CrossingInput::foh);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(p.g_prev[i], d.coeffs.gamma_prev[i], 1e-12 * std::fabs(d.coeffs.gamma_prev[i]));
    EXPECT_NEAR(p.g_new[i], d.coeffs.gamma_new[i], 1e-12 * std::fabs(d.coeffs.gamma_new[i]));
  }
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(p.q[i], d.coeffs.q[i], 1e-9 * std::fabs(d.coeffs.q[i]));
  const design::CrossingDesign z = make(h, 10, CrossingInput::zoh);
  EXPECT_NEAR(z.coeffs.gamma_prev[0], kKy * h * h / 2, 1e-12 * kKy * h * h);
  EXPECT_NEAR(z.coeffs.gamma_prev[1], kKy * h, 1e-12 * kKy * h);
  EXPECT_EQ(z.coeffs.gamma_new[0], 0.0);
  EXPECT_EQ(z.coeffs.gamma_new[1], 0.0);
  // Newest: the ZOH column on the new sample.
  const design::CrossingDesign nw = make(h, 10, CrossingInput::newest);
  EXPECT_EQ(nw.coeffs.gamma_prev[0], 0.0);
  EXPECT_EQ(nw.coeffs.gamma_prev[1], 0.0);
  EXPECT_NEAR(nw.coeffs.gamma_new[0], kKy * h * h / 2, 1e-12 * kKy * h * h);
  EXPECT_NEAR(nw.coeffs.gamma_new[1], kKy * h, 1e-12 * kKy * h);
  const auto pn = rkse::detail::crossing_period<double>(h, kKy, nw.coeffs.q_w, true, CrossingInput::newest);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(pn.g_prev[i], 0.0);
    EXPECT_NEAR(pn.g_new[i], nw.coeffs.gamma_new[i], 1e-12 * std::fabs(nw.coeffs.gamma_new[i]));
  }
  // White noise: Van Loan's Q is a semigroup, Q(2h) = Phi Q(h) Phi^T + Q(h).
  const design::CrossingDesign w1 = make(h, 10, CrossingInput::zoh, 7.3e-6, design::AccelNoiseModel::white);
  const design::CrossingDesign w2 = make(2 * h, 10, CrossingInput::zoh, 7.3e-6, design::AccelNoiseModel::white);
  const Eigen::MatrixXd q2 = w1.phi * w1.q * w1.phi.transpose() + w1.q;
  EXPECT_LT((q2 - w2.q).norm(), 1e-9 * w2.q.norm());
}

TEST(CrossingDesign, RefusesBadSpecsNamingTheParameter) {
  auto named = [](auto mutate, const char* name) {
    design::CrossingSpec s;
    mutate(s);
    try {
      design::design_crossing(s);
      ADD_FAILURE() << name << " accepted";
    } catch (const design::DesignError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  };
  named([](design::CrossingSpec& s) { s.accel_noise_psd_m2ps3 = 0; }, "accel_noise_psd_m2ps3");
  named([](design::CrossingSpec& s) { s.resolution_um = -1; }, "resolution_um");
  named([](design::CrossingSpec& s) { s.step_s = std::nan(""); }, "step_s");
  named([](design::CrossingSpec& s) { s.initial_v_std_mps = 0; }, "initial_v_std_mps");
  named([](design::CrossingSpec& s) { s.boundary_std_um = 0; }, "boundary_std_um");
  named([](design::CrossingSpec& s) { s.input_hold = static_cast<CrossingInput>(7); }, "input_hold");
}

// The same filter written with Eigen matrices and the Joseph form, as a second implementation.
struct EigenCrossing {
  rkse::CrossingCoeffs<double> c;
  Count count = 0;
  Eigen::Vector2d x = Eigen::Vector2d::Zero();
  Eigen::Matrix2d p = Eigen::Matrix2d::Zero();
  double a_prev = 0;
  void init(Count n, double a0) {
    count = n;
    x.setZero();
    p << c.p0[0], c.p0[1], c.p0[1], c.p0[2];
    a_prev = a0;
  }
  void step(Count n, double a) {
    const double h = c.step_s, half = c.delta_um / 2;
    Eigen::Matrix2d phi;
    phi << 1, h, 0, 1;
    const Eigen::Vector2d gp(c.gamma_prev[0], c.gamma_prev[1]), gn(c.gamma_new[0], c.gamma_new[1]);
    Eigen::Matrix2d q;
    q << c.q[0], c.q[1], c.q[1], c.q[2];
    x = phi * x + gp * a_prev + gn * a;
    p = phi * p * phi.transpose() + q;
    a_prev = a;
    if (n != count) {
      const double jump = static_cast<double>(n - count);
      x(0) -= jump * c.delta_um;
      count = n;
      const double m = std::min(std::fabs(x(1)) * h, c.delta_um);
      const double z = jump > 0 ? m / 2 - half : half - m / 2;
      const double r = m * m / 12 + c.r_min_um2;
      const Eigen::RowVector2d hm(1, 0);
      const Eigen::Vector2d k = p * hm.transpose() / (hm * p * hm.transpose() + r);
      x += k * (z - x(0));
      const Eigen::Matrix2d ikh = Eigen::Matrix2d::Identity() - k * hm;
      p = ikh * p * ikh.transpose() + r * k * k.transpose();
    }
    if (std::fabs(x(0)) > half) {
      const double b = x(0) > 0 ? half : -half;
      // argmin (x' - x)^T P^-1 (x' - x) subject to y' = b.
      const Eigen::Vector2d d = p.col(0) / p(0, 0) * (b - x(0));
      x += d;
    }
    if (p(0, 0) > c.p_yy_max) {
      // The cell centre as a measurement whose R leaves P_yy = p_yy_max afterwards.
      const double r = p(0, 0) * c.p_yy_max / (p(0, 0) - c.p_yy_max);
      const Eigen::RowVector2d hm(1, 0);
      const Eigen::Vector2d k = p * hm.transpose() / (hm * p * hm.transpose() + r);
      x += k * (0 - x(0));
      const Eigen::Matrix2d ikh = Eigen::Matrix2d::Identity() - k * hm;
      p = ikh * p * ikh.transpose() + r * k * k.transpose();
    }
  }
};

TEST(CrossingEstimator, EqualsAMatrixImplementationOfTheSameFilter) {
  for (CrossingInput in : {CrossingInput::foh, CrossingInput::zoh, CrossingInput::newest}) {
    const double h = 125e-6, delta = 10;
    design::CrossingDesign d = make(h, delta, in);
    d.coeffs.p_ww_max = 1e300;  // the reference has no cap on P_ww
    CrossingEstimator<double> e(d.coeffs);
    EigenCrossing ref;
    ref.c = d.coeffs;
    Rng rng{5};
    double y = 3, v = 0.02;
    Count n0 = static_cast<Count>(std::floor(y / delta + 0.5));
    e.init(n0, 0);
    ref.init(n0, 0);
    double worst_y = 0, worst_v = 0;
    for (int k = 0; k < 20000; ++k) {
      const double a = 3 * std::sin(2 * kPi * 7 * k * h) + 0.3 * rng.uniform();
      v += a * h;
      y += v * h * 1e6;
      const Count n = static_cast<Count>(std::floor(y / delta + 0.5));
      e.step(n, a);
      ref.step(n, a);
      worst_y = std::max(worst_y, std::fabs(e.y_um() - (static_cast<double>(ref.count) * delta + ref.x(0))));
      worst_v = std::max(worst_v, std::fabs(e.v_mps() - ref.x(1) / kKy));
      EXPECT_EQ(e.count(), ref.count);
    }
    EXPECT_LT(worst_y, 1e-9);
    EXPECT_LT(worst_v, 1e-12);
  }
}

// With no count change (a huge cell, no noise) the step is the model's prediction alone: over a
// sinusoidal acceleration the first-order hold is second-order accurate (the error falls 4x when
// h halves), the held input first-order (2x), against the analytic trajectory.
TEST(CrossingEstimator, FirstOrderHoldIsSecondOrderAccurate) {
  const double w = 2 * kPi * 50, amp = 10;  // a(t) = amp sin(w t)
  auto error_at = [&](CrossingInput in, double h) {
    design::CrossingSpec s;
    s.step_s = h;
    s.resolution_um = 1e9;
    s.input_hold = in;
    s.accel_noise_psd_m2ps3 = 1e-30;
    CrossingEstimator<double> e(design::design_crossing(s).coeffs);
    e.init(0, 0, 0, -amp / w);  // v(0) = -amp / w so that y(t) = -amp sin(w t) / w^2
    const int n = static_cast<int>(std::lround(0.01 / h));
    for (int k = 1; k <= n; ++k) e.step(0, amp * std::sin(w * k * h));
    const double t = n * h;
    return std::fabs(e.y_um() - (-amp * std::sin(w * t) / (w * w)) * kKy);
  };
  const double f1 = error_at(CrossingInput::foh, 100e-6), f2 = error_at(CrossingInput::foh, 50e-6);
  const double z1 = error_at(CrossingInput::zoh, 100e-6), z2 = error_at(CrossingInput::zoh, 50e-6);
  EXPECT_NEAR(f1 / f2, 4.0, 0.4);
  EXPECT_NEAR(z1 / z2, 2.0, 0.2);
  EXPECT_LT(f2, z2 / 20);
}

// A force the drive holds over each period, read by the accelerometer at the period's end: the
// acceleration over (t_{k-1}, t_k] is a_m(k). The newest hold predicts that trajectory exactly
// (to rounding), the held input and the first-order hold lag it by a part of the period.
TEST(CrossingEstimator, NewestHoldIsExactForAForceHeldOverThePeriod) {
  const double h = 50e-6;
  auto error_of = [&](CrossingInput in) {
    design::CrossingSpec s;
    s.step_s = h;
    s.resolution_um = 1e9;  // no count change: the prediction alone
    s.input_hold = in;
    s.accel_noise_psd_m2ps3 = 1e-30;
    s.initial_y_std_um = 1e-3;  // P far below the cell's Delta^2/12: no cell measurement either
    s.initial_v_std_mps = 1e-6;
    CrossingEstimator<double> e(design::design_crossing(s).coeffs);
    e.init(0, 0, 0, 0.01);
    double y = 0, v = 0.01, worst = 0;  // um, m/s: the exact staircase trajectory
    for (int k = 1; k <= 2000; ++k) {
      const double a = 20 * std::sin(2 * kPi * 150 * k * h);  // held over (t_{k-1}, t_k]
      y += (v * h + 0.5 * a * h * h) * kKy;
      v += a * h;
      e.step(0, a);
      worst = std::max(worst, std::fabs(e.y_um() - y));
    }
    return worst;
  };
  const double newest = error_of(CrossingInput::newest), zoh = error_of(CrossingInput::zoh), foh = error_of(CrossingInput::foh);
  EXPECT_LT(newest, 1e-9);
  EXPECT_GT(zoh, 1e4 * newest + 1e-3);
  EXPECT_GT(foh, 1e4 * newest + 1e-3);
}

// At a high rate (|w| h << Delta) the crossing puts the estimate on the boundary crossed, eq. (26),
// to within |w| h; the velocity is learnt from the crossings of a constant-speed run.
TEST(CrossingEstimator, CrossingsResetToTheBoundaryAndTeachTheSpeed) {
  const double h = 1e-6, delta = 10, v = 0.012;  // 0.0012 cells per sample
  CrossingEstimator<double> e(make(h, delta).coeffs);
  double y = 2.0;
  e.init(0, 0);
  int crossings = 0;
  for (int k = 1; k <= 200000; ++k) {
    y += v * h * kKy;
    const Count n = static_cast<Count>(std::floor(y / delta + 0.5));
    const Count before = e.count();
    const Status st = e.step(n, 0.0);
    if (n != before) {
      ++crossings;
      EXPECT_TRUE(rkse::has(st, Status::transition_reset));
      const double boundary = (static_cast<double>(n) - 0.5) * delta;
      if (crossings > 1) {
        EXPECT_LT(std::fabs(e.y_um() - boundary), std::fabs(e.v_mps()) * h * kKy + 1e-3);
      }
    }
  }
  EXPECT_GE(crossings, 230);
  EXPECT_NEAR(e.v_mps(), v, 1e-3 * v);
  EXPECT_NEAR(e.y_um(), y, 0.01);
}

// Whatever the data (noisy, multi-level jumps, reversals), the estimate lies in the reading's cell;
// and a stage at rest for a long time keeps P within its caps and finite, in float too.
TEST(CrossingEstimator, StaysInTheCellAndBounded) {
  const double h = 250e-6, delta = 10;
  const design::CrossingDesign d = make(h, delta);
  CrossingEstimator<double> e(d.coeffs);
  CrossingEstimator<float> f(design::to_float(d.coeffs));
  Rng rng{9};
  e.init(0, 0);
  f.init(0, 0);
  Count n = 0;
  for (int k = 0; k < 400000; ++k) {
    if (k < 20000) n += static_cast<Count>(std::lround(3 * rng.uniform()));  // jumps of up to 3
    const double a = 50 * rng.uniform();
    const Status se = e.step(n, a), sf = f.step(n, static_cast<float>(a));
    ASSERT_FALSE(rkse::is_error(se));
    ASSERT_FALSE(rkse::is_error(sf));
    ASSERT_LE(std::fabs(e.y_offset_um()), delta / 2);
    ASSERT_LE(std::fabs(f.y_offset_um()), delta / 2 * (1 + 1e-6));
  }
  EXPECT_LE(e.p(0), d.coeffs.p_yy_max);
  EXPECT_LE(e.p(2), d.coeffs.p_ww_max);
  EXPECT_TRUE(std::isfinite(f.p(0)) && std::isfinite(f.p(1)) && std::isfinite(f.p(2)));
  EXPECT_LE(e.p(1) * e.p(1), e.p(0) * e.p(2) * (1 + 1e-9));
}

// A stage at rest inside a cell with a noisy accelerometer: what the data says is "somewhere in the
// cell", whose best estimate is the centre with the uniform's error Delta / sqrt(12). The cell
// measurement holds the estimate near it (P_yy <= Delta^2 / 12); without it the integrated noise
// pushes the estimate against a bound of the cell.
TEST(CrossingEstimator, AtRestTheCellHoldsTheEstimateNearItsCentre) {
  const double h = 100e-6, delta = 10;
  const design::CrossingDesign d = make(h, delta, CrossingInput::foh, 7.3e-6);
  auto mean_square = [&](bool cell) {
    rkse::CrossingCoeffs<double> c = d.coeffs;
    if (!cell) c.p_yy_max = 1e300;
    Rng rng{21};
    double ms = 0;
    int n = 0;
    const double sigma = std::sqrt(7.3e-6 / h);  // the held sample noise of that density
    for (int run = 0; run < 40; ++run) {
      const double y_true = delta * (run + 0.5) / 40 - delta / 2;  // uniform over the cell
      CrossingEstimator<double> e(c);
      e.init(0, 0);
      for (int k = 0; k < 20000; ++k) {
        // three uniforms on [-1, 1) sum to variance 1: approximately normal, variance sigma^2
        const double a = sigma * (rng.uniform() + rng.uniform() + rng.uniform());
        e.step(0, a);
        if (k >= 10000) {
          ms += (e.y_um() - y_true) * (e.y_um() - y_true);
          ++n;
        }
      }
      if (cell) {
        EXPECT_LE(e.p(0), delta * delta / 12 * (1 + 1e-12));
      }
    }
    return ms / n;
  };
  const double with_cell = mean_square(true), without = mean_square(false);
  // Measured: 10.3 um^2 with the cell (1.23 x the centre's 8.33; the noise still moves the
  // estimate inside the cell), 28.3 without (3.4 x).
  EXPECT_LT(with_cell, 1.3 * delta * delta / 12);
  EXPECT_GT(without, 2 * with_cell);
}

TEST(CrossingEstimator, FloatFollowsDouble) {
  const double h = 100e-6, delta = 10;
  const design::CrossingDesign d = make(h, delta);
  CrossingEstimator<double> e(d.coeffs);
  CrossingEstimator<float> f(design::to_float(d.coeffs));
  double y = 1e6 + 1.0, v = 0;  // far from the origin: the anchor keeps float precise
  const Count n0 = static_cast<Count>(std::floor(y / delta + 0.5));
  e.init(n0, 0);
  f.init(n0, 0);
  double worst = 0;
  for (int k = 0; k < 100000; ++k) {
    const double a = 2 * std::sin(2 * kPi * 3 * k * h);
    v += a * h;
    y += v * h * kKy;
    const Count n = static_cast<Count>(std::floor(y / delta + 0.5));
    e.step(n, a);
    f.step(n, static_cast<float>(a));
    worst = std::max(worst, std::fabs(e.y_um() - f.y_um()));
  }
  EXPECT_LT(worst, 0.01 * delta);
}

TEST(CrossingEstimator, OffNominalPeriodAndBadInput) {
  const double h = 100e-6;
  design::CrossingDesign d = make(h, 10, CrossingInput::zoh, 7.3e-6, design::AccelNoiseModel::white);
  d.coeffs.p_ww_max = d.coeffs.p_yy_max = 1e300;  // neither the cap nor the cell acting on either path
  // One step of 2h with a held input is two steps of h (exact discretisation, white-noise Q).
  CrossingEstimator<double> one(d.coeffs), two(d.coeffs);
  one.init(0, 1.5, 0.5, 0.001);
  two.init(0, 1.5, 0.5, 0.001);
  EXPECT_TRUE(rkse::has(one.step(0, 1.5, 2 * h), Status::rediscretized));
  two.step(0, 1.5);
  two.step(0, 1.5);
  EXPECT_NEAR(one.y_offset_um(), two.y_offset_um(), 1e-12);
  EXPECT_NEAR(one.v_mps(), two.v_mps(), 1e-15);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(one.p(i), two.p(i), 1e-9 * std::fabs(two.p(i)) + 1e-15);
  // The nominal period through step(h) is the nominal step, bit for bit.
  CrossingEstimator<double> a(d.coeffs), b(d.coeffs);
  a.init(0, 0);
  b.init(0, 0);
  EXPECT_EQ(a.step(1, 0.3, h), b.step(1, 0.3));
  EXPECT_EQ(a.y_offset_um(), b.y_offset_um());
  EXPECT_EQ(a.step(1, 0.3, -h), Status::step_rejected);
  const Status st = a.step(1, std::numeric_limits<double>::quiet_NaN());
  EXPECT_TRUE(rkse::has(st, Status::input_rejected));
  EXPECT_TRUE(std::isfinite(a.y_um()) && std::isfinite(a.v_mps()));
  EXPECT_TRUE(rkse::has(a.step(1, 1e303), Status::input_rejected));  // k_y a_m overflows
  EXPECT_TRUE(std::isfinite(a.y_um()) && std::isfinite(a.v_mps()));
  // A state at the edge of double: the prediction overflows; back to the cell centre at rest, P0.
  a.init(1, 0, std::numeric_limits<double>::max(), std::numeric_limits<double>::max() / kKy);
  const Status fb = a.step(1, 0.0);
  EXPECT_TRUE(rkse::has(fb, Status::state_fallback));
  EXPECT_FALSE(rkse::has(fb, Status::input_rejected));
  EXPECT_EQ(a.y_offset_um(), 0.0);
  EXPECT_EQ(a.v_mps(), 0.0);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(a.p(i), d.coeffs.p0[i]);
  // Bad coefficients are refused and the object does not run.
  for (int bad = 0; bad < 5; ++bad) {
    rkse::CrossingCoeffs<double> c = d.coeffs;
    if (bad == 0) c.delta_um = 0;
    if (bad == 1) c.q[1] = 1e9;  // Q not positive semidefinite
    if (bad == 2) c.r_min_um2 = 0;
    if (bad == 3) c.p0[2] = std::numeric_limits<double>::infinity();
    if (bad == 4) c.input_hold = static_cast<CrossingInput>(9);
    CrossingEstimator<double> x;
    EXPECT_EQ(x.configure(c), Status::invalid_config) << bad;
    EXPECT_EQ(x.step(0, 0), Status::invalid_config);
  }
}

}  // namespace
