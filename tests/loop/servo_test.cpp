// The composed servo (Fig. 6): the documented order of one step against a hand composition of the
// parts, Exp B's held u_c against an RK4 integration of the continuous SSE, tracking of the
// nominal loop, float against double, no allocation, and bad inputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "../common/rk4.hpp"
#include "../core/alloc_guard.hpp"
#include "rkse/design/control.hpp"
#include "rkse/servo.hpp"

namespace {

namespace design = rkse::design;
using rkse::Count;
using rkse::Status;
constexpr double kPi = 3.14159265358979323846;
constexpr double kKf = 50, kM = 3.31, kKy = 1e6, kTs = 2e-4, kW0 = 2 * kPi * 10;

design::ServoDesign make(design::Experiment e, double delta_um = 10, int ratio = 1, double f_n = 40,
                         rkse::DiscreteForm form = rkse::DiscreteForm::current) {
  design::ServoSpec s;
  s.experiment = e;
  s.estimator.form = form;
  s.estimator_ratio = ratio;
  s.estimator.bandwidth_hz = f_n;
  s.estimator.resolution_um = delta_um;
  return design::design_servo(s);
}

// Exact sampled plant: over [t_k, t_{k+1}) the acceleration is constant, g (k_f u_k - w)/M.
struct Plant {
  double g = 1, w_n = 0, y_um = 0, v = 0, a = 0;
  void advance(double u) {
    a = g * (kKf * u - w_n) / kM;
    y_um += kKy * (v * kTs + a * kTs * kTs / 2);
    v += a * kTs;
  }
};

struct Trace {
  std::vector<double> u, et;
};

// Closed loop at T_s; a_m(k) is the acceleration of the interval that ends at t_k.
template <class S>
Trace run_loop(const rkse::ServoCoeffs<S>& c, double delta_um, double r_um, int n, Plant p = {}) {
  rkse::Servo<S> servo(c);
  EXPECT_TRUE(servo.valid());
  Trace t;
  for (int k = 0; k < n; ++k) {
    const double yr = r_um * std::sin(kW0 * k * kTs);
    servo.step(rkse::quantize_count(p.y_um, delta_um), static_cast<S>(p.a), static_cast<S>(yr));
    t.et.push_back(yr - p.y_um);
    t.u.push_back(static_cast<double>(servo.u()));
    p.advance(static_cast<double>(servo.u()));
  }
  return t;
}

double rms_tail(const std::vector<double>& x, int n) {
  double s = 0;
  for (std::size_t i = x.size() - static_cast<std::size_t>(n); i < x.size(); ++i) s += x[i] * x[i];
  return std::sqrt(s / n);
}

TEST(Servo, OneStepIsTheDocumentedCompositionOfTheParts) {
  const auto d = make(design::Experiment::a, 10, 2);  // estimator at 100 us, controller at 200 us
  rkse::Servo<double> servo(d.coeffs);
  rkse::KinematicEstimator<double> est(d.coeffs.estimator, rkse::ResetMode::reset);
  rkse::AccelDob<double> dob(d.coeffs.accel_dob);
  rkse::ImpController<double> imp(d.coeffs.imp);
  double u_prev = 0, a_sum = 0;
  int a_n = 0;
  for (int j = 0; j < 400; ++j) {  // estimator ticks
    const double t = j * 1e-4;
    const Count count = static_cast<Count>(std::floor(3 * std::sin(2 * kPi * 7 * t) + 0.5));
    const double a_m = 0.3 * std::cos(2 * kPi * 13 * t);
    est.step(count, a_m);
    a_sum += a_m;
    ++a_n;
    if (j % 2 == 1) {  // controller tick
      const double yr = 20 * std::sin(kW0 * t);
      servo.step(count, a_m, yr);
      dob.step(a_sum / a_n, u_prev);  // mean a_m over the interval, applied u(k-1)
      a_sum = 0;
      a_n = 0;
      imp.step(est.y_um(), est.v_mps(), yr, dob.u_d());
      const double u = imp.u_c() + dob.u_d();
      ASSERT_EQ(servo.u(), u) << j;
      ASSERT_EQ(servo.u_d(), dob.u_d());
      u_prev = u;
    } else {
      servo.estimator_step(count, a_m);
    }
    ASSERT_EQ(servo.y_hat_um(), est.y_um());
  }
}

TEST(Servo, ExpBHoldsTheNewControlAsTheEstimatorInput) {
  // The model-based SSE (15) with B = [0; k_f/M]: u_c(k) and y_q(k) held over [t_k, t_{k+1}),
  // integrated by RK4 in absolute coordinates.
  const auto d = make(design::Experiment::b, 10, 1, 120, rkse::DiscreteForm::paper);
  rkse::Servo<double> servo(d.coeffs);
  const rkse::test::SseContinuous ref{kKy, d.coeffs.estimator.l1, d.coeffs.estimator.l2, kKf / kM};
  Plant p;
  p.y_um = 3;
  std::array<double, 2> x{0, 0};
  double uc_prev = 0, yq_prev = 0;
  for (int k = 0; k < 3000; ++k) {
    const Count count = rkse::quantize_count(p.y_um, 10.0);
    servo.step(count, 0.0, 100 * std::sin(kW0 * k * kTs));
    if (k == 0) x = {count * 10.0, 0};
    else x = ref.rk4(x, uc_prev, yq_prev, kTs, 40);
    ASSERT_NEAR(servo.y_hat_um(), x[0], 1e-9 * (1 + std::fabs(x[0]))) << k;
    ASSERT_NEAR(servo.v_hat_mps(), x[1], 1e-9 * (1e-3 + std::fabs(x[1]))) << k;
    uc_prev = servo.u_c();
    yq_prev = count * 10.0;
    p.advance(servo.u());
  }
}

TEST(Servo, ExpBCurrentFormPredictsWithTheHeldControlAndCorrectsWithTheNewCount) {
  // The same servo in the current form, against a predict-correct loop written out here in
  // absolute coordinates: x- = Phi_r x + Gamma_r (k_f/M) u_c(k-1), x = x- + K (y_q(k) - y-), with K
  // from the pole equations 1 - k1 = exp(-l1 T), k_y T k2 = 1 - 2 exp(-l1 T / 2) cos(w_d T) + exp(-l1 T).
  const auto d = make(design::Experiment::b, 10, 1, 120, rkse::DiscreteForm::current);
  rkse::Servo<double> servo(d.coeffs);
  const double l1 = d.coeffs.estimator.l1, l2 = d.coeffs.estimator.l2;
  const double wd = std::sqrt(4 * kKy * l2 - l1 * l1) / 2;
  const double k1 = 1 - std::exp(-l1 * kTs);
  const double k2 = (1 - 2 * std::exp(-l1 * kTs / 2) * std::cos(wd * kTs) + std::exp(-l1 * kTs)) / (kKy * kTs);
  Plant p;
  p.y_um = 3;
  double y = 0, v = 0, uc_prev = 0;
  for (int k = 0; k < 3000; ++k) {
    const Count count = rkse::quantize_count(p.y_um, 10.0);
    servo.step(count, 0.0, 100 * std::sin(kW0 * k * kTs));
    if (k == 0) {
      y = count * 10.0;
      v = 0;
    } else {
      const double b = kKf / kM * uc_prev;
      const double ym = y + kKy * (v * kTs + b * kTs * kTs / 2), vm = v + b * kTs;
      const double r = count * 10.0 - ym;
      y = ym + k1 * r;
      v = vm + k2 * r;
    }
    ASSERT_NEAR(servo.y_hat_um(), y, 1e-9 * (1 + std::fabs(y))) << k;
    ASSERT_NEAR(servo.v_hat_mps(), v, 1e-8 * (1e-3 + std::fabs(v))) << k;
    uc_prev = servo.u_c();
    p.advance(servo.u());
  }
}

TEST(Servo, NominalLoopTracksTheSineWithAFineEncoder) {
  // Fine encoder, no disturbance: what remains is the estimators' and DOBs' sampling error, and
  // the IMP removes its 10 Hz part.
  const double r = 100;
  const auto a = run_loop(make(design::Experiment::a, 1e-3).coeffs, 1e-3, r, 12501);
  EXPECT_LT(rms_tail(a.et, 2501), 1e-3 * r);
  const auto b = run_loop(make(design::Experiment::b, 1e-3, 1, 150).coeffs, 1e-3, r, 12501);
  EXPECT_LT(rms_tail(b.et, 2501), 1e-2 * r);
  // A constant force and a 1 kg payload: Exp A's DOB still leaves a small error.
  Plant p;
  p.g = 1 - 1 / (3.31 + 1);
  p.w_n = 5;
  const auto ap = run_loop(make(design::Experiment::a, 1e-3).coeffs, 1e-3, r, 12501, p);
  EXPECT_LT(rms_tail(ap.et, 2501), 1e-3 * r);
}

template <design::Experiment E>
void check_float_vs_double() {
  // Each servo closes its own loop on its own plant. The encoder is made so fine (1e-6 um) that
  // the quantizer cannot branch: with a coarse one, float rounding moves the sample at which a
  // count flips and the two loops then differ by a quantization event (proportional to Delta),
  // which says nothing about arithmetic. What is left is float rounding, accumulated by the loop.
  const double delta = 1e-6;
  const auto d = make(E, delta, 1, E == design::Experiment::a ? 40 : 150);
  rkse::Servo<double> sd(d.coeffs);
  rkse::Servo<float> sf(design::to_float(d.coeffs));
  ASSERT_TRUE(sf.valid());
  Plant pd, pf;
  pd.w_n = pf.w_n = 3;  // a constant force for the DOB
  double worst = 0, u_max = 0;
  for (int k = 0; k < 20000; ++k) {  // 4 s
    const double yr = 50 * std::sin(kW0 * k * kTs);
    sd.step(rkse::quantize_count(pd.y_um, delta), pd.a, yr);
    sf.step(rkse::quantize_count(pf.y_um, delta), static_cast<float>(pf.a), static_cast<float>(yr));
    worst = std::max(worst, std::fabs(sd.u() - static_cast<double>(sf.u())));
    u_max = std::max(u_max, std::fabs(sd.u()));
    pd.advance(sd.u());
    pf.advance(static_cast<double>(sf.u()));
  }
  // Measured: 3.8e-6 (A) and 2.0e-6 (B) of max|u|, i.e. a few tens of float ulps.
  EXPECT_LT(worst, 2e-5 * u_max) << "u_max = " << u_max;
}

TEST(Servo, FloatAgreesWithDouble) {
  check_float_vs_double<design::Experiment::a>();
  check_float_vs_double<design::Experiment::b>();
}

TEST(Servo, StepNeverAllocates) {
  for (auto e : {design::Experiment::a, design::Experiment::b}) {
    const auto d = make(e, 10, 4);
    rkse::Servo<double> s(d.coeffs);
    rkse::Servo<float> f(design::to_float(d.coeffs));
    const long n = rkse::test::allocations_during([&] {
      for (int k = 0; k < 1000; ++k) {
        if (k % 4 != 3) {
          s.estimator_step(k / 50, 0.1);
          f.estimator_step(k / 50, 0.1f);
        } else {
          s.step(k / 50, 0.1, 5.0);
          f.step(k / 50, 0.1f, 5.0f);
        }
      }
    });
    EXPECT_EQ(n, 0);
  }
}

TEST(Servo, NonFiniteInputsAreFlaggedAndNeverReachTheOutput) {
  const auto d = make(design::Experiment::a);
  rkse::Servo<float> s(design::to_float(d.coeffs));
  s.step(0, 0.0f, 0.0f);
  EXPECT_TRUE(rkse::has(s.step(0, NAN, 1.0f), Status::input_rejected));
  EXPECT_TRUE(std::isfinite(s.u()));
  EXPECT_TRUE(rkse::has(s.step(0, 0.0f, INFINITY), Status::input_rejected));
  EXPECT_TRUE(std::isfinite(s.u()));
  EXPECT_TRUE(rkse::has(s.step(0, 3e38f, 3e38f), Status::input_rejected));
  EXPECT_TRUE(std::isfinite(s.u()));
  EXPECT_LE(std::fabs(s.u()), d.coeffs.imp.u_limit_v);
  bool clamped = false;
  for (int k = 0; k < 50; ++k) {
    clamped = rkse::has(s.step(k, -1e30f, 1e30f), Status::output_clamped) || clamped;
    ASSERT_TRUE(std::isfinite(s.u()));
    ASSERT_LE(std::fabs(s.u()), 10.0f);  // u_c is limited so that u_c + u_d stays within 10 V
  }
  EXPECT_TRUE(clamped);
  // Inconsistent periods are refused.
  auto bad = d.coeffs;
  bad.estimator_ratio = 2;  // estimator designed for T = T_s
  rkse::Servo<double> sb(bad);
  EXPECT_FALSE(sb.valid());
  EXPECT_EQ(sb.step(0, 0.0, 0.0), Status::invalid_config);
  EXPECT_EQ(sb.u(), 0.0);
}

}  // namespace

namespace {
TEST(Servo, EncoderOffsetOfWholeCellsChangesNothing) {
  // The encoder counts y + phi and the servo is told phi: with phi a whole number of cells the
  // counts are those of y shifted by phi / Delta, so every output must equal the unshifted loop's.
  for (double phi : {30.0, -70.0}) {
    auto d0 = make(design::Experiment::a, 10, 1, 60);
    design::ServoSpec s1 = d0.spec;
    s1.encoder_offset_um = phi;
    const auto d1 = design::design_servo(s1);
    rkse::Servo<double> a(d0.coeffs), b(d1.coeffs);
    Plant pa, pb;
    pa.y_um = pb.y_um = 3;
    for (int k = 0; k < 4000; ++k) {
      const double yr = 50 * std::sin(kW0 * k * kTs);
      a.step(rkse::quantize_count(pa.y_um, 10.0), 0.0, yr);
      b.step(rkse::quantize_count(pb.y_um + phi, 10.0), 0.0, yr);
      ASSERT_NEAR(a.u(), b.u(), 1e-9 * (1 + std::fabs(a.u()))) << phi << " " << k;
      pa.advance(a.u());
      pb.advance(b.u());
    }
    EXPECT_NEAR(pa.y_um, pb.y_um, 1e-6);
  }
}
}  // namespace
