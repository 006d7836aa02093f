// Properties every baseline real-time estimator must have: finite outputs and a status flag for
// non-finite or absurd inputs, no heap allocation in step, float agreeing with double, precision
// kept far from the origin (count + offset anchoring).
#include <gtest/gtest.h>

#include <type_traits>

#include <cmath>
#include <limits>

#include "alloc_guard.hpp"
#include "data.hpp"
#include "rkse/design/baselines.hpp"
#include "rkse/design/kinematic.hpp"
#include "rkse/diff_estimator.hpp"
#include "rkse/kalman_estimator.hpp"
#include "rkse/kinematic_estimator.hpp"
#include "rkse/pll_estimator.hpp"

namespace {

namespace design = rkse::design;
using rkse::Count;
using rkse::Status;

template <class S>
struct All {
  rkse::Kkf<S> kkf_ss, kkf_tv;
  rkse::KkfBias<S> kkfb_ss, kkfb_tv;
  rkse::PllEstimator<S> pll;
  rkse::DiffEstimator<S> diff;
  template <class F>
  void each(F&& f) {
    f(kkf_ss, true);
    f(kkf_tv, true);
    f(kkfb_ss, true);
    f(kkfb_tv, true);
    f(pll, false);  // encoder-only: a_m is ignored, not rejected
    f(diff, false);
  }
};

All<double> make_double() {
  design::KalmanSpec ks;
  ks.accel_noise_psd_m2ps3 = design::accel_psd_from_sample_std(0.5, ks.step_s);
  auto kss = design::design_kalman(ks);
  ks.mode = rkse::KalmanGainMode::time_varying;
  auto ktv = design::design_kalman(ks);
  ks.bias_state = true;
  auto kbtv = design::design_kalman(ks);
  ks.mode = rkse::KalmanGainMode::steady_state;
  auto kbss = design::design_kalman(ks);
  All<double> a;
  EXPECT_EQ(a.kkf_ss.configure(kss.coeffs), Status::ok);
  EXPECT_EQ(a.kkf_tv.configure(ktv.coeffs), Status::ok);
  EXPECT_EQ(a.kkfb_ss.configure(kbss.coeffs), Status::ok);
  EXPECT_EQ(a.kkfb_tv.configure(kbtv.coeffs), Status::ok);
  EXPECT_EQ(a.pll.configure(design::design_pll({40, 10, 50e-6, 1e6}).coeffs), Status::ok);
  EXPECT_EQ(a.diff.configure(design::design_diff({300, 10, 50e-6, 1e6}).coeffs), Status::ok);
  return a;
}

All<float> make_float(All<double>& d) {
  All<float> a;
  EXPECT_EQ(a.kkf_ss.configure(design::to_float(d.kkf_ss.coeffs())), Status::ok);
  EXPECT_EQ(a.kkf_tv.configure(design::to_float(d.kkf_tv.coeffs())), Status::ok);
  EXPECT_EQ(a.kkfb_ss.configure(design::to_float(d.kkfb_ss.coeffs())), Status::ok);
  EXPECT_EQ(a.kkfb_tv.configure(design::to_float(d.kkfb_tv.coeffs())), Status::ok);
  EXPECT_EQ(a.pll.configure(design::to_float(d.pll.coeffs())), Status::ok);
  EXPECT_EQ(a.diff.configure(design::to_float(d.diff.coeffs())), Status::ok);
  return a;
}

template <class S>
void non_finite_inputs(All<S>& all) {
  const S nan = std::numeric_limits<S>::quiet_NaN(), inf = std::numeric_limits<S>::infinity();
  all.each([&](auto& e, bool uses_a_m) {
    e.init(0, S(0));
    for (int k = 0; k < 50; ++k) e.step(k / 5, S(0.1));
    for (S bad : {nan, inf, -inf}) {
      const Status st = e.step(10, bad);
      if (uses_a_m) {
        EXPECT_TRUE(rkse::has(st, Status::input_rejected));
      }
      EXPECT_TRUE(std::isfinite(e.y_um()) && std::isfinite(e.v_mps()));
      EXPECT_EQ(e.step(10, S(0), bad), Status::step_rejected);
      EXPECT_EQ(e.step(10, S(0), S(-1e-3)), Status::step_rejected);
      EXPECT_TRUE(std::isfinite(e.y_um()) && std::isfinite(e.v_mps()));
    }
    // Absurd but finite: the largest a_m and a count jump across the whole int64 range.
    e.step(std::numeric_limits<Count>::max(), std::numeric_limits<S>::max());
    e.step(std::numeric_limits<Count>::min(), -std::numeric_limits<S>::max());
    e.step(0, std::numeric_limits<S>::max(), std::numeric_limits<S>::max());
    e.step(std::numeric_limits<Count>::max(), S(0), std::numeric_limits<S>::min());
    EXPECT_TRUE(std::isfinite(e.y_um()) && std::isfinite(e.v_mps()));
    // A state at the edge of the type (position and velocity at its largest): the prediction
    // overflows, the step falls back to the reading at rest and says so (not as a bad input).
    // The differentiator has no position state and a velocity that only decays: nothing overflows.
    if (!std::is_same<std::decay_t<decltype(e)>, rkse::DiffEstimator<S>>::value) {
      const S big = std::numeric_limits<S>::max();
      e.init(7, S(0), big, big / e.coeffs().ky);
      const Status fb = e.step(7, S(0));
      EXPECT_TRUE(rkse::has(fb, Status::state_fallback));
      EXPECT_FALSE(rkse::has(fb, Status::input_rejected));
      EXPECT_TRUE(std::isfinite(e.y_um()) && std::isfinite(e.v_mps()));
      EXPECT_EQ(e.v_mps(), S(0));
    }
    // Uninitialised: the first step initialises and says so.
    auto fresh = e;
    fresh.configure(e.coeffs());
    EXPECT_TRUE(rkse::has(fresh.step(3, S(0)), Status::not_initialized));
  });
}

TEST(Baselines, NeverNonFiniteOutputsAndFlagsBadInputsDouble) {
  auto d = make_double();
  non_finite_inputs(d);
}
TEST(Baselines, NeverNonFiniteOutputsAndFlagsBadInputsFloat) {
  auto d = make_double();
  auto f = make_float(d);
  non_finite_inputs(f);
}

TEST(Baselines, InvalidCoefficientsAreRefused) {
  rkse::KalmanCoeffs<double> kc;
  kc.r_um2 = 0;
  EXPECT_EQ(rkse::Kkf<double>().configure(kc), Status::invalid_config);
  rkse::Kkf<double> k(kc);
  EXPECT_EQ(k.step(1, 0.0), Status::invalid_config);
  rkse::PllCoeffs<double> pc;
  pc.kp_per_s = 1e5;  // k_p h = 5: unstable loop
  pc.ki_per_s2 = 1;
  EXPECT_EQ(rkse::PllEstimator<double>().configure(pc), Status::invalid_config);
  rkse::DiffCoeffs<double> dc;
  dc.cutoff_rad_s = 100;
  dc.alpha = 1;
  EXPECT_EQ(rkse::DiffEstimator<double>().configure(dc), Status::invalid_config);
}

TEST(Baselines, StepDoesNotAllocate) {
  auto d = make_double();
  auto f = make_float(d);
  const auto t = rkse::test::make_trajectory(200, 50e-6, 10, 0, 0.01, 1e-5, 30, 0.5, 2);
  auto check = [&](auto& all) {
    all.each([&](auto& e, bool) {
      using S = std::decay_t<decltype(e.v_mps())>;
      e.init(t.count[0], S(0));
      const long n = rkse::test::allocations_during([&] {
        for (std::size_t k = 1; k < t.size(); ++k) {
          e.step(t.count[k], static_cast<S>(t.a_m_mps2[k]));
          e.step(t.count[k], static_cast<S>(t.a_m_mps2[k]), S(60e-6));
        }
      });
      EXPECT_EQ(n, 0);
    });
  };
  check(d);
  check(f);
}

// Same data through float and double objects: the estimates agree to float precision of the
// offsets (the count part is exact in both).
TEST(Baselines, FloatAgreesWithDouble) {
  auto d = make_double();
  auto f = make_float(d);
  const auto t = rkse::test::make_trajectory(20000, 50e-6, 10, 1e9 + 3.3, 0.01, 2e-4, 5, 0.5, 8);
  double ye[6] = {0}, ve[6] = {0}, vmax = 0;
  for (double v : t.v_mps) vmax = std::max(vmax, std::fabs(v));
  d.each([&](auto& e, bool) { e.init(t.count[0], t.a_m_mps2[0]); });
  f.each([&](auto& e, bool) { e.init(t.count[0], static_cast<float>(t.a_m_mps2[0])); });
  double yd[6], vd[6];
  for (std::size_t k = 1; k < t.size(); ++k) {
    int i = 0;
    d.each([&](auto& e, bool) {
      e.step(t.count[k], t.a_m_mps2[k]);
      yd[i] = e.y_um();
      vd[i++] = e.v_mps();
    });
    i = 0;
    f.each([&](auto& e, bool) {
      e.step(t.count[k], static_cast<float>(t.a_m_mps2[k]));
      ye[i] = std::max(ye[i], std::fabs(e.y_um() - yd[i]));
      ve[i] = std::max(ve[i], std::fabs(static_cast<double>(e.v_mps()) - vd[i]));
      ++i;
    });
  }
  const char* names[6] = {"kkf_ss", "kkf_tv", "kkfb_ss", "kkfb_tv", "pll", "diff"};
  for (int i = 0; i < 6; ++i) {
    EXPECT_LT(ye[i], 0.05) << names[i];          // um, with y = 1e9 um from the origin
    EXPECT_LT(ve[i], 1e-3 * vmax + 1e-6) << names[i];
    RecordProperty(std::string("float_vs_double_y_um_") + names[i], std::to_string(ye[i]));
  }
}

// Offsets relative to the count: a stage 1e12 counts from the origin behaves exactly as at the
// origin (bit-identical offsets and velocities), in float.
TEST(Baselines, FarFromTheOriginIsLikeTheOrigin) {
  auto d = make_double();
  auto near = make_float(d);
  auto far = make_float(d);
  const auto t = rkse::test::make_trajectory(3000, 50e-6, 10, 0, 0.01, 1e-4, 20, 0.5, 4);
  const Count big = 1000000000000;
  near.each([&](auto& e, bool) { e.init(t.count[0], 0.0f); });
  far.each([&](auto& e, bool) { e.init(t.count[0] + big, 0.0f); });
  for (std::size_t k = 1; k < t.size(); ++k) {
    std::vector<float> a, b;
    const float u = static_cast<float>(t.a_m_mps2[k]);
    near.each([&](auto& e, bool) {
      e.step(t.count[k], u);
      a.push_back(e.y_offset_um());
      a.push_back(e.v_mps());
    });
    far.each([&](auto& e, bool) {
      e.step(t.count[k] + big, u);
      b.push_back(e.y_offset_um());
      b.push_back(e.v_mps());
    });
    ASSERT_EQ(a, b) << k;
  }
}

}  // namespace
