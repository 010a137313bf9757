#include "models/world/scripted_walker.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "models/core/angles.h"

namespace omnilrf::world {

using V = Eigen::Vector2d;

std::optional<V> ScriptedWalker::PositionAt(double t) const {
  if (keyframes.empty() || t < keyframes.front().first || t > keyframes.back().first) {
    return std::nullopt;
  }
  for (size_t k = 1; k < keyframes.size(); ++k) {
    const auto& [t0, p0] = keyframes[k - 1];
    const auto& [t1, p1] = keyframes[k];
    if (t <= t1) return t1 > t0 ? V(p0 + (p1 - p0) * ((t - t0) / (t1 - t0))) : p1;
  }
  return keyframes.back().second;
}

std::optional<WalkerPose> ScriptedWalker::PoseAt(double t, double stride,
                                                 double full_swing_speed) const {
  const auto position = PositionAt(t);
  if (!position) return std::nullopt;
  double walked = 0.0;
  std::optional<double> heading, heading_after;
  double speed = 0.0;
  for (size_t k = 1; k < keyframes.size(); ++k) {
    const auto& [t0, p0] = keyframes[k - 1];
    const auto& [t1, p1] = keyframes[k];
    const V step = p1 - p0;
    const double length = step.norm();
    if (t0 > t) {
      if (!heading && length > 1e-9) {
        heading_after = std::atan2(step.y(), step.x());
        break;
      }
      continue;
    }
    const double share = t1 > t0 ? std::min(1.0, (t - t0) / (t1 - t0)) : 1.0;
    walked += length * share;
    if (length > 1e-9) heading = std::atan2(step.y(), step.x());
    if (t <= t1) {
      speed = t1 > t0 ? length / (t1 - t0) : 0.0;
      if (!heading) continue;  // look for the first step ahead
      break;
    }
  }
  return WalkerPose{.position = *position,
                    .heading_radians = heading.value_or(heading_after.value_or(0.0)),
                    .gait_phase_radians = 2.0 * std::numbers::pi * walked / stride,
                    .gait_amplitude = std::clamp(speed / full_swing_speed, 0.0, 1.0)};
}

void ScriptedWalker::WalkTo(const V& to, double speed) {
  const auto [t, from] = keyframes.back();
  keyframes.emplace_back(t + (to - from).norm() / speed, to);
}

void ScriptedWalker::WaitUntil(double time) {
  const V at = keyframes.back().second;
  keyframes.emplace_back(time, at);
}

core::Pose2 FollowStep(const core::Pose2& robot, const V& target, double dt,
                       const FollowControllerOptions& o) {
  const V at(robot.x(), robot.y());
  const V to_target = target - at;
  const double distance = to_target.norm();
  // A differential drive: turn towards the target (rate limited), drive along the heading.
  double turn = 0.0;
  if (distance > 1e-6) {
    const double wanted = std::atan2(to_target.y(), to_target.x());
    const double max_turn = core::DegreesToRadians(o.max_turn_rate_degrees_per_second) * dt;
    turn = std::clamp(core::AngleDifference(wanted, robot.theta()), -max_turn, max_turn);
  }
  const double mid = robot.theta() + 0.5 * turn;
  const V forward(std::cos(mid), std::sin(mid));
  double step = 0.0;
  if (distance > o.min_distance_meters) {
    // Towards the point follow_distance short of the target, as far as it lies ahead.
    step = std::clamp((distance - o.follow_distance_meters) * forward.dot(to_target / distance),
                      0.0, o.max_speed_meters_per_second * dt);
  }
  // The lane: shorten the step where it would leave [lane_min_y, lane_max_y].
  const double y = at.y() + step * forward.y();
  if (y > o.lane_max_y_meters && forward.y() > 0.0) {
    step = std::max(0.0, (o.lane_max_y_meters - at.y()) / forward.y());
  } else if (y < o.lane_min_y_meters && forward.y() < 0.0) {
    step = std::max(0.0, (o.lane_min_y_meters - at.y()) / forward.y());
  }
  const V next = at + step * forward;
  return core::Pose2(next.x(), next.y(), core::NormalizeAngle(robot.theta() + turn));
}

}  // namespace omnilrf::world
