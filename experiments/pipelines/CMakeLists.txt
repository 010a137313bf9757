# The chains that run the models as a system: localise a log, track people in scans, run a
# pedestrian case, and the thesis' robot end to end. Experiments (tables/) and the CLI call them.
omnilrf_add_library(pipelines
  PUBLIC_DEPS omnilrf::io omnilrf::metrics omnilrf::sensors omnilrf::world omnilrf::camera
              omnilrf::calibration omnilrf::maps omnilrf::people omnilrf::solvers)
