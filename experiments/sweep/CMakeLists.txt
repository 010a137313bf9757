omnilrf_add_library(sweep
  PUBLIC_DEPS omnilrf::core omnilrf::io omnilrf::figures omnilrf::metrics omnilrf::solvers)
