# One benchmark binary, build/bin/rkse_bench; every bench_*.cpp here is part of it.
file(GLOB RKSE_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
add_executable(rkse_bench ${RKSE_BENCH_SOURCES})
target_link_libraries(rkse_bench PRIVATE rkse::core rkse::design rkse_sim rkse_estimators benchmark::benchmark benchmark::benchmark_main rkse_warnings)

# Instruction counts per step under callgrind (scripts/callgrind-steps.sh).
add_executable(rkse_callgrind_steps callgrind_steps.cpp)
target_link_libraries(rkse_callgrind_steps PRIVATE rkse::core rkse::design rkse_sim rkse_estimators rkse_warnings)
