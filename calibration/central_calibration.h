// Calibrating a central camera model (central_model.h) from checkerboard corners: a bundle
// adjustment over the model's parameters and every board's pose (Ceres, Levenberg–Marquardt,
// Huber loss on each corner's reprojection error in pixels), as OCamCalib's and Mei's toolboxes
// refine their linear starts (Scaramuzza et al. 2006 §4, Mei & Rives 2007 §4).
//
// Start without the user's help: the centre at `initial_centre_px` (the mirror rim's centre,
// rim_detector.h, when the caller has the images; else the image centre); the model at
// CentralModel::ParabolicParameters for each horizon radius of a geometric sweep, each view's pose
// from its corners' rays (board_pose.h), the radius whose views reproject best (median of the
// views' RMS) kept. Then the adjustment; a view whose RMS exceeds
// max(reject_min_rms_px, reject_rms_multiple × the median view RMS) is dropped, named with the
// reason, and the adjustment rerun; a view dropped before (too few corners, no pose) is named too.
// Nothing is dropped silently: every input view is in `views` or in `rejected`.
//
// Optional terms (CentralModel::OptionalTerms): after the full fit, each group is refitted held
// at 0 from the fit's parameters; the group stays at 0 (named in `held_terms`, σ 0) when the rise
// of the squared error is not significant (a likelihood-ratio test): terms the corners cannot
// tell from the model's geometry would otherwise wander along a valley with them, and their
// linearised σ with it.
//
// Uncertainty: the covariance of the parameters from Ceres (J^T J)^-1 at the optimum, scaled by
// the residual variance Σ r² / (2 N − unknowns); `parameter_sigma` is its diagonal's square root.
//
// Deterministic (no randomness, one thread). Thread-safe (pure function).
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "calibration/central_model.h"
#include "calibration/unified_model.h"
#include "models/core/option_schema.h"

namespace omnilrf::calibration {

struct CentralCalibrationOptions {
  // The centre the start assumes (px); the image centre when unset.
  std::optional<Eigen::Vector2d> initial_centre_px;
  // Horizon radii tried by the start, as fractions of the image's short side (a geometric sweep):
  // wide enough for any mirror that fills 20 %–200 % of the frame.
  double sweep_min_fraction = 0.1;
  double sweep_max_fraction = 2.0;
  int sweep_steps = 48;
  // Huber scale of the reprojection error (px): corner noise is a few tenths of a pixel, so a
  // corner a pixel off is down-weighted.
  double huber_px = 1.0;
  int max_iterations = 500;
  // A view is dropped when its RMS exceeds both the floor and the multiple of the median view RMS.
  double reject_rms_multiple = 5.0;
  double reject_min_rms_px = 1.0;
  // Fewer views than this (after rejections) is an error.
  int min_views = 3;
  // Parameters held at their start (by name, e.g. "skew" for Kalibr's omni-radtan, which has
  // none); their σ is 0. Not a key=value option.
  std::vector<std::string> fixed_parameters;
  // The start instead of the sweep (one value per model parameter, e.g. an earlier calibration):
  // each view posed from its corners' rays under it. With every parameter fixed, the adjustment
  // fits the board poses alone — that camera checked on other views. Not a key=value option.
  std::optional<std::vector<double>> initial_parameters;
  // A group of the model's optional terms (CentralModel::OptionalTerms, e.g. the unified model's
  // radial distortion) is kept only if holding it at 0 raises the squared reprojection error by
  // more than the chi-square quantile of this upper-tail probability (its parameters as degrees
  // of freedom, the residual variance of the full fit as scale): a likelihood-ratio test, group
  // by group in the model's order. 0 keeps every term.
  double term_significance = 0.01;

  template <typename Visitor>
  void Visit(Visitor& v) {
    v("sweep_min_fraction", sweep_min_fraction, "", "smallest horizon radius tried / short side",
      core::GreaterThan(0.0));
    v("sweep_max_fraction", sweep_max_fraction, "", "largest horizon radius tried / short side",
      core::GreaterThan(0.0));
    v("sweep_steps", sweep_steps, "", "horizon radii tried", core::AtLeast(2));
    v("huber_px", huber_px, "px", "Huber scale of the reprojection error", core::GreaterThan(0.0));
    v("max_iterations", max_iterations, "", "Levenberg-Marquardt iterations", core::AtLeast(1));
    v("reject_rms_multiple", reject_rms_multiple, "", "view dropped above this x median RMS",
      core::GreaterThan(1.0));
    v("reject_min_rms_px", reject_min_rms_px, "px", "never drop a view below this RMS",
      core::AtLeast(0.0));
    v("min_views", min_views, "", "views needed", core::AtLeast(1));
    v("term_significance", term_significance, "",
      "optional terms kept only if significant at this level (0 = keep all)",
      core::InRange(0.0, 0.5));
  }
  void Validate() const;
};

struct CalibratedView {
  std::string name;
  int corners = 0;
  double rms_px = 0.0;
  Eigen::Vector3d rotation = Eigen::Vector3d::Zero();     // board → camera, angle-axis (rad)
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();  // board units
  std::vector<Eigen::Vector2d> reprojected_px;            // corner order of the input
};

struct RejectedView {
  std::string view;
  std::string why;
};

// An optional term group the corners did not need, held at 0 (CentralCalibrationOptions::
// term_significance): the rise of Σ r² it costs over the residual variance, against the threshold.
struct HeldTerms {
  std::string group;
  std::vector<std::string> parameters;
  double statistic = 0.0;  // (Σ r² held − Σ r² free) / residual variance
  double threshold = 0.0;  // the chi-square quantile with parameters.size() degrees of freedom
};

struct CentralCalibration {
  std::string model;
  std::vector<std::string> parameter_names;
  std::vector<double> parameters;
  std::vector<double> parameter_sigma;  // 1σ, same order
  cv::Size image_size;
  double rms_px = 0.0;                // √(mean |r|²) over every corner of the views used
  double mean_error_px = 0.0;         // mean |r| (what cv::omnidir::calibrate returns as its "RMS")
  std::vector<CalibratedView> views;  // used, in input order
  std::vector<RejectedView> rejected;
  std::vector<HeldTerms> held_terms;       // the optional terms held at 0, in the model's order
  double initial_horizon_radius_px = 0.0;  // the start the sweep chose
  int iterations = 0;
  std::string termination;  // Ceres' brief report of the last adjustment

  Eigen::Vector2d PrincipalPointPx() const;
  Eigen::Vector2d PrincipalPointSigmaPx() const;
};

// The options that check `camera` on other views: started at its parameters, every one of them
// fixed, so only the board poses are fitted; one view suffices.
CentralCalibrationOptions HeldFixedOptions(const CentralCalibration& camera);

// Throws core::InvalidOptions for broken options, core::InvalidInput for an unknown-size image or
// a view with unequal point counts, and core::DataError("<model> model", 0, ...) when fewer than
// min_views views remain (the message names each rejected view and why).
CentralCalibration CalibrateCentralModel(const CentralModel& model,
                                         const std::vector<UnifiedView>& views,
                                         const cv::Size& image_size,
                                         const CentralCalibrationOptions& options = {});

}  // namespace omnilrf::calibration
