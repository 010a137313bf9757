// ROS1 bags (rosbag format v2.0, Quigley et al. 2009's ROS; the format of most public 2D-laser
// data: leg_tracker, Cartographer's Deutsches Museum, ...) read into the types the people-scan and
// CARMEN readers produce, so every command taking --scans or --log also takes a .bag.
//
//   scans     sensor_msgs/LaserScan of the bag's only LaserScan topic (or the one named by
//             --scan-topic); time = header.stamp (exactly the sec.nsec decimal, as the text
//             conversions of ../shared/data/people write it), ranges as float32 → double, ±inf
//             and NaN kept (invalid beams, as LaserScan defines).
//   odometry  nav_msgs/Odometry (the only such topic, or /odom among several), pose.pose
//             projected to SE(2); without one, the /tf edge odom → <base>. Header stamps.
//   mount     the laser frame's pose in the odometry's base frame, composed along /tf_static
//             (else /tf: first sample of each edge) from the base frame to the scans' frame_id.
// Frame names are compared without a leading '/' (ROS1's tf accepted both).
//
// The bag format (v2.0 only) is read by Debian's rosbag_storage, after a strict pass over every
// record (rosbag/ros_bag_records.h), because rosbag_storage trusts the lengths in a file.
//
// Errors (core::DataError, one line "<file>: <problem>"): a bag that is not v2.0, a record cut
// short or with a length past its container, a chunk with an unknown compression or that does not
// decompress to its size, an index entry pointing into no record, a message whose array counts
// (LaserScan ranges, TFMessage transforms) exceed its bytes, no LaserScan topic or several
// without --scan-topic, a scan whose beam geometry differs from the first one's, a non-finite
// geometry, range_min >= range_max, header stamps that go backwards.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "experiments/io/carmen_log.h"
#include "experiments/io/people_scans.h"
#include "models/core/pose2.h"

namespace omnilrf::experiments::io {

struct RosBagTopic {
  std::string name;
  std::string type;
  size_t messages = 0;
};

struct RosBagReadOptions {
  // The LaserScan topic; empty: the bag's only one.
  std::string scan_topic;
};

struct RosBag {
  std::string path;
  std::vector<RosBagTopic> topics;  // every topic, sorted by name
  std::string scan_topic;
  std::vector<PeopleScan> scans;  // PeopleScan::line = the 1-based message index on scan_topic
  // Where the odometry came from ("/odom (nav_msgs/Odometry)", "/tf odom -> base_link"); empty
  // when the bag has none, and then `odometry` is empty.
  std::string odometry_source;
  OdometryTrack odometry;
  std::string base_frame;  // the odometry's moving frame (child_frame_id), without '/'
  // The scans' frame in base_frame; unset when no transform chain joins them.
  std::optional<core::Pose2> laser_mount;
  std::string laser_mount_source;  // "/tf_static base_link -> laser" etc.

  // Several lines: topics with types and counts, then what omnilrf uses.
  std::string Summary() const;
};

// True for a path ending in ".bag".
bool IsRosBagPath(std::string_view path);

RosBag ReadRosBag(const std::string& path, const RosBagReadOptions& options = {});

// The bag as a CARMEN log: one FLASER-like record per scan with odometry_pose = reported_pose =
// laser_pose = odometry(t) ∘ mount (the laser's odometry pose; identity without odometry) and
// no-return beams (outside [range_min, range_max] or non-finite) as +infinity.
CarmenLog CarmenLogOf(const RosBag& bag);

// What every --log reads: a .bag through ReadRosBag + CarmenLogOf (`scan_topic` as
// RosBagReadOptions::scan_topic), anything else through ReadCarmenLog.
CarmenLog ReadLaserLog(const std::string& path, const CarmenReadOptions& options = {},
                       const std::string& scan_topic = "");

// Writes a bag from omnilrf's values (rosbag_storage's writer; "none", "bz2" or "lz4" chunks):
// the scans on `scan_topic`, odometry poses as nav_msgs/Odometry on /odom (odom → base_link)
// when not empty, and the mount as /tf_static base_link → the scans' frame_id. For tests and
// converters.
struct RosBagWriteInput {
  std::string scan_topic = "/scan";
  std::vector<PeopleScan> scans;
  std::vector<std::pair<double, core::Pose2>> odometry;  // (time_seconds, pose)
  bool odometry_as_tf = false;  // write the odometry as /tf odom → base_link instead
  std::optional<core::Pose2> laser_mount;
  std::string compression = "none";
  size_t chunk_bytes = 768 * 1024;
};
void WriteRosBag(const std::string& path, const RosBagWriteInput& input);

}  // namespace omnilrf::experiments::io
