// Image confirmation of laser person candidates (thesis §4.3.2–4.3.3, Figs. 4.26, 4.28, 5.36,
// 5.37): a candidate's bounding box in the panorama of the omnidirectional image, a head test by
// Hough circles (Ballard 1981; OpenCV's HOUGH_GRADIENT) on the equalised crop, the head/body
// ratio and the YCbCr skin test of Eq. 4.16–4.18.
//
// Box. Left and right lines: the candidate's bearing edges (LRF frame) widened by
// `box_margin_meters` at its range, taken to image azimuths through the calibrated rig (the LRF
// azimuth α appears at α − rotation offset). Lower line: the floor point at the candidate's range
// through the mirror model — the construction of calibration/lower_line.h (Eq. 4.7–4.13), whose
// LowerLineModel::Camera() is the `camera` passed here (people/ cannot include calibration/,
// which depends on it). Upper line: first `max_person_height_meters`, then, once a head is
// found, the head's top.
//
// Crop ("local panorama"). Each candidate is unwrapped alone (camera::UnwrapPanoramaRegion) with
// one row per pixel of image radius and as many columns per radian as the image radius at the
// candidate's head: a head is then about as wide in columns as it is tall in rows, and a
// horizontal metre at range d spans r_head / d columns — the scale the Hough radii come from.
// The box is also reported in the coordinates of the frame's panorama (`panorama`, the thesis'
// 350 × 721 by default) for figures.
//
// Head size (decided from physics): the thesis gives "circle radius 15–20 cm", which is a head's
// width (adult head breadth ≈ 0.15 m, length ≈ 0.20 m), i.e. a diameter; a radius of 15–20 cm
// would be a 0.3–0.4 m head. Here the Hough circle's diameter must lie in
// [head_diameter_min_meters, head_diameter_max_meters] at the candidate's range (the renderer's
// head is 0.20 m across).
//
// Head/body ratio ("4 to 9", thesis §4.3.3): the person's height (the head top above the floor,
// from the circle's top row through the mirror model at the candidate's range) over the head's
// diameter in metres. A person of 1.7 m with a 0.2 m head gives 8.5.
//
// Skin (Eq. 4.17–4.18): the fraction of pixels inside the head circle (and, at most
// max_surround_skin_fraction, in a ring around it) whose Cb, Cr (Eq. 4.16,
// BT.601 studio swing — not OpenCV's full-range YCrCb, whose channel order is Y, Cr, Cb) fall in
// `skin`'s ranges. The thesis' ranges (Cb ∈ [111, 170], Cr ∈ [115, 195]) contain the neutral
// point (128, 128), so any gray, white or dark pixel passes them: alone they do not tell skin from
// a wall (measured: the off-white pillars passed as skin). The default here is therefore
// Chai & Ngan's (1999) skin cluster Cb ∈ [77, 127] with Cr ∈ [145, 173] (their lower Cr bound of
// 133 raised), applied after each pixel's brightness is normalised (scaled so its largest
// channel is 255; the darkened mirror image pulls every chroma towards 128). Normalised, the
// renderer's "skin" (B, G, R = 125, 160, 215) has Cb ≈ 100, Cr ≈ 160 — inside both the thesis'
// and these ranges; its off-white walls and pillars (Cb ≈ 118, Cr ≈ 134.5), wood (Cr ≈ 177) and
// the shirts fall outside; its beige floor (Cb ≈ 99, Cr ≈ 153) falls inside, so the skin test
// works only together with the head circle, which places it above the shoulders.
//
// Deterministic; const methods are thread-safe.
#pragma once

#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "models/camera/hyperbolic_camera.h"
#include "models/camera/image_ops.h"
#include "models/people/appearance.h"
#include "models/people/laser_people.h"

namespace omnilrf::people {

struct ImageConfirmationOptions {
  double box_margin_meters = 0.08;         // widens the laser bearing edges (arms, coat)
  double max_person_height_meters = 2.0;   // the box's upper line before the head is found
  double head_zone_min_meters = 1.30;      // the head is searched above this height
  double head_diameter_min_meters = 0.15;  // adult head breadth (thesis "radius" 15–20 cm)
  double head_diameter_max_meters = 0.24;  // 0.20 m + pixel quantisation at 8 m
  double head_body_ratio_min = 4.0;        // thesis §4.3.3
  double head_body_ratio_max = 9.0;
  double min_skin_fraction = 0.25;          // of the pixels inside the head circle
  double max_surround_skin_fraction = 0.3;  // of a ring 1.3–1.8 radii around it: a head is skin
                                            // against something else (not a skin-coloured floor)
  double head_max_offset_meters = 0.15;     // the head sits over the laser cluster's centre
  bool normalise_brightness = true;         // see the header comment
  SkinOptions skin{.cb_min = 77.0, .cb_max = 127.0, .cr_min = 145.0, .cr_max = 173.0};
  double canny_high_threshold = 60.0;  // HoughCircles param1 on the equalised crop
  double accumulator_threshold = 5.0;  // HoughCircles param2 (votes)
  double max_range_meters = 8.0;       // beyond, the head is a few pixels (the thesis' 8 m)

  // Throws core::InvalidOptions naming the field.
  void Validate() const;
  // The thesis' own settings: its skin ranges on the raw pixels, no surround test.
  static ImageConfirmationOptions Thesis();
};

// The calibrated rig the boxes come from.
struct ConfirmationRig {
  camera::HyperbolicCamera camera;        // e.g. calibration::LowerLineModel::Camera()
  double viewpoint_height_meters = 1.8;   // thesis: camera at 180 cm
  double rotation_offset_degrees = 4.75;  // LRF azimuth − camera azimuth (Table 5.6)
  camera::PanoramaOptions panorama;       // the frame panorama boxes are reported in
};

// A box in the omnidirectional image's polar coordinates and in the frame panorama.
struct PanoramaBox {
  double azimuth_start_degrees = 0.0;  // image azimuth of the box's first column
  double azimuth_span_degrees = 0.0;   // > 0, towards increasing azimuth
  double radius_top_px = 0.0;          // upper line (largest image radius)
  double radius_bottom_px = 0.0;       // lower line (floor at the candidate's range)
  // The same box in `ConfirmationRig::panorama` (columns may exceed its width when the box wraps
  // through azimuth 0).
  cv::Rect2d panorama;
  // True when the pixel (u, v) of the omnidirectional image lies inside the box.
  bool Contains(const Eigen::Vector2d& pixel, const Eigen::Vector2d& center_px) const;
};

struct HeadCircle {
  double column = 0.0, row = 0.0, radius_px = 0.0;  // in the candidate's crop
  double diameter_meters = 0.0;
  double top_height_meters = 0.0;
  // The same circle in the frame panorama (ConfirmationRig::panorama): centre column (may exceed
  // its width, as PanoramaBox::panorama), row, and radius in panorama columns.
  double panorama_column = 0.0, panorama_row = 0.0, panorama_radius_px = 0.0;
};

enum class ConfirmationReason {
  kConfirmed,
  kOutOfRange,
  kOutsideImage,
  kNoHead,
  kHeadBodyRatio,
  kNoSkin
};
const char* ConfirmationReasonName(ConfirmationReason reason);

struct Confirmation {
  bool confirmed = false;
  ConfirmationReason reason = ConfirmationReason::kNoHead;
  PanoramaBox box;                 // upper line at the head's top when confirmed
  std::optional<HeadCircle> head;  // the best circle of the right size, if any
  double head_body_ratio = 0.0;
  double skin_fraction = 0.0;
  cv::Mat crop;                   // the candidate's local panorama (BGR)
  cv::Rect body_region;           // shirt and trousers in `crop` (for the appearance)
  double pixels_per_meter = 0.0;  // horizontal scale of `crop` at the candidate
};

class ImageConfirmer {
 public:
  // Validates both (core::InvalidOptions).
  ImageConfirmer(const ConfirmationRig& rig, const ImageConfirmationOptions& options = {});

  // The box before the head test (upper line at max_person_height_meters).
  PanoramaBox Box(const PersonCandidate& candidate) const;
  // Runs the head, ratio and skin tests on `omni_bgr`, which must be an 8-bit BGR image of the
  // camera's size (else core::InvalidInput naming the size found and the size expected).
  Confirmation Confirm(const cv::Mat& omni_bgr, const PersonCandidate& candidate) const;

  const ConfirmationRig& rig() const { return rig_; }
  const ImageConfirmationOptions& options() const { return options_; }

 private:
  // The head, ratio and skin tests on the Hough circles of the crop's head band (band_left: the
  // band's first column in the crop); the best stage reached goes into `out`.
  void TestHeadCircles(const std::vector<cv::Vec3f>& circles, int band_left, int columns,
                       const camera::PanoramaOptions& local, double distance,
                       Confirmation* out) const;
  ConfirmationRig rig_;
  ImageConfirmationOptions options_;
};

}  // namespace omnilrf::people
