# The determinism tests reproduce every experiment three times: the longest tests of the run, in
# their own executable so they start first. Three quick reproductions take minutes on two free
# cores and can take three times as long on a loaded machine: their own timeout of 25 minutes
# instead of the presets' 10.
file(GLOB cli_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
list(REMOVE_ITEM cli_test_sources ${CMAKE_CURRENT_SOURCE_DIR}/determinism_test.cc)
omnilrf_add_test(cli_test SOURCES ${cli_test_sources} DEPS omnilrf::tables nlohmann_json::nlohmann_json)
add_dependencies(cli_test omnilrf)
omnilrf_add_test(determinism_test SOURCES determinism_test.cc COST 1000 TIMEOUT 1500
    DEPS omnilrf::tables nlohmann_json::nlohmann_json)
add_dependencies(determinism_test omnilrf)
add_test(NAME fetch_data_verify COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fetch_data_test.sh)
set_tests_properties(fetch_data_verify PROPERTIES LABELS unit
    ENVIRONMENT "OMNILRF_TEST_TMP=${CMAKE_BINARY_DIR}/test-tmp")
