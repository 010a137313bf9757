// Image operations of the thesis' vertical-line pipeline (§4.1.2, §4.2.3, Fig. 4.13, Fig. 5.17):
// histogram equalisation (Eq. 4.1–4.3, Gonzalez & Woods 2008 §3.3.1), the polar panorama
// (Grassi & Okamoto 2006; 350 × 721 in the thesis, Fig. 5.14) and Sobel vertical lines with an
// area filter (Fig. 4.11, 4.13).
//
// Conventions: image pixels (u, v) with u right and v down, pixel centres at integers. An
// omnidirectional image's azimuth φ is measured at the projection centre from the +u axis
// towards +v (clockwise as displayed); the panorama's column j is φ_j = φ0 + j·360°/(width − 1)
// (so the thesis' 721 columns are 0.5° apart, both ends at 0°/360°) and its row 0 is the outer
// radius. Pure functions; thread-safe.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

namespace omnilrf::camera {

// Bilinear interpolation of a one-channel float (CV_32F) image at (x, y) (pixel centres at
// integers); 0 where the 2 × 2 neighbourhood leaves the image.
double SampleBilinear(const cv::Mat& image, double x, double y);

// Eq. 4.3: s_k = Σ_{j<=k} p_r(r_j), written as round(255·s_k), for an 8-bit one-channel image.
// A colour (BGR) image is equalised on its luma (Y of YCrCb) and converted back. Throws
// core::InvalidInput for an empty image or an unsupported type.
cv::Mat EqualizeHistogram(const cv::Mat& image);
// The transfer T(r_k) = s_k of Eq. 4.3 for an 8-bit gray image (256 entries in [0, 1]).
std::vector<double> EqualizationTransfer(const cv::Mat& gray8);

struct PanoramaOptions {
  // Projection centre (px); the thesis found (530, 394) (Table 5.4).
  Eigen::Vector2d centre_px{530.0, 394.0};
  // Radius band unwrapped (px): the mirror's useful annulus, outside the camera's own reflection.
  double min_radius_px = 60.0;
  double max_radius_px = 410.0;
  // Output size: the thesis' 350 rows (radius) × 721 columns (0.5° azimuth steps).
  int width_px = 721;
  int height_px = 350;
  // Azimuth of column 0 (degrees, see the file comment).
  double start_azimuth_degrees = 0.0;

  void Validate() const;
};

// Unwraps an omnidirectional image to a panorama by bilinear sampling (outside pixels are 0).
cv::Mat UnwrapPanorama(const cv::Mat& image, const PanoramaOptions& options = {});
// The part `region` (columns × rows of the full panorama; columns may run past width_px, which
// continues the azimuth past 360°) of UnwrapPanorama's output, sampled alone.
cv::Mat UnwrapPanoramaRegion(const cv::Mat& image, const PanoramaOptions& options,
                             const cv::Rect& region);
// The azimuth (degrees) of panorama column `column` (may be fractional).
double PanoramaColumnAzimuthDegrees(double column, const PanoramaOptions& options);
// The radius (px) of panorama row `row`.
double PanoramaRowRadiusPx(double row, const PanoramaOptions& options);

struct VerticalLineOptions {
  // Equalise first (the thesis' remedy for the dark mirror image, §4.1.2).
  bool equalize = true;
  // |Sobel x| threshold (Fig. 4.11 mask, 8-bit scale: a 1-level step gives 4).
  double gradient_threshold = 120.0;
  // Area filter: connected edge regions smaller than this are noise (px²).
  int min_area_px = 40;
  // A vertical line must cover at least this share of the panorama's rows in one column band.
  double min_length_fraction = 0.2;
  // Columns closer than this merge into one line (px).
  int merge_columns_px = 3;

  void Validate() const;
};

struct VerticalLine {
  double column_px = 0.0;  // centroid column in the panorama
  double azimuth_degrees = 0.0;
  int length_px = 0;  // edge pixels in the column band
};

struct VerticalLineResult {
  cv::Mat edges;                    // 8-bit binary edge map after the area filter
  std::vector<int> column_counts;   // edge pixels per column (the thesis' stem plot, Fig. 5.17h)
  std::vector<VerticalLine> lines;  // ordered by column
};

// Sobel vertical edges on a panorama (gray or BGR) and the vertical lines among them.
VerticalLineResult DetectVerticalLines(const cv::Mat& panorama,
                                       const PanoramaOptions& panorama_options,
                                       const VerticalLineOptions& options = {});

}  // namespace omnilrf::camera
