// The ROS1 bag messages omnilrf reads, as plain values: the bridge between Debian's ROS1
// libraries (rosbag_storage, roscpp_serialization and the sensor_msgs / nav_msgs / tf2_msgs
// message headers) and the rest of omnilrf. Those message headers use std::allocator<void>::
// rebind, which C++20 removed, so ros_bag_messages.cc alone is compiled as C++17 and this header
// holds nothing but standard types; ros_bag.h turns its values into omnilrf's.
//
// The bag format itself (ROS bag v2.0: records, chunks uncompressed / bz2 / lz4, the index) is
// read and written by rosbag_storage. When omnilrf is built without it, every function here
// throws std::runtime_error saying so.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace omnilrf::experiments::io::ros_bag_messages {

struct Stamp {
  std::uint32_t sec = 0;
  std::uint32_t nsec = 0;
};

struct Topic {
  std::string name;
  std::string type;  // e.g. "sensor_msgs/LaserScan"
  std::size_t messages = 0;
};

// sensor_msgs/LaserScan (float32 fields as the message carries them).
struct Scan {
  Stamp stamp;
  std::string frame_id;
  float angle_min = 0, angle_max = 0, angle_increment = 0, time_increment = 0, scan_time = 0;
  float range_min = 0, range_max = 0;
  std::vector<float> ranges, intensities;
};

// A rigid transform: nav_msgs/Odometry's pose.pose (parent = header.frame_id, child =
// child_frame_id) or one geometry_msgs/TransformStamped of a tf2_msgs/TFMessage.
struct Transform {
  Stamp stamp;
  std::string parent, child;
  double tx = 0, ty = 0, tz = 0;
  double qx = 0, qy = 0, qz = 0, qw = 1;
};

struct Messages {
  std::vector<Topic> topics;        // every connection's topic, sorted by name, with message counts
  std::string scan_topic;           // the LaserScan topic read
  std::vector<Scan> scans;          // in bag order
  std::string odometry_topic;       // the nav_msgs/Odometry topic read, or empty
  std::vector<Transform> odometry;  // its messages in bag order
  std::vector<Transform> tf, tf_static;  // /tf and /tf_static, every transform, bag order
};

// Reads `path`. `scan_topic` empty: the bag's only sensor_msgs/LaserScan topic. Odometry: the
// only nav_msgs/Odometry topic, or "/odom" among several. Throws std::runtime_error with a
// one-line problem (no file name) for a bag rosbag cannot read (truncated, unknown
// compression, not a bag), no or several LaserScan topics, or a `scan_topic` that is not a
// LaserScan topic of the bag.
Messages Read(const std::string& path, const std::string& scan_topic);

// Writes `messages` as a bag ("none", "bz2" or "lz4" chunks of about `chunk_bytes`): scans on
// scan_topic, odometry on odometry_topic (when not empty), tf on /tf, tf_static on /tf_static;
// each message recorded at its own stamp. For tests and converters.
void Write(const std::string& path, const Messages& messages, const std::string& compression,
           std::uint32_t chunk_bytes = 768 * 1024);

// True when omnilrf was built with rosbag_storage.
bool Available();

}  // namespace omnilrf::experiments::io::ros_bag_messages
