# Studies layer: sweeps, metrics and reports of the paper's studies.
add_library(rkse_studies STATIC estimation_study.cpp calibration.cpp table3.cpp table3_report.cpp estimator_comparison.cpp
  closed_loop.cpp closed_loop_report.cpp fault_study.cpp guard_clean.cpp validation_logs.cpp tune_validation.cpp reproduce.cpp progress.cpp report_kit.cpp)
target_include_directories(rkse_studies PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rkse_studies PUBLIC rkse_sim rkse_tools rkse_estimators rkse::design rkse_io nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE rkse_warnings)
