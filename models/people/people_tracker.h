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

  // Throws core::InvalidOptions naming the field.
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

 private:
  PeopleTrackerOptions options_;
  std::vector<PersonTrack> tracks_;
  double time_ = 0.0;
  bool started_ = false;
  int next_id_ = 1;
};

}  // namespace omnilrf::people
