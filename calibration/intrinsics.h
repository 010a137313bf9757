// Pinhole intrinsics from checkerboard views (thesis §5.5.1, Table 5.9, which used the Bouguet
// Camera Calibration Toolbox for MATLAB): corners by cv::findChessboardCorners + cornerSubPix,
// then Zhang's method as implemented by cv::calibrateCamera (Zhang 2000), with the radial k3
// fixed at 0 as in the toolbox's default (est_dist = [1 1 1 1 0]). Uncertainties are OpenCV's
// stdDeviationsIntrinsics (1σ, from the Jacobian at the optimum). Note: the toolbox's printed
// fc_error, cc_error, kc_error are "approximately three times the standard deviations"
// (Bouguet's documentation), so its "±" is a ~3σ band.
//
// Thread-safe (pure functions).
#pragma once

#include <array>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

namespace omnilrf::calibration {

struct CheckerboardOptions {
  // Inner corners per row and per column (the Bouguet sample "7x5", OpenCV's pattern size).
  int columns = 7;
  int rows = 5;
  // Side of one square; only scales the extrinsics, not the intrinsics (mm).
  double square_size_mm = 30.0;
  // Half-size of the cornerSubPix search window (px): 5 → an 11 × 11 window, suited to squares
  // of >= 15 px.
  int subpixel_half_window_px = 5;
  // When the classic detector finds no board, try OpenCV's sector-based one
  // (cv::findChessboardCornersSB, Duda & Frese 2018), which copes with the curved squares of a
  // catadioptric image; its corners are already sub-pixel.
  bool sector_based_fallback = false;

  void Validate() const;
};

struct IntrinsicsOptions {
  CheckerboardOptions board;
  // Fix k3 = 0 (the toolbox's default; k3 is not observable from a few near-fronto views).
  bool fix_k3 = true;
  // Views needed; Zhang's method needs >= 3 for a full intrinsic matrix.
  int min_views = 3;

  void Validate() const;
};

// The corners of one view in OpenCV's order (row-major over the inner corners), or nullopt when
// the board is not found.
std::optional<std::vector<cv::Point2f>> DetectCheckerboard(const cv::Mat& image,
                                                           const CheckerboardOptions& options);

struct IntrinsicsResult {
  cv::Size image_size;
  double fx_px = 0.0, fy_px = 0.0, cx_px = 0.0, cy_px = 0.0;
  // Bouguet's kc order: k1, k2, p1, p2, k3.
  std::array<double, 5> distortion{};
  // 1σ of the same fields (OpenCV stdDeviationsIntrinsics).
  double fx_stddev_px = 0.0, fy_stddev_px = 0.0, cx_stddev_px = 0.0, cy_stddev_px = 0.0;
  std::array<double, 5> distortion_stddev{};
  double rms_px = 0.0;                  // overall reprojection RMS
  std::vector<double> per_view_rms_px;  // one per view, in input order
  int views = 0;
};

// Calibrates from views' corners (each the full board). Throws core::InvalidInput for fewer
// than `min_views` views or a corner count that is not columns × rows.
IntrinsicsResult CalibrateIntrinsics(const std::vector<std::vector<cv::Point2f>>& corners,
                                     cv::Size image_size, const IntrinsicsOptions& options = {});

}  // namespace omnilrf::calibration
