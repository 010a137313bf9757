// The unified (Mei & Rives 2007) omnidirectional camera model by OpenCV's cv::omnidir::calibrate
// (opencv_contrib ccalib, as shipped in Debian's OpenCV 4.6): a cross-check of the rig's
// projection centre from checkerboard corners, independent of the mirror-rim and gray-board
// searches (thesis §4.2.3), which need no target.
//
// Trap handled here: OpenCV 4.6 drops, silently, every view whose initial reprojection error is
// >= 100 px, and fails with an unrelated assertion when it drops them all. The views kept are
// reported (OpenCV's `idx` output), and too few views is a clear error.
//
// Thread-safe (pure function).
#pragma once

#include <array>
#include <opencv2/core.hpp>
#include <span>
#include <string>
#include <vector>

namespace omnilrf::calibration {

struct UnifiedView {
  std::string name;                   // for messages and reports
  std::vector<cv::Point3f> object;    // board coordinates (any unit, Z = 0)
  std::vector<cv::Point2f> image_px;  // 0-based pixels, same order
};

// A view from parallel arrays of board points (x, y, z) and their pixels (u, v), e.g. the
// columns of a corner table (experiments/io/corners_csv.h). Sizes are checked by the calibration.
UnifiedView MakeUnifiedView(std::string name, std::span<const double> board_x,
                            std::span<const double> board_y, std::span<const double> board_z,
                            std::span<const double> u_px, std::span<const double> v_px);

struct UnifiedModelOptions {
  // OpenCV's termination: iterations and relative change.
  int max_iterations = 300;
  double epsilon = 1e-8;
  // Skew fixed at 0 (a modern sensor has none).
  bool fix_skew = true;
  // Fewer kept views than this is an error.
  int min_views = 3;

  void Validate() const;
};

struct UnifiedModelResult {
  cv::Size image_size;
  double fx_px = 0.0, fy_px = 0.0, cx_px = 0.0, cy_px = 0.0, skew = 0.0;
  double xi = 0.0;                     // the mirror parameter (1 for a parabola, < 1 hyperbola)
  std::array<double, 4> distortion{};  // k1, k2, p1, p2
  double rms_px = 0.0;
  std::vector<std::string> used_views;  // the views OpenCV kept, in input order
  int given_views = 0;
};

// Throws core::InvalidInput for views with fewer than 4 corners or mismatched sizes, and
// core::DataError("unified model", 0, ...) when fewer than min_views survive OpenCV's
// initialisation or the solve fails.
UnifiedModelResult CalibrateUnifiedModel(const std::vector<UnifiedView>& views,
                                         const cv::Size& image_size,
                                         const UnifiedModelOptions& options = {});

}  // namespace omnilrf::calibration
