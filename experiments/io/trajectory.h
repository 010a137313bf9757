// The trajectory file of `omnilrf localize` and `omnilrf evaluate relations`: one pose per scan.
//
//   # omnilrf trajectory: time_seconds x_meters y_meters theta_radians
//   0.000000 0.000000 0.000000 0.000000
//   0.212000 0.103512 -0.001200 0.010472
//
// Whitespace-separated, one pose per line, times on the log's own clock. Lines starting with '#'
// and blank lines are skipped; a fifth and later column are allowed and ignored (room for flags).
// Plain or gzip-compressed.
#pragma once

#include <string>
#include <vector>

#include "models/core/pose2.h"

namespace omnilrf::experiments::io {

struct TrajectoryPose {
  double time_seconds = 0.0;
  core::Pose2 pose;
};

// Throws core::DataError("<path>:<line>: <problem>") for a line with fewer than 4 columns
// (naming the missing one), a non-numeric or non-finite value, and "<path>: ..." for a file that
// cannot be read or holds no pose.
std::vector<TrajectoryPose> ReadTrajectory(const std::string& path);
// The same from an open reader (e.g. text in memory).
class LineReader;
std::vector<TrajectoryPose> ReadTrajectory(LineReader& reader);

// The file's text (header comment + one line per pose, 9 significant decimals).
std::string TrajectoryToText(const std::vector<TrajectoryPose>& trajectory);

// Writes TrajectoryToText atomically (a reader never sees half a file).
void WriteTrajectory(const std::string& path, const std::vector<TrajectoryPose>& trajectory);

}  // namespace omnilrf::experiments::io
