omnilrf_add_test(localization_test SOURCES localization_test.cc loop_closure_test.cc
    DEPS omnilrf::pipelines omnilrf::solvers omnilrf::world omnilrf::io)
omnilrf_add_test(localization_real_data_test SOURCES localization_real_data_test.cc
    DEPS omnilrf::pipelines omnilrf::solvers omnilrf::io omnilrf::metrics LABELS real-data)
