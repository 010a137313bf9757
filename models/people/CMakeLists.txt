omnilrf_add_library(people PUBLIC_DEPS omnilrf::core omnilrf::sensors ${OpenCV_LIBS})
