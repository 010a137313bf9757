// Rotation offset between the LRF and the omnidirectional camera from matched features (thesis
// §4.2.4, §5.2.2 III, Table 5.6): each pair is the azimuth of one feature — a corner (break or
// angular point) in the scan and the vertical line it makes in the panorama. The offset is the
// circular mean of the differences LRF − camera (Mardia & Jupp 2000, §2.2), its uncertainty the
// circular standard deviation over √n. The thesis averaged the differences arithmetically and
// printed 4.75° — from a difference column whose first entry (2.5°) disagrees with its own
// angle pair (158.0° − 156.5° = 1.5°); computed from the pairs the offset is 4.5°.
// Pure functions; thread-safe.
#pragma once

#include <span>
#include <vector>

namespace omnilrf::calibration {

struct AnglePair {
  double lrf_degrees = 0.0;
  double camera_degrees = 0.0;
};

struct RotationOffset {
  double offset_degrees = 0.0;           // circular mean of LRF − camera, in (−180, 180]
  double stddev_degrees = 0.0;           // circular standard deviation of the differences
  double standard_error_degrees = 0.0;   // stddev / √n
  double arithmetic_mean_degrees = 0.0;  // plain mean of the wrapped differences (the thesis' way)
  std::vector<double> differences_degrees;  // per pair, wrapped to (−180, 180]
  std::vector<double> residuals_degrees;    // difference − offset, wrapped
};

// Throws core::InvalidInput for no pairs, non-finite angles, or differences whose resultant
// vanishes (no defined mean direction).
RotationOffset FitRotationOffset(std::span<const AnglePair> pairs);

// Wraps degrees into (−180, 180].
double WrapDegrees(double degrees);

}  // namespace omnilrf::calibration
