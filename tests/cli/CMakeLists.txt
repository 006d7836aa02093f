# Command-line behaviour: the table of bad inputs (bad_inputs.tsv) and replay end to end.
add_test(NAME cli_bad_inputs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_table.sh $<TARGET_FILE:rkse>
  ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs.tsv ${CMAKE_CURRENT_BINARY_DIR}/bad_inputs_work)
add_executable(rkse_io_tests replay_test.cpp)
target_link_libraries(rkse_io_tests PRIVATE rkse_studies GTest::gtest_main rkse_warnings)
gtest_discover_tests(rkse_io_tests DISCOVERY_TIMEOUT 60)
add_test(NAME cli_paper_form_golden COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/paper_form_golden.sh $<TARGET_FILE:rkse>
  ${CMAKE_CURRENT_SOURCE_DIR}/golden ${CMAKE_CURRENT_BINARY_DIR}/paper_form_work)
# The built binary as a user runs it (files, links, the summary, the plot, live streaming).
add_executable(rkse_cli_tests replay_cli_test.cpp)
target_link_libraries(rkse_cli_tests PRIVATE rkse_io nlohmann_json::nlohmann_json GTest::gtest_main rkse_warnings)
target_compile_definitions(rkse_cli_tests PRIVATE RKSE_BIN="$<TARGET_FILE:rkse>")
add_dependencies(rkse_cli_tests rkse)
gtest_discover_tests(rkse_cli_tests DISCOVERY_TIMEOUT 60)
