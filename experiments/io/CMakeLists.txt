omnilrf_add_library(io
  PUBLIC_DEPS omnilrf::core omnilrf::sensors nlohmann_json::nlohmann_json
  PRIVATE_DEPS ZLIB::ZLIB)
