omnilrf_add_test(localization_test DEPS omnilrf::tables omnilrf::solvers omnilrf::world omnilrf::io)
