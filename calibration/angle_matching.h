// Matching LRF corners with image vertical lines for the rotation offset (thesis §4.2.2–4.2.4,
// §5.2.2 III, Figs. 4.6, 5.10–5.11, Table 5.6). The thesis matched its four pairs by hand; this
// pairs them automatically.
//
// LRF corners: break points (Eq. 4.4–4.5, sensors::SegmentScan; the edge is placed halfway between
// the two beams of the jump, where it lies on average) and angular points (Jia et al. 2010: the
// point of a segment farthest from its chord, when farther than δ, split recursively).
// With near_edge_widening_degrees the break point is moved towards the near beam by the
// footprint's widening of the near surface (measured on renders: the plain midpoint of the
// LMS-100 lies about a third of a degree out towards the far side).
// Association: every corner/line difference of one view votes for the offsets within a window
// of it, weighted by closeness (a triangle); the most voted offset pairs each corner with its
// nearest line, the pairs give a circular mean (calibration/rotation_offset.h), and the corners are
// re-paired with a tighter tolerance around that mean and refitted; a pair is kept only when corner
// and line are each other's nearest (one_to_one). Views (rig poses) are pooled.
//
// Pure functions; thread-safe.
#pragma once

#include <span>
#include <vector>

#include "calibration/rotation_offset.h"
#include "models/sensors/laser_scan.h"

namespace omnilrf::calibration {

struct ScanCornerOptions {
  // Corners beyond this range are too sparse to place (m).
  double max_range_meters = 8.0;
  // δ of the angular points (m).
  double angular_delta_meters = 0.1;
  // A first-echo LRF (the LMS-100) reads the near surface of a jump while any part of the beam's
  // footprint is on it, so the near surface looks wider by up to half the beam divergence and the
  // plain midpoint between the jump's beams lies that far out towards the far side. The break
  // point is moved this far back towards the near beam (degrees; half the spec's divergence for
  // such a sensor, 0 for the plain midpoint).
  double near_edge_widening_degrees = 0.0;

  void Validate() const;
};

// Corner azimuths (degrees, the scan's frame), sorted.
std::vector<double> ScanCornerDegrees(const sensors::LaserScan& scan,
                                      const ScanCornerOptions& options = {});

// The features of one rig pose: LRF corner azimuths and image vertical-line azimuths (degrees).
struct AngleFeatures {
  std::vector<double> lrf_degrees;
  std::vector<double> camera_degrees;
};

struct AngleMatchOptions {
  // Offsets searched: [−search, +search] (degrees); a mounted camera is within a few degrees.
  double search_degrees = 20.0;
  double bin_degrees = 0.25;
  // A difference votes for every bin within this distance, less the farther (degrees).
  double vote_window_degrees = 1.0;
  // Pairing tolerance around the voted offset, then around the first fit (degrees).
  double first_tolerance_degrees = 1.5;
  double final_tolerance_degrees = 0.75;
  // Fewer pairs than this are no evidence of an offset (one line can pair with anything).
  int min_pairs = 3;

  void Validate() const;
};

struct AngleMatch {
  std::vector<AnglePair> pairs;
  RotationOffset offset;
  double voted_offset_degrees = 0.0;
};

// Throws core::InvalidInput when fewer than min_pairs pairs are found.
AngleMatch MatchAngles(std::span<const AngleFeatures> views, const AngleMatchOptions& options = {});

}  // namespace omnilrf::calibration
