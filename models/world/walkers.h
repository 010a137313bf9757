// Pedestrians for the LRF and the omnidirectional camera (thesis §3.3.2, §4.3, §5.3.3: the
// pedestrians of Figs. 5.23/5.24 that the dynamic map must tell from static structure, and the
// people of Figs. 5.36–5.40 that the laser finds and the image confirms).
//
// Body model (WalkerBody): two legs that swing as pendulums from the hips, a torso (two
// overlapping vertical cylinders: ~0.4 m across, ~0.22 m deep), two arms that swing from the
// shoulders opposite to the legs, hands, and a head. The gait phase advances 2π per stride
// (two steps) of distance walked, so a walker's legs and arms move with its speed, and a
// standing walker (gait_amplitude 0) has its legs together and its arms hanging. Limbs are
// approximated by stacks of short vertical cylinders, each at the pendulum's offset at its
// mid-height: the LRF and the renderer see the same staircase. A laser at leg height (≈ 0.3 m)
// sees two leg circles whose separation oscillates with the gait; the LMS-100 at 0.9 m sees the
// hips/torso and the two arms (hands at ≈ 0.75–0.9 m).
//
// A Walker walks a polyline at constant speed (heading along the current leg of it), or stands
// still in a given WalkerPose (`still`: a snapshot of a walker scripted elsewhere, e.g.
// ScriptedWalker::PoseAt). WalkersInScene decorates any sensors::RayTracer (usually a Scene) with
// the walkers' bodies at one instant, so the LRF simulator sees them without the scene being
// copied or edited.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <span>
#include <vector>

#include "models/core/pose2.h"
#include "models/sensors/laser_scan.h"
#include "models/sensors/ray_tracer.h"

namespace omnilrf::world {

// A walker's body at one instant (world frame).
struct WalkerPose {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // between the feet (m)
  double heading_radians = 0.0;                        // the direction it faces (and walks)
  double gait_phase_radians = 0.0;  // 2π per stride; at 0 and π the legs pass each other
  double gait_amplitude = 1.0;      // 1: walking, 0: standing (no swing), in between: slowing
};

// Body dimensions of an adult (anthropometric means, rounded).
struct WalkerBody {
  double stride_length_meters = 1.3;  // two steps at ~1 m/s (step ≈ 0.65 m)
  double hip_height_meters = 0.85;    // hip joint: the legs' pivot and the torso's lower end
  double shoulder_height_meters = 1.45;
  double head_top_meters = 1.70;        // the head spans shoulder → head top (with the neck)
  double head_radius_meters = 0.10;     // head breadth ≈ 0.15–0.2 m
  double leg_radius_meters = 0.065;     // thigh/calf mean
  double hip_half_width_meters = 0.10;  // leg axis from the body's centre line
  double arm_radius_meters = 0.045;
  double hand_length_meters = 0.15;  // the skin-coloured lower end of each arm
  double arm_length_meters = 0.70;   // shoulder → finger tips (hands at ≈ 0.75 m)
  // Fore-aft swing at full gait amplitude: foot ±step/2, hand ±0.25 m (arms swing less).
  double foot_swing_meters = 0.32;
  double hand_swing_meters = 0.22;
  int leg_segments = 5;  // cylinders per leg (the staircase the renderer and the LRF see)
  int arm_segments = 4;  // cylinders per arm, the lowest one the hand

  // Throws core::InvalidInput naming the field.
  void Validate() const;
};

enum class BodyPartKind { kShoe, kLeg, kTorso, kArm, kHand, kHead };

// One vertical cylinder of a body: [bottom, top] above the floor.
struct BodyPart {
  BodyPartKind kind = BodyPartKind::kTorso;
  Eigen::Vector2d center_meters = Eigen::Vector2d::Zero();
  double radius_meters = 0.0;
  double bottom_meters = 0.0;
  double top_meters = 0.0;
};

// The cylinders of a body in `pose`; the torso is 2 × torso_half_width across. Legs first
// (left, right), then the torso, the arms (left, right) and the head last.
std::vector<BodyPart> BodyParts(const WalkerPose& pose, const WalkerBody& body,
                                double torso_half_width_meters);

struct Walker {
  // The polyline walked, world frame, >= 2 points.
  std::vector<Eigen::Vector2d> waypoints_meters;
  // 1.0 m/s: a relaxed indoor walking pace (1.2–1.4 m/s outdoors).
  double speed_meters_per_second = 1.0;
  // The walker appears at the first waypoint at this time and disappears at the last one.
  double start_time_seconds = 0.0;
  // Half the torso's width (shoulders, hips): ~0.4 m across.
  double radius_meters = 0.2;
  // Clothing: dark fabric, still well above the LMS-100's detection threshold at 10 m.
  sensors::SurfaceOptics optics{.diffuse_reflectance = 0.3};
  WalkerBody body;
  // Gait phase at the first waypoint (desynchronises walkers).
  double gait_phase_offset_radians = 0.0;
  // When set, the walker stands in this pose at every time and the waypoints, speed and start
  // are ignored (a snapshot of a walker scripted elsewhere).
  std::optional<WalkerPose> still;

  // A walker frozen in `pose` (see `still`).
  static Walker Still(const WalkerPose& pose);
  // The centre at `time_seconds`, or nullopt before the start or after the end of the walk.
  std::optional<Eigen::Vector2d> PositionAt(double time_seconds) const;
  // Position, heading along the polyline, gait phase from the distance walked; nullopt as
  // PositionAt.
  std::optional<WalkerPose> PoseAt(double time_seconds) const;
  // The radius about the centre that holds the whole body in any pose (swinging limbs).
  double ReachMeters() const;
  // Horizontal distance from `point` to the body's surface at `height_meters` (0 inside a
  // part) at `time_seconds`, over the parts of `kinds` (empty: all); nullopt when the walker is
  // absent or no such part spans that height. Tells the beams that end on the walker from those
  // that end on a wall behind it (and, with kTorso, a person in view from a hand beside a pillar).
  std::optional<double> SurfaceDistance(double time_seconds, const Eigen::Vector2d& point,
                                        double height_meters,
                                        std::span<const BodyPartKind> kinds = {}) const;
  // Throws core::InvalidInput naming the problem (fewer than 2 waypoints, non-positive speed or
  // radius, non-finite numbers, a broken body).
  void Validate() const;
};

// `base` with the walkers' bodies at `time_seconds` (BodyParts: at each beam height the
// cylinders that span it). Holds a reference: `base` must outlive it. Thread-safe like `base`.
class WalkersInScene final : public sensors::RayTracer {
 public:
  WalkersInScene(const sensors::RayTracer& base, std::span<const Walker> walkers,
                 double time_seconds);
  void TraceRay(const Eigen::Vector2d& origin, const Eigen::Vector2d& direction,
                double height_meters, double max_range_meters,
                std::vector<sensors::SurfaceHit>* hits) const override;
  // Centres and reaches (Walker::ReachMeters) of the walkers present at this instant.
  const std::vector<std::pair<Eigen::Vector2d, double>>& circles() const { return circles_; }

  // Surface ids of walkers start here (scene ids are far below).
  static constexpr int kWalkerSurfaceIdBase = 1 << 28;

 private:
  const sensors::RayTracer& base_;
  std::vector<std::pair<Eigen::Vector2d, double>> circles_;
  std::vector<std::vector<BodyPart>> parts_;
  std::vector<sensors::SurfaceOptics> optics_;
};

// Per beam of `scan` taken at `sensor_pose`: true when its end point lies on a walker present at
// the scan's time (within `tolerance_meters` of its body at the scan height `height_meters`). The
// truth mask that stands in for the pedestrian detector (thesis §4.3.4).
std::vector<bool> WalkerBeamMask(const sensors::LaserScan& scan, const core::Pose2& sensor_pose,
                                 std::span<const Walker> walkers, double tolerance_meters = 0.1,
                                 double height_meters = 0.9);

}  // namespace omnilrf::world
