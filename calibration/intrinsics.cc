#include "calibration/intrinsics.h"

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "models/core/error.h"

namespace omnilrf::calibration {
namespace {

[[noreturn]] void Fail(const char* type, const std::string& field, double value, const char* rule) {
  throw core::InvalidOptions(std::string(type) + "::" + field + " = " + std::to_string(value) +
                             "; " + rule);
}

}  // namespace

void CheckerboardOptions::Validate() const {
  if (columns < 2) Fail("CheckerboardOptions", "columns", columns, "must be >= 2");
  if (rows < 2) Fail("CheckerboardOptions", "rows", rows, "must be >= 2");
  if (!(square_size_mm > 0.0)) {
    Fail("CheckerboardOptions", "square_size_mm", square_size_mm, "must be > 0");
  }
  if (subpixel_half_window_px < 1) {
    Fail("CheckerboardOptions", "subpixel_half_window_px", subpixel_half_window_px, "must be >= 1");
  }
}

void IntrinsicsOptions::Validate() const {
  board.Validate();
  if (min_views < 3) Fail("IntrinsicsOptions", "min_views", min_views, "must be >= 3");
}

std::optional<std::vector<cv::Point2f>> DetectCheckerboard(const cv::Mat& image,
                                                           const CheckerboardOptions& options) {
  options.Validate();
  if (image.empty()) throw core::InvalidInput("DetectCheckerboard: empty image");
  cv::Mat gray;
  if (image.channels() == 3) {
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  } else {
    gray = image;
  }
  const cv::Size pattern(options.columns, options.rows);
  std::vector<cv::Point2f> corners;
  const bool found = cv::findChessboardCorners(
      gray, pattern, corners,
      cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_FAST_CHECK);
  const size_t expected = static_cast<size_t>(options.columns * options.rows);
  if (!found || corners.size() != expected) {
    if (options.sector_based_fallback &&
        cv::findChessboardCornersSB(
            gray, pattern, corners,
            cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_EXHAUSTIVE | cv::CALIB_CB_ACCURACY) &&
        corners.size() == expected) {
      return corners;
    }
    return std::nullopt;
  }
  const int w = options.subpixel_half_window_px;
  cv::cornerSubPix(gray, corners, cv::Size(w, w), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-4));
  return corners;
}

IntrinsicsResult CalibrateIntrinsics(const std::vector<std::vector<cv::Point2f>>& corners,
                                     cv::Size image_size, const IntrinsicsOptions& options) {
  options.Validate();
  if (static_cast<int>(corners.size()) < options.min_views) {
    throw core::InvalidInput("CalibrateIntrinsics: " + std::to_string(corners.size()) +
                             " views with a detected board; at least " +
                             std::to_string(options.min_views) + " are needed");
  }
  const size_t expected = static_cast<size_t>(options.board.columns * options.board.rows);
  std::vector<cv::Point3f> board;
  for (int r = 0; r < options.board.rows; ++r) {
    for (int c = 0; c < options.board.columns; ++c) {
      board.emplace_back(static_cast<float>(c * options.board.square_size_mm),
                         static_cast<float>(r * options.board.square_size_mm), 0.0f);
    }
  }
  for (size_t v = 0; v < corners.size(); ++v) {
    if (corners[v].size() != expected) {
      throw core::InvalidInput("CalibrateIntrinsics: view " + std::to_string(v) + " has " +
                               std::to_string(corners[v].size()) + " corners; expected " +
                               std::to_string(expected));
    }
  }
  const std::vector<std::vector<cv::Point3f>> object(corners.size(), board);
  cv::Mat camera_matrix = cv::Mat::eye(3, 3, CV_64F), distortion = cv::Mat::zeros(5, 1, CV_64F);
  std::vector<cv::Mat> rvecs, tvecs;
  cv::Mat std_intrinsics, std_extrinsics, per_view;
  const int flags = options.fix_k3 ? cv::CALIB_FIX_K3 : 0;
  IntrinsicsResult result;
  try {
    result.rms_px = cv::calibrateCamera(
        object, corners, image_size, camera_matrix, distortion, rvecs, tvecs, std_intrinsics,
        std_extrinsics, per_view, flags,
        cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-12));
  } catch (const cv::Exception& e) {
    throw core::InvalidInput(std::string("CalibrateIntrinsics: OpenCV calibrateCamera failed: ") +
                             e.what());
  }
  result.image_size = image_size;
  result.views = static_cast<int>(corners.size());
  result.fx_px = camera_matrix.at<double>(0, 0);
  result.fy_px = camera_matrix.at<double>(1, 1);
  result.cx_px = camera_matrix.at<double>(0, 2);
  result.cy_px = camera_matrix.at<double>(1, 2);
  for (int i = 0; i < 5; ++i) result.distortion[i] = distortion.at<double>(i);
  // stdDeviationsIntrinsics: fx, fy, cx, cy, k1, k2, p1, p2, k3, ...
  auto sd = [&](int i) { return i < std_intrinsics.rows ? std_intrinsics.at<double>(i) : 0.0; };
  result.fx_stddev_px = sd(0);
  result.fy_stddev_px = sd(1);
  result.cx_stddev_px = sd(2);
  result.cy_stddev_px = sd(3);
  for (int i = 0; i < 5; ++i) result.distortion_stddev[i] = sd(4 + i);
  for (int v = 0; v < per_view.rows; ++v) result.per_view_rms_px.push_back(per_view.at<double>(v));
  return result;
}

}  // namespace omnilrf::calibration
