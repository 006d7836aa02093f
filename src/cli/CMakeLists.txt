# The rkse command (build/bin/rkse): parses and validates, then calls the layers below.
file(GLOB RKSE_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(rkse ${RKSE_CLI_SOURCES})
target_include_directories(rkse PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rkse PRIVATE rkse_io rkse_sim rkse::design nlohmann_json::nlohmann_json CLI11::CLI11 rkse_warnings)
if(TARGET rkse_studies)
  target_link_libraries(rkse PRIVATE rkse_studies)
endif()
# Data files the command finds at <prefix>/share/rkse beside <prefix>/bin (the same layout in the
# build tree and an installation): the replay's plotting script.
configure_file(${PROJECT_SOURCE_DIR}/scripts/plot_replay.py ${CMAKE_BINARY_DIR}/share/rkse/plot_replay.py COPYONLY)
install(FILES ${PROJECT_SOURCE_DIR}/scripts/plot_replay.py DESTINATION ${CMAKE_INSTALL_DATADIR}/rkse)
