# One benchmark binary, build/bin/rkse_bench; every bench_*.cpp here is part of it.
file(GLOB RKSE_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
add_executable(rkse_bench ${RKSE_BENCH_SOURCES})
target_link_libraries(rkse_bench PRIVATE rkse::core rkse::design rkse_sim benchmark::benchmark benchmark::benchmark_main rkse_warnings)
