// Simulator throughput: plant + friction + encoder + accelerometer at 1 us steps (issue 3 target:
// >= 20 million steps/s on one core). Items are plant steps.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>

#include "rkse/sim/params.hpp"
#include "rkse/sim/plant.hpp"
#include "rkse/sim/reference.hpp"
#include "rkse/sim/sensors.hpp"
#include "rkse/sim/simulator.hpp"

namespace {

using namespace rkse::sim;

// The paper's stage tracking a 50 um, 10 Hz sinusoid by force feed-forward, so that the friction
// model switches branch (velocity reversals, stick events) as in the studies. Noise drawn every
// 1 us step (the hardest case), 100 Hz first-order sensor bandwidth.
void BM_SimPlantSensors(benchmark::State& state) {
  Scenario s;
  s.plant.initial_position_um = 0;
  const double h = s.loop.step_s;
  Plant plant(s.plant, s.friction);
  Encoder encoder(s.encoder);
  Accelerometer accel(s.accelerometer, h, s.seed);
  const double w = kTwoPi * 10.0, r_m = 50e-6, m = s.plant.effective_mass_kg();
  std::int64_t k = 0;
  rkse::Count count_sum = 0;
  double am_sum = 0;
  double f = 0;
  for (auto _ : state) {
    for (int i = 0; i < 1000; ++i, ++k) {
      if (i % 200 == 0) {  // feed-forward force, updated every 200 steps (T_s = 0.2 ms), ZOH DAC
        const double t = static_cast<double>(k) * h;
        f = m * (-r_m * w * w * std::sin(w * t)) + 14.8 * (std::cos(w * t) > 0 ? 1 : -1);
      }
      plant.step(f, h);
      accel.step(plant.mean_a_mps2());
      count_sum += encoder.count(plant.y_um());
      am_sum += accel.output();
    }
  }
  benchmark::DoNotOptimize(count_sum);
  benchmark::DoNotOptimize(am_sum);
  state.SetItemsProcessed(state.iterations() * 1000);
}
BENCHMARK(BM_SimPlantSensors);

// The whole multi-rate loop with the built-in PID at T_s = 0.2 ms and an estimator-rate callback.
void BM_SimLoopPaper(benchmark::State& state) {
  Scenario s;
  s.plant.initial_position_um = 23;
  s.loop.duration_s = 0.1;
  Simulator sim(s);
  double acc = 0;
  for (auto _ : state) {
    const RunResult r = sim.run([&](const Sample& smp) { acc += smp.a_m_mps2; });
    benchmark::DoNotOptimize(r.steps);
  }
  benchmark::DoNotOptimize(acc);
  state.SetItemsProcessed(state.iterations() * sim.total_steps());
}
BENCHMARK(BM_SimLoopPaper)->Unit(benchmark::kMillisecond);

}  // namespace
