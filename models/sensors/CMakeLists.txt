omnilrf_add_library(sensors PUBLIC_DEPS omnilrf::core)
