// Cost of one composed servo step (issue 5): BM_ServoStep/<double|float> is Exp A (acceleration
// DOB + RKSE + IMP), BM_ServoStep/expB/<double|float> is Exp B (position DOB + SSE + IMP); one
// step per iteration, so the reported time is ns per step. Input: the measurements of a closed
// Exp A loop (r = 100 um at 10 Hz, Delta = 10 um, exact sampled plant with a 3 N force), 4000
// samples = 8 reference periods, recorded once and replayed; the servo restarts at each wrap
// (1 in 4000 steps) so that the replay never presents a count jump.
#include <benchmark/benchmark.h>

#include <cmath>
#include <type_traits>
#include <vector>

#include "rkse/constants.hpp"
#include "rkse/design/control.hpp"
#include "rkse/servo.hpp"

namespace {

namespace design = rkse::design;
constexpr std::size_t kSamples = 4000;
constexpr double kTs = 2e-4, kDelta = 10;

design::ServoDesign make(design::Experiment e) {
  design::ServoSpec s;
  s.experiment = e;
  s.estimator.bandwidth_hz = e == design::Experiment::a ? 40 : 150;
  s.estimator.resolution_um = kDelta;
  return design::design_servo(s);
}

struct Input {
  std::vector<rkse::Count> count;
  std::vector<double> a_m, y_r;
};

const Input& input() {
  static const Input in = [] {
    Input r;
    rkse::Servo<double> servo(make(design::Experiment::a).coeffs);
    double y = 0, v = 0, a = 0;
    const double w0 = rkse::kTwoPi * 10;
    for (std::size_t k = 0; k < 3 * kSamples; ++k) {  // record the last 4000 of 12000 (settled)
      const double yr = 100 * std::sin(w0 * static_cast<double>(k) * kTs);
      const rkse::Count c = rkse::quantize_count(y, kDelta);
      if (k >= 2 * kSamples) {
        r.count.push_back(c);
        r.a_m.push_back(a);
        r.y_r.push_back(yr);
      }
      servo.step(c, a, yr);
      a = (50 * servo.u() - 3) / 3.31;
      y += 1e6 * (v * kTs + a * kTs * kTs / 2);
      v += a * kTs;
    }
    return r;
  }();
  return in;
}

template <class S>
void run(benchmark::State& state, design::Experiment e) {
  const Input& in = input();
  std::vector<S> a_m, y_r;
  for (std::size_t k = 0; k < kSamples; ++k) {
    a_m.push_back(static_cast<S>(in.a_m[k]));
    y_r.push_back(static_cast<S>(in.y_r[k]));
  }
  rkse::ServoCoeffs<S> c;
  if constexpr (std::is_same<S, float>::value) c = design::to_float(make(e).coeffs);
  else c = make(e).coeffs;
  rkse::Servo<S> servo(c);
  std::size_t k = 0;
  for (auto _ : state) {
    const rkse::Status st = servo.step(in.count[k], a_m[k], y_r[k]);
    benchmark::DoNotOptimize(st);
    S u = servo.u();
    benchmark::DoNotOptimize(u);
    if (++k == kSamples) {
      k = 0;
      servo.reset();
    }
  }
  state.SetItemsProcessed(state.iterations());
}

const bool registered = [] {
  benchmark::RegisterBenchmark("BM_ServoStep/double", [](benchmark::State& s) { run<double>(s, design::Experiment::a); });
  benchmark::RegisterBenchmark("BM_ServoStep/float", [](benchmark::State& s) { run<float>(s, design::Experiment::a); });
  benchmark::RegisterBenchmark("BM_ServoStep/expB/double", [](benchmark::State& s) { run<double>(s, design::Experiment::b); });
  benchmark::RegisterBenchmark("BM_ServoStep/expB/float", [](benchmark::State& s) { run<float>(s, design::Experiment::b); });
  return true;
}();

}  // namespace
