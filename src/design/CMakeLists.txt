# Design-time math on Eigen: may allocate and throw (rkse::design::DesignError).
add_library(rkse_design STATIC linalg.cpp linalg_lyapunov.cpp linalg_expm.cpp kinematic.cpp baselines.cpp control.cpp crossing.cpp guard.cpp)
add_library(rkse::design ALIAS rkse_design)
set_target_properties(rkse_design PROPERTIES EXPORT_NAME design POSITION_INDEPENDENT_CODE ON)
target_include_directories(rkse_design PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(rkse_design PUBLIC rkse::core Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:rkse_warnings>)
install(DIRECTORY rkse/design DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/rkse)
