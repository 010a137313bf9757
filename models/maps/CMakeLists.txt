omnilrf_add_library(maps PUBLIC_DEPS omnilrf::core omnilrf::sensors)
