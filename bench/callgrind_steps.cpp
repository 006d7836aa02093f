// Instruction counts per step for `scripts/callgrind-steps.sh`: runs 1e6 steps of one estimator
// (argv[1]: a registry row on the benchmarks' surface by its name, registry_steps.hpp) on precomputed inputs (a 100 um sinusoid through a 10 um encoder, noisy a_m) inside
// run_steps(), which callgrind counts alone (--toggle-collect). "none" runs the same loop with a
// do-nothing estimator so that the loop's own cost can be subtracted. "bank_<sse|rkse|kkf>_<N>"
// steps a bank of N lanes per sample (lane N/2 reported); the script divides by N. "sim" runs
// BM_SimPlantSensors' loop (plant, accelerometer, encoder at every 1 us step) for 1e6 steps in
// run_steps_sim(), counted whole (no baseline to subtract).
#include <cmath>
#include <cstdio>
#include <cstring>
#include <type_traits>
#include <vector>

#include <memory>
#include <string>

#include "registry_steps.hpp"
#include "rkse/constants.hpp"
#include "rkse/bias_estimator.hpp"
#include "rkse/crossing_estimator.hpp"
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
#include "rkse/design/control.hpp"
#include "rkse/servo.hpp"
#include "rkse/sim/params.hpp"
#include "rkse/sim/plant.hpp"
#include "rkse/common/random.hpp"
#include "rkse/sim/sensors.hpp"

namespace design = rkse::design;
static std::vector<rkse::Count> cnt;
static std::vector<double> am;
volatile double sink_y, sink_v;
volatile unsigned sink_s;

template <class E>
__attribute__((noinline)) void run_steps(E& e, int n) {
  e.init(cnt[0], am[0]);
  for (int k = 1; k < n; ++k) {
    const std::size_t i = static_cast<std::size_t>(k) & 4095;
    sink_s = rkse::bits(e.step(cnt[i], am[i]));
    sink_y = e.y_um();
    sink_v = e.v_mps();
  }
}

// rkse_edge, rkse_ct_edge: the step with the age of the latest edge, as a capture register reports
// it (t_k - the last crossing before t_k; older than the period on samples without a crossing).
static std::vector<double> edge_age;
template <class E>
struct Edged {
  explicit Edged(const E& x) : e(x) {}
  void init(rkse::Count c, double a) { e.init(c, a); }
  rkse::Status step(rkse::Count c, double a) { return e.step_edge(c, a, edge_age[++i & 4095]); }
  double y_um() const { return e.y_um(); }
  double v_mps() const { return e.v_mps(); }
  E e;
  std::size_t i = 0;
};

struct None {
  void init(rkse::Count, double) {}
  rkse::Status step(rkse::Count c, double a) {
    y = static_cast<double>(c);
    v = a;
    return rkse::Status::ok;
  }
  double y_um() const { return y; }
  double v_mps() const { return v; }
  double y = 0, v = 0;
};

// The composed servo step (DOB + estimator + IMP) behind the same loop: y_r is a 10 Hz sinusoid
// (precomputed); "y" reports u and "v" u_c. Est: the servo's estimator (Servo<S, Est>).
template <class S, class Est = rkse::KinematicEstimator<S>>
struct ServoLoop {
  explicit ServoLoop(const rkse::ServoCoeffs<S, Est>& c) : servo(c) {}
  void init(rkse::Count, double) {}
  rkse::Status step(rkse::Count c, double a) {
    const rkse::Status st = servo.step(c, static_cast<S>(a), yr[k++ & 4095]);
    return st;
  }
  double y_um() const { return static_cast<double>(servo.u()); }
  double v_mps() const { return static_cast<double>(servo.u_c()); }
  rkse::Servo<S, Est> servo;
  std::size_t k = 0;
  S yr[4096];
};

// A bank of N lanes behind the same loop (bandwidths 5-500 Hz or assumed noise 0.05-5 m/s^2,
// as BM_Bank); reports lane N/2.
template <class Bank>
struct BankLoop {
  void init(rkse::Count c, double a) { bank.init(c, a); }
  rkse::Status step(rkse::Count c, double a) { return bank.step(c, a).flags; }
  double y_um() const { return bank.y_um(bank.size() / 2); }
  double v_mps() const { return bank.v_mps(bank.size() / 2); }
  Bank bank;
};

template <std::size_t N>
bool run_bank(const char* which, int n) {
  const std::string w = which;
  const double scale[2] = {5, 0.05};
  auto x = [](std::size_t i) { return std::pow(100.0, static_cast<double>(i) / (N - 1)); };
  if (w == "bank_sse_" + std::to_string(N) || w == "bank_rkse_" + std::to_string(N)) {
    auto loop = std::make_unique<BankLoop<rkse::KinematicBank<double, N>>>();
    for (std::size_t i = 0; i < N; ++i) {
      design::KinematicSpec ks;
      ks.bandwidth_hz = scale[0] * x(i);
      loop->bank.add(design::design_kinematic(ks).coeffs, w[5] == 'r' ? rkse::ResetMode::reset : rkse::ResetMode::none);
    }
    run_steps(*loop, n);
    return true;
  }
  if (w == "bank_kkf_" + std::to_string(N)) {
    auto loop = std::make_unique<BankLoop<rkse::KalmanBank<double, N>>>();
    for (std::size_t i = 0; i < N; ++i) {
      design::KalmanSpec kk;
      kk.accel_noise_psd_m2ps3 = design::accel_psd_from_sample_std(scale[1] * x(i), 50e-6);
      loop->bank.add(design::design_kalman(kk).coeffs);
    }
    run_steps(*loop, n);
    return true;
  }
  return false;
}

// The loop of BM_SimPlantSensors (bench/bench_sim.cpp), n plant steps.
__attribute__((noinline)) void run_steps_sim(int n) {
  using namespace rkse::sim;
  Scenario s;
  const double h = s.loop.step_s;
  Plant plant(s.plant, s.friction);
  Encoder encoder(s.encoder);
  Accelerometer accel(s.accelerometer, h, s.seed);
  const double w = kTwoPi * 10.0, r_m = 50e-6, m = s.plant.effective_mass_kg();
  rkse::Count count_sum = 0;
  double am_sum = 0, f = 0;
  for (int k = 0; k < n; ++k) {
    if (k % 200 == 0) {
      const double t = static_cast<double>(k) * h;
      f = m * (-r_m * w * w * std::sin(w * t)) + 14.8 * (std::cos(w * t) > 0 ? 1 : -1);
    }
    plant.step(f, h);
    accel.step(plant.mean_a_mps2());
    count_sum += encoder.count(plant.y_um());
    am_sum += accel.output();
  }
  sink_y = am_sum;
  sink_s = static_cast<unsigned>(count_sum);
}

template <class S, class Est = rkse::KinematicEstimator<S>>
void run_servo_loop(const rkse::ServoCoeffs<S, Est>& c, int n) {
  auto loop = std::make_unique<ServoLoop<S, Est>>(c);  // on the heap: the loop holds a 4096-sample reference
  for (int i = 0; i < 4096; ++i) loop->yr[i] = static_cast<S>(50 * std::sin(rkse::kTwoPi * 10 * i * 2e-4));
  run_steps(*loop, n);
}

template <class S>
void run_servo(rkse::design::Experiment exp, int n, rkse::DiscreteForm form = rkse::DiscreteForm::current) {
  rkse::design::ServoSpec spec;
  spec.experiment = exp;
  spec.estimator.form = form;
  const auto d = rkse::design::design_servo(spec);
  if constexpr (std::is_same<S, float>::value) run_servo_loop(rkse::design::to_float(d.coeffs), n);
  else run_servo_loop(d.coeffs, n);
}

// Exp A's servo (N = 1, T = T_s = 0.2 ms) with another estimator designed for its period (double).
template <class Est>
void run_servo_with(const typename Est::CoeffsType& e, int n) {
  rkse::design::ServoSpec spec;
  spec.experiment = rkse::design::Experiment::a;
  run_servo_loop(rkse::with_estimator<Est>(rkse::design::design_servo(spec).coeffs, e), n);
}

int main(int argc, char** argv) {
  rkse::common::NormalGenerator noise(2024);
  const double w = rkse::kTwoPi * 4 / (4096 * 50e-6);
  double last_edge = -1;
  for (int k = 0; k < 4096; ++k) {
    const double t = k * 50e-6;
    cnt.push_back(rkse::quantize_count(100 * std::sin(w * t), 10.0));
    am.push_back(-100e-6 * w * w * std::sin(w * t) + rkse::bench::kInputSigma * noise.next());
    if (k > 0 && cnt[k] != cnt[k - 1]) {  // the crossing of the boundary next to the new level, by bisection
      const double b = (static_cast<double>(cnt[k]) + (cnt[k] > cnt[k - 1] ? -0.5 : 0.5)) * 10.0;
      double lo = t - 50e-6, hi = t;
      for (int j = 0; j < 50; ++j) {
        const double mid = 0.5 * (lo + hi);
        ((100 * std::sin(w * mid) - b) * (100 * std::sin(w * hi) - b) > 0 ? hi : lo) = mid;
      }
      last_edge = hi;
    }
    edge_age.push_back(last_edge < 0 ? -1.0 : t - last_edge);
  }
  const int n = 1000000;
  const char* which = argc > 1 ? argv[1] : "none";
  // rkse_guarded*: the paper's discrete form (the figures of docs/performance.md before the
  // current form existed). The registry's rows by their names (rkse: the current form).
  design::KinematicSpec ks;
  ks.bandwidth_hz = 30;
  ks.form = rkse::DiscreteForm::paper;
  design::KalmanSpec kk;
  kk.accel_noise_psd_m2ps3 = design::accel_psd_from_sample_std(0.5, 50e-6);
  if (!std::strcmp(which, "--list")) {  // the registry rows it counts, for the script's default
    for (const std::string& name : rkse::estimators::name_list(rkse::estimators::kBench)) std::printf("%s\n", name.c_str());
  } else if (!std::strcmp(which, "none")) {
    None e;
    run_steps(e, n);
  } else if (const rkse::estimators::Kind* k = rkse::estimators::find(which); k && k->on(rkse::estimators::kBench)) {
    // A registry row (registry_steps.hpp); the edge rows step with the edge ages.
    rkse::bench::with_core<double>(*k, 50e-6, [&](auto& e) {
      using E = std::decay_t<decltype(e)>;
      if constexpr (rkse::bench::HasEdge<E>::value) {
        if (k->edge) {
          Edged<E> x(e);
          return run_steps(x, n);
        }
      }
      run_steps(e, n);
    });
  } else if (!std::strcmp(which, "rkse_guarded") || !std::strcmp(which, "rkse_guarded_tracker")) {
    // The guard designed for the RKSE (every check on); "_tracker" adds the 250 Hz encoder-only
    // acceleration tracker and the bias estimate.
    design::GuardSpec gs;
    gs.accel_noise_mps2 = 0.38;
    if (!std::strcmp(which, "rkse_guarded_tracker")) {
      gs.tracker_hz = 250;
      gs.bias_tau_s = 0.1;
    }
    const rkse::GuardConfig<double> g = design::design_guard(gs, design::design_kinematic(ks).coeffs).config;
    using KE = rkse::KinematicEstimator<double>;
    rkse::SensorGuard<KE, double> e(KE(design::design_kinematic(ks).coeffs, rkse::ResetMode::reset), g);
    run_steps(e, n);
  } else if (!std::strcmp(which, "servo_a")) {
    run_servo<double>(rkse::design::Experiment::a, n);
  } else if (!std::strcmp(which, "servo_a_float")) {
    run_servo<float>(rkse::design::Experiment::a, n);
  } else if (!std::strcmp(which, "servo_a_paper")) {
    run_servo<double>(rkse::design::Experiment::a, n, rkse::DiscreteForm::paper);
  } else if (!std::strcmp(which, "servo_b")) {
    run_servo<double>(rkse::design::Experiment::b, n);
  } else if (!std::strcmp(which, "servo_b_float")) {
    run_servo<float>(rkse::design::Experiment::b, n);
  } else if (!std::strcmp(which, "servo_a_rkse_ct")) {
    design::CrossingSpec cs;
    cs.step_s = 2e-4;
    cs.accel_noise_psd_m2ps3 = kk.accel_noise_psd_m2ps3;
    run_servo_with<rkse::CrossingEstimator<double>>(design::design_crossing(cs).coeffs, n);
  } else if (!std::strcmp(which, "servo_a_rkse_bias")) {
    design::BiasSpec bs;
    bs.step_s = 2e-4;
    run_servo_with<rkse::BiasEstimator<double>>(design::design_bias(bs).coeffs, n);
  } else if (!std::strcmp(which, "servo_a_kkf")) {
    design::KalmanSpec k = kk;
    k.step_s = 2e-4;
    run_servo_with<rkse::Kkf<double>>(design::design_kalman(k).coeffs, n);
  } else if (!std::strcmp(which, "servo_a_pll")) {
    run_servo_with<rkse::PllEstimator<double>>(design::design_pll({200, 10, 2e-4, 1e6}).coeffs, n);
  } else if (!std::strcmp(which, "servo_a_diff")) {
    run_servo_with<rkse::DiffEstimator<double>>(design::design_diff({300, 10, 2e-4, 1e6}).coeffs, n);
  } else if (!std::strcmp(which, "sim")) {
    run_steps_sim(n);
  } else if (run_bank<8>(which, n) || run_bank<64>(which, n) || run_bank<256>(which, n)) {
  } else {
    std::fprintf(stderr, "unknown estimator '%s'\n", which);
    return 2;
  }
  return 0;
}
