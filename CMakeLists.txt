cmake_minimum_required(VERSION 3.25)
# The version is written here only: rkse/version.h (below), `rkse --version`, the CMake package
# version file, rkse.pc / rkse-c.pc and Python's rkse.__version__ all take it from project().
project(rkse VERSION 0.1.0 LANGUAGES C CXX)

# Layers, bottom to top (each depends only on the ones below it):
#   rkse::core    include/rkse/   real-time, header-only, no heap/exceptions/RTTI
#   rkse::design  src/design/     design-time math on Eigen (may allocate and throw)
#   rkse_common   src/common/     the portable random generator, the error metric
#   rkse_estimators src/estimators/ the registry of estimators, the particle filters
#   rkse_tools    src/tools/      rkse replay and rkse tune, the features over a log
#   rkse_sim      src/sim/        plant, sensors, multi-rate loop, scenarios
#   rkse_studies  src/studies/    the paper's studies, sweeps, reports
#   rkse (CLI)    src/cli/        the command line
# Beside them: rkse::c (src/capi, the C API over rkse::core) and the Python module (python/, over
# rkse::design and rkse_sim).

option(RKSE_WERROR "Treat warnings as errors" OFF)
option(RKSE_BUILD_TESTS "Build the tests" ON)
option(RKSE_BUILD_BENCH "Build the benchmarks" ON)
option(RKSE_BUILD_TOOLS "Build simulator, studies and CLI" ON)
option(RKSE_SANITIZE "Set by the asan preset (its CMAKE_CXX_FLAGS instrument the build)" OFF)
option(RKSE_BUILD_PYTHON "Build the Python module (needs RKSE_BUILD_TOOLS; skipped with a notice without pybind11)" ON)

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
# rkse/version.h is generated into the build tree's include/ (and installed beside the core).
configure_file(cmake/version.h.in ${CMAKE_BINARY_DIR}/include/rkse/version.h @ONLY)
add_library(rkse_core INTERFACE)
add_library(rkse::core ALIAS rkse_core)
set_target_properties(rkse_core PROPERTIES EXPORT_NAME core)
target_include_directories(rkse_core INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(rkse_core INTERFACE cxx_std_17)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
add_subdirectory(src/design)
add_subdirectory(src/capi)  # rkse::c: needs the core only

if(RKSE_BUILD_TOOLS)
  find_package(tomlplusplus REQUIRED)
  find_package(nlohmann_json 3 REQUIRED)
  find_package(CLI11 REQUIRED)
  find_package(Threads REQUIRED)
  add_subdirectory(src/common)
  add_subdirectory(src/io)
  add_subdirectory(src/estimators)
  add_subdirectory(src/tools)
  add_subdirectory(src/sim)
  add_subdirectory(src/studies)
  add_subdirectory(src/cli)
endif()

if(RKSE_BUILD_PYTHON AND RKSE_BUILD_TOOLS)
  add_subdirectory(python)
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

# ---- install / export ------------------------------------------------------------------------
# cmake --install build --prefix P gives (README.md, "Install"):
#   P/include/rkse/...              the core headers, rkse.h (C API), version.h, design/
#   P/lib/librkse_design.a          rkse::design
#   P/lib/librkse_c.a, librkse_c.so rkse::c (static) and rkse::c_shared; no C++ runtime needed
#   P/bin/rkse                      the command line (rkse::rkse)
#   P/lib/cmake/rkse/               find_package(rkse [COMPONENTS core design c])
#   P/lib/pkgconfig/rkse.pc         C++: core + design (Requires: eigen3)
#   P/lib/pkgconfig/rkse-c.pc       C: the C API
#   P/share/doc/rkse/, P/share/rkse/scenarios/   docs, example scenarios
#   P/${RKSE_PYTHON_INSTALL_DIR}/rkse/           the Python module (python/CMakeLists.txt)
include(CMakePackageConfigHelpers)
set(RKSE_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/rkse)
install(DIRECTORY include/rkse DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${CMAKE_BINARY_DIR}/include/rkse/version.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/rkse)
set(RKSE_INSTALLED_TARGETS rkse_core rkse_design rkse_c rkse_c_shared)
if(TARGET rkse)
  list(APPEND RKSE_INSTALLED_TARGETS rkse)
endif()
install(TARGETS ${RKSE_INSTALLED_TARGETS} EXPORT rkseTargets
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT rkseTargets NAMESPACE rkse:: DESTINATION ${RKSE_CMAKE_INSTALL_DIR})
configure_package_config_file(cmake/rkseConfig.cmake.in ${CMAKE_BINARY_DIR}/rkseConfig.cmake
  INSTALL_DESTINATION ${RKSE_CMAKE_INSTALL_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/rkseConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/rkseConfig.cmake ${CMAKE_BINARY_DIR}/rkseConfigVersion.cmake
  DESTINATION ${RKSE_CMAKE_INSTALL_DIR})
# pkg-config files, relocatable: prefix is found from the .pc file's own place (${pcfiledir}), so
# they stay right under any --prefix.
file(RELATIVE_PATH RKSE_PC_PREFIX_FROM_PCFILEDIR ${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig ${CMAKE_INSTALL_PREFIX})
string(REGEX REPLACE "/$" "" RKSE_PC_PREFIX_FROM_PCFILEDIR "${RKSE_PC_PREFIX_FROM_PCFILEDIR}")
foreach(pc rkse rkse-c)
  configure_file(cmake/${pc}.pc.in ${CMAKE_BINARY_DIR}/pkgconfig/${pc}.pc @ONLY)
  install(FILES ${CMAKE_BINARY_DIR}/pkgconfig/${pc}.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endforeach()
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY scenarios/ DESTINATION ${CMAKE_INSTALL_DATADIR}/rkse/scenarios)
