# C API over the real-time core (include/rkse/rkse.h). rkse_c is the host static library; the
# same rkse_c.cpp is compiled into the Cortex-M firmware by tests/target/firmware (float only
# there, -DRKSE_CAPI_NO_DOUBLE). It must build without exceptions, RTTI or the C++ runtime.
add_library(rkse_c STATIC rkse_c.cpp)
add_library(rkse::c ALIAS rkse_c)
target_link_libraries(rkse_c PUBLIC rkse::core PRIVATE rkse_warnings)
target_compile_options(rkse_c PRIVATE -fno-exceptions -fno-rtti -fno-threadsafe-statics)
