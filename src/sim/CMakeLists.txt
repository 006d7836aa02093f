# Simulator layer: plant, friction, sensors, references, multi-rate loop, scenarios (TOML), output.
add_library(rkse_sim STATIC
  params.cpp
  sensors.cpp
  compliance.cpp
  reference.cpp
  simulator.cpp
  faults.cpp
  scenario.cpp
  toml_keys.cpp
  stage.cpp
  output.cpp)
target_include_directories(rkse_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rkse_sim
  PUBLIC rkse::core rkse_common rkse_io tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
  PRIVATE rkse_warnings)
target_compile_features(rkse_sim PUBLIC cxx_std_17)
