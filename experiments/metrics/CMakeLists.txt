omnilrf_add_library(metrics PUBLIC_DEPS omnilrf::core omnilrf::sensors omnilrf::io omnilrf::solvers omnilrf::people omnilrf::maps)
