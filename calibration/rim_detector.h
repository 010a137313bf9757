// Projection centre of a catadioptric image from the circular boundary of its mirror (the outer
// rim), or from any other circular intensity edge around the centre (the inner black disc that
// is the camera's own reflection). Not in the thesis, which found its centre from a gray floor
// board (§4.2.3; see thesis_centre_search.h); on real images of other rigs the mirror rim is the
// feature that is always there (Scaramuzza's OCamCalib and Mei's toolbox use it too).
//
// Method: from a coarse centre (the image centre unless given) cast `rays` radial profiles of the
// Gaussian-smoothed gray image; on each, keep the strongest local maxima of the radial derivative
// (with the requested polarity) inside the radius band, refined to sub-pixel by a parabola;
// fit a circle to all candidates robustly (RANSAC + trimmed geometric fit, Gander et al. 1994);
// repeat once from the fitted centre so the rays cross the rim at right angles. Rays that leave
// the image before the band ends simply contribute nothing (the VMR rim is cut at the top and
// bottom of the frame).
//
// Thread-safe (pure function of the image and options).
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "calibration/circle_fit.h"

namespace omnilrf::calibration {

enum class EdgePolarity {
  kAny,           // either direction
  kBrightInside,  // intensity falls when going outwards (a lit mirror on a dark housing)
  kDarkInside,    // intensity rises outwards (the camera's dark reflection in the mirror)
};

struct RimDetectorOptions {
  // Radial profiles; 720 (0.5°) gives ~500 rim points on a half-visible rim.
  int rays = 720;
  // Radius band searched, as fractions of min(width, height); the outer rim of a mirror that
  // fills the frame lies at 0.5–0.7 of the short side (VMR: 452/768 = 0.59, Mei's rig:
  // 529/960 = 0.55); below 0.45 circular furniture edges inside the mirror compete.
  double min_radius_fraction = 0.45;
  double max_radius_fraction = 0.80;
  // Expected polarity of the edge; kAny for unknown rigs.
  EdgePolarity polarity = EdgePolarity::kAny;
  // Gaussian σ of the smoothing before profiling (px): suppresses JPEG blocks and sensor noise.
  double smoothing_sigma_px = 1.5;
  // Radial sampling step along each profile (px).
  double step_px = 0.5;
  // Edge candidates kept per ray (strongest first, plus the outermost); the rim is rarely the
  // strongest edge on every ray, but it is among the first few.
  int candidates_per_ray = 4;
  // A candidate needs at least this |dI/dr| (gray levels per px, 8-bit scale). After the
  // smoothing a step of h gray levels peaks at h / (σ √(2π)), so 2 keeps steps of 7.5 levels: a
  // low-light image's rim against a dark housing is that faint where the mirror shows the ceiling
  // (rig-sim-renders: at 4 a dark corridor's rim was found on two short arcs, centre errors up to
  // 1.4 px; at 2 on the whole circle); the bright rims of VMR and Mei's rig find the same circle
  // (their centres' image-to-image spread drops, real-omni-centre).
  double min_gradient = 2.0;
  // Margin from the image border where profiles stop (px): the border itself is not an edge.
  double border_margin_px = 4.0;
  // Coarse centre; the image centre when unset.
  std::optional<Eigen::Vector2d> initial_centre_px;
  // Keep only rim points whose antipodal ray (θ + 180°) also has one, and refit. A rim that is
  // slightly elliptical (a tilted mirror, a decentred lens) biases a circle fit towards the
  // better-covered side; with point-symmetric coverage the fitted centre is the curve's centre
  // of symmetry whatever its shape (VMR: the image-to-image scatter drops from ~0.2 to ~0.1 px).
  bool balance_antipodal = true;
  // Passes of (profile → robust fit); the second pass starts at the first fit.
  int passes = 2;
  // 4000 trials find a rim that holds only 10 % of the candidates with probability 0.98; the
  // final trim at 2σ drops the points where dark mirror content shifts the edge.
  RobustCircleFitOptions robust = {
      .inlier_threshold_px = 2.0, .ransac_iterations = 4000, .final_sigma_multiple = 2.0};

  void Validate() const;
  // The inner black disc of a catadioptric image: radii 0.04–0.15 of the short side (VMR 80/768,
  // Mei's rig 62/960), dark inside.
  static RimDetectorOptions InnerDisc();
};

struct RimDetection {
  CircleFitResult fit;                          // geometric fit on the rim points (centre ± 1σ)
  std::vector<Eigen::Vector2d> edge_points_px;  // the inlier rim points used by the fit
  size_t candidates = 0;                        // edge candidates before the robust fit
  int rays_with_rim = 0;  // rays with an edge within the RANSAC threshold of the final circle
};

// Throws core::InvalidInput for an empty image and core::Error ("no circular edge found ...")
// when no circle is supported by enough rays (e.g. an all-black image).
RimDetection DetectRim(const cv::Mat& image, const RimDetectorOptions& options = {});

// The overlay a person checks: the image with the fitted circle, its centre and the rim points.
cv::Mat DrawRimOverlay(const cv::Mat& image, const RimDetection& detection);

}  // namespace omnilrf::calibration
