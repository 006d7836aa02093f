// Cost of one estimator step (issue 6): BM_Step/<estimator>/<float|double> for every registry row
// on the benchmarks' surface (registry_steps.hpp: its defaults, the input's noise), one step per
// iteration, so the reported time is ns per step. Input: a 100 um, 19.5 Hz sinusoid quantised to
// Delta = 10 um and a_m with N(0, 0.5^2) m/s^2 noise per sample, precomputed (4096 samples,
// exactly 4 periods, so the index wraps without a jump). The particle filter (not real-time) at
// a few particle counts: BM_Step/pf/double/<N>.
// Banks (estimator_bank.hpp): BM_Bank/<sse|rkse|kkf>/<N>/<float|double>, one sample for N lanes
// per iteration (bandwidths 5-500 Hz, or assumed noise 0.05-5 m/s^2 for kkf); items are
// estimator-steps, N per sample, so 1/items_per_second is the time per estimator-step. The banks
// run the widest copy of their loop the CPU has; BM_BankKernel/rkse/<N>/double/<copy> runs each
// copy (portable = 16-byte vectors, SSE2 on x86-64; avx2; avx512) where the CPU has it.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "registry_steps.hpp"
#include "rkse/constants.hpp"
#include "rkse/estimators/particle_filter.hpp"
#include "rkse/common/random.hpp"
#include "rkse/design/baselines.hpp"
#include "rkse/design/bias.hpp"
#include "rkse/design/crossing.hpp"
#include "rkse/design/guard.hpp"
#include "rkse/design/kinematic.hpp"
#include "rkse/diff_estimator.hpp"
#include "rkse/estimator_bank.hpp"
#include "rkse/kalman_estimator.hpp"
#include "rkse/kinematic_estimator.hpp"
#include "rkse/pll_estimator.hpp"
#include "rkse/sensor_guard.hpp"

namespace {

namespace design = rkse::design;
constexpr std::size_t kSamples = 4096;
constexpr double kStep = 50e-6, kDelta = 10, kSigma = rkse::bench::kInputSigma;

struct Input {
  std::vector<rkse::Count> count;
  std::vector<double> a_m;
  std::vector<double> edge_age;  // t_k - the last crossing (older than h without one; -1 before the first)
};

const Input& input() {
  static const Input in = [] {
    Input r;
    rkse::common::NormalGenerator noise(2024);
    const double w = rkse::kTwoPi * 4 / (kSamples * kStep), amp_m = 100e-6;
    double last_edge = -1;
    for (std::size_t k = 0; k < kSamples; ++k) {
      const double t = static_cast<double>(k) * kStep;
      r.count.push_back(rkse::quantize_count(1e6 * amp_m * std::sin(w * t), kDelta));
      r.a_m.push_back(-amp_m * w * w * std::sin(w * t) + kSigma * noise.next());
      if (k > 0 && r.count[k] != r.count[k - 1]) {  // the crossing next to the new level, by bisection
        const double b = (static_cast<double>(r.count[k]) + (r.count[k] > r.count[k - 1] ? -0.5 : 0.5)) * kDelta;
        auto y = [&](double x) { return 1e6 * amp_m * std::sin(w * x) - b; };
        double lo = t - kStep, hi = t;
        for (int j = 0; j < 50; ++j) {
          const double mid = 0.5 * (lo + hi);
          (y(mid) * y(hi) > 0 ? hi : lo) = mid;
        }
        last_edge = hi;
      }
      r.edge_age.push_back(last_edge < 0 ? -1.0 : t - last_edge);
    }
    return r;
  }();
  return in;
}

template <class S>
struct Arrays {
  std::vector<rkse::Count> count;
  std::vector<S> a_m, edge_age;
  Arrays() : count(input().count) {
    for (double a : input().a_m) a_m.push_back(static_cast<S>(a));
    for (double a : input().edge_age) edge_age.push_back(static_cast<S>(a));
  }
};

// Edge: step_edge with the edge age of each sample (rkse_edge, rkse_ct_edge).
template <class S, class E, bool Edge = false>
void run(benchmark::State& state, E& e) {
  static const Arrays<S> in;
  e.init(in.count[0], in.a_m[0]);
  std::size_t k = 1;
  for (auto _ : state) {
    const std::size_t i = k++ & (kSamples - 1);
    rkse::Status st;
    if constexpr (Edge) st = e.step_edge(in.count[i], in.a_m[i], in.edge_age[i]);
    else st = e.step(in.count[i], in.a_m[i]);
    benchmark::DoNotOptimize(st);
    const double y = e.y_um();
    const S v = e.v_mps();
    benchmark::DoNotOptimize(y);
    benchmark::DoNotOptimize(v);
  }
  state.SetItemsProcessed(state.iterations());
}

// sse / rkse: the paper's discrete form (as measured before the current form existed);
// sse_current / rkse_current: the current form, rkse's default.
rkse::EstimatorCoeffs<double> kinematic_coeffs(double bandwidth_hz = 30, rkse::DiscreteForm form = rkse::DiscreteForm::paper) {
  design::KinematicSpec s;
  s.form = form;
  s.bandwidth_hz = bandwidth_hz;
  s.resolution_um = kDelta;
  s.step_s = kStep;
  return design::design_kinematic(s).coeffs;
}

design::KalmanDesign kalman(bool bias, rkse::KalmanGainMode mode, double sigma = kSigma) {
  design::KalmanSpec s;
  s.accel_noise_psd_m2ps3 = design::accel_psd_from_sample_std(sigma, kStep);
  s.bias_state = bias;
  s.mode = mode;
  s.resolution_um = kDelta;
  s.step_s = kStep;
  return design::design_kalman(s);
}

template <class S>
auto coeffs(const rkse::EstimatorCoeffs<double>& c) {
  if constexpr (std::is_same<S, float>::value) return design::to_float(c);
  else return c;
}
template <class S>
auto coeffs(const rkse::KalmanCoeffs<double>& c) {
  if constexpr (std::is_same<S, float>::value) return design::to_float(c);
  else return c;
}
// RKSE behind the sensor guard designed for it (every check on; the consistency interval of the
// counts, the dropout run); Tracker: plus the 250 Hz encoder-only acceleration tracker and the
// bias estimate.
template <class S, bool Tracker>
void BM_RkseGuarded(benchmark::State& state) {
  design::GuardSpec g;
  g.accel_noise_mps2 = 0.38;
  if (Tracker) {
    g.tracker_hz = 250;
    g.bias_tau_s = 0.1;
  }
  const rkse::GuardConfig<double> gd = design::design_guard(g, kinematic_coeffs()).config;
  rkse::GuardConfig<S> gs;
  rkse::copy_guard_fields<rkse::GuardConfig<S>, rkse::GuardConfig<double>, S>(gs, gd);
  using KE = rkse::KinematicEstimator<S>;
  rkse::SensorGuard<KE, S> e(KE(coeffs<S>(kinematic_coeffs()), rkse::ResetMode::reset), gs);
  run<S>(state, e);
}
// N lanes, one sample per iteration; lane i at bandwidth 5 * 100^(i / (N - 1)) Hz (kkf: assumed
// noise 0.05 * 100^(i / (N - 1)) m/s^2). The bank is on the heap (it is large at N = 256).
template <class S, std::size_t N, class Bank, class Add>
void run_bank(benchmark::State& state, Add&& add, const rkse::BankKernel* kernel = nullptr) {
  static const Arrays<S> in;
  auto bank = std::make_unique<Bank>();
  if (kernel && !bank->use_kernel(*kernel)) {
    state.SkipWithError("this CPU does not run that copy of the loop");
    return;
  }
  for (std::size_t i = 0; i < N; ++i) add(*bank, std::pow(100.0, static_cast<double>(i) / (N - 1)));
  bank->init(in.count[0], in.a_m[0]);
  std::size_t k = 1;
  for (auto _ : state) {
    const std::size_t i = k++ & (kSamples - 1);
    const rkse::BankStatus st = bank->step(in.count[i], in.a_m[i]);
    benchmark::DoNotOptimize(st);
    const double y = bank->y_um(N / 2);
    benchmark::DoNotOptimize(y);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * N));
}
template <class S, std::size_t N, rkse::ResetMode M>
void BM_KinematicBankKernel(benchmark::State& state, const rkse::BankKernel* kernel) {
  run_bank<S, N, rkse::KinematicBank<S, N>>(
      state, [](rkse::KinematicBank<S, N>& b, double x) { b.add(coeffs<S>(kinematic_coeffs(5 * x)), M); }, kernel);
}
template <class S, std::size_t N, rkse::ResetMode M>
void BM_KinematicBank(benchmark::State& state) {
  BM_KinematicBankKernel<S, N, M>(state, nullptr);
}
template <class S, std::size_t N>
void BM_KalmanBank(benchmark::State& state) {
  run_bank<S, N, rkse::KalmanBank<S, N>>(state, [](rkse::KalmanBank<S, N>& b, double x) {
    b.add(coeffs<S>(kalman(false, rkse::KalmanGainMode::steady_state, 0.05 * x).coeffs));
  });
}
template <std::size_t N>
void register_banks() {
  using rkse::ResetMode;
  const std::string n = "/" + std::to_string(N);
  benchmark::RegisterBenchmark(("BM_Bank/sse" + n + "/float").c_str(), BM_KinematicBank<float, N, ResetMode::none>);
  benchmark::RegisterBenchmark(("BM_Bank/sse" + n + "/double").c_str(), BM_KinematicBank<double, N, ResetMode::none>);
  benchmark::RegisterBenchmark(("BM_Bank/rkse" + n + "/float").c_str(), BM_KinematicBank<float, N, ResetMode::reset>);
  benchmark::RegisterBenchmark(("BM_Bank/rkse" + n + "/double").c_str(), BM_KinematicBank<double, N, ResetMode::reset>);
  benchmark::RegisterBenchmark(("BM_Bank/kkf" + n + "/float").c_str(), BM_KalmanBank<float, N>);
  benchmark::RegisterBenchmark(("BM_Bank/kkf" + n + "/double").c_str(), BM_KalmanBank<double, N>);
}
template <std::size_t N>
void register_bank_kernels() {
  static const rkse::BankKernel kernels[] = {rkse::BankKernel::portable, rkse::BankKernel::avx2, rkse::BankKernel::avx512};
  static const char* const names[] = {"portable", "avx2", "avx512"};
  for (int k = 0; k < 3; ++k)
    benchmark::RegisterBenchmark(("BM_BankKernel/rkse/" + std::to_string(N) + "/double/" + names[k]).c_str(),
                                 [k](benchmark::State& st) { BM_KinematicBankKernel<double, N, rkse::ResetMode::reset>(st, &kernels[k]); });
}

// BM_Step/<name>/<float|double> for every registry row on the benchmarks' surface
// (registry_steps.hpp: designed from its defaults; the edge rows step with the edge ages).
template <class S>
void register_steps() {
  for (const rkse::estimators::Kind& k : rkse::estimators::kinds()) {
    if (!k.on(rkse::estimators::kBench)) continue;
    const std::string name = std::string("BM_Step/") + k.name + (std::is_same<S, float>::value ? "/float" : "/double");
    benchmark::RegisterBenchmark(name.c_str(), [&k](benchmark::State& state) {
      rkse::bench::with_core<S>(k, kStep, [&](auto& e) {
        using E = std::decay_t<decltype(e)>;
        if constexpr (rkse::bench::HasEdge<E>::value)
          if (k.edge) return run<S, E, true>(state, e);
        run<S>(state, e);
      });
    });
  }
}

// The particle filter (not real-time) at a few particle counts: BM_Step/pf/double/<N>, the
// registry's pf with the input's noise.
void BM_Pf(benchmark::State& state) {
  const rkse::estimators::Kind& k = rkse::estimators::kind("pf");
  rkse::estimators::Settings s = rkse::bench::bench_settings(k, kStep);
  s.particles = state.range(0);
  rkse::estimators::Scales sc;
  sc.step_s = kStep;
  auto any = rkse::estimators::make(k, s, sc);
  run<double>(state, std::get<rkse::estimators::ParticleFilter<double>>(any.variant()));
}

[[maybe_unused]] const int registered = [] {
  register_steps<float>();
  register_steps<double>();
  benchmark::RegisterBenchmark("BM_Step/rkse_guarded/float", BM_RkseGuarded<float, false>);
  benchmark::RegisterBenchmark("BM_Step/rkse_guarded/double", BM_RkseGuarded<double, false>);
  benchmark::RegisterBenchmark("BM_Step/rkse_guarded_tracker/float", BM_RkseGuarded<float, true>);
  benchmark::RegisterBenchmark("BM_Step/rkse_guarded_tracker/double", BM_RkseGuarded<double, true>);
  benchmark::RegisterBenchmark("BM_Step/pf/double", BM_Pf)->Arg(100)->Arg(1000)->Arg(10000);  // .../<N>
  register_banks<8>();
  register_banks<64>();
  register_banks<256>();
  register_bank_kernels<64>();
  register_bank_kernels<256>();
  return 0;
}();

}  // namespace
