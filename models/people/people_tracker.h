// Laser tracking of people (beyond the thesis, its §6.2 remedy): one constant-velocity Kalman
// filter per person in a fixed world frame, gated nearest-neighbour assignment of the frame's
// candidates, and a life cycle that keeps furniture out:
//  - a new candidate starts a tentative track;
//  - a track is confirmed once it has been seen `confirm_hits` times AND has moved
//    `confirm_motion_meters` from where it started (table and chair legs do not walk; a person who
//    stops later stays confirmed);
//  - a track missed `max_misses` frames in a row (tentative: `max_tentative_misses`) is dropped.
// Positions are in the world frame the caller chooses (e.g. the scan-matched ego-motion frame);
// reported tracks are the confirmed ones seen in the current frame or missed for at most
// `report_misses` frames (predicted through short occlusions).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "models/core/option_schema.h"

namespace omnilrf::people {

struct PeopleTrackerOptions {
  double gate_meters = 0.6;         // a candidate farther than this from a track's prediction
                                    // is not that track's
  double acceleration_sigma = 2.0;  // m/s², the constant-velocity model's process noise
  double measurement_sigma_meters = 0.08;
  double max_speed_meters_per_second = 2.5;  // velocities are clamped to walking speeds
  int confirm_hits = 3;
  double confirm_motion_meters = 0.4;
  int max_misses = 8;
  int max_tentative_misses = 2;
  int report_misses = 1;

  template <typename Visitor>
  void Visit(Visitor& v) {
    v("gate_m", gate_meters, "m", "a candidate farther from a track's prediction is not its",
      core::GreaterThan(0.0));
    v("acceleration_sigma_m_per_s2", acceleration_sigma, "m/s^2",
      "constant-velocity model's process noise", core::GreaterThan(0.0));
    v("measurement_sigma_m", measurement_sigma_meters, "m", "candidate position noise",
      core::GreaterThan(0.0));
    v("max_speed_m_per_s", max_speed_meters_per_second, "m/s", "velocities are clamped to this",
      core::GreaterThan(0.0));
    v("confirm_hits", confirm_hits, "scans", "hits before a track is confirmed", core::AtLeast(1));
    v("confirm_motion_m", confirm_motion_meters, "m", "travel before a track is confirmed",
      core::AtLeast(0.0));
    v("max_misses", max_misses, "scans", "a confirmed track ends after this many misses",
      core::AtLeast(0));
    v("max_tentative_misses", max_tentative_misses, "scans",
      "a tentative track ends after this many misses", core::AtLeast(0));
    v("report_misses", report_misses, "scans", "a coasting track is reported this long",
      core::AtLeast(0));
  }
  // Throws core::InvalidOptions naming the key, value, unit and rule.
  void Validate() const;
};

struct PersonTrack {
  int id = 0;  // unique, increasing from 1
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
  Eigen::Matrix4d covariance = Eigen::Matrix4d::Identity();
  Eigen::Vector2d birth = Eigen::Vector2d::Zero();
  double max_displacement_meters = 0.0;  // farthest it has been from its birth position
  int hits = 0;
  int misses = 0;  // consecutive
  bool confirmed = false;
};

class PeopleTracker {
 public:
  explicit PeopleTracker(const PeopleTrackerOptions& options = {});

  // Advances to `time_seconds` (non-decreasing) and assigns the frame's candidate positions.
  void Step(double time_seconds, const std::vector<Eigen::Vector2d>& candidates);

  // Every live track (tentative and confirmed).
  const std::vector<PersonTrack>& tracks() const { return tracks_; }
  // The tracks to report for the current frame (see the header comment).
  std::vector<PersonTrack> Reported() const;
  // Per candidate of the last Step, the id of the track it updated or started.
  const std::vector<int>& candidate_tracks() const { return candidate_tracks_; }

 private:
  PeopleTrackerOptions options_;
  std::vector<PersonTrack> tracks_;
  std::vector<int> candidate_tracks_;
  double time_ = 0.0;
  bool started_ = false;
  int next_id_ = 1;
};

}  // namespace omnilrf::people
