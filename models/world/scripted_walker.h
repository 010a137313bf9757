// Scripted pedestrians and the robot's follow controller: the people of the target-following
// cases (thesis §5.5.3, §5.6, Fig. 5.35) and the robot that follows one of them.
//
// A ScriptedWalker follows keyframes (time, position): linear in between, standing still where
// two keyframes share a position, absent before the first and after the last keyframe. Its
// PoseAt adds what the body model (models/world/walkers.h) needs: the heading of the motion
// (kept while standing), the gait phase from the distance walked and a gait amplitude that is 0
// while standing and ramps with speed up to 1 at `full_swing_speed_meters_per_second`.
//
// FollowStep is a differential drive's step: it turns towards the target (turn rate limited) and
// drives along its heading towards the point `follow_distance_meters` short of the target (as far
// as that point lies ahead) at up to `max_speed_meters_per_second`, standing still while closer
// than `min_distance_meters`; a step that would leave the lane (a y range clear of the pillars
// and the walls of a corridor along x) is shortened to its edge. No sideways motion, so wheel
// odometry can integrate it as an arc. Where the target comes from is the caller's: the true position
// (the idealised runs) or the tracker's estimate (the robot end to end).
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "models/core/pose2.h"
#include "models/world/walkers.h"

namespace omnilrf::world {

struct ScriptedWalker {
  std::string name;
  std::vector<std::pair<double, Eigen::Vector2d>> keyframes;  // (time s, position m), increasing
  std::array<double, 3> shirt{}, trousers{};                  // clothing, B, G, R in [0, 255]
  // The position at `time_seconds`; nullopt before the first or after the last keyframe.
  std::optional<Eigen::Vector2d> PositionAt(double time_seconds) const;
  // Position, heading, gait phase (2π per `stride_length_meters` walked since the first
  // keyframe) and gait amplitude at `time_seconds`; nullopt as PositionAt. The heading is the
  // direction of the current keyframe interval, or while standing of the last one walked (the
  // next one before the first step).
  std::optional<WalkerPose> PoseAt(double time_seconds,
                                   double stride_length_meters = WalkerBody{}.stride_length_meters,
                                   double full_swing_speed_meters_per_second = 0.6) const;
  // Appends a leg walked at `speed_meters_per_second` from the last keyframe to `to`.
  void WalkTo(const Eigen::Vector2d& to, double speed_meters_per_second = 1.0);
  // Appends a stop at the last keyframe's position until `time_seconds`.
  void WaitUntil(double time_seconds);
};

struct FollowControllerOptions {
  double follow_distance_meters = 2.0;  // the robot aims this far short of the target
  double min_distance_meters = 1.5;     // closer than this it stands still
  double max_speed_meters_per_second = 1.3;
  double max_turn_rate_degrees_per_second = 120.0;
  double lane_min_y_meters = -1.5;  // the robot stays in [lane_min_y, lane_max_y]
  double lane_max_y_meters = 0.9;
};

// The robot pose after one control step of `dt_seconds` towards `target` (world frame).
core::Pose2 FollowStep(const core::Pose2& robot, const Eigen::Vector2d& target, double dt_seconds,
                       const FollowControllerOptions& options = {});

}  // namespace omnilrf::world
