omnilrf_add_library(io
  PUBLIC_DEPS omnilrf::core omnilrf::sensors nlohmann_json::nlohmann_json ${OpenCV_LIBS}
  PRIVATE_DEPS ZLIB::ZLIB)
