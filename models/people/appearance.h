// Appearance of a pedestrian in the colour image (thesis §4.3.3, §4.4): the YCbCr colour space of
// Eq. 4.16 and its skin test (Eq. 4.17–4.18), local binary patterns (Eq. 4.19), the Y, Cb, Cr and
// LBP histograms of a region, the Bhattacharyya coefficient between two histograms (Eq. 4.20),
// and the target database of §4.4.4 (four coefficients above their thresholds plus a spatial
// gate).
//
// Eq. 4.16 is ITU-R BT.601 "studio swing" for R, G, B in [0, 1]: Y ∈ [16, 235], Cb, Cr ∈
// [16, 240]. The thesis prints the green coefficient of Y as 128.533; BT.601 has 128.553 (the
// row then sums to 219 = 235 − 16, as it must for white to reach 235), which is what is used
// here. This is not OpenCV's COLOR_BGR2YCrCb (full range, and Cr before Cb).
//
// LBP (Eq. 4.19, Fig. 4.30): the eight neighbours I1 … I8 of a pixel I0, clockwise from the top
// left (I1 top-left, I2 top, I3 top-right, I4 right, I5 bottom-right, I6 bottom, I7 bottom-left,
// I8 left), each give bit k − 1 of the code, set when the neighbour is brighter than I0. The thesis
// leaves ties open; here a neighbour equal to I0 sets its bit (Ojala et al.'s s(x) = [x >= 0]),
// so a flat patch gives 255 everywhere. Fig. 4.30's patch gives (10100100)₂ = 164.
//
// Bhattacharyya coefficient (Eq. 4.20): BC = Σ_i sqrt(a_i b_i) / N_total, printed with one pixel
// count N_total for both histograms; that is Σ sqrt(p_i q_i) only when both regions have the same
// number of pixels. Here each histogram is normalised by its own total, BC = Σ sqrt(a_i/A · b_i/B),
// which equals the printed form when A = B and stays in [0, 1] otherwise. (OpenCV's
// HISTCMP_BHATTACHARYYA returns the distance sqrt(1 − BC), not the coefficient.)
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <span>
#include <vector>

namespace omnilrf::people {

struct YCbCr {
  double y = 0.0, cb = 0.0, cr = 0.0;
};
// Eq. 4.16 (BT.601 studio swing) for 8-bit R, G, B.
YCbCr ToYCbCr(std::uint8_t r, std::uint8_t g, std::uint8_t b);
// The three channels of an 8-bit BGR image, each rounded to 8 bits (CV_8UC3, in Y, Cb, Cr order).
cv::Mat ToYCbCrImage(const cv::Mat& bgr);

// Skin colour (Eq. 4.17–4.18): Cb and Cr inside their ranges (inclusive).
struct SkinOptions {
  double cb_min = 111.0, cb_max = 170.0;  // thesis R_Cb
  double cr_min = 115.0, cr_max = 195.0;  // thesis R_Cr
  void Validate() const;
};
bool IsSkin(const YCbCr& colour, const SkinOptions& options = {});
// The fraction of pixels of `bgr` (where `mask` is non-zero, or all) that are skin-coloured.
double SkinFraction(const cv::Mat& bgr, const cv::Mat& mask = {}, const SkinOptions& options = {});

// Eq. 4.19 for one 3×3 patch, row-major (patch[4] is I0).
std::uint8_t LbpCode(std::span<const std::uint8_t, 9> patch);
// The LBP image of an 8-bit single-channel image: the code of every interior pixel; the one-pixel
// border (which lacks neighbours) is 0 and is excluded from histograms.
cv::Mat LbpImage(const cv::Mat& gray);

// 256-bin counts.
using Histogram = std::array<double, 256>;
// Counts of an 8-bit single-channel image where `mask` (same size, 8-bit) is non-zero, or of every
// pixel when `mask` is empty.
Histogram ChannelHistogram(const cv::Mat& channel, const cv::Mat& mask = {});
// Eq. 4.20 on the histograms normalised by their own totals; 0 when either is empty.
double BhattacharyyaCoefficient(const Histogram& a, const Histogram& b);

// The four histograms of §4.4.4 of a region of an 8-bit BGR image.
struct Appearance {
  Histogram y{}, cb{}, cr{}, lbp{};
};
// LBP codes are taken on Y over the region's interior (pixels whose 3×3 neighbourhood lies in the
// image), so a region touching the image border still has colour histograms.
Appearance DescribeRegion(const cv::Mat& bgr, const cv::Rect& region, const cv::Mat& mask = {});

// A copy of `bgr` scaled by one gain so that the mean of max(B, G, R) over `region` is 128
// (saturating): a change of the lamps' output (one gain on every channel) leaves the region's
// histograms where they were, while its colours and shading stay. A region that is black stays.
cv::Mat NormaliseRegionGain(const cv::Mat& bgr, const cv::Rect& region);

// The four coefficients between two appearances (Y, Cb, Cr, LBP).
std::array<double, 4> Similarity(const Appearance& a, const Appearance& b);

// The target database of §4.4.4: a candidate is the target when its four coefficients against the
// stored appearance are all at or above their thresholds and it lies within the spatial gate of
// the target's last position (gated only for `gate_seconds` after that position; beyond, the
// position says nothing). A match replaces the stored appearance and position.
struct TargetOptions {
  std::array<double, 4> thresholds = {0.80, 0.80, 0.80, 0.75};  // Y, Cb, Cr, LBP
  double gate_meters = 1.0;
  double gate_seconds = 2.0;
  void Validate() const;
};

struct TargetCandidate {
  Appearance appearance;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // world frame (m)
};

class TargetDatabase {
 public:
  explicit TargetDatabase(const TargetOptions& options = {});
  // Stores the target's appearance (first frame, or a re-initialisation).
  void Initialise(const TargetCandidate& target, double time_seconds);
  bool initialised() const { return initialised_; }
  // The index of the candidate taken as the target (the highest mean coefficient among those
  // that pass), or none. A match updates the database.
  std::optional<size_t> Update(std::span<const TargetCandidate> candidates, double time_seconds);
  const TargetCandidate& target() const { return target_; }

 private:
  TargetOptions options_;
  bool initialised_ = false;
  TargetCandidate target_;
  double last_seen_seconds_ = 0.0;
};

}  // namespace omnilrf::people
