# The user-facing features over a log: `rkse replay` (any estimator of the registry, behind the
# sensor guard or not) and `rkse tune` (its setting chosen from the log). The command line and the
# Python module link this library without the studies; the studies use it, not the other way.
add_library(rkse_tools STATIC replay.cpp log_twin.cpp tune.cpp)
target_include_directories(rkse_tools PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rkse_tools PUBLIC rkse_estimators rkse_io rkse::design rkse_common nlohmann_json::nlohmann_json
  PRIVATE rkse_warnings)
