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
omnilrf_add_bench(bench_pedestrians SOURCES pedestrian_bench.cc DEPS omnilrf::pipelines)
omnilrf_add_bench(bench_localization SOURCES localization_bench.cc DEPS omnilrf::pipelines)
target_compile_definitions(bench_localization PRIVATE OMNILRF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
omnilrf_add_bench(bench_real_pairs SOURCES real_pairs_bench.cc DEPS omnilrf::metrics)
target_compile_definitions(bench_real_pairs PRIVATE OMNILRF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# pagmo2 (Debian libpagmo-dev) is optional: without it the omnilrf-vs-pagmo pso benchmark is
# left out and everything else builds as before.
find_package(Pagmo CONFIG QUIET)
if(Pagmo_FOUND)
  target_link_libraries(bench_solvers PRIVATE Pagmo::pagmo)
  target_compile_definitions(bench_solvers PRIVATE OMNILRF_HAVE_PAGMO=1)
  message(STATUS "pagmo2 ${Pagmo_VERSION}: bench_solvers compares omnilrf pso with pagmo pso")
else()
  message(STATUS "pagmo2 not found: bench_solvers skips the pagmo pso comparison")
endif()
