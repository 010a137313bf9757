# Google Benchmark programs: `ctest -L benchmark` runs each briefly; run the binaries for numbers.
function(omnilrf_add_bench name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} benchmark::benchmark)
  omnilrf_target_warnings(${name})
  add_test(NAME ${name} COMMAND ${name} --benchmark_min_time=0.01)
  set_tests_properties(${name} PROPERTIES LABELS benchmark)
endfunction()

omnilrf_add_bench(bench_raycast SOURCES raycast_bench.cc DEPS omnilrf::sensors omnilrf::world)
omnilrf_add_bench(bench_solvers SOURCES solvers_bench.cc DEPS omnilrf::solvers)
