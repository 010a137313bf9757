# The one program. Every *_command.cc here is a subcommand (added to the program in main.cc).
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(omnilrf ${cli_sources})
target_link_libraries(omnilrf PRIVATE omnilrf::tables omnilrf::pipelines omnilrf::io omnilrf::figures omnilrf::metrics
                      omnilrf::sweep omnilrf::world omnilrf::sensors omnilrf::camera
                      omnilrf::calibration CLI11::CLI11)
if(TARGET omnilrf_solvers)
  target_link_libraries(omnilrf PRIVATE omnilrf::solvers)
endif()
target_compile_definitions(omnilrf PRIVATE OMNILRF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(omnilrf PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
omnilrf_target_warnings(omnilrf)
omnilrf_unity(omnilrf)
install(TARGETS omnilrf RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
