// Laser pre-detection of pedestrians (thesis §4.3.1, Fig. 4.17–4.19): break-point segmentation
// of a scan, the distance factor (a range gate) and the cluster size → person candidates with
// their bearing edges and range. Written for any LaserScan geometry.
//
// Segmentation: the break points of models/sensors/segmentation.h (thesis Eq. 4.4–4.5).
//
// Candidates. A leg-sized cluster (width within [min_leg_width, max_leg_width], at least
// min_points points) is a leg; two legs closer than max_leg_pair_distance are one person at
// their midpoint; a wider cluster up to max_person_width (two legs side by side, a torso) is one
// person; a lone leg is a person too (the other leg hidden). With wide clusters (an LRF at chest
// height) a leg-sized cluster whose centroid lies within max_arm_distance of a torso-sized one is
// that person's arm, swinging beside the body at the laser's height: it joins the torso's
// candidate (its beams, the torso's position) instead of standing as a person of its own — in the
// simulated corridor 1.6–1.75 candidates per walker came from arms before — unless it lies more
// than max_arm_depth nearer or farther than the torso (another person, half hidden). Clusters
// beyond max_range (the thesis' distance factor, 8 m) are dropped: too few points to tell a leg
// from a chair.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "models/core/option_schema.h"
#include "models/sensors/laser_scan.h"
#include "models/sensors/segmentation.h"

namespace omnilrf::people {

struct LaserPeopleOptions {
  sensors::SegmentationOptions segmentation;  // break points C0, C1, β (Eq. 4.4–4.5)
  double max_range_meters = 8.0;              // the thesis' distance factor
  int min_points = 3;                         // the benchmark's annotation rule: ≥ 3 points
  double min_leg_width_meters = 0.03;
  double max_leg_width_meters = 0.30;
  double max_leg_pair_distance_meters = 0.55;
  double max_person_width_meters = 0.70;
  // One cluster wider than a leg (up to max_person_width) is a person: a torso, for an LRF at
  // chest height like the thesis' LMS-100 at 0.9 m. Off for a laser at leg height (the
  // leg_tracker recordings), where such clusters are furniture and wall pieces.
  bool wide_clusters = true;
  // With wide clusters: a leg-sized cluster this near a torso's centroid is its arm (0 = never).
  // 0.45 m: an arm's centroid lies ≤ 0.35 m from a 0.4 m torso's, while two people walking side
  // by side are ≥ 0.6 m apart.
  double max_arm_distance_meters = 0.45;
  // ... and lies at most this much nearer or farther from the laser than the torso: an arm
  // swings beside the body, while a leg-sized cluster well in front of or behind a torso is
  // another person, the torso half hiding them or something else hiding most of them.
  double max_arm_depth_meters = 0.25;
  // A person stands in free space: no scan point other than the candidate's own (and the two
  // beams beside it) may lie within this distance of its position. Rejects wall fragments and
  // furniture pieces next to other structure. 0 turns the test off.
  double clearance_meters = 0.0;

  template <typename Visitor>
  void Visit(Visitor& v) {
    segmentation.Visit(v);
    v("max_range_m", max_range_meters, "m", "the thesis' distance factor", core::GreaterThan(0.0));
    v("min_points", min_points, "points", "a cluster needs this many points", core::AtLeast(1));
    v("min_leg_width_m", min_leg_width_meters, "m", "narrowest leg", core::AtLeast(0.0));
    v("max_leg_width_m", max_leg_width_meters, "m", "widest leg", core::GreaterThan(0.0));
    v("max_leg_pair_distance_m", max_leg_pair_distance_meters, "m",
      "two legs farther apart are two people", core::GreaterThan(0.0));
    v("max_person_width_m", max_person_width_meters, "m", "widest one-cluster person",
      core::GreaterThan(0.0));
    v("wide_clusters", wide_clusters, "", "a cluster wider than a leg may be a person (torso)");
    v("max_arm_distance_m", max_arm_distance_meters, "m",
      "a leg-sized cluster this near a torso is its arm (0: never)", core::AtLeast(0.0));
    v("max_arm_depth_m", max_arm_depth_meters, "m",
      "... and within this of the torso's range (else a half-hidden person)", core::AtLeast(0.0));
    v("clearance_m", clearance_meters, "m", "free space around a person (0: no test)",
      core::AtLeast(0.0));
  }
  // Throws core::InvalidOptions naming the key, value, unit and rule.
  void Validate() const;
};

struct PersonCandidate {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // sensor frame (m)
  double range_meters = 0.0;
  double bearing_min_radians = 0.0;  // bearing edges (for the image box)
  double bearing_max_radians = 0.0;
  int legs = 1;  // 1 or 2 leg clusters, 0 for one wide cluster
  int first_beam = 0;
  int last_beam = 0;
};

// Options for a laser at leg height (the leg_tracker recordings of ../shared/data/people, a
// Hokuyo at about 0.3–0.4 m): only leg clusters are candidates (a wider cluster there is a wall
// piece or furniture — in that recording's labelled front sector, 285 wide clusters and no person),
// one leg is at most 0.18 m across (a calf seen from any side, with a trouser), and a candidate
// needs 0.4 m of free space around it (a person stands clear of walls and other objects).
LaserPeopleOptions LegHeightOptions();

// Per beam of a scan of `beams` beams: true on the beams of any of `candidates` (the mask that
// leaves people out of matching and mapping, thesis §4.3.4).
std::vector<bool> CandidateBeamMask(size_t beams, const std::vector<PersonCandidate>& candidates);

// Person candidates of a scan, in beam order of their first beam.
std::vector<PersonCandidate> DetectPeople(const sensors::LaserScan& scan,
                                          const LaserPeopleOptions& options = {});

}  // namespace omnilrf::people
