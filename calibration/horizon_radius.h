// The HPVCL radius (thesis §4.3.2, §5.2.2, Fig. 5.15–5.16, Eq. 5.3–5.4): the image radius of the
// points at the mirror viewpoint's height ("the horizontal passing through the virtual centre
// line", models/camera/hyperbolic_camera.h). The thesis lays a gray board at that height, so every
// direction of the image shows a dark-to-bright edge on one circle about the projection centre;
// its radius measured along rays every few tenths of a degree gives Current_Radius, their median
// Pixel_Radius, and Eq. 5.3–5.4 the Difference of Pixel and the Error Pixel.
//
// The edge along one ray is where the profile crosses the mid level between its darkest and
// brightest sample inside a window about the expected radius (sub-pixel by linear interpolation);
// of several crossings the one nearest to the expected radius. Deviation: the thesis does not say
// how it located the edge; this is the plainest sub-pixel estimate.
//
// Free functions on value types; thread-safe.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

namespace omnilrf::calibration {

struct BandEdgeOptions {
  // Expected radius of the edge (px); the default mirror's HPVCL radius is about 308 px.
  double expected_radius_px = 308.0;
  // Search ±window about the expected radius (px).
  double window_px = 40.0;
  // Profile sampling step (px); 0.1 px keeps the interpolation error far below the edge noise.
  double step_px = 0.1;
  // A profile whose darkest and brightest samples differ by less than this has no edge (gray
  // levels, 8-bit scale).
  double min_contrast = 8.0;

  // Throws core::InvalidOptions naming the field.
  void Validate() const;
};

// The radius (px) of the dark-to-bright edge along the ray from `centre_px` at `azimuth_radians`
// (image x towards image y) in `gray`, a one-channel float (CV_32F) image on the 8-bit scale;
// NaN when the window holds no such edge or lies outside the image.
double MeasureBandEdgePx(const cv::Mat& gray, const Eigen::Vector2d& centre_px,
                         double azimuth_radians, const BandEdgeOptions& options = {});

// `image` (BGR or one-channel, 8-bit or float) as the one-channel float image MeasureBandEdgePx
// reads.
cv::Mat ToGrayFloat(const cv::Mat& image);

struct HorizonRadius {
  double radius_px = 0.0;                // Pixel_Radius: the median of the measured radii
  std::vector<double> azimuths_radians;  // of the rays with an edge
  std::vector<double> radii_px;          // Current_Radius, one per measured azimuth
  double mean_abs_difference_px = 0.0;   // mean |Current_Radius − Pixel_Radius| (Eq. 5.3)
  double max_abs_difference_px = 0.0;
  double error_percent = 0.0;  // Eq. 5.4: mean |difference| / Pixel_Radius · 100
  int azimuths = 0;            // rays tried
};

// The edge radius on `azimuths` rays evenly spaced from azimuth 0. Throws core::InvalidInput for
// an empty image or when no ray finds an edge.
HorizonRadius MeasureHorizonRadius(const cv::Mat& image, const Eigen::Vector2d& centre_px,
                                   int azimuths = 720, const BandEdgeOptions& options = {});

// The median of the edge radii along the rays at `azimuths_radians` (e.g. an LRF's beams); NaN
// when none finds an edge. `gray` as for MeasureBandEdgePx.
double MedianBandEdgePx(const cv::Mat& gray, const Eigen::Vector2d& centre_px,
                        const std::vector<double>& azimuths_radians,
                        const BandEdgeOptions& options = {});

}  // namespace omnilrf::calibration
