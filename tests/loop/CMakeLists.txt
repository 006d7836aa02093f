# Closed-loop pieces: DOBs, IMP controller, composed servo, and their design.
# The new core headers must compile with -fno-exceptions -fno-rtti, both scalars.
add_library(rkse_loop_noexcept OBJECT noexcept_compile.cpp)
target_link_libraries(rkse_loop_noexcept PRIVATE rkse::core rkse_warnings)
target_compile_options(rkse_loop_noexcept PRIVATE -fno-exceptions -fno-rtti)

add_executable(rkse_loop_tests
  accel_dob_test.cpp position_dob_test.cpp imp_test.cpp servo_test.cpp servo_estimators_test.cpp control_design_test.cpp
  ../core/alloc_guard.cpp $<TARGET_OBJECTS:rkse_loop_noexcept>)
target_link_libraries(rkse_loop_tests PRIVATE rkse::core rkse::design GTest::gtest_main rkse_warnings)
gtest_discover_tests(rkse_loop_tests DISCOVERY_TIMEOUT 60)
