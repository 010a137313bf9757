omnilrf_add_library(solvers
  PUBLIC_DEPS omnilrf::core omnilrf::sensors
  PRIVATE_DEPS Ceres::ceres NLopt::nlopt)
