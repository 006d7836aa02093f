add_executable(rkse_sim_tests
  test_random.cpp
  test_plant.cpp
  test_accelerometer.cpp
  test_reference.cpp
  test_loop.cpp
  test_scenario.cpp
  test_output.cpp
  test_faults.cpp
  test_trace.cpp
  test_edges.cpp
  test_realism.cpp
  test_compliance.cpp)
target_link_libraries(rkse_sim_tests PRIVATE rkse_sim GTest::gtest_main rkse_warnings)
target_compile_definitions(rkse_sim_tests PRIVATE RKSE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(rkse_sim_tests TEST_PREFIX "sim." DISCOVERY_TIMEOUT 60)
