// Compiled as C++17 (see ros_bag_messages.h): the ROS1 message headers do not build as C++20.
#include "experiments/io/ros_bag_messages.h"
#include "experiments/io/rosbag/ros_bag_records.h"

#include <console_bridge/console.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/exceptions.h>
#include <rosbag/view.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>
#include <boost/make_shared.hpp>
#include <cstring>
#include <map>
#include <new>
#include <stdexcept>

namespace omnilrf::experiments::io::ros_bag_messages {
namespace {

constexpr const char* kLaserScan = "sensor_msgs/LaserScan";
constexpr const char* kOdometry = "nav_msgs/Odometry";
constexpr const char* kTfMessage = "tf2_msgs/TFMessage";

Stamp StampOf(const ros::Time& t) { return {t.sec, t.nsec}; }
ros::Time TimeOf(const Stamp& s) { return ros::Time(s.sec, s.nsec); }

Transform TransformOf(const geometry_msgs::TransformStamped& m) {
  Transform t;
  t.stamp = StampOf(m.header.stamp);
  t.parent = m.header.frame_id;
  t.child = m.child_frame_id;
  t.tx = m.transform.translation.x;
  t.ty = m.transform.translation.y;
  t.tz = m.transform.translation.z;
  t.qx = m.transform.rotation.x;
  t.qy = m.transform.rotation.y;
  t.qz = m.transform.rotation.z;
  t.qw = m.transform.rotation.w;
  return t;
}

geometry_msgs::TransformStamped MessageOf(const Transform& t) {
  geometry_msgs::TransformStamped m;
  m.header.stamp = TimeOf(t.stamp);
  m.header.frame_id = t.parent;
  m.child_frame_id = t.child;
  m.transform.translation.x = t.tx;
  m.transform.translation.y = t.ty;
  m.transform.translation.z = t.tz;
  m.transform.rotation.x = t.qx;
  m.transform.rotation.y = t.qy;
  m.transform.rotation.z = t.qz;
  m.transform.rotation.w = t.qw;
  return m;
}

// The serialized bytes of one message, walked before roscpp deserialises them: roscpp sizes a
// vector by the count in the data before it checks the data holds that many elements, so a corrupt
// count in a LaserScan's ranges or a TFMessage's transforms made it allocate gigabytes.
class Walk {
 public:
  Walk(const std::vector<std::uint8_t>& bytes, const std::string& what)
      : bytes_(bytes), what_(what) {}
  void Skip(std::uint64_t n, const char* field) {
    if (n > bytes_.size() - at_) {
      throw std::runtime_error(what_ + ": " + field + " claims " + std::to_string(n) +
                               " bytes where " + std::to_string(bytes_.size() - at_) + " remain");
    }
    at_ += n;
  }
  std::uint32_t U32(const char* field) {
    const std::uint64_t at = at_;
    Skip(4, field);
    std::uint32_t v = 0;
    std::memcpy(&v, bytes_.data() + at, 4);
    return v;
  }
  void String(const char* field) { Skip(U32(field), field); }
  void Header() {
    Skip(12, "header.seq/stamp");
    String("header.frame_id");
  }

 private:
  const std::vector<std::uint8_t>& bytes_;
  std::string what_;
  std::uint64_t at_ = 0;
};

void CheckScan(Walk& w) {
  w.Header();
  w.Skip(7 * 4, "the scan's angles and ranges limits");
  w.Skip(4 * std::uint64_t{w.U32("ranges")}, "ranges");
  w.Skip(4 * std::uint64_t{w.U32("intensities")}, "intensities");
}

void CheckTf(Walk& w) {
  const std::uint32_t n = w.U32("transforms");
  for (std::uint32_t k = 0; k < n; ++k) {
    w.Header();
    w.String("child_frame_id");
    w.Skip(7 * 8, "transform");
  }
}

// The message deserialised after `check` walked its bytes.
template <class T>
boost::shared_ptr<T> Instantiate(const rosbag::MessageInstance& m, void (*check)(Walk&),
                                 size_t index) {
  std::vector<std::uint8_t> bytes(m.size());
  ros::serialization::OStream out(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
  m.write(out);
  if (check != nullptr) {
    Walk walk(bytes, m.getTopic() + " message " + std::to_string(index));
    check(walk);
  }
  auto message = boost::make_shared<T>();
  ros::serialization::IStream in(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
  ros::serialization::deserialize(in, *message);
  return message;
}

std::string Join(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

Messages ReadOpen(rosbag::Bag& bag, const std::string& wanted_scan_topic) {
  Messages out;
  std::map<std::string, Topic> topics;
  {
    rosbag::View all(bag);
    for (const rosbag::ConnectionInfo* c : all.getConnections()) {
      Topic& t = topics[c->topic];
      t.name = c->topic;
      t.type = c->datatype;
    }
    for (auto& [name, topic] : topics) {
      rosbag::View one(bag, rosbag::TopicQuery(name));
      topic.messages = one.size();
    }
  }
  std::vector<std::string> scan_topics, odometry_topics;
  for (const auto& [name, topic] : topics) {
    out.topics.push_back(topic);
    if (topic.type == kLaserScan) scan_topics.push_back(name);
    if (topic.type == kOdometry) odometry_topics.push_back(name);
  }
  if (!wanted_scan_topic.empty()) {
    const auto it = topics.find(wanted_scan_topic);
    if (it == topics.end()) {
      throw std::runtime_error("--scan-topic " + wanted_scan_topic +
                               ": no such topic in the bag (LaserScan topics: " +
                               (scan_topics.empty() ? "none" : Join(scan_topics)) + ")");
    }
    if (it->second.type != kLaserScan) {
      throw std::runtime_error("--scan-topic " + wanted_scan_topic + " carries " + it->second.type +
                               ", not " + kLaserScan);
    }
    out.scan_topic = wanted_scan_topic;
  } else if (scan_topics.empty()) {
    throw std::runtime_error(std::string("no ") + kLaserScan + " topic in the bag (" +
                             std::to_string(topics.size()) + " topics)");
  } else if (scan_topics.size() > 1) {
    throw std::runtime_error("several " + std::string(kLaserScan) + " topics (" +
                             Join(scan_topics) + "); choose one with --scan-topic");
  } else {
    out.scan_topic = scan_topics.front();
  }
  if (odometry_topics.size() == 1) {
    out.odometry_topic = odometry_topics.front();
  } else if (std::find(odometry_topics.begin(), odometry_topics.end(), "/odom") !=
             odometry_topics.end()) {
    out.odometry_topic = "/odom";
  }

  std::vector<std::string> wanted = {out.scan_topic};
  if (!out.odometry_topic.empty()) wanted.push_back(out.odometry_topic);
  for (const char* tf : {"/tf", "/tf_static"}) {
    const auto it = topics.find(tf);
    if (it != topics.end() && it->second.type == kTfMessage) wanted.push_back(tf);
  }
  rosbag::View view(bag, rosbag::TopicQuery(wanted));
  std::map<std::string, size_t> counts;
  for (const rosbag::MessageInstance& m : view) {
    const std::string& topic = m.getTopic();
    const size_t index = ++counts[topic];
    if (topic == out.scan_topic) {
      const auto s = Instantiate<sensor_msgs::LaserScan>(m, &CheckScan, index);
      if (!s) continue;
      Scan scan;
      scan.stamp = StampOf(s->header.stamp);
      scan.frame_id = s->header.frame_id;
      scan.angle_min = s->angle_min;
      scan.angle_max = s->angle_max;
      scan.angle_increment = s->angle_increment;
      scan.time_increment = s->time_increment;
      scan.scan_time = s->scan_time;
      scan.range_min = s->range_min;
      scan.range_max = s->range_max;
      scan.ranges = s->ranges;
      scan.intensities = s->intensities;
      out.scans.push_back(std::move(scan));
    } else if (topic == out.odometry_topic) {
      const auto o = Instantiate<nav_msgs::Odometry>(m, nullptr, index);
      if (!o) continue;
      Transform t;
      t.stamp = StampOf(o->header.stamp);
      t.parent = o->header.frame_id;
      t.child = o->child_frame_id;
      t.tx = o->pose.pose.position.x;
      t.ty = o->pose.pose.position.y;
      t.tz = o->pose.pose.position.z;
      t.qx = o->pose.pose.orientation.x;
      t.qy = o->pose.pose.orientation.y;
      t.qz = o->pose.pose.orientation.z;
      t.qw = o->pose.pose.orientation.w;
      out.odometry.push_back(t);
    } else {
      const auto tf = Instantiate<tf2_msgs::TFMessage>(m, &CheckTf, index);
      if (!tf) continue;
      std::vector<Transform>& into = topic == "/tf" ? out.tf : out.tf_static;
      for (const auto& t : tf->transforms) into.push_back(TransformOf(t));
    }
  }
  return out;
}

}  // namespace

bool Available() { return true; }

Messages Read(const std::string& path, const std::string& scan_topic) {
  // rosbag_storage and cpp_common also print their complaints to stderr through console_bridge;
  // the exception carries the same text, and omnilrf's errors are one line.
  console_bridge::noOutputHandler();
  CheckBagRecords(path);
  try {
    rosbag::Bag bag;
    bag.open(path, rosbag::bagmode::Read);
    return ReadOpen(bag, scan_topic);
  } catch (const rosbag::BagUnindexedException&) {
    throw std::runtime_error(
        "the bag has no index (a recording that was cut off); run `rosbag reindex` on it");
  } catch (const ros::serialization::StreamOverrunException& e) {
    throw std::runtime_error(std::string("a message is cut short: ") + e.what());
  } catch (const ros::Exception& e) {
    throw std::runtime_error(std::string("not a readable ROS1 bag: ") + e.what());
  } catch (const std::bad_alloc&) {
    throw std::runtime_error(
        "a record or message claims more memory than there is (a corrupt length)");
  }
}

void Write(const std::string& path, const Messages& messages, const std::string& compression,
           std::uint32_t chunk_bytes) {
  rosbag::Bag bag;
  bag.open(path, rosbag::bagmode::Write);
  if (compression == "bz2") {
    bag.setCompression(rosbag::compression::BZ2);
  } else if (compression == "lz4") {
    bag.setCompression(rosbag::compression::LZ4);
  } else if (compression != "none") {
    throw std::runtime_error("unknown bag compression '" + compression + "' (none, bz2, lz4)");
  }
  bag.setChunkThreshold(chunk_bytes);
  for (const Scan& s : messages.scans) {
    sensor_msgs::LaserScan m;
    m.header.stamp = TimeOf(s.stamp);
    m.header.frame_id = s.frame_id;
    m.angle_min = s.angle_min;
    m.angle_max = s.angle_max;
    m.angle_increment = s.angle_increment;
    m.time_increment = s.time_increment;
    m.scan_time = s.scan_time;
    m.range_min = s.range_min;
    m.range_max = s.range_max;
    m.ranges = s.ranges;
    m.intensities = s.intensities;
    bag.write(messages.scan_topic, m.header.stamp, m);
  }
  for (const Transform& t : messages.odometry) {
    nav_msgs::Odometry m;
    m.header.stamp = TimeOf(t.stamp);
    m.header.frame_id = t.parent;
    m.child_frame_id = t.child;
    m.pose.pose.position.x = t.tx;
    m.pose.pose.position.y = t.ty;
    m.pose.pose.position.z = t.tz;
    m.pose.pose.orientation.x = t.qx;
    m.pose.pose.orientation.y = t.qy;
    m.pose.pose.orientation.z = t.qz;
    m.pose.pose.orientation.w = t.qw;
    bag.write(messages.odometry_topic, m.header.stamp, m);
  }
  for (const auto* list : {&messages.tf, &messages.tf_static}) {
    for (const Transform& t : *list) {
      tf2_msgs::TFMessage m;
      m.transforms.push_back(MessageOf(t));
      bag.write(list == &messages.tf ? "/tf" : "/tf_static", TimeOf(t.stamp), m);
    }
  }
  bag.close();
}

}  // namespace omnilrf::experiments::io::ros_bag_messages
