file(GLOB unit_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
list(FILTER unit_sources EXCLUDE REGEX "_real_data_test\\.cc$")
omnilrf_add_test(solvers_test SOURCES ${unit_sources} DEPS omnilrf::solvers)
omnilrf_add_test(solvers_real_data_test SOURCES solvers_real_data_test.cc
    DEPS omnilrf::solvers omnilrf::io omnilrf::metrics LABELS real-data)
