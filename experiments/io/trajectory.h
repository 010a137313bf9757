// Trajectory files: one pose per line, in one of three formats chosen by the file's extension.
//
//   omnilrf (any other extension, e.g. .txt): the file of `omnilrf localize` and `omnilrf
//   evaluate relations`:
//     # omnilrf trajectory: time_seconds x_meters y_meters theta_radians
//     0.000000 0.000000 0.000000 0.000000
//     0.212000 0.103512 -0.001200 0.010472
//   Whitespace-separated, times on the log's own clock. Lines starting with '#' and blank lines
//   are skipped; a fifth and later column are allowed and ignored (room for flags).
//
//   .tum: TUM RGB-D / evo (`t x y z qx qy qz qw`), see trajectory_formats.h.
//   .kitti: KITTI odometry (12 numbers, [R|t] row-major, no times), see trajectory_formats.h.
//
// A trailing ".gz" is ignored when choosing the format; reading accepts plain or gzip text.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "models/core/pose2.h"

namespace omnilrf::experiments::io {

struct TrajectoryPose {
  double time_seconds = 0.0;
  core::Pose2 pose;
};

enum class TrajectoryFormat {
  kOmnilrf,  // time_seconds x_meters y_meters theta_radians
  kTum,      // t x y z qx qy qz qw
  kKitti,    // r00 r01 r02 x r10 r11 r12 y r20 r21 r22 z
};

// By extension: ".tum" → kTum, ".kitti" → kKitti, anything else → kOmnilrf (".gz" stripped
// first, case-sensitive as the file system is).
TrajectoryFormat TrajectoryFormatForPath(std::string_view path);
// "omnilrf", "tum", "kitti".
std::string_view TrajectoryFormatName(TrajectoryFormat format);

struct TrajectoryReadOptions {
  // KITTI files have no times: pose k gets time k (the frame index) unless this names a times
  // file (one time_seconds per line, as KITTI's times.txt) with exactly one line per pose.
  // Ignored for the other formats.
  std::string kitti_times_path;
  // A TUM or KITTI rotation whose axis is tilted more than this from z is refused (the file is
  // not planar); smaller tilts are projected to the yaw about z. Degrees.
  double max_tilt_degrees = 1.0;
};

// Reads `path` in the format of its extension (TrajectoryFormatForPath). Throws
// core::DataError("<path>:<line>: <problem>") for a malformed line (a missing column is named, a
// non-numeric or non-finite value, a non-planar rotation) and "<path>: ..." for a file that
// cannot be read or holds no pose.
std::vector<TrajectoryPose> ReadTrajectory(const std::string& path,
                                           const TrajectoryReadOptions& options = {});
// The omnilrf format from an open reader (e.g. text in memory).
class LineReader;
std::vector<TrajectoryPose> ReadTrajectory(LineReader& reader);

// The omnilrf format's text (header comment + one line per pose, 9 decimals).
std::string TrajectoryToText(const std::vector<TrajectoryPose>& trajectory);
// The text of `format` (TumTrajectoryToText, KittiTrajectoryToText or the above).
std::string TrajectoryToText(const std::vector<TrajectoryPose>& trajectory,
                             TrajectoryFormat format);

// Writes `trajectory` in the format of `path`'s extension, atomically (a reader never sees half a
// file). The one function every trajectory writer goes through. KITTI keeps no times.
void WriteTrajectory(const std::string& path, const std::vector<TrajectoryPose>& trajectory);

}  // namespace omnilrf::experiments::io
