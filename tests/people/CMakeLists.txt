omnilrf_add_test(people_test SOURCES people_test.cc appearance_test.cc
                 DEPS omnilrf::people omnilrf::metrics omnilrf::pipelines omnilrf::io LABELS unit)
omnilrf_add_test(people_real_data_test SOURCES people_real_data_test.cc
                 DEPS nlohmann_json::nlohmann_json LABELS real-data)
add_dependencies(people_real_data_test omnilrf)
omnilrf_add_test(pedestrian_test SOURCES pedestrian_test.cc DEPS omnilrf::pipelines LABELS unit)
add_dependencies(pedestrian_test omnilrf)
omnilrf_add_test(robot_test SOURCES robot_test.cc DEPS omnilrf::pipelines LABELS unit)
add_dependencies(robot_test omnilrf)
