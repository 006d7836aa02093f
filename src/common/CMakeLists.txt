# Below the simulator and the estimators: the one portable random generator and the one error
# metric, which the simulator, the particle filters, the replay and the studies share.
add_library(rkse_common STATIC metrics.cpp)
target_include_directories(rkse_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rkse_common PRIVATE rkse_warnings)
target_compile_features(rkse_common PUBLIC cxx_std_17)
# The portable normal transform (random.hpp, inline) relies on every a*b+c being rounded twice:
# no contraction into fused multiply-adds, on any target that has them, in every user.
target_compile_options(rkse_common PUBLIC $<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off>)
