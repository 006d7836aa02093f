#include "rkse/studies/validation_logs.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "rkse/common/random.hpp"
#include "rkse/io/format.hpp"
#include "rkse/sim/simulator.hpp"

namespace rkse::studies {

namespace {
constexpr std::uint32_t kOffsetStream = 64;  // the generator's stream of the encoder offset
}

std::vector<sim::Scenario> load_validation_scenarios(const std::string& dir) {
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.path().extension() == ".toml") files.push_back(e.path().string());
  if (ec || files.empty()) throw std::runtime_error("validation logs: no scenario files (*.toml) in '" + dir + "'");
  std::sort(files.begin(), files.end());
  std::vector<sim::Scenario> v;
  for (const std::string& f : files) v.push_back(sim::load_scenario_file(f));
  return v;
}

sim::Scenario validation_instance(const sim::Scenario& s, std::uint64_t seed) {
  sim::Scenario x = s;
  x.seed = seed;
  common::Xoshiro256ss g(seed, kOffsetStream);
  x.encoder.offset_um = (g.uniform() - 0.5) * s.encoder.resolution_um;
  x.name = s.name + "#" + std::to_string(seed);
  return x;
}

std::vector<io::Sample> simulate_log(const sim::Scenario& s) {
  std::vector<io::Sample> rows;
  const sim::RunResult run = sim::Simulator(s).run([&](const sim::Sample& smp) {
    io::Sample r;
    r.t_s = smp.t_s;
    r.count = smp.count;
    r.y_q_um = smp.y_q_um;
    r.a_m_mps2 = smp.a_m_mps2;
    r.y_true_um = smp.y_um;
    r.v_true_mps = smp.v_mps;
    r.t_edge_s = smp.t_edge_s;
    r.line = rows.size() + 2;
    rows.push_back(r);
  });
  if (!run.ok()) throw std::runtime_error("validation log: the simulation of '" + s.name + "' did not complete");
  return rows;
}

std::string log_csv(const std::vector<io::Sample>& rows) {
  std::string s = std::string(io::kSampleHeader) + ",y_true_um,v_true_mps,t_edge_s\n";
  s.reserve(rows.size() * 100);
  for (const io::Sample& r : rows) {
    for (double x : {r.t_s, r.y_q_um, r.a_m_mps2, r.y_true_um, r.v_true_mps}) {
      io::append_double(s, x);
      s += ',';
    }
    if (std::isfinite(r.t_edge_s)) io::append_double(s, r.t_edge_s);
    s += '\n';
  }
  return s;
}

}  // namespace rkse::studies
