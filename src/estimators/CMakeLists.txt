# The estimator family: the registry (every estimator's name, inputs, settings, design and
# make()), AnyEstimator (one type over every estimator), the particle filter and the offline
# Bayesian reference. Above the core, the design math and the common generator; below the
# simulator's users (the replay, the studies).
add_library(rkse_estimators STATIC registry.cpp particle_filter.cpp bayes_filter.cpp)
target_include_directories(rkse_estimators PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rkse_estimators PUBLIC rkse::core rkse::design rkse_common PRIVATE rkse_warnings)
