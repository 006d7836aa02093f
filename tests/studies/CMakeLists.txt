add_executable(rkse_studies_tests estimation_study_test.cpp estimator_comparison_test.cpp closed_loop_test.cpp fault_study_test.cpp guard_clean_test.cpp tune_test.cpp calibration_test.cpp)
target_compile_definitions(rkse_studies_tests PRIVATE RKSE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(rkse_studies_tests PRIVATE rkse_studies GTest::gtest_main rkse_warnings)
gtest_discover_tests(rkse_studies_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "study")
