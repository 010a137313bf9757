// The rig file, typed: one JSON object that the `omnilrf calibrate` steps fill in, one key per
// step, each step rewriting only its own key:
//   "centre"          calibrate centre          projection centre (thesis §4.2.3, Table 5.4)
//   "mirror"          calibrate mirror          hyperbolic mirror a, b, c (§4.3.2, Eq. 5.7)
//   "intrinsics"      calibrate intrinsics      pinhole fc, cc, kc (Table 5.9)
//   "unified"         calibrate unified         Mei's unified model (cv::omnidir)
//   "camera"          calibrate rig             a central camera model by bundle adjustment
//                                               (central_calibration.h), each parameter ± 1σ
//   "distance_pixel"  calibrate distance-pixel  LRF distance → image radius (Table 5.5)
//   "rotation"        calibrate rotation        LRF ↔ camera rotation offset (Table 5.6)
//   "horizon"         calibrate horizon         HPVCL radius (Fig. 5.15–5.16, Eq. 5.3–5.4)
// Every member is optional (a rig is calibrated one step at a time); a present member must have
// all its keys with the right types. Reading fails with core::DataError(file, line, problem), the
// line of the offending key or value, so a rig file with "centre": "abc" is reported as
// "rig.json:2: ...". Top-level keys this version does not know are kept as they are.
#pragma once

#include <Eigen/Core>
#include <array>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "calibration/central_calibration.h"
#include "calibration/circle_fit.h"
#include "calibration/horizon_radius.h"
#include "calibration/intrinsics.h"
#include "calibration/mirror_fit.h"
#include "calibration/polynomial_fit.h"
#include "calibration/rotation_offset.h"
#include "calibration/unified_model.h"

namespace omnilrf::calibration {

// One image's projection centre (a circle fit to the mirror rim, the inner disc or the gray
// board).
struct RigCentreImage {
  std::string image;
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();
  Eigen::Vector2d centre_stddev_px = Eigen::Vector2d::Zero();  // 1σ of the fit
  double radius_px = 0.0;
  double radius_stddev_px = 0.0;
  double residual_rms_px = 0.0;
  int points = 0;                           // edge points fitted
  std::optional<int> rays_with_rim;         // rim / inner-disc: rays that found the edge
  std::vector<Eigen::Vector2d> iterations;  // gray-board: the centre after each iteration (px)
};

// "centre": one image's circle, or the mean over several with their spread.
struct RigCentre {
  std::string feature;  // "rim", "inner-disc" or "gray-board"
  std::vector<RigCentreImage> images;
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();  // mean over images
  Eigen::Vector2d spread_px = Eigen::Vector2d::Zero();  // population σ over images (0 for one)
  double radius_px = 0.0;                               // mean over images
  double residual_rms_px = 0.0;                         // RMS of the images' residual RMS

  // The mean, spread, radius and residual over `images` (at least one).
  static RigCentre Combine(std::string feature, std::vector<RigCentreImage> images);
};

// "mirror": the hyperbola fitted to a side photograph of the mirror.
struct RigMirror {
  double a_mm = 0.0, b_mm = 0.0, c_mm = 0.0;
  std::array<double, 6> conic{};  // A..F in the photograph's pixels
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();
  double residual_rms_px = 0.0;  // Sampson RMS
  int edge_points = 0;
  double px_per_mm = 0.0;
  std::string image;
};

// "intrinsics": the pinhole calibration and the board it used.
struct RigIntrinsics {
  IntrinsicsResult result;
  CheckerboardOptions board;  // columns, rows, square_size_mm
};

// "distance_pixel": image radius (px) as a polynomial of the LRF distance (m).
struct RigDistancePixel {
  int degree = 0;
  std::vector<double> coefficients;        // ascending powers
  std::vector<double> coefficient_stddev;  // 1σ, same order
  double residual_rms_px = 0.0;
  double max_abs_residual_px = 0.0;
  int pairs = 0;
};

// "rotation": the circular mean of LRF − camera azimuth differences.
struct RigRotation {
  double offset_degrees = 0.0;
  double standard_error_degrees = 0.0;
  double stddev_degrees = 0.0;
  double arithmetic_mean_degrees = 0.0;
  std::vector<double> differences_degrees;
  int pairs = 0;
};

// "horizon": the HPVCL radius measured on an image (calibration/horizon_radius.h).
struct RigHorizon {
  std::string image;
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();  // the centre the rays start at
  double radius_px = 0.0;                               // median over azimuths (Pixel_Radius)
  double mean_abs_difference_px = 0.0;                  // mean |Current_Radius − Pixel_Radius|
  double max_abs_difference_px = 0.0;
  double error_percent = 0.0;  // Eq. 5.4: mean |difference| / Pixel_Radius · 100
  int azimuths = 0;            // rays tried
  int measured = 0;            // rays with an edge
};

struct Rig {
  std::optional<RigCentre> centre;
  std::optional<RigMirror> mirror;
  std::optional<RigIntrinsics> intrinsics;
  std::optional<UnifiedModelResult> unified;
  // The views' reprojected corners are not stored (only each view's corners and RMS).
  std::optional<CentralCalibration> camera;
  std::optional<RigDistancePixel> distance_pixel;
  std::optional<RigRotation> rotation;
  std::optional<RigHorizon> horizon;
  nlohmann::json other = nlohmann::json::object();  // keys this version does not know
};

// The rig file's members from the calibration steps' results: one conversion each, shared by
// `omnilrf calibrate` and the chain on renders (experiments/pipelines/rig_calibration.h).
RigCentreImage CentreImageFromFit(std::string image, const CircleFitResult& fit);
RigMirror MirrorFromFit(const MirrorFit& fit, double px_per_mm, std::string image);
RigDistancePixel DistancePixelFromFit(const PolynomialFit& fit);

// The distance → pixel curve a calibrated central camera implies for an LRF whose scan plane lies
// `lrf_below_viewpoint_m` from the camera's single viewpoint along the direction its principal
// point sees (a rig whose image centre sees the floor, as the thesis' camera looking up into its
// mirror: the LRF's height below the viewpoint). At each of `samples` distances spread over
// [min_m, max_m] the mean image radius about the principal point of that circle of the scan
// plane (36 azimuths), and the polynomial of `degree` fitted to them (`pairs` = samples; the
// residuals are the polynomial's misfit and the camera's anisotropy). Throws core::InvalidInput
// for a broken range or a distance the camera does not image.
RigDistancePixel DistancePixelFromCamera(const CentralCalibration& camera,
                                         double lrf_below_viewpoint_m, double min_m, double max_m,
                                         int degree = 4, int samples = 50);

// The shape of the hyperbolic mirror a unified camera's ξ implies (Barreto & Araujo 2001: ξ =
// d / √(d² + 4p²), d the distance of the foci, 4p the latus rectum): for Z²/b² − R²/a² = 1 (b
// along the axis, calibration/mirror_fit.h's convention) a / b and c / b, c = √(a² + b²). The
// scale needs a length (calibrate mirror fits a, b from a side view). nullopt outside 0 < ξ < 1
// (a parabola or a plane, no hyperbola).
struct MirrorShape {
  double a_over_b = 0.0;
  double c_over_b = 0.0;
};
std::optional<MirrorShape> HyperbolicMirrorShapeFromXi(double xi);
RigRotation RotationFromFit(const RotationOffset& offset);
RigHorizon HorizonFromMeasurement(const HorizonRadius& horizon, std::string image,
                                  const Eigen::Vector2d& centre_px);

// Parses `text` as the rig file `file_name`. Throws core::DataError(file_name, line, problem) when
// it is not JSON (the line of the first error), not an object, or a member lacks a key or holds
// a wrong type (the line of that member or value).
Rig ParseRig(const std::string& file_name, std::string_view text);

// The rig file's JSON (the inverse of ParseRig); one member's JSON, as `calibrate --json` writes.
nlohmann::json ToJson(const Rig& rig);
nlohmann::json ToJson(const RigCentre& centre);
nlohmann::json ToJson(const RigMirror& mirror);
nlohmann::json ToJson(const RigIntrinsics& intrinsics);
nlohmann::json ToJson(const UnifiedModelResult& unified);
// The keys of `calibrate rig --json`, the same for every model: "model", "rms_px",
// "mean_error_px", "views_used" (a count), "views_rejected" [{"view", "why"}], "views" [{"view",
// "corners", "rms_px"}], "principal_point_px", "principal_point_sigma_px", "parameter_names",
// "parameters", "parameter_sigma", "image_size", "initial_horizon_radius_px".
nlohmann::json ToJson(const CentralCalibration& camera);
nlohmann::json ToJson(const RigDistancePixel& distance_pixel);
nlohmann::json ToJson(const RigRotation& rotation);
nlohmann::json ToJson(const RigHorizon& horizon);

}  // namespace omnilrf::calibration
