omnilrf_add_library(calibration
  PUBLIC_DEPS omnilrf::core omnilrf::sensors omnilrf::camera Eigen3::Eigen ${OpenCV_LIBS}
              nlohmann_json::nlohmann_json
  PRIVATE_DEPS Ceres::ceres)
