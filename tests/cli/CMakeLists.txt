omnilrf_add_test(cli_test DEPS omnilrf::tables nlohmann_json::nlohmann_json)
add_dependencies(cli_test omnilrf)
