# Toolchain file for the Cortex-M4F target (Debian's gcc-arm-none-eabi + libnewlib-arm-none-eabi):
# cmake -DCMAKE_TOOLCHAIN_FILE=cmake/arm-none-eabi.cmake. Used by tests/target for the firmware
# images; the host build never sees it.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)  # no startup code for a test executable
set(RKSE_TARGET_CPU_FLAGS "-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard")
set(CMAKE_C_FLAGS_INIT "${RKSE_TARGET_CPU_FLAGS}")
set(CMAKE_CXX_FLAGS_INIT "${RKSE_TARGET_CPU_FLAGS} -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${RKSE_TARGET_CPU_FLAGS}")
find_program(CMAKE_SIZE arm-none-eabi-size)
find_program(CMAKE_NM arm-none-eabi-nm)
find_program(CMAKE_OBJDUMP arm-none-eabi-objdump)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
