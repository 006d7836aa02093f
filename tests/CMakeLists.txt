include(GoogleTest)
# Each layer's tests live in their own folder; helpers are in tests/common.
add_subdirectory(core)
add_subdirectory(design)
add_subdirectory(loop)
add_subdirectory(baselines)
if(RKSE_BUILD_TOOLS)
  foreach(dir sim studies cli)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
      add_subdirectory(${dir})
    endif()
  endforeach()
  add_subdirectory(capi)    # C API (include/rkse/rkse.h) against the C++ core
  add_subdirectory(python)  # the Python package (pytest; skipped visibly without pybind11)
  add_subdirectory(target)  # Cortex-M4F cross build + QEMU test vectors (ctest -L target)
endif()

# Consumers of an installed rkse (tests/consumer/run.cmake): this build installed into a scratch
# prefix once (fixture), then C++ and C projects built against it by CMake and by pkg-config.
set(RKSE_CONSUMER_ARGS -DBUILD=${CMAKE_BINARY_DIR} -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer_work -DLIBDIR=${CMAKE_INSTALL_LIBDIR} "-DFLAGS=${CMAKE_CXX_FLAGS}"
    -DCC=${CMAKE_C_COMPILER} -DCXX=${CMAKE_CXX_COMPILER} -DREADME=${PROJECT_SOURCE_DIR}/README.md -DVERSION=${PROJECT_VERSION}
    -DPYTHON=${RKSE_PYTHON} -DPYTHON_DIR=${RKSE_PYTHON_INSTALL_DIR})
set(RKSE_CONSUMER_MODES install cxx_find_package readme_snippet cxx_pkgconfig c_find_package c_pkgconfig versions)
if(TARGET rkse_py)
  list(APPEND RKSE_CONSUMER_MODES python)
endif()
foreach(mode ${RKSE_CONSUMER_MODES})
  set(name consumer_${mode})
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} ${RKSE_CONSUMER_ARGS} -DMODE=${mode} -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
  if(mode STREQUAL "install")
    set_tests_properties(${name} PROPERTIES FIXTURES_SETUP rkse_installed LABELS consumer)
  else()
    set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED rkse_installed LABELS consumer)
  endif()
endforeach()

# libFuzzer targets (clang): CSV reader, scenario loader, estimator step; a short run each, one
# test per target so that their clang builds overlap with the rest of the suite.
foreach(target sample_csv scenario estimator_step)
  add_test(NAME fuzz_short_${target} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzz.sh ${PROJECT_SOURCE_DIR}
    ${CMAKE_CURRENT_BINARY_DIR}/fuzz_work 20 ${target})
  set_tests_properties(fuzz_short_${target} PROPERTIES LABELS "fuzz;slow" SKIP_RETURN_CODE 77 TIMEOUT 600
    COST 1000)  # long: start first
endforeach()
