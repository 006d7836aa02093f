# The real-time core must compile with -fno-exceptions -fno-rtti: every core header, both scalars.
add_library(rkse_core_noexcept OBJECT noexcept_compile.cpp)
target_link_libraries(rkse_core_noexcept PRIVATE rkse::core rkse_warnings)
target_compile_options(rkse_core_noexcept PRIVATE -fno-exceptions -fno-rtti)

add_executable(rkse_core_tests quantizer_test.cpp estimator_test.cpp current_form_test.cpp crossing_test.cpp edge_test.cpp bias_test.cpp bank_test.cpp guard_test.cpp property_test.cpp alloc_guard.cpp $<TARGET_OBJECTS:rkse_core_noexcept>)
target_link_libraries(rkse_core_tests PRIVATE rkse::core rkse::design GTest::gtest_main rkse_warnings)
gtest_discover_tests(rkse_core_tests DISCOVERY_TIMEOUT 60)
