# libFuzzer targets, one per reader of outside data (built with OMNILRF_BUILD_FUZZERS=ON and the
# `fuzz` preset: clang, the libraries with -fsanitize=fuzzer-no-link,address,undefined).
# Run them all with scripts/fuzz.sh; seeds live in corpus/<target>/.
set(omnilrf_fuzzers
  carmen_log_fuzzer|omnilrf::io
  carmen_log_gz_fuzzer|omnilrf::io
  relations_fuzzer|omnilrf::io
  trajectory_fuzzer|omnilrf::io
  tum_trajectory_fuzzer|omnilrf::io
  kitti_trajectory_fuzzer|omnilrf::io
  pairs_csv_fuzzer|omnilrf::io
  rig_file_fuzzer|omnilrf::calibration
  people_scans_fuzzer|omnilrf::io
  ros_bag_fuzzer|omnilrf::io
  scene_json_fuzzer|omnilrf::world
  option_map_fuzzer|omnilrf::core)
set(omnilrf_fuzzer_names "")
foreach(entry IN LISTS omnilrf_fuzzers)
  string(REPLACE "|" ";" parts ${entry})
  list(GET parts 0 name)
  list(GET parts 1 dep)
  if(NOT TARGET ${dep})
    message(STATUS "omnilrf: ${name} skipped (${dep} not built)")
    continue()
  endif()
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${dep} ZLIB::ZLIB)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  list(APPEND omnilrf_fuzzer_names ${name})
endforeach()
add_custom_target(fuzzers DEPENDS ${omnilrf_fuzzer_names})
