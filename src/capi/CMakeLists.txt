# C API over the real-time core (include/rkse/rkse.h), as the static rkse::c (librkse_c.a) and the
# shared rkse::c_shared (librkse_c.so) from the same rkse_c.cpp; tests/target/firmware compiles
# that file into the Cortex-M firmware too (float only there, -DRKSE_CAPI_NO_DOUBLE). It builds
# without exceptions, RTTI or the C++ runtime: both libraries need libc and libm only, and the
# shared one is linked by the C driver with --no-undefined, so a C++ runtime symbol would fail
# its link. Its exported symbols are rkse_* only (rkse_c.map).
set(RKSE_CAPI_FLAGS -fno-exceptions -fno-rtti -fno-threadsafe-statics)
add_library(rkse_c STATIC rkse_c.cpp)
add_library(rkse_c_shared SHARED rkse_c.cpp)
add_library(rkse::c ALIAS rkse_c)
add_library(rkse::c_shared ALIAS rkse_c_shared)
foreach(t rkse_c rkse_c_shared)
  # rkse.h is all a C caller includes; the C++ core is private (no C++ compile features leak).
  target_include_directories(${t} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${t} PRIVATE $<BUILD_INTERFACE:rkse_core> $<BUILD_INTERFACE:rkse_warnings> m)
  target_compile_options(${t} PRIVATE ${RKSE_CAPI_FLAGS})
endforeach()
set_target_properties(rkse_c PROPERTIES EXPORT_NAME c)
set_target_properties(rkse_c_shared PROPERTIES EXPORT_NAME c_shared OUTPUT_NAME rkse_c LINKER_LANGUAGE C
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
  LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/rkse_c.map)
target_link_options(rkse_c_shared PRIVATE -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/rkse_c.map -Wl,--as-needed)
if(RKSE_SANITIZE)
  # The asan preset instruments rkse_c.cpp through CMAKE_CXX_FLAGS, which the C driver does not
  # pass to the link: add them so that the sanitizer runtimes come in.
  separate_arguments(RKSE_SANITIZER_LINK_FLAGS UNIX_COMMAND "${CMAKE_CXX_FLAGS}")
  target_link_options(rkse_c_shared PRIVATE ${RKSE_SANITIZER_LINK_FLAGS})
else()
  target_link_options(rkse_c_shared PRIVATE -Wl,--no-undefined)
endif()
