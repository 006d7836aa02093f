# Firmware images for the Cortex-M4F (QEMU mps2-an386), configured by tests/target/CMakeLists.txt
# as an external project with cmake/arm-none-eabi.cmake. Float core + C API only, -Os,
# -Wall -Wextra -Wpedantic -Werror, no exceptions, no RTTI, linked by the C driver without the
# C++ runtime. Inputs: RKSE_SOURCE_DIR (the repository), RKSE_GENERATED_DIR (gen_vectors output).
cmake_minimum_required(VERSION 3.25)
project(rkse_firmware C CXX)

if(NOT CMAKE_CROSSCOMPILING)
  message(FATAL_ERROR "tests/target/firmware must be configured with -DCMAKE_TOOLCHAIN_FILE=cmake/arm-none-eabi.cmake")
endif()
set(TARGET_DIR ${RKSE_SOURCE_DIR}/examples/firmware/target)
set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
add_compile_options(-Os -g -Wall -Wextra -Wpedantic -Werror -ffunction-sections -fdata-sections)

# The real-time core (header-only) + the C API, float only: what a drive links.
add_library(rkse_c_target STATIC ${RKSE_SOURCE_DIR}/src/capi/rkse_c.cpp)
target_include_directories(rkse_c_target PUBLIC ${RKSE_SOURCE_DIR}/include)
target_compile_definitions(rkse_c_target PRIVATE RKSE_CAPI_NO_DOUBLE)

add_library(rkse_target_support STATIC ${TARGET_DIR}/startup.c ${TARGET_DIR}/semihost.c)
target_include_directories(rkse_target_support PUBLIC ${TARGET_DIR})

function(rkse_image name)
  add_executable(${name} ${ARGN})
  set_target_properties(${name} PROPERTIES SUFFIX .elf LINKER_LANGUAGE C)
  target_include_directories(${name} PRIVATE ${RKSE_GENERATED_DIR})
  # Startup objects must be linked whole (the vector table is referenced by nothing).
  target_link_libraries(${name} PRIVATE -Wl,--whole-archive rkse_target_support -Wl,--no-whole-archive rkse_c_target m)
  target_link_options(${name} PRIVATE -nostartfiles --specs=nano.specs -T${TARGET_DIR}/mps2_an386.ld -Wl,--gc-sections
                      -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/${name}.map)
  set_property(TARGET ${name} APPEND PROPERTY LINK_DEPENDS ${TARGET_DIR}/mps2_an386.ld)
  add_custom_command(TARGET ${name} POST_BUILD COMMAND ${CMAKE_SIZE} $<TARGET_FILE:${name}>)
endfunction()

rkse_image(rkse_target_vectors ${CMAKE_CURRENT_SOURCE_DIR}/vector_test.c)
rkse_image(rkse_target_bench ${CMAKE_CURRENT_SOURCE_DIR}/bench.c)
rkse_image(rkse_example_drive ${RKSE_SOURCE_DIR}/examples/firmware/main.c ${TARGET_DIR}/hal_qemu.c)
target_include_directories(rkse_example_drive PRIVATE ${RKSE_SOURCE_DIR}/examples/firmware)

# Code size of the core + C API object (text/data/bss), for docs/target.md.
add_custom_target(rkse_c_target_size ALL COMMAND ${CMAKE_SIZE} -t $<TARGET_FILE:rkse_c_target> DEPENDS rkse_c_target)
