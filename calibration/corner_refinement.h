// Sub-pixel refinement of checkerboard corners on the image itself, seeded by corners found
// elsewhere (a reference table, a detector): the saddle-point fit of Lucchese & Mitra 2002
// ("Using saddle points for subpixel feature detection in camera calibration targets", APCCAS).
// Low-pass filtered, the intensity around a checkerboard corner is a hyperbolic paraboloid whose
// saddle is the corner; a quadratic z = a x² + b xy + c y² + d x + e y + f is fitted (least
// squares, Gaussian-weighted) to the blurred image in a window about the current estimate, the
// estimate moved to its saddle (∇z = 0), and the fit repeated there until the step is below
// `epsilon_px`.
//
// Why a saddle fit and a small window in a catadioptric image: the squares of a board seen in a
// hyperbolic mirror shrink and curve from one side of the board to the other, so methods that
// assume straight edges through the corner across a large window (cv::cornerSubPix's gradient
// orthogonality, Förstner & Gülch 1987) are biased where the board bends. The saddle model holds
// only where the blur has made the corner smooth — within about 3 × the blur's scale (the 1 px
// Gaussian here combined with the lens' own ~1 px spread: 3 √2 ≈ 4 px) — so the window is that
// size whatever the squares' size, and never more than half-way to the nearest other corner (its
// edges must stay out). Measured on the real sets (real-omni-models), the unified model's RMS:
// VMR 0.333 px on the reference corners → 0.290 px refined; mei-gsoc2015 0.356 px on OpenCV's
// detected corners → 0.345 px; the result changes by < 0.005 px for a blur of 0.7–1.3 px or a
// half window of 3–6 px on VMR (mei-gsoc2015 prefers the smaller windows). cv::cornerSubPix with
// a window half-way to the nearest corner (at most 8 px) gave 0.321 and 0.350 px; with larger
// windows both sets got worse.
//
// A corner whose blurred neighbourhood is not a saddle (the fit's Hessian is not indefinite),
// that the fit moves farther than `max_shift_px` from its seed, or whose window leaves the image
// keeps its seed; the count is reported.
//
// Deterministic; thread-safe (pure function).
#pragma once

#include <opencv2/core.hpp>
#include <span>
#include <vector>

#include "models/core/option_schema.h"

namespace omnilrf::calibration {

struct CornerRefinementOptions {
  // Standard deviation of the Gaussian low-pass filter applied first (px): it turns the corner's
  // step edges into a smooth saddle and averages out a JPEG's block noise.
  double blur_sigma_px = 1.0;
  // Half-size of the fitted window (px): see the file comment (3 × the combined blur scale).
  int half_window_px = 4;
  // ... but at most this fraction of the distance to the nearest other corner, so that corner's
  // edges stay out of the window (squares smaller than 8 px), and at least `min_half_window_px`
  // (a quadratic needs a 5 × 5 window at least).
  double max_window_fraction = 0.5;
  int min_half_window_px = 2;
  // A refined corner farther than this from its seed is not believed (px): reference corners and
  // a detector's are good to a few tenths of a pixel.
  double max_shift_px = 1.5;
  // The fit's iterations and the step (px) below which it stops.
  int max_iterations = 20;
  double epsilon_px = 1e-4;

  template <typename Visitor>
  void Visit(Visitor& v) {
    v("blur_sigma_px", blur_sigma_px, "px", "Gaussian low-pass before the fit",
      core::GreaterThan(0.0));
    v("half_window_px", half_window_px, "px", "half-size of the fitted window", core::AtLeast(1));
    v("max_window_fraction", max_window_fraction, "", "half window / nearest-corner distance",
      core::GreaterThan(0.0));
    v("min_half_window_px", min_half_window_px, "px", "smallest half window", core::AtLeast(1));
    v("max_shift_px", max_shift_px, "px", "a corner moved farther keeps its seed",
      core::GreaterThan(0.0));
    v("max_iterations", max_iterations, "", "fit iterations", core::AtLeast(1));
    v("epsilon_px", epsilon_px, "px", "step to stop at", core::GreaterThan(0.0));
  }
  // Throws core::InvalidOptions naming the field.
  void Validate() const;
};

struct RefinedCorners {
  std::vector<cv::Point2f> corners;  // same order as the seeds
  int kept_seeds = 0;                // corners left at their seed (see the file comment)
  double mean_shift_px = 0.0;        // mean distance refined − seed over the corners refined
};

// `seeds` refined on `image` (BGR or gray, 8-bit). Fewer than two seeds: returned unchanged (no
// neighbour to bound a window by). Throws core::InvalidInput for an empty image.
RefinedCorners RefineCorners(const cv::Mat& image, std::span<const cv::Point2f> seeds,
                             const CornerRefinementOptions& options = {});

}  // namespace omnilrf::calibration
