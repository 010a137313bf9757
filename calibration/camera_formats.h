// A calibrated central camera (central_calibration.h) in the formats other tools read and write:
//
//   OCamCalib   calib_results.txt of Scaramuzza's toolbox (model "scaramuzza"): the direct
//               polynomial (ss), an inverse polynomial ρ(θ) for world2cam (fitted here to the
//               model to 0.01 px over the image), the centre (row, column, 0-based), the affine
//               c, d, e and the size. Its x is our row and its z is −ours; a file with e ≠ 0 is
//               rewritten with e = 0 (scaramuzza_model.cc): its frame turned about the axis, the
//               same pixels for the turned points.
//   Kalibr      camchain.yaml of Kalibr (and basalt's import): cam0's camera_model "omni" with
//               distortion_model "radtan" (model "unified", whose skew must be 0), "eucm" or "ds"
//               (model "double-sphere"); intrinsics in Kalibr's order.
//   OpenCV      the YAML of OpenCV's omnidir calibration sample (cv::FileStorage): camera_matrix
//               (with the skew in K(0, 1)), D (k1, k2, p1, p2), xi, image_width, image_height
//               (model "unified").
//
// Exporting and importing back gives the same parameters (17 significant digits), so the same
// projections. An import has no views, no RMS and σ = NaN. Thread-safe (pure functions).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "calibration/central_calibration.h"

namespace omnilrf::calibration {

enum class CameraFormat { kOcamCalib, kKalibr, kOpenCv };

// "ocamcalib", "kalibr", "opencv".
std::vector<std::string> CameraFormatNames();
// Throws core::InvalidOptions listing the names.
CameraFormat CameraFormatFromName(std::string_view name);

// The file's text. Throws core::InvalidInput when the format cannot hold the model (OCamCalib:
// only "scaramuzza"; Kalibr: a skew ≠ 0; OpenCV: only "unified"), naming the model and the format.
std::string ExportCamera(const CentralCalibration& camera, CameraFormat format);

// Parses `text`, the file `file_name`. Throws core::DataError(file_name, line, problem) for a
// malformed file or a model omnilrf does not have (e.g. Kalibr's "pinhole"), with the line of the
// offending key where the format has lines (OpenCV's parser gives none: line 0).
CentralCalibration ImportCamera(const std::string& file_name, std::string_view text,
                                CameraFormat format);

}  // namespace omnilrf::calibration
