file(GLOB unit_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
list(FILTER unit_sources EXCLUDE REGEX "_real_data_test\\.cc$")
omnilrf_add_test(solvers_test SOURCES ${unit_sources} DEPS omnilrf::solvers)
omnilrf_add_test(solvers_real_data_test SOURCES solvers_real_data_test.cc
    DEPS omnilrf::solvers omnilrf::io omnilrf::metrics LABELS real-data)
# The solvers' unit tests once more on the portable paths (OMNILRF_KERNEL=portable: batch kernel,
# field rasterisation, residual and lattice passes), which the run above skips on an AVX2 CPU.
add_test(NAME solvers_test_portable COMMAND solvers_test)
set_tests_properties(solvers_test_portable PROPERTIES LABELS unit
    ENVIRONMENT "OMNILRF_KERNEL=portable;OMNILRF_TEST_TMP=${CMAKE_BINARY_DIR}/test-tmp")
