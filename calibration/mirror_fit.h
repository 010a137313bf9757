// The hyperbolic mirror from a side photograph of it (thesis §4.3.2 Fig. 4.22–4.23, §5.5.1
// Fig. 5.32, Eq. 5.7–5.8): select the mirror's region, Canny edges (Gonzalez & Woods 2008), refine
// each edge point to sub-pixel along its gradient (a parabola through the gradient magnitude),
// drop the flat top cut of the mirror, and fit a hyperbola (calibration/hyperbola_fit.h). The
// semi-axes in pixels become a, b, c in millimetres through the photograph's scale. The mirror
// axis must be roughly vertical in the image (the transverse axis is b).
//
// Deviation: the thesis fitted Canny's integer edge pixels; the sub-pixel step (on by default)
// is what brings a and b within 1 % on a rendered profile, because a and b are strongly
// correlated on the short arc a real mirror shows.
//
// Pure function; thread-safe.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "calibration/hyperbola_fit.h"

namespace omnilrf::calibration {

struct MirrorFitOptions {
  // Scale of the photograph (px per mm at the mirror); required.
  double px_per_mm = 0.0;
  // Where the mirror is (the thesis selects it by hand, Fig. 4.22b); the whole image when unset.
  std::optional<cv::Rect> region;
  // Canny thresholds on the 8-bit gradient (OpenCV's L2 gradient), after a Gaussian of σ below.
  double canny_low = 40.0;
  double canny_high = 100.0;
  double smoothing_sigma_px = 1.0;
  // Edge points within this many rows of the topmost edge row are the mirror's flat top cut,
  // not the hyperbola (px).
  int top_margin_px = 6;
  bool subpixel = true;
  HyperbolaFitOptions fit;
  // Edges that scatter more than this about the fitted curve are not a mirror profile (px; a
  // rendered profile gives ~0.1 px).
  double max_residual_rms_px = 2.0;

  // Throws core::InvalidOptions naming the field.
  void Validate() const;
};

struct MirrorFit {
  double a_mm = 0.0;                            // radial semi-axis
  double b_mm = 0.0;                            // vertical semi-axis
  double c_mm = 0.0;                            // √(a² + b²): the foci are 2c apart
  HyperbolaFit hyperbola;                       // in pixels
  std::vector<Eigen::Vector2d> edge_points_px;  // the points fitted
};

// Throws core::InvalidInput for an empty image, core::Error when too few edges are found or they
// do not lie on one hyperbola.
MirrorFit FitMirrorProfile(const cv::Mat& image, const MirrorFitOptions& options);

// The overlay a person checks: the photograph, the fitted edge points and the fitted hyperbola.
cv::Mat DrawMirrorOverlay(const cv::Mat& image, const MirrorFit& fit);

}  // namespace omnilrf::calibration
