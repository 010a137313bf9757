// Writes scans in the CARMEN log format that ReadCarmenLog reads (see carmen_log.h), as
// ROBOTLASER1 messages (which carry their own beam geometry, so any LRF round-trips) plus ODOM.
// No-return beams are written as the scan's range_max, which the reader turns back into
// +infinity through the ROBOTLASER1 maximum_range field.
#pragma once

#include <string>
#include <vector>

#include "models/core/pose2.h"
#include "models/sensors/laser_scan.h"

namespace omnilrf::experiments::io {

struct CarmenScanToWrite {
  sensors::LaserScan scan;
  core::Pose2 robot_pose;     // written as robot_x robot_y robot_theta (the reference pose)
  core::Pose2 laser_pose;     // written as laser_x laser_y laser_theta (world frame)
  core::Pose2 odometry_pose;  // written as an ODOM line just before the scan
};

// The whole log as text; `comment` becomes a leading "# ..." line.
std::string CarmenLogText(const std::vector<CarmenScanToWrite>& scans, const std::string& comment);

}  // namespace omnilrf::experiments::io
