omnilrf_add_library(camera PUBLIC_DEPS omnilrf::core omnilrf::sensors omnilrf::world ${OpenCV_LIBS})
