// The thesis' projection-centre search (§4.2.3 Fig. 4.7–4.8, §5.2.2 II Fig. 5.13, Table 5.4):
// from a guess (the image centre), cut the image around it, keep the gray floor board's pixels by
// an RGB threshold, grow the region from a seed next to the guess, fill its holes (the camera's
// own reflection, feet, noise), fit a circle (x − c1)² + (y − c2)² = R² (Eq. 4.6) to the region's
// outer boundary by least squares (Gander et al. 1994, calibration/circle_fit.h), and repeat from
// the fitted centre until it stops moving. Each iteration is recorded (Table 5.4's columns).
//
// Needs a round gray board centred under the rig (camera::AddRoundFloorBoard): its outline
// images to a circle about the projection centre. Deviations from the thesis: the thesis does not
// say how it cut the image ("the lower image is cut") or where it seeded the growth; here the cut
// keeps a disc of `cut_radius_px` about the current centre and the seed is the first board pixel
// met walking from that centre along +v (downwards). The thesis prints its final result rounded
// to whole pixels (530, 394); here the last fit is the result.
//
// Pure function of the image and options; thread-safe.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "calibration/circle_fit.h"

namespace omnilrf::calibration {

struct CentreSearchOptions {
  // The guess; the image centre ((w − 1)/2, (h − 1)/2 rounded: (512, 384) at 1024 × 768, as the
  // thesis' Table 5.4) when unset.
  std::optional<Eigen::Vector2d> initial_centre_px;
  // The cut: only pixels within this radius of the current centre are considered (px).
  double cut_radius_px = 200.0;
  // RGB threshold of "gray": max − min channel ≤ this (8-bit levels) and the mean channel level
  // inside [min_level, max_level]. The darkened board is ~55 gray levels, the beige floor has a
  // channel spread of ~25.
  int max_channel_spread = 12;
  int min_level = 20;
  int max_level = 160;
  // A board pixel seeds the growth when this many of its 3 × 3 neighbours also pass (noise guard).
  int seed_support = 8;
  int max_iterations = 10;
  // Stop when the centre moves less than this (px).
  double tolerance_px = 0.01;
  CircleFitOptions fit;
  // A board outline that scatters more than this about its circle is not a round board (px; a
  // rendered board's pixel outline scatters by ~0.3 px).
  double max_residual_rms_px = 2.0;

  // Throws core::InvalidOptions naming the field.
  void Validate() const;
};

struct CentreSearchIteration {
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();
  double radius_px = 0.0;  // 0 for the initial guess
  double residual_rms_px = 0.0;
  size_t boundary_points = 0;
};

struct CentreSearchResult {
  CircleFitResult fit;  // the last fit: centre ± 1σ, radius
  // iterations[0] is the guess, then one entry per fit.
  std::vector<CentreSearchIteration> iterations;
  bool converged = false;
  cv::Mat region;                         // the filled board region of the last iteration (8U)
  std::vector<Eigen::Vector2d> boundary;  // its outer boundary (px)
};

// Throws core::InvalidInput for an empty or non-BGR image, core::Error ("no gray board ...")
// when no board pixel is found from the centre or the region's outline is not a circle.
CentreSearchResult SearchProjectionCentre(const cv::Mat& bgr,
                                          const CentreSearchOptions& options = {});

}  // namespace omnilrf::calibration
