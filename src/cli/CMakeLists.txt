# The rkse command (build/bin/rkse): parses and validates, then calls the layers below.
file(GLOB RKSE_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(rkse ${RKSE_CLI_SOURCES})
target_include_directories(rkse PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rkse PRIVATE rkse_io rkse_sim rkse::design nlohmann_json::nlohmann_json CLI11::CLI11 rkse_warnings)
if(TARGET rkse_studies)
  target_link_libraries(rkse PRIVATE rkse_studies)
endif()
# Data files the command finds at <prefix>/share/rkse beside <prefix>/bin (the same layout in the
# build tree and an installation): the plotting scripts and the stored reading of Section V.C.
foreach(f scripts/plot_replay.py scripts/plot_reproduction.py scenarios/paper.reading.json)
  get_filename_component(name ${f} NAME)
  configure_file(${PROJECT_SOURCE_DIR}/${f} ${CMAKE_BINARY_DIR}/share/rkse/${name} COPYONLY)
  install(FILES ${PROJECT_SOURCE_DIR}/${f} DESTINATION ${CMAKE_INSTALL_DATADIR}/rkse)
endforeach()
# The validation logs of rkse tune and the sensor guard, at <prefix>/share/rkse/scenarios/validation
# (installed with every scenario by the top-level install of scenarios/).
file(GLOB RKSE_VALIDATION_SCENARIOS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenarios/validation/*.toml)
foreach(f ${RKSE_VALIDATION_SCENARIOS})
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${CMAKE_BINARY_DIR}/share/rkse/scenarios/validation/${name} COPYONLY)
endforeach()
