// libFuzzer target: the TOML scenario loader on arbitrary bytes. Either a valid scenario (which
// must round-trip through scenario_to_toml) or a ScenarioError with a one-line message.
#include <cstddef>
#include <cstdint>
#include <string>

#include "rkse/sim/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const rkse::sim::Scenario s = rkse::sim::load_scenario_string(text, "fuzz.toml");
    const rkse::sim::Scenario back = rkse::sim::load_scenario_string(rkse::sim::scenario_to_toml(s), "back.toml");
    if (rkse::sim::scenario_to_toml(back) != rkse::sim::scenario_to_toml(s)) __builtin_trap();
  } catch (const rkse::sim::ScenarioError& e) {
    if (std::string(e.what()).find('\n') != std::string::npos) __builtin_trap();
  }
  return 0;
}
