# Particle filter (not real-time) and the estimator variant used by the studies (issue 6).
add_library(rkse_pf STATIC particle_filter.cpp bayes_filter.cpp)
target_include_directories(rkse_pf PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rkse_pf PUBLIC rkse::core rkse::design rkse_sim PRIVATE rkse_warnings)
