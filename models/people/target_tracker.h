// Following one target pedestrian (thesis §4.4): the appearance database of §4.4.4 (Y, Cb, Cr
// and LBP histograms compared by the Bhattacharyya coefficient, Eq. 4.20, thresholds and a
// spatial gate; people::TargetDatabase) and, beyond the thesis (its §6.2 remedy), the same
// appearance fused with a laser track per person (people::PeopleTracker, constant-velocity
// Kalman filters with gated nearest-neighbour assignment):
//  - while the target's laser track is updated by a detection whose appearance still resembles
//    the database (mean coefficient >= keep_min_similarity), that detection is the target — a
//    newcomer beside the target does not take the label;
//  - when the track is missed (a pillar hides the target) the target is reported as hidden at
//    the track's predicted position; no detection is labelled;
//  - when the track is lost, or its detection no longer looks like the target (the assignment
//    swapped people), the target is re-identified among the frame's detections: the four
//    coefficients at or above their thresholds and within a gate around the last estimate that
//    grows at `reacquire_speed_meters_per_second` while the target is unseen (or, beyond the
//    thesis, a mean coefficient of at least `reacquire_min_mean_similarity` against both the
//    latest and the first view: the Y histogram of a target stepping from a dim bay into lamp
//    light falls below its threshold while the others hold); the best mean
//    coefficient wins (ties broken towards the prediction), and its laser track becomes the
//    target's. The thresholds are tried against the latest stored appearance and against the
//    first one (the database takes a new view only when it is update_min_similarity alike to
//    the latest and the first, and a partly hidden view still drifts it).
// With `fuse_laser_tracks = false` the tracker is the thesis' colour tracker alone
// (TargetDatabase::Update on every frame).
//
// Positions are in a fixed world frame chosen by the caller. Deterministic; not thread-safe.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <span>
#include <vector>

#include "models/people/appearance.h"
#include "models/people/people_tracker.h"

namespace omnilrf::people {

struct TargetTrackerOptions {
  bool fuse_laser_tracks = true;
  TargetOptions appearance;  // thresholds and spatial gate of §4.4.4
  PeopleTrackerOptions laser{.confirm_hits = 1, .confirm_motion_meters = 0.0, .max_misses = 12};
  double keep_min_similarity = 0.55;    // mean coefficient for the tracked detection to stay the
                                        // target (below: the track swapped people)
  double update_min_similarity = 0.75;  // the database takes a view only this much alike (a
                                        // partly hidden target would drift it)
  double reacquire_min_mean_similarity = 0.75;     // or every coefficient at its threshold
  double reacquire_gate_meters = 1.0;              // around the last estimate, at once
  double reacquire_speed_meters_per_second = 1.2;  // the gate's growth while unseen
  double reacquire_max_gate_meters = 6.0;

  // Throws core::InvalidOptions naming the field.
  void Validate() const;
};

struct TargetObservation {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // world frame (m)
  Appearance appearance;
};

struct TargetDecision {
  std::optional<size_t> observation;        // the detection labelled as the target, if any
  std::optional<Eigen::Vector2d> estimate;  // the target's position (predicted when hidden)
  bool hidden = false;                      // the target's track was predicted through a miss
  double similarity = 0.0;                  // mean coefficient of the labelled detection
};

class TargetTracker {
 public:
  explicit TargetTracker(const TargetTrackerOptions& options = {});

  // Stores the target (the person the user points at) from the frame's detections.
  void Initialise(double time_seconds, std::span<const TargetObservation> observations,
                  size_t target_index);
  bool initialised() const { return database_.initialised(); }
  // One frame (time non-decreasing).
  TargetDecision Step(double time_seconds, std::span<const TargetObservation> observations);

 private:
  std::optional<size_t> Reacquire(double time_seconds,
                                  std::span<const TargetObservation> observations,
                                  double* similarity) const;
  // The detection nearest to a laser track updated this frame (within the laser gate).
  std::optional<size_t> ObservationOfTrack(const PersonTrack& track,
                                           std::span<const TargetObservation> observations) const;
  int TrackNearest(const Eigen::Vector2d& position) const;

  TargetTrackerOptions options_;
  TargetDatabase database_;
  PeopleTracker laser_;
  Appearance anchor_;        // the appearance pointed out at the start
  int target_track_id_ = 0;  // 0: none
  Eigen::Vector2d last_estimate_ = Eigen::Vector2d::Zero();
  double last_seen_seconds_ = 0.0;
};

// Mean of the four coefficients of Similarity().
double MeanSimilarity(const Appearance& a, const Appearance& b);

}  // namespace omnilrf::people
