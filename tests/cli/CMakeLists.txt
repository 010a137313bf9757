omnilrf_add_test(cli_test DEPS omnilrf::tables nlohmann_json::nlohmann_json)
add_dependencies(cli_test omnilrf)
add_test(NAME fetch_data_verify COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fetch_data_test.sh)
set_tests_properties(fetch_data_verify PROPERTIES LABELS unit
    ENVIRONMENT "OMNILRF_TEST_TMP=${CMAKE_BINARY_DIR}/test-tmp")
