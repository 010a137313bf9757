omnilrf_add_library(sweep PUBLIC_DEPS omnilrf::core omnilrf::io omnilrf::metrics omnilrf::solvers)
