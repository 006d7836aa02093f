# The C API (include/rkse/rkse.h, src/capi) from C99 against the C++ core, and the C headers
# written by rkse::io::emit_c_header (src/io/rkse/io/emit_c.hpp).
enable_language(C)

add_executable(rkse_capi_gen_headers gen_headers.cpp)
target_include_directories(rkse_capi_gen_headers PRIVATE ${PROJECT_SOURCE_DIR}/src/io)
target_link_libraries(rkse_capi_gen_headers PRIVATE rkse::design rkse_warnings)

set(RKSE_CAPI_GEN ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(RKSE_CAPI_HEADERS)
foreach(n a_f a_d b_f b_d)
  list(APPEND RKSE_CAPI_HEADERS ${RKSE_CAPI_GEN}/rkse_ctest_${n}.h)
endforeach()
add_custom_command(OUTPUT ${RKSE_CAPI_HEADERS}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${RKSE_CAPI_GEN}
  COMMAND rkse_capi_gen_headers ${RKSE_CAPI_GEN}
  DEPENDS rkse_capi_gen_headers
  COMMENT "Emitting the C API test headers")

# `rkse design --emit-c` into generated/<prefix>_d.h and _f.h (--c-name the file's name, --float
# for _f), with the flags ARGN; the two headers are appended to the list `out`.
function(rkse_emit_headers out prefix depends)
  set(headers ${${out}})
  foreach(scalar d f)
    set(name ${prefix}_${scalar})
    set(float_flag)
    if(scalar STREQUAL "f")
      set(float_flag --float)
    endif()
    add_custom_command(OUTPUT ${RKSE_CAPI_GEN}/${name}.h
      COMMAND ${CMAKE_COMMAND} -E make_directory ${RKSE_CAPI_GEN}
      COMMAND rkse design --emit-c ${RKSE_CAPI_GEN}/${name}.h --c-name ${name} ${float_flag} ${ARGN}
      DEPENDS rkse ${depends}
      COMMENT "rkse design --emit-c ${ARGN} (${scalar})")
    list(APPEND headers ${RKSE_CAPI_GEN}/${name}.h)
  endforeach()
  set(${out} ${headers} PARENT_SCOPE)
endfunction()

# Stage files through the command line (rkse design --emit-c --stage): tests/capi/stage_{a,b}.toml,
# whose ServoSpecs capi_test.cpp writes out again, and the documented example scenarios/stage_example.toml.
# Stage a with the sensor guard of its estimator too (--guard: the GuardSpec of spec.hpp).
set(RKSE_STAGE_HEADERS)
foreach(stage a b example)
  set(guard_flags)
  if(stage STREQUAL "example")
    set(file ${PROJECT_SOURCE_DIR}/scenarios/stage_example.toml)
  else()
    set(file ${CMAKE_CURRENT_SOURCE_DIR}/stage_${stage}.toml)
  endif()
  if(stage STREQUAL "a")
    set(guard_flags --guard --guard-accel-noise-mps2 0.2 --guard-accel-bias-mps2 0.01 --guard-adc-step-mps2 0.005)
  endif()
  rkse_emit_headers(RKSE_STAGE_HEADERS rkse_ctest_stage_${stage} ${file} --stage ${file} ${guard_flags})
endforeach()

# One real-time estimator each through the command line (rkse design --emit-c --estimator NAME, a
# row of the registry, and its own settings), double and float: emit_estimator_test.cpp designs the same estimators from the
# same settings written out in C++ and compares coefficients and runs bit for bit. A case is
# "name|flags".
set(RKSE_EMIT_CASES
  "rkse|--estimator rkse --bandwidth-hz 35 --zeta 0.8 --resolution-um 5 --step-s 1e-4 --reset-interval-s 2e-4 --transition-reset boundary"
  "rkse_paper|--estimator rkse_paper --bandwidth-hz 45 --resolution-um 2 --step-s 5e-5 --reset-direction balanced"
  "sse_paper|--estimator sse_paper --bandwidth-hz 25 --step-s 1.25e-4"
  "rkse_edge|--estimator rkse_edge --bandwidth-hz 40 --step-s 1.25e-4"
  "rkse_ct|--estimator rkse_ct --accel-noise-psd 4e-6 --step-s 1.25e-4"
  "rkse_ct_edge|--estimator rkse_ct_edge --accel-noise-psd 2e-6 --edge-resolution-s 1e-6 --step-s 1.25e-4"
  "rkse_bias|--estimator rkse_bias --bandwidth-hz 60 --bias-bandwidth-hz 15 --reset-interval-s 5e-4 --step-s 1.25e-4"
  "kkf|--estimator kkf --accel-noise-psd 4e-6 --step-s 1.25e-4"
  "kkf_tv|--estimator kkf_tv --accel-noise-psd 4e-6 --step-s 1.25e-4"
  "kkf_bias|--estimator kkf_bias --accel-noise-psd 4e-6 --bias-walk-psd 2e-6 --step-s 1.25e-4"
  "pll|--estimator pll --pll-bandwidth-hz 60 --step-s 1.25e-4"
  "diff|--estimator diff --diff-cutoff-hz 400 --step-s 1.25e-4"
  "rkse_guard|--estimator rkse --step-s 1.25e-4 --guard --guard-accel-noise-mps2 0.2")
set(RKSE_EMIT_HEADERS)
foreach(c ${RKSE_EMIT_CASES})
  string(FIND "${c}" "|" bar)
  string(SUBSTRING "${c}" 0 ${bar} case)
  math(EXPR bar "${bar} + 1")
  string(SUBSTRING "${c}" ${bar} -1 flag_text)
  separate_arguments(case_flags UNIX_COMMAND "${flag_text}")
  rkse_emit_headers(RKSE_EMIT_HEADERS rkse_ctest_est_${case} "" ${case_flags})
endforeach()

# The C side: strict C99, warnings are errors whatever RKSE_WERROR says (it is test code).
add_library(rkse_capi_c_side STATIC capi_c_side.c crossing_c_side.c estimators_c_side.c emitted_c_side.c servo_c_side.c ${RKSE_CAPI_HEADERS}
  ${RKSE_STAGE_HEADERS} ${RKSE_EMIT_HEADERS})
set_target_properties(rkse_capi_c_side PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_include_directories(rkse_capi_c_side PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/include PRIVATE ${RKSE_CAPI_GEN})
target_compile_options(rkse_capi_c_side PRIVATE -Wall -Wextra -Wpedantic -Werror)
target_link_libraries(rkse_capi_c_side PUBLIC rkse_c)

add_executable(rkse_capi_tests capi_test.cpp crossing_capi_test.cpp estimators_capi_test.cpp emit_estimator_test.cpp
  servo_capi_test.cpp)
target_include_directories(rkse_capi_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/io)
target_link_libraries(rkse_capi_tests PRIVATE rkse_capi_c_side rkse::design GTest::gtest_main rkse_warnings)
gtest_discover_tests(rkse_capi_tests DISCOVERY_TIMEOUT 60)
