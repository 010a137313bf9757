omnilrf_add_library(calibration
  PUBLIC_DEPS omnilrf::core omnilrf::sensors omnilrf::people omnilrf::camera Eigen3::Eigen ${OpenCV_LIBS}
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
