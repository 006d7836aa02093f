// The C API (include/rkse/rkse.h), used from C99 (capi_c_side.c), against the C++ core on the same
// inputs: every output and status bit for bit, float and double, for SSE, RKSE, both DOBs, the IMP
// controller and the composed servo of Exp A and B; coefficients taken from headers written by
// rkse::io::emit_c_header must equal the design's bits; unconfigured objects refuse; counters unwrap.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <sstream>
#include <vector>

#include "capi_c_side.h"
#include "fields.hpp"
#include "rkse/design/guard.hpp"
#include "rkse/io/emit_c.hpp"
#include "rkse/sensor_guard.hpp"
#include "rkse/servo.hpp"
#include "spec.hpp"

namespace {

using rkse::Count;
namespace design = rkse::design;
constexpr double kPi = 3.14159265358979323846;

using rkse::capi_test::bits_of;
#define EXPECT_BITEQ(a, b) EXPECT_EQ(bits_of(a), bits_of(b)) << #a " = " << (a) << ", " #b " = " << (b)

// ---- coefficients from the emitted headers equal the design's bits -------------------------
using rkse::capi_test::expect_same_fields;
template <class CS, class S>
void expect_same(const CS& c, const rkse::ServoCoeffs<S>& r) {
  // Every field of the parts' field lists (rkse/estimator_fields.h, rkse/control_fields.h).
  EXPECT_EQ(c.dob, static_cast<unsigned>(r.dob));
  expect_same_fields(c.accel_dob, r.accel_dob);
  expect_same_fields(c.position_dob, r.position_dob);
  expect_same_fields(c.estimator, r.estimator);
  EXPECT_EQ(c.reset_mode, static_cast<unsigned>(r.reset_mode));
  EXPECT_EQ(c.estimator_input, static_cast<unsigned>(r.estimator_input));
  expect_same_fields(c.imp, r.imp);
  EXPECT_BITEQ(c.step_s, r.step_s);
  EXPECT_EQ(c.estimator_ratio, r.estimator_ratio);
  EXPECT_BITEQ(c.encoder_offset_um, r.encoder_offset_um);
}

const design::ServoDesign& da() {
  static const design::ServoDesign d = rkse::capi_test::design_a();
  return d;
}
const design::ServoDesign& db() {
  static const design::ServoDesign d = rkse::capi_test::design_b();
  return d;
}
rkse::ServoCoeffs<double> coeffs(const design::ServoDesign& d, double) { return d.coeffs; }
rkse::ServoCoeffs<float> coeffs(const design::ServoDesign& d, float) { return design::to_float(d.coeffs); }

TEST(EmittedHeader, DoubleAndFloatRoundTripToTheDesignsBits) {
  expect_same(*ctest_coeffs_a_d(), da().coeffs);
  expect_same(*ctest_coeffs_b_d(), db().coeffs);
  expect_same(*ctest_coeffs_a_f(), design::to_float(da().coeffs));
  expect_same(*ctest_coeffs_b_f(), design::to_float(db().coeffs));
  EXPECT_EQ(ctest_coeffs_a_d()->estimator_ratio, 4);  // the multi-rate path is exercised below
}

TEST(EmittedHeader, StageFileGivesTheCoefficientsOfItsServoSpec) {
  // rkse design --emit-c --stage on tests/capi/stage_{a,b}.toml (no paper value in either)
  // against design_servo of the same ServoSpecs written out in spec.hpp.
  const design::ServoDesign a = design::design_servo(rkse::capi_test::stage_a_spec());
  const design::ServoDesign b = design::design_servo(rkse::capi_test::stage_b_spec());
  expect_same(*ctest_coeffs_stage_a_d(), a.coeffs);
  expect_same(*ctest_coeffs_stage_a_f(), design::to_float(a.coeffs));
  expect_same(*ctest_coeffs_stage_b_d(), b.coeffs);
  expect_same(*ctest_coeffs_stage_b_f(), design::to_float(b.coeffs));
  // The settings reached the coefficients (not the paper's): a few read back directly.
  EXPECT_EQ(ctest_coeffs_stage_a_d()->estimator_ratio, 3);
  EXPECT_EQ(ctest_coeffs_stage_a_d()->accel_dob.mass_kg, 0.85);
  EXPECT_EQ(ctest_coeffs_stage_a_d()->estimator.delta_um, 0.5);
  EXPECT_EQ(ctest_coeffs_stage_a_d()->encoder_offset_um, -2.25);
  EXPECT_EQ(ctest_coeffs_stage_a_d()->imp.u_limit_v, 7.5);
  EXPECT_EQ(ctest_coeffs_stage_a_d()->estimator.form, RKSE_FORM_PAPER);
  EXPECT_EQ(ctest_coeffs_stage_b_d()->dob, RKSE_DOB_POSITION);
  EXPECT_EQ(ctest_coeffs_stage_b_d()->position_dob.delta_um, 2.0);
  // The documented example (scenarios/stage_example.toml, docs/target.md) compiles as C and is
  // the stage it describes.
  EXPECT_EQ(ctest_coeffs_stage_example_d()->step_s, 1e-4);
  EXPECT_EQ(ctest_coeffs_stage_example_d()->estimator_ratio, 2);
  EXPECT_EQ(ctest_coeffs_stage_example_d()->estimator.delta_um, 1.0);
  EXPECT_EQ(ctest_coeffs_stage_example_f()->accel_dob.kf_n_per_v, 20.0f);
}

TEST(EmittedHeader, StageFileWithTheGuardOfItsEstimator) {
  // --stage with --guard: the guard designed for the stage's estimator (Delta 0.5 um, h = T_s/3),
  // against design_guard of the written-out specs, double and float, field by field.
  const design::ServoDesign a = design::design_servo(rkse::capi_test::stage_a_spec());
  const rkse::GuardConfig<double> d = design::design_guard(rkse::capi_test::stage_a_guard_spec(), a.coeffs.estimator).config;
  const rkse::GuardConfig<float> f = design::to_float(d);
  const rkse_d_guard_config& ed = *ctest_guard_stage_a_d();
  const rkse_f_guard_config& ef = *ctest_guard_stage_a_f();
#define RKSE_EXPECT_FIELD(name, def, doc) \
  EXPECT_BITEQ(ed.name, d.name) << #name; \
  EXPECT_BITEQ(ef.name, f.name) << #name;
#define RKSE_EXPECT_INTEGER(name, def, doc) \
  EXPECT_EQ(ed.name, d.name) << #name;      \
  EXPECT_EQ(ef.name, f.name) << #name;
  RKSE_GUARD_CONFIG_FIELDS(RKSE_EXPECT_FIELD, RKSE_EXPECT_INTEGER)
#undef RKSE_EXPECT_FIELD
#undef RKSE_EXPECT_INTEGER
  EXPECT_EQ(ed.encoder_check, 1);
  EXPECT_GT(ed.tracker_alpha, 0.0);  // the tracker's default, as rkse replay's
  EXPECT_EQ(ed.edge_allowance_um, 0.125);  // Delta/4 of the stage's 0.5 um encoder
}

TEST(EmittedHeader, RejectsBadNamesAndKeepsIntegersAsFloatingLiterals) {
  std::ostringstream out;
  EXPECT_THROW(rkse::io::emit_c_header(da(), true, out, "9bad"), std::invalid_argument);
  EXPECT_THROW(rkse::io::emit_c_header(da(), true, out, "x", "a */ b"), std::invalid_argument);
  std::ostringstream f, d;
  rkse::io::emit_c_header(da(), true, f, "n");
  rkse::io::emit_c_header(da(), false, d, "n");
  EXPECT_NE(f.str().find("1000000.0f, /* ky */"), std::string::npos);  // "1000000f" would not be C
  EXPECT_NE(d.str().find("1000000.0, /* ky */"), std::string::npos);
  EXPECT_NE(f.str().find("static const rkse_f_servo_coeffs n_servo"), std::string::npos);
}

TEST(CApi, ObjectSizesAgreeBetweenCAndCxx) {
  EXPECT_EQ(ctest_sizeof_f_servo(), sizeof(rkse_f_servo));
  EXPECT_EQ(ctest_sizeof_d_servo(), sizeof(rkse_d_servo));
  EXPECT_EQ(ctest_sizeof_f_servo_coeffs(), sizeof(rkse_f_servo_coeffs));
}

// ---- inputs: a moving stage with quantised counts, a few bad samples -------------------------
struct Inputs {
  std::vector<Count> count;
  std::vector<double> a, r, y, v, u;
};
Inputs make_inputs(int n, double step_s, double delta_um) {
  Inputs in;
  std::uint64_t s = 12345;
  auto noise = [&s] {  // SplitMix64 -> [-0.5, 0.5)
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53 - 0.5;
  };
  const double w = 2 * kPi * 7, amp_um = 400;
  for (int k = 0; k < n; ++k) {
    const double t = k * step_s;
    const double y_um = amp_um * std::sin(w * t) + 2e4 * t + 1e7;  // far from the origin
    Count c = rkse::quantize_count(y_um, delta_um);
    if (k == 300) c += 5;  // a multi-level jump
    in.count.push_back(c);
    in.a.push_back(-amp_um * 1e-6 * w * w * std::sin(w * t) + 0.05 * noise());
    in.r.push_back(100 * std::sin(2 * kPi * 10 * t) + 1e7);
    in.y.push_back(30 * std::sin(w * t) + 2 * noise());
    in.v.push_back(1e-3 * std::cos(w * t));
    in.u.push_back(k > 600 && k < 700 ? 40.0 : 2 * std::sin(w * t));  // a stretch that saturates the IMP
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  in.a[100] = nan;
  in.r[200] = nan;
  in.u[150] = nan;
  in.y[250] = std::numeric_limits<double>::infinity();
  return in;
}
template <class S>
std::vector<S> as(const std::vector<double>& x) {
  return std::vector<S>(x.begin(), x.end());
}

template <class S>
struct Api;
template <>
struct Api<float> {
  static constexpr auto estimator = ctest_run_estimator_f;
  static constexpr auto guard = ctest_run_guard_f;
  using GuardConfig = rkse_f_guard_config;
  static constexpr auto accel_dob = ctest_run_accel_dob_f;
  static constexpr auto position_dob = ctest_run_position_dob_f;
  static constexpr auto imp = ctest_run_imp_f;
  static constexpr auto servo = ctest_run_servo_f;
  static const rkse_f_servo_coeffs* a() { return ctest_coeffs_a_f(); }
  static const rkse_f_servo_coeffs* b() { return ctest_coeffs_b_f(); }
  static const rkse_f_guard_config* guard_a() { return ctest_guard_a_f(); }
};
template <>
struct Api<double> {
  static constexpr auto estimator = ctest_run_estimator_d;
  static constexpr auto guard = ctest_run_guard_d;
  using GuardConfig = rkse_d_guard_config;
  static constexpr auto accel_dob = ctest_run_accel_dob_d;
  static constexpr auto position_dob = ctest_run_position_dob_d;
  static constexpr auto imp = ctest_run_imp_d;
  static constexpr auto servo = ctest_run_servo_d;
  static const rkse_d_servo_coeffs* a() { return ctest_coeffs_a_d(); }
  static const rkse_d_servo_coeffs* b() { return ctest_coeffs_b_d(); }
  static const rkse_d_guard_config* guard_a() { return ctest_guard_a_d(); }
};

template <class S>
class CApiVsCore : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(CApiVsCore, Scalars);

constexpr int kN = 2000;

TYPED_TEST(CApiVsCore, EstimatorSseAndRkseBitForBit) {
  using S = TypeParam;
  const rkse::ServoCoeffs<S> sc = coeffs(da(), S{});
  const Inputs in = make_inputs(kN, static_cast<double>(sc.estimator.step_s), static_cast<double>(sc.estimator.delta_um));
  const std::vector<S> u = as<S>(in.a);
  for (std::uint8_t mode : {std::uint8_t{RKSE_RESET_NONE}, std::uint8_t{RKSE_RESET}}) {
    std::vector<S> y_off(kN), v(kN);
    std::vector<double> y_um(kN);
    std::vector<std::uint32_t> st(kN);
    Api<S>::estimator(&Api<S>::a()->estimator, mode, kN, in.count.data(), u.data(), y_off.data(), v.data(), y_um.data(),
                      st.data());
    rkse::KinematicEstimator<S> ref(sc.estimator, static_cast<rkse::ResetMode>(mode));
    int resets = 0;
    for (int k = 0; k < kN; ++k) {
      const std::uint32_t rs = rkse::bits(ref.step(in.count[k], u[k]));
      ASSERT_EQ(st[k], rs) << "k = " << k;
      EXPECT_BITEQ(y_off[k], ref.y_offset_um());
      EXPECT_BITEQ(v[k], ref.v_mps());
      EXPECT_BITEQ(y_um[k], ref.y_um());
      ASSERT_TRUE(std::isfinite(y_off[k]) && std::isfinite(v[k]));
      resets += (rs & RKSE_STATUS_TRANSITION_RESET) != 0;
    }
    EXPECT_EQ(st[0], RKSE_STATUS_NOT_INITIALIZED);
    EXPECT_NE(st[100] & RKSE_STATUS_INPUT_REJECTED, 0u);
    if (mode == RKSE_RESET) {
      EXPECT_GT(resets, 100);
      EXPECT_NE(st[300] & RKSE_STATUS_MULTI_LEVEL_JUMP, 0u);
    }
  }
}

// The guarded RKSE through the C API against SensorGuard in C++, on samples with a glitch, an
// accelerometer dropout and a NaN: same bits, and the fault flags reach the C caller.
TYPED_TEST(CApiVsCore, GuardBitForBitWithItsFaultFlags) {
  using S = TypeParam;
  const rkse::ServoCoeffs<S> sc = coeffs(da(), S{});
  Inputs in = make_inputs(kN, static_cast<double>(sc.estimator.step_s), static_cast<double>(sc.estimator.delta_um));
  in.count[900] += 7;                                        // one-sample glitch
  for (int k = 1200; k < 1300; ++k) in.a[k] = in.a[1200];    // dropout (stuck value)
  const std::vector<S> a = as<S>(in.a);
  // The guard emitted in the header (what firmware uses) against the design, converted to S, field
  // by field; then the C API with the emitted one against the C++ core with the design's.
  rkse::GuardConfig<S> cfg;
  rkse::copy_guard_fields<rkse::GuardConfig<S>, rkse::GuardConfig<double>, S>(cfg, rkse::capi_test::guard_a().config);
  const typename Api<S>::GuardConfig& g = *Api<S>::guard_a();
#define RKSE_EXPECT_FIELD(name, def, doc) EXPECT_BITEQ(g.name, cfg.name) << #name;
#define RKSE_EXPECT_INTEGER(name, def, doc) EXPECT_EQ(g.name, cfg.name) << #name;
  RKSE_GUARD_CONFIG_FIELDS(RKSE_EXPECT_FIELD, RKSE_EXPECT_INTEGER)
#undef RKSE_EXPECT_FIELD
#undef RKSE_EXPECT_INTEGER
  std::vector<double> y_um(kN);
  std::vector<S> a_enc(kN);
  std::vector<std::uint32_t> st(kN);
  Api<S>::guard(&Api<S>::a()->estimator, &g, kN, in.count.data(), a.data(), y_um.data(), a_enc.data(), st.data());
  rkse::SensorGuard<rkse::KinematicEstimator<S>, S> ref(rkse::KinematicEstimator<S>(sc.estimator, rkse::ResetMode::reset), cfg);
  std::uint32_t all = 0;
  for (int k = 0; k < kN; ++k) {
    const std::uint32_t rs = rkse::bits(ref.step(in.count[k], a[k]));
    ASSERT_EQ(st[k], rs) << "k = " << k;
    EXPECT_BITEQ(y_um[k], ref.y_um());
    EXPECT_BITEQ(a_enc[k], ref.encoder_accel_mps2());
    all |= rs;
  }
  EXPECT_EQ(st[0], RKSE_STATUS_NOT_INITIALIZED);
  EXPECT_NE(st[900] & RKSE_STATUS_ENCODER_GLITCH, 0u);
  EXPECT_NE(st[1250] & RKSE_STATUS_ACCEL_STUCK, 0u);
  // The counts are clean but for the two one-sample jumps (k = 300: +5, k = 900: +7).
  for (int k = 0; k < kN; ++k) {
    if (k == 300 || k == 900) continue;
    EXPECT_EQ(st[k] & (RKSE_STATUS_ENCODER_GLITCH | RKSE_STATUS_ENCODER_REANCHORED | RKSE_STATUS_ENCODER_STUCK), 0u) << k;
  }
  EXPECT_NE(st[100] & RKSE_STATUS_INPUT_REJECTED, 0u);
  EXPECT_EQ(all & RKSE_STATUS_INVALID_CONFIG, 0u);
}

TYPED_TEST(CApiVsCore, AccelDobBitForBit) {
  using S = TypeParam;
  const rkse::ServoCoeffs<S> sc = coeffs(da(), S{});
  const Inputs in = make_inputs(kN, 2e-4, 10);
  const std::vector<S> a = as<S>(in.a), u = as<S>(in.u);
  std::vector<S> u_d(kN);
  std::vector<std::uint32_t> st(kN);
  Api<S>::accel_dob(&Api<S>::a()->accel_dob, kN, a.data(), u.data(), u_d.data(), st.data());
  rkse::AccelDob<S> ref(sc.accel_dob);
  for (int k = 0; k < kN; ++k) {
    ASSERT_EQ(st[k], rkse::bits(ref.step(a[k], u[k]))) << k;
    EXPECT_BITEQ(u_d[k], ref.u_d());
    ASSERT_TRUE(std::isfinite(u_d[k]));
  }
  EXPECT_EQ(st[100], RKSE_STATUS_INPUT_REJECTED);
  EXPECT_NE(u_d[kN - 1], S(0));
}

TYPED_TEST(CApiVsCore, PositionDobBitForBit) {
  using S = TypeParam;
  const rkse::ServoCoeffs<S> sc = coeffs(db(), S{});
  const Inputs in = make_inputs(kN, 2e-4, static_cast<double>(sc.position_dob.delta_um));
  const std::vector<S> u = as<S>(in.u);
  std::vector<S> d(kN);
  std::vector<std::uint32_t> st(kN);
  Api<S>::position_dob(&Api<S>::b()->position_dob, kN, in.count.data(), u.data(), d.data(), st.data());
  rkse::PositionDob<S> ref(sc.position_dob);
  for (int k = 0; k < kN; ++k) {
    ASSERT_EQ(st[k], rkse::bits(ref.step(in.count[k], u[k]))) << k;
    EXPECT_BITEQ(d[k], ref.d_hat());
    ASSERT_TRUE(std::isfinite(d[k]));
  }
  EXPECT_NE(st[150] & RKSE_STATUS_INPUT_REJECTED, 0u);
}

TYPED_TEST(CApiVsCore, ImpBitForBit) {
  using S = TypeParam;
  const rkse::ServoCoeffs<S> sc = coeffs(da(), S{});
  const Inputs in = make_inputs(kN, 2e-4, 10);
  std::vector<double> r(kN, 0.0);
  const std::vector<S> y = as<S>(in.y), v = as<S>(in.v), rr = as<S>(r), uo = as<S>(in.u);
  std::vector<S> u_c(kN);
  std::vector<std::uint32_t> st(kN);
  Api<S>::imp(&Api<S>::a()->imp, kN, y.data(), v.data(), rr.data(), uo.data(), u_c.data(), st.data());
  rkse::ImpController<S> ref(sc.imp);
  int clamped = 0;
  for (int k = 0; k < kN; ++k) {
    ASSERT_EQ(st[k], rkse::bits(ref.step(y[k], v[k], rr[k], uo[k]))) << k;
    EXPECT_BITEQ(u_c[k], ref.u_c());
    ASSERT_TRUE(std::isfinite(u_c[k]));
    clamped += (st[k] & RKSE_STATUS_OUTPUT_CLAMPED) != 0;
  }
  EXPECT_GT(clamped, 50);  // u_other = 40 V exceeds the 10 V limit
  EXPECT_NE(st[250] & RKSE_STATUS_INPUT_REJECTED, 0u);
}

template <class S, class C>
void servo_bit_for_bit(const design::ServoDesign& d, const C* cc) {
  const rkse::ServoCoeffs<S> sc = coeffs(d, S{});
  const Inputs in = make_inputs(kN, static_cast<double>(sc.estimator.step_s), static_cast<double>(sc.estimator.delta_um));
  const std::vector<S> a = as<S>(in.a), r = as<S>(in.r);
  std::vector<S> u(kN), u_d(kN);
  std::vector<double> y_um(kN);
  std::vector<std::uint32_t> st(kN);
  Api<S>::servo(cc, kN, in.count.data(), a.data(), r.data(), u.data(), u_d.data(), y_um.data(), st.data());
  rkse::Servo<S> ref(sc);
  ASSERT_TRUE(ref.valid());
  const int ratio = sc.estimator_ratio;
  int controller_ticks = 0;
  for (int k = 0; k < kN; ++k) {
    const bool tick = k % ratio == ratio - 1;
    const rkse::Status rs = tick ? ref.step(in.count[k], a[k], r[k]) : ref.estimator_step(in.count[k], a[k]);
    controller_ticks += tick;
    ASSERT_EQ(st[k], rkse::bits(rs)) << k;
    EXPECT_BITEQ(u[k], ref.u());
    EXPECT_BITEQ(u_d[k], ref.u_d());
    EXPECT_BITEQ(y_um[k], ref.y_hat_um());
    ASSERT_TRUE(std::isfinite(u[k]) && std::isfinite(y_um[k]));
    ASSERT_LE(std::fabs(static_cast<double>(u[k])), static_cast<double>(sc.imp.u_limit_v) * (1 + 1e-6));
  }
  EXPECT_EQ(controller_ticks, kN / ratio);
}

TYPED_TEST(CApiVsCore, ServoExpAMultiRateBitForBit) { servo_bit_for_bit<TypeParam>(da(), Api<TypeParam>::a()); }
TYPED_TEST(CApiVsCore, ServoExpBBitForBit) { servo_bit_for_bit<TypeParam>(db(), Api<TypeParam>::b()); }

TEST(CApi, UnconfiguredObjectsAndNullPointersRefuse) { EXPECT_EQ(ctest_unconfigured(), 0); }

TEST(CApi, ResetReturnsToTheFirstSample) {
  rkse_f_servo s;
  ASSERT_EQ(rkse_f_servo_configure(&s, ctest_coeffs_b_f()), RKSE_STATUS_OK);
  const std::uint32_t first = rkse_f_servo_step(&s, 1000, 0.0f, 5.0f);
  const float u1 = rkse_f_servo_u(&s);
  for (int k = 0; k < 50; ++k) rkse_f_servo_step(&s, 1000 + k, 0.0f, 5.0f);
  ASSERT_EQ(rkse_f_servo_reset(&s), RKSE_STATUS_OK);
  EXPECT_EQ(rkse_f_servo_step(&s, 1000, 0.0f, 5.0f), first);
  EXPECT_BITEQ(rkse_f_servo_u(&s), u1);
  EXPECT_EQ(first & RKSE_STATUS_NOT_INITIALIZED, RKSE_STATUS_NOT_INITIALIZED);

  rkse_d_estimator e;
  ASSERT_EQ(rkse_d_estimator_configure(&e, &ctest_coeffs_a_d()->estimator, RKSE_RESET), RKSE_STATUS_OK);
  EXPECT_EQ(rkse_d_estimator_init(&e, 42, 0.0, 1.0, 0.01), RKSE_STATUS_OK);
  rkse_d_estimate x;
  ASSERT_EQ(rkse_d_estimator_get(&e, &x), RKSE_STATUS_OK);
  EXPECT_EQ(x.count, 42);
  EXPECT_EQ(x.initialized, 1);
  EXPECT_DOUBLE_EQ(x.y_um, 42 * 10.0 + 1.0);
  ASSERT_EQ(rkse_d_estimator_reset(&e), RKSE_STATUS_OK);
  rkse_d_estimator_get(&e, &x);
  EXPECT_EQ(x.initialized, 0);
  EXPECT_EQ(rkse_d_estimator_step(&e, 7, 0.0), RKSE_STATUS_NOT_INITIALIZED);
  // Off-nominal period: recomputed Phi, as the core reports.
  EXPECT_NE(rkse_d_estimator_step_h(&e, 7, 0.0, 3e-5) & RKSE_STATUS_REDISCRETIZED, 0u);
  EXPECT_EQ(rkse_d_estimator_step_h(&e, 7, 0.0, -1.0), RKSE_STATUS_STEP_REJECTED);
}

TEST(CApi, InvalidCoefficientsAreRefused) {
  rkse_f_servo_coeffs c = *ctest_coeffs_a_f();
  c.imp.u_limit_v = -1;
  rkse_f_servo s;
  EXPECT_EQ(rkse_f_servo_configure(&s, &c), RKSE_STATUS_INVALID_CONFIG);
  EXPECT_EQ(rkse_f_servo_step(&s, 0, 0.0f, 0.0f), RKSE_STATUS_INVALID_CONFIG);
  EXPECT_EQ(rkse_f_servo_u(&s), 0.0f);
  c = *ctest_coeffs_a_f();
  c.dob = 9;  // not an enumerator
  EXPECT_EQ(rkse_f_servo_configure(&s, &c), RKSE_STATUS_INVALID_CONFIG);
  c = *ctest_coeffs_a_f();
  c.estimator.phi[0][1] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(rkse_f_servo_configure(&s, &c), RKSE_STATUS_INVALID_CONFIG);
  rkse_d_accel_dob d;
  rkse_d_accel_dob_coeffs dc = ctest_coeffs_a_d()->accel_dob;
  dc.gamma = 1;  // loop pole 1 - 50 outside the unit circle
  EXPECT_EQ(rkse_d_accel_dob_configure(&d, &dc), RKSE_STATUS_INVALID_CONFIG);
  EXPECT_EQ(rkse_d_accel_dob_step(&d, 0, 0), RKSE_STATUS_INVALID_CONFIG);
}

TEST(UnwrapCounter, RandomWalksInBothDirectionsWithStepsBelowHalfRange) {
  std::int64_t wraps16 = 0, wraps32 = 0;
  EXPECT_EQ(ctest_unwrap(&wraps16, &wraps32), 0);
  EXPECT_GT(wraps16, 10000);  // the walks cross the wrap point many times
  EXPECT_GT(wraps32, 10000);
}

TEST(UnwrapCounter, HandChecked) {
  EXPECT_EQ(rkse_unwrap_counter16(65534, 3), 65539);          // up across 2^16
  EXPECT_EQ(rkse_unwrap_counter16(65539, 65534), 65534);      // back down
  EXPECT_EQ(rkse_unwrap_counter16(-1, 65535), -1);            // counter at 0xFFFF is -1 near 0
  EXPECT_EQ(rkse_unwrap_counter16(-70000, 0), -65536);        // -70000 reads 61072: 0 is 4464 counts above
  EXPECT_EQ(rkse_unwrap_counter32(0xFFFFFFF0ll, 0x10u), 0x100000010ll);
  EXPECT_EQ(rkse_unwrap_counter32(-5, 0xFFFFFFFBu), -5);
  EXPECT_EQ(rkse_unwrap_counter32(1ll << 40, 0x7FFFFFFFu), (1ll << 40) + 0x7FFFFFFF);
}

}  // namespace
