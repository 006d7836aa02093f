# Input/output for the tools: sample CSV reading and atomic output files.
add_library(rkse_io STATIC atomic_file.cpp sample_csv.cpp)
target_include_directories(rkse_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rkse_io PUBLIC rkse::core rkse::design PRIVATE rkse_warnings)
