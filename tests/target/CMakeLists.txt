# On-target tests (ctest -L target): the float core + C API cross-compiled for a Cortex-M4F with
# Debian's arm-none-eabi toolchain (cmake/arm-none-eabi.cmake, as an external project so that this
# build stays host-only) and run under QEMU's mps2-an386 board with semihosting:
#   target_vectors  recorded host-double vectors through the servo (Exp A, B) and the RKSE
#   target_example  examples/firmware/main.c closing the loop on a simulated stage
#   target_budget   instructions per composed servo step, counted from the image (guard below)
# RKSE_TARGET_TESTS=ON (the default) makes a missing toolchain or QEMU a configuration error.
option(RKSE_TARGET_TESTS "Cross-build for Cortex-M4F and run the target tests under QEMU" ON)
if(NOT RKSE_TARGET_TESTS)
  return()
endif()

set(_rkse_need "scripts/install-deps.sh installs gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib qemu-system-arm; or configure with -DRKSE_TARGET_TESTS=OFF")
find_program(RKSE_ARM_GCC arm-none-eabi-gcc)
find_program(RKSE_ARM_GXX arm-none-eabi-g++)
find_program(RKSE_ARM_SIZE arm-none-eabi-size)
find_program(RKSE_QEMU_ARM qemu-system-arm)
foreach(tool RKSE_ARM_GCC RKSE_ARM_GXX RKSE_ARM_SIZE RKSE_QEMU_ARM)
  if(NOT ${tool})
    message(FATAL_ERROR "RKSE_TARGET_TESTS=ON: ${tool} not found (${_rkse_need})")
  endif()
endforeach()
set(_rkse_cpu -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard)
execute_process(COMMAND ${RKSE_ARM_GCC} ${_rkse_cpu} --specs=nano.specs -print-file-name=libc_nano.a
  OUTPUT_VARIABLE _rkse_libc OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT IS_ABSOLUTE "${_rkse_libc}" OR NOT EXISTS "${_rkse_libc}")
  message(FATAL_ERROR "RKSE_TARGET_TESTS=ON: newlib for Cortex-M4F (libc_nano.a) not found (${_rkse_need})")
endif()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/check_cxx_headers.cpp "#include <cmath>\n#include <new>\n#include <type_traits>\n")
execute_process(COMMAND ${RKSE_ARM_GXX} ${_rkse_cpu} -std=c++17 -fsyntax-only ${CMAKE_CURRENT_BINARY_DIR}/check_cxx_headers.cpp
  RESULT_VARIABLE _rkse_rc ERROR_VARIABLE _rkse_err)
if(_rkse_rc)
  message(FATAL_ERROR "RKSE_TARGET_TESTS=ON: the arm-none-eabi C++ headers are missing (${_rkse_need}): ${_rkse_err}")
endif()
execute_process(COMMAND ${RKSE_QEMU_ARM} -machine help OUTPUT_VARIABLE _rkse_machines ERROR_QUIET)
if(NOT _rkse_machines MATCHES "mps2-an386")
  message(FATAL_ERROR "RKSE_TARGET_TESTS=ON: ${RKSE_QEMU_ARM} does not emulate mps2-an386 (QEMU >= 7.0 needed)")
endif()

# Host side: designs, closed-loop vectors in double, float coefficient headers.
add_executable(rkse_target_gen_vectors gen_vectors.cpp)
target_include_directories(rkse_target_gen_vectors PRIVATE ${PROJECT_SOURCE_DIR}/src/io ${PROJECT_SOURCE_DIR}/tests/capi)
target_link_libraries(rkse_target_gen_vectors PRIVATE rkse::design rkse_warnings)
set(RKSE_TARGET_GEN ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(_rkse_gen_files ${RKSE_TARGET_GEN}/rkse_tv.h ${RKSE_TARGET_GEN}/rkse_tv_a.h ${RKSE_TARGET_GEN}/rkse_tv_b.h
    ${RKSE_TARGET_GEN}/rkse_tv_rkse.h ${RKSE_TARGET_GEN}/rkse_tv_est.h)
# The estimators alone (gen_vectors.cpp, estimator_cases()): one coefficient header each.
set(RKSE_TARGET_ESTIMATORS sse rkse rkse_paper rkse_edge rkse_ct rkse_ct_edge rkse_bias kkf kkf_tv kkf_bias kkf_bias_tv pll diff)
foreach(e ${RKSE_TARGET_ESTIMATORS})
  list(APPEND _rkse_gen_files ${RKSE_TARGET_GEN}/rkse_tv_est_${e}.h)
endforeach()
# ... and each other one at the servo's period, for the servo's instruction count with it.
foreach(e rkse_ct rkse_bias kkf kkf_bias pll diff)
  list(APPEND _rkse_gen_files ${RKSE_TARGET_GEN}/rkse_tv_servo_${e}.h)
endforeach()
add_custom_command(OUTPUT ${_rkse_gen_files}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${RKSE_TARGET_GEN}
  COMMAND rkse_target_gen_vectors ${RKSE_TARGET_GEN}
  DEPENDS rkse_target_gen_vectors
  COMMENT "Recording the target test vectors (host double)")
# The example's coefficients come from the CLI exactly as its comment says.
add_custom_command(OUTPUT ${RKSE_TARGET_GEN}/rkse_design.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${RKSE_TARGET_GEN}
  COMMAND rkse design --emit-c ${RKSE_TARGET_GEN}/rkse_design.h --float --step-s 2e-4 --bandwidth-hz 40 --resolution-um 10
  DEPENDS rkse
  COMMENT "rkse design --emit-c rkse_design.h --float")
add_custom_target(rkse_target_inputs ALL DEPENDS ${_rkse_gen_files} ${RKSE_TARGET_GEN}/rkse_design.h)

include(ExternalProject)
set(RKSE_FIRMWARE_DIR ${CMAKE_CURRENT_BINARY_DIR}/firmware)
ExternalProject_Add(rkse_firmware
  SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/firmware
  BINARY_DIR ${RKSE_FIRMWARE_DIR}
  CMAKE_ARGS -DCMAKE_TOOLCHAIN_FILE=${PROJECT_SOURCE_DIR}/cmake/arm-none-eabi.cmake -DCMAKE_BUILD_TYPE=
             -DRKSE_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DRKSE_GENERATED_DIR=${RKSE_TARGET_GEN}
  BUILD_ALWAYS TRUE
  INSTALL_COMMAND ""
  DEPENDS rkse_target_inputs)

set(_rkse_qemu ${RKSE_QEMU_ARM} -machine mps2-an386 -cpu cortex-m4 -nographic -monitor none -serial none
    -semihosting-config enable=on,target=native)
add_test(NAME target_vectors COMMAND ${_rkse_qemu} -kernel ${RKSE_FIRMWARE_DIR}/rkse_target_vectors.elf)
add_test(NAME target_example COMMAND ${_rkse_qemu} -kernel ${RKSE_FIRMWARE_DIR}/rkse_example_drive.elf)
# Guard on the measured count (docs/target.md): 508 instructions per composed step today, of which
# ~160 are the soft-float double that Servo::step uses to form y_hat; the issue's target of 400 is
# met (348) once include/rkse/servo.hpp forms y_hat in S. Lower this to 400 with that change.
set(RKSE_TARGET_STEP_BUDGET 400 CACHE STRING "Upper bound on instructions per rkse_f_servo_step on the Cortex-M4F")
add_test(NAME target_budget
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/count_insns.sh ${RKSE_QEMU_ARM} ${RKSE_FIRMWARE_DIR}/rkse_target_bench.elf 200
          ${RKSE_TARGET_STEP_BUDGET})
set_tests_properties(target_vectors PROPERTIES LABELS target TIMEOUT 300
  PASS_REGULAR_EXPRESSION "RKSE TARGET PASS" FAIL_REGULAR_EXPRESSION "FAIL|fault")
set_tests_properties(target_example PROPERTIES LABELS target TIMEOUT 300
  PASS_REGULAR_EXPRESSION "RKSE EXAMPLE PASS" FAIL_REGULAR_EXPRESSION "FAIL|fault")
set_tests_properties(target_budget PROPERTIES LABELS target TIMEOUT 300)
