#include "models/camera/image_io.h"

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "models/core/error.h"

namespace omnilrf::camera {

cv::Mat LoadColorImage(const std::string& path) {
  std::error_code error;
  if (!std::filesystem::exists(path, error)) throw core::DataError(path, 0, "no such file");
  if (std::filesystem::is_directory(path, error)) {
    throw core::DataError(path, 0, "is a directory, not an image");
  }
  cv::Mat image;
  try {
    image = cv::imread(path, cv::IMREAD_COLOR);
  } catch (const cv::Exception& e) {
    throw core::DataError(path, 0, std::string("cannot decode image: ") + e.what());
  }
  if (image.empty()) {
    throw core::DataError(path, 0, "not a readable image (unknown format or corrupt file)");
  }
  return image;
}

}  // namespace omnilrf::camera
