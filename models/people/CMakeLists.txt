omnilrf_add_library(people PUBLIC_DEPS omnilrf::core omnilrf::sensors omnilrf::camera ${OpenCV_LIBS})
