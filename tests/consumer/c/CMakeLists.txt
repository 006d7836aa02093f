# A C-only project (no C++ compiler enabled) that links the installed C API through find_package
# (ctest consumer_c_find_package): rkse::c (static) and rkse::c_shared, without Eigen.
cmake_minimum_required(VERSION 3.25)
project(rkse_c_consumer LANGUAGES C)
find_package(rkse REQUIRED COMPONENTS c)
foreach(kind c c_shared)
  add_executable(consumer_${kind} main.c)
  set_target_properties(consumer_${kind} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_compile_options(consumer_${kind} PRIVATE -Wall -Wextra -Wpedantic -Werror)
  target_include_directories(consumer_${kind} PRIVATE ${DESIGN_HEADER_DIR})
  target_compile_definitions(consumer_${kind} PRIVATE RKSE_PACKAGE_VERSION="${rkse_VERSION}")
  target_link_libraries(consumer_${kind} PRIVATE rkse::${kind})
endforeach()
