// The camera part of `omnilrf calibrate rig` (issue 20): from a folder of checkerboard images of a
// catadioptric rig to a central camera model with uncertainties, every view accounted for.
//
//   1. the mirror rim's circle in every image (calibration/rim_detector.h): the start's centre and
//      the rig file's "centre";
//   2. the board's corners: a corner table (experiments/io/corners_csv.h) or found in each image
//      (calibration/intrinsics.h DetectCheckerboard); an image without the board is a rejected
//      view, named;
//   3. optionally (refine_corners), each view's corners refined on its image
//      (calibration/corner_refinement.h), seeded by the table's or the detector's;
//   4. each model asked for fitted by bundle adjustment (calibration/central_calibration.h); with
//      no model named, every model is fitted and the one with the least RMS is chosen (a fixed
//      rule, not tuned to an input).
//
// Deterministic; thread-safe (pure function of its inputs).
#pragma once

#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "calibration/central_calibration.h"
#include "calibration/corner_refinement.h"
#include "calibration/rig.h"

namespace omnilrf::pipelines {

struct CameraCalibrationInput {
  std::string images_dir;  // *.jpg, *.jpeg, *.png, *.bmp, in name order
  int board_columns = 0;   // inner corners
  int board_rows = 0;
  double square_mm = 30.0;  // detected boards: the board's unit
  std::string corners_csv;  // instead of detection (its own board units)
  // Where the classic detector finds no board, try the sector-based one too
  // (CheckerboardOptions::sector_based_fallback). Off: on mei-gsoc2015 it finds the board in the
  // six images the classic one misses, but its corners there reproject worse.
  bool sector_based_fallback = false;
  // Refine every view's corners on its own image (a view of the table without an image of its
  // name is an error). On by default: on both real sets (real-omni-models) the saddle-point fit
  // lowers the RMS of every model and of cv::omnidir on the same corners alike — the corners get
  // better, not the fit — VMR's reference table included (0.333 → 0.290 px, unified). Off: the
  // table's corners are taken as they are.
  bool refine_corners = true;
  calibration::CornerRefinementOptions refinement;
  std::string model;  // empty: every model, the least RMS chosen
  // fixed_parameters: each model fixes those it has; a name no model fitted has is an error.
  calibration::CentralCalibrationOptions options;
};

struct CameraCalibrationRun {
  std::vector<std::string> images;  // paths, in name order
  cv::Size image_size;
  std::optional<calibration::RigCentre> rim;      // the images whose rim was found
  std::vector<calibration::RejectedView> no_rim;  // images whose rim was not (why)
  std::vector<calibration::UnifiedView> views;    // the corners given to the models
  // With refine_corners: corners left at their seed and the mean shift of the others (px),
  // over every view.
  int refinement_kept_seeds = 0;
  double refinement_mean_shift_px = 0.0;
  std::vector<calibration::CentralCalibration> fits;  // per model tried, in CentralModelNames order
  size_t best = 0;                                    // index into fits

  const calibration::CentralCalibration& Best() const { return fits.at(best); }
};

// Throws core::DataError(images_dir, 0, ...) for a folder without images, images of different
// sizes, or no image with the board; core::DataError(corners_csv, line, ...) for a malformed
// table; core::InvalidOptions for an unknown model or broken options.
CameraCalibrationRun CalibrateCameraFromImages(const CameraCalibrationInput& input);

// The images of `dir` (see CameraCalibrationInput::images_dir); throws core::DataError(dir, 0,
// ...) when it is not a folder or holds none.
std::vector<std::string> ImageFiles(const std::string& dir);

// Corners in the file OpenCV's omnidir tutorial keeps them in (cv::FileStorage XML or YAML with
// `objectPoints` and `imagePoints`, one matrix of board points / pixels per view, and
// `imageSize`): the views, named "view0", "view1", ..., and the image size. Throws
// core::DataError(path, 0, ...) naming what is missing or inconsistent.
std::vector<calibration::UnifiedView> ReadOmnidirCorners(const std::string& path,
                                                         cv::Size* image_size);

}  // namespace omnilrf::pipelines
