// Break-point segmentation of a laser scan (thesis §4.3.1, Eq. 4.4–4.5): consecutive valid points
// i, i+1 belong to different clusters when their distance
// D = sqrt(r_i² + r_{i+1}² − 2 r_i r_{i+1} cos Δα) (the law of cosines; the printed Eq. 4.4 squares
// r_i and r_{i+1} inside the cosine term, a slip) exceeds
//   D_th = C0 + C1 · min(r_i, r_{i+1}) · sin Δα / sin(β − Δα),
// the adaptive break-point threshold of Borges & Aldon (2004) that Eq. 4.5 (Rebai et al. 2009)
// paraphrases: the largest gap two samples of one surface seen at incidence up to 90° − β can
// have, plus C0 for range noise. The printed Eq. 4.5 divides by cot β (cos Δα/2 − sin Δα/2),
// which for the thesis' own 0.5° beams gives no usable threshold; we take the physical form.
// Invalid beams (no return, out of range) also break a cluster.
//
// Used by the people pre-detection (models/people/laser_people.h) and the LRF corners of the
// rotation calibration (calibration/angle_matching.h). Written for any LaserScan geometry.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "models/core/option_schema.h"
#include "models/sensors/laser_scan.h"

namespace omnilrf::sensors {

struct SegmentationOptions {
  double c0_meters = 0.03;     // C0: range noise margin (3σ of a 1 cm sensor)
  double c1 = 1.0;             // C1
  double beta_degrees = 10.0;  // β: steepest incidence still called one surface

  template <typename Visitor>
  void Visit(Visitor& v) {
    v("c0_m", c0_meters, "m", "C0 of Eq. 4.4: range noise margin", core::AtLeast(0.0));
    v("c1", c1, "", "C1 of Eq. 4.4", core::AtLeast(0.0));
    v("beta_deg", beta_degrees, "deg", "steepest incidence still called one surface",
      core::InOpenRange(0.0, 90.0));
  }
  // Throws core::InvalidOptions naming the key, value, unit and rule.
  void Validate() const;
};

struct LaserCluster {
  int first_beam = 0;  // inclusive
  int last_beam = 0;   // inclusive
  int points = 0;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();  // sensor frame (m)
  double width_meters = 0.0;                           // distance between the first and last point
  double range_meters = 0.0;                           // of the centroid
};

// The break-point threshold D_th for two neighbouring ranges.
double BreakPointThreshold(double r_i, double r_next, double angle_increment,
                           const SegmentationOptions& options);

// Clusters of consecutive valid beams split at break points (every cluster, any size), in beam
// order.
std::vector<LaserCluster> SegmentScan(const LaserScan& scan,
                                      const SegmentationOptions& options = {});

}  // namespace omnilrf::sensors
