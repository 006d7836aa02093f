# The estimator registry: names, kinds and make() for the studies (below them, above the core,
# the design math and the particle filter).
add_library(rkse_estimators STATIC registry.cpp)
target_include_directories(rkse_estimators PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rkse_estimators PUBLIC rkse_pf rkse::design PRIVATE rkse_warnings)
