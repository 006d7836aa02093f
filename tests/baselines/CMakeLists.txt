# Baseline estimators of issue 6 (kkf, pll, diff, pf): design, core step objects, particle filter.
# The core headers are also compiled with -fno-exceptions -fno-rtti (baselines_noexcept.cpp).
add_library(rkse_baselines_noexcept OBJECT baselines_noexcept.cpp)
target_link_libraries(rkse_baselines_noexcept PRIVATE rkse::core rkse_warnings)
target_compile_options(rkse_baselines_noexcept PRIVATE -fno-exceptions -fno-rtti)

set(RKSE_BASELINE_TEST_SOURCES kalman_test.cpp pll_test.cpp diff_test.cpp common_test.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/../core/alloc_guard.cpp)
if(TARGET rkse_estimators)
  list(APPEND RKSE_BASELINE_TEST_SOURCES pf_test.cpp bayes_test.cpp)
endif()
add_executable(rkse_baseline_tests ${RKSE_BASELINE_TEST_SOURCES} $<TARGET_OBJECTS:rkse_baselines_noexcept>)
target_include_directories(rkse_baseline_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../core)
target_link_libraries(rkse_baseline_tests PRIVATE rkse::core rkse::design GTest::gtest_main rkse_warnings)
if(TARGET rkse_estimators)
  target_link_libraries(rkse_baseline_tests PRIVATE rkse_estimators)
  target_compile_definitions(rkse_baseline_tests PRIVATE RKSE_HAVE_PF=1)
endif()
gtest_discover_tests(rkse_baseline_tests DISCOVERY_TIMEOUT 60)
