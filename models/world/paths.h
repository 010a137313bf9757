// The robot paths of the thesis' localisation experiments (§5.3.1 Fig. 5.20, §5.4 Figs. 5.27 and
// 5.29): a straight run, a circle and a square in the Ming-Da 4F corridor, driven by a
// differential-drive robot at constant speed. Circle: one lap of constant curvature, started
// tangentially, turning left (`laps` times). Square: four sides joined by point turns of +90° (the
// Pioneer turning in place). The thesis gives no dimensions; ours fit the 2.4 m wide corridor scene
// (`corridor-4f`) with a 0.25 m robot radius to spare.
#pragma once

#include <string_view>
#include <vector>

#include "models/core/pose2.h"

namespace omnilrf::world {

enum class ScenarioPathKind { kStraight, kCircle, kSquare };
// "straight", "circle", "square".
std::string_view ToString(ScenarioPathKind kind);
// Throws core::InvalidInput for another name, listing the known ones.
ScenarioPathKind ScenarioPathKindFromString(std::string_view name);

struct PathSample {
  double time_seconds = 0.0;
  core::Pose2 pose;  // robot centre, world frame
};

struct ScenarioPathOptions {
  // Where the path starts: the circle's lowest point / the square's lower-left corner / the
  // straight run's start, heading +x. x = 1 m leaves the corridor's west end 6 m behind (visible
  // to the LMS-100) so the corridor is not a featureless tube for the scan matcher.
  double start_x_meters = 1.0;
  double start_y_meters = -0.7;
  // 0.3 m/s: a Pioneer 3-DX's cautious indoor speed (its maximum is 1.2 m/s).
  double speed_meters_per_second = 0.3;
  // 0.5 rad/s ≈ 29°/s for point turns.
  double turn_rate_radians_per_second = 0.5;
  double straight_length_meters = 6.0;
  // 0.7 m: the circle spans y ∈ [−0.7, 0.7] of the corridor's [−1.2, 1.2].
  double circle_radius_meters = 0.7;
  // 1.4 m: the square spans the same band.
  double square_side_meters = 1.4;
  // Circle and square: laps driven (a loop driven several times, for loop closure).
  int laps = 1;
  // Truth and odometry are sampled this often (a P3-DX reports odometry at 10–50 Hz).
  double sample_period_seconds = 0.02;
  // Throws core::InvalidOptions naming the field.
  void Validate() const;
};

// The path sampled every sample_period_seconds from t = 0 to its end (the end sample included).
std::vector<PathSample> MakeScenarioPath(ScenarioPathKind kind,
                                         const ScenarioPathOptions& options = {});

}  // namespace omnilrf::world
