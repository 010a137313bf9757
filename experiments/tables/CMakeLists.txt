configure_file(${CMAKE_CURRENT_SOURCE_DIR}/build_info.h.in
               ${PROJECT_BINARY_DIR}/generated/omnilrf/build_info.h @ONLY)
omnilrf_add_library(tables
  PUBLIC_DEPS omnilrf::pipelines omnilrf::io omnilrf::figures omnilrf::metrics omnilrf::sensors omnilrf::world
              omnilrf::camera omnilrf::calibration omnilrf::maps omnilrf::solvers)
