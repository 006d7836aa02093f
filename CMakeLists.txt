cmake_minimum_required(VERSION 3.25)
project(rkse VERSION 0.1.0 LANGUAGES CXX)

# Layers, bottom to top (each depends only on the ones below it):
#   rkse::core    include/rkse/   real-time, header-only, no heap/exceptions/RTTI
#   rkse::design  src/design/     design-time math on Eigen (may allocate and throw)
#   rkse_sim      src/sim/        plant, sensors, multi-rate loop, scenarios
#   rkse_studies  src/studies/    the paper's studies, sweeps, reports
#   rkse (CLI)    src/cli/        the command line

option(RKSE_WERROR "Treat warnings as errors" OFF)
option(RKSE_BUILD_TESTS "Build the tests" ON)
option(RKSE_BUILD_BENCH "Build the benchmarks" ON)
option(RKSE_BUILD_TOOLS "Build simulator, studies and CLI" ON)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
include(GNUInstallDirs)  # before the subdirectories: they install into CMAKE_INSTALL_INCLUDEDIR
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

add_library(rkse_warnings INTERFACE)
target_compile_options(rkse_warnings INTERFACE -Wall -Wextra -Wpedantic $<$<BOOL:${RKSE_WERROR}>:-Werror>)

# ---- real-time core: header-only ------------------------------------------------------------
add_library(rkse_core INTERFACE)
add_library(rkse::core ALIAS rkse_core)
set_target_properties(rkse_core PROPERTIES EXPORT_NAME core)
target_include_directories(rkse_core INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(rkse_core INTERFACE cxx_std_17)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
add_subdirectory(src/design)

if(RKSE_BUILD_TOOLS)
  find_package(tomlplusplus REQUIRED)
  find_package(nlohmann_json 3 REQUIRED)
  find_package(CLI11 REQUIRED)
  find_package(Threads REQUIRED)
  add_subdirectory(src/io)
  add_subdirectory(src/capi)
  add_subdirectory(src/sim)
  add_subdirectory(src/pf)
  add_subdirectory(src/studies)
  add_subdirectory(src/cli)
endif()

if(RKSE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(RKSE_BUILD_BENCH AND RKSE_BUILD_TOOLS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# ---- install / export: find_package(rkse) from another project -------------------------------
include(CMakePackageConfigHelpers)
install(DIRECTORY include/rkse DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS rkse_core rkse_design EXPORT rkseTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT rkseTargets NAMESPACE rkse:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rkse)
configure_package_config_file(cmake/rkseConfig.cmake.in ${CMAKE_BINARY_DIR}/rkseConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rkse)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/rkseConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_BINARY_DIR}/rkseConfig.cmake ${CMAKE_BINARY_DIR}/rkseConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rkse)
