omnilrf_add_library(solvers
  PUBLIC_DEPS omnilrf::core omnilrf::sensors
  PRIVATE_DEPS Ceres::ceres NLopt::nlopt)
target_compile_options(omnilrf_solvers PRIVATE -fopenmp-simd)
add_subdirectory(peers)
