// Reader for the relation files of the SLAM benchmark of Kümmerle et al. 2009, "On measuring the
// accuracy of SLAM algorithms" (Autonomous Robots 27(4)): one manually verified relative pose per
// line, `t1 t2 x y z roll pitch yaw` — the pose of the robot at time t2 in the frame of the robot
// at time t1 (seconds on the original log clock; meters; radians). Blank lines and lines starting
// with '#' are skipped. The planar logs have z = roll = pitch = 0; those columns are checked to be
// numbers and otherwise ignored.
#pragma once

#include <string>
#include <vector>

#include "models/core/pose2.h"

namespace omnilrf::experiments::io {

struct Relation {
  double t1_seconds = 0.0;
  double t2_seconds = 0.0;
  core::Pose2 pose;  // (x, y, yaw): the robot at t2 seen from the robot at t1
  int line = 0;      // 1-based line in the file
};

// Reads a relations file (plain or .gz). Throws core::DataError("<path>:<line>: <problem>") on
// a line that does not hold exactly 8 finite numbers, and "<path>: cannot open: ..." when the
// file cannot be read.
std::vector<Relation> ReadRelations(const std::string& path);
// The same from an open reader (e.g. text in memory).
class LineReader;
std::vector<Relation> ReadRelations(LineReader& reader);

}  // namespace omnilrf::experiments::io
