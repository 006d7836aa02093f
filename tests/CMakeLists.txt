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
  add_subdirectory(target)  # Cortex-M4F cross build + QEMU test vectors (ctest -L target)
endif()

# find_package(rkse) from another project, against this build installed into a scratch prefix.
add_test(NAME consumer_find_package
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/consumer -DBUILD=${CMAKE_BINARY_DIR}
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer_work "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)

# libFuzzer targets (clang): CSV reader, scenario loader, estimator step; a short run each, one
# test per target so that their clang builds overlap with the rest of the suite.
foreach(target sample_csv scenario estimator_step)
  add_test(NAME fuzz_short_${target} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzz.sh ${PROJECT_SOURCE_DIR}
    ${CMAKE_CURRENT_BINARY_DIR}/fuzz_work 20 ${target})
  set_tests_properties(fuzz_short_${target} PROPERTIES LABELS "fuzz;slow" SKIP_RETURN_CODE 77 TIMEOUT 600
    COST 1000)  # long: start first
endforeach()
