# Studies layer: sweeps, metrics and reports of the paper's studies.
add_library(rkse_studies STATIC estimation_study.cpp estimator_comparison.cpp closed_loop.cpp fault_study.cpp guard_clean.cpp tune.cpp reproduce.cpp progress.cpp replay.cpp)
target_include_directories(rkse_studies PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rkse_studies PUBLIC rkse_sim rkse_pf rkse::design rkse_io nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE rkse_warnings)
target_compile_definitions(rkse_studies PRIVATE RKSE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
