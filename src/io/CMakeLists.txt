# Input/output for the tools: sample CSV reading, atomic output files, estimator replay.
add_library(rkse_io STATIC atomic_file.cpp sample_csv.cpp replay.cpp)
target_include_directories(rkse_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rkse_io PUBLIC rkse::core rkse::design PRIVATE rkse_warnings)
