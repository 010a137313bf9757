// Reading images with the project's error contract: a missing file, a file that is not an
// image, or an empty image ends in core::DataError("<path>: <problem>"), never in an empty
// cv::Mat that fails later.
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace omnilrf::camera {

// Reads a colour (BGR, 8-bit) image. Throws core::DataError naming the path.
cv::Mat LoadColorImage(const std::string& path);

}  // namespace omnilrf::camera
