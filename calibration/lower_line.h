// The lower line of a pedestrian's bounding box from the mirror model (thesis §4.3.2,
// Eq. 4.7–4.13, Fig. 4.24–4.25, Table 5.10): an LRF point at range ρ and beam angle α, at height
// h above the floor, appears at image azimuth α − offset and at the radius where the line from
// it through the mirror's focus meets the mirror, projected through the pinhole.
//
// Eq. 4.7–4.13 are that construction in the (d, z) plane of the azimuth; derived here from the
// geometry instead of copied (models/camera/hyperbolic_camera.h lists the printed typos: the slope
// of Eq. 4.7 needs d_2, not d_1; Eq. 4.8's d_c must be a²/b; Eq. 4.9 names the axes the other
// way round from Eq. 5.7). The model needs only what the calibration chain measures: the mirror's
// a and b (Eq. 5.7, calibration/mirror_fit.h), the projection centre (Table 5.4), the HPVCL
// radius (the image radius of points at the viewpoint's height; Fig. 5.16's Pixel_Radius) — which
// fixes the pixel scale through Eq. 4.11 — the mounting height and the rotation offset. With
// these the construction is a HyperbolicCamera with f = R_HPVCL · 2bc / a², so the model and the
// renderer share one projection.
//
// Value type; thread-safe.
#pragma once

#include <Eigen/Core>

#include "models/camera/hyperbolic_camera.h"

namespace omnilrf::calibration {

struct LowerLineModel {
  double a_mm = 8.1;
  double b_mm = 7.9;
  Eigen::Vector2d centre_px{530.0, 394.0};
  double horizon_radius_px = 308.0;
  double viewpoint_height_meters = 1.8;
  // LRF azimuth − camera azimuth (Table 5.6).
  double rotation_offset_degrees = 4.75;

  // Throws core::InvalidOptions naming the field.
  void Validate() const;
  // The camera these calibrated values describe (Eq. 4.11: f = R_HPVCL · 2bc / a²).
  camera::HyperbolicCamera Camera() const;
  // Image radius (px) of a point `distance_meters` from the mirror axis and `height_meters` above
  // the floor; NaN above the mirror's asymptote.
  double RadiusPx(double distance_meters, double height_meters) const;
  // Pixel of the LRF point (range, beam angle in the LRF frame) raised to `height_meters`.
  Eigen::Vector2d Pixel(double range_meters, double lrf_angle_radians, double height_meters) const;
};

}  // namespace omnilrf::calibration
