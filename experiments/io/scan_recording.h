// A recording of laser scans with what ego-motion needs beside it, from either source a tracker
// takes:
//   - the people-scan text format (people_scans.h), with `odom.txt` (t x y theta) and
//     `tf_static.txt` (the laser mount) beside it when they are there;
//   - a ROS1 bag (ros_bag.h): its LaserScan topic, its odometry and its /tf_static mount.
// An explicit odometry file replaces either source's own odometry.
#pragma once

#include <string>
#include <vector>

#include "experiments/io/carmen_log.h"
#include "experiments/io/people_scans.h"
#include "models/core/pose2.h"

namespace omnilrf::experiments::io {

struct ScanRecordingOptions {
  std::string odometry_path;  // `t x y theta` file to use instead of the recording's own
  std::string scan_topic;     // for a bag: the LaserScan topic (empty: the only one)
};

struct ScanRecording {
  std::vector<PeopleScan> scans;
  OdometryTrack odometry;       // empty when there is none
  std::string odometry_source;  // a file or a bag topic; empty when there is none
  core::Pose2 laser_mount;      // the laser in the odometry's base frame (identity if unknown)
};

// Throws core::DataError from the readers it uses.
ScanRecording ReadScanRecording(const std::string& path, const ScanRecordingOptions& options = {});

}  // namespace omnilrf::experiments::io
