// The people-scan text format of ../shared/data/people (converted from the leg_tracker benchmark
// of Leigh et al., ICRA 2015), readable for any laser:
//   scans:  `t_sec frame_id angle_min angle_increment range_min range_max n r1 ... rn` per line
//           (`nan` = no return; readings outside [range_min, range_max] are invalid);
//   people: `t_sec frame_id track_id x y` per labelled person, t_sec equal to the time of the
//           annotated scan (matched by equal time, not nearest time); x, y in the laser frame (m).
// '#' lines and blank lines are skipped in both.
#pragma once

#include <string>
#include <vector>

#include "experiments/io/carmen_log.h"
#include "models/core/pose2.h"
#include "models/sensors/laser_scan.h"

namespace omnilrf::experiments::io {

class LineReader;

struct PeopleScan {
  sensors::LaserScan scan;  // scan.time = t_sec
  std::string frame_id;
  int line = 0;
};

// Throws core::DataError(path, line, problem) on: fewer than 8 fields, a count n that is not an
// integer in [1, 100000] or does not match the number of ranges, a geometry (n, angle_min,
// angle_increment) that differs from the first scan's, non-finite geometry, range_min >=
// range_max, a range that is neither a number nor `nan`, a time that goes backwards; "no scan"
// for a file without any.
std::vector<PeopleScan> ReadPeopleScans(const std::string& path);
std::vector<PeopleScan> ReadPeopleScans(LineReader& reader);

struct PersonLabel {
  double time_seconds = 0.0;
  int track_id = 0;
  double x_meters = 0.0;
  double y_meters = 0.0;
  int line = 0;
};

// Throws core::DataError(path, line, problem) for a line that is not `t frame id x y` with a
// finite time, an integer id and finite coordinates.
std::vector<PersonLabel> ReadPersonLabels(const std::string& path);
std::vector<PersonLabel> ReadPersonLabels(LineReader& reader);

// The laser's pose in the base frame from a tf_static.txt of ../shared/data/people
// (`parent child tx ty tz qx qy qz qw yaw_rad` per line): the line `base_link <frame_id> ...`;
// identity when the file or the line is missing. Throws core::DataError for a malformed line.
core::Pose2 ReadLaserMount(const std::string& path, const std::string& frame_id);

// Wheel odometry `t_sec x y theta` per line (the trajectory format) as an OdometryTrack.
OdometryTrack ReadOdometryTrack(const std::string& path);

}  // namespace omnilrf::experiments::io
