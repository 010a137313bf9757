#include "experiments/io/ros_bag.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include "experiments/io/line_reader.h"
#include "experiments/io/ros_bag_messages.h"
#include "models/core/error.h"

namespace omnilrf::experiments::io {
namespace {

namespace msgs = ros_bag_messages;

std::string Frame(const std::string& name) {
  return !name.empty() && name.front() == '/' ? name.substr(1) : name;
}

// The stamp as the decimal sec.nsec reads: the same double as the text conversions' t_sec.
double Seconds(const msgs::Stamp& stamp) {
  char text[32];
  std::snprintf(text, sizeof text, "%u.%09u", stamp.sec, stamp.nsec);
  double t = 0.0;
  ParseDouble(text, &t);
  return t;
}

msgs::Stamp StampOf(double seconds) {
  const double whole = std::floor(seconds);
  auto nsec = static_cast<std::uint32_t>(std::llround((seconds - whole) * 1e9));
  auto sec = static_cast<std::uint32_t>(whole);
  if (nsec >= 1'000'000'000u) {
    ++sec;
    nsec -= 1'000'000'000u;
  }
  return {sec, nsec};
}

core::Pose2 PlanarPose(const msgs::Transform& t) {
  const double yaw =
      std::atan2(2.0 * (t.qw * t.qz + t.qx * t.qy), 1.0 - 2.0 * (t.qy * t.qy + t.qz * t.qz));
  return core::Pose2(t.tx, t.ty, yaw);
}

msgs::Transform TransformOf(const core::Pose2& pose, double time, std::string parent,
                            std::string child) {
  msgs::Transform t;
  t.stamp = StampOf(time);
  t.parent = std::move(parent);
  t.child = std::move(child);
  t.tx = pose.x();
  t.ty = pose.y();
  t.qz = std::sin(pose.theta() / 2);
  t.qw = std::cos(pose.theta() / 2);
  return t;
}

[[noreturn]] void Fail(const std::string& path, const std::string& topic, size_t index,
                       const std::string& problem) {
  throw core::DataError(path, 0, topic + " message " + std::to_string(index) + ": " + problem);
}

void ConvertScans(const std::string& path, const msgs::Messages& m, RosBag* bag) {
  size_t index = 0;
  for (const msgs::Scan& s : m.scans) {
    ++index;
    PeopleScan p;
    p.line = static_cast<int>(index);
    p.frame_id = Frame(s.frame_id);
    p.scan.time = Seconds(s.stamp);
    p.scan.angle_min = s.angle_min;
    p.scan.angle_increment = s.angle_increment;
    p.scan.range_min = s.range_min;
    p.scan.range_max = s.range_max;
    if (!std::isfinite(p.scan.angle_min) || !std::isfinite(p.scan.angle_increment) ||
        !(p.scan.angle_increment > 0.0)) {
      Fail(path, m.scan_topic, index, "angle_min / angle_increment not finite or increment <= 0");
    }
    if (!(p.scan.range_min >= 0.0) || !(p.scan.range_min < p.scan.range_max)) {
      Fail(path, m.scan_topic, index, "range_min must be >= 0 and < range_max");
    }
    if (s.ranges.empty()) Fail(path, m.scan_topic, index, "no ranges");
    p.scan.ranges.assign(s.ranges.begin(), s.ranges.end());
    if (!bag->scans.empty()) {
      const sensors::LaserScan& first = bag->scans.front().scan;
      if (p.scan.size() != first.size() || p.scan.angle_min != first.angle_min ||
          p.scan.angle_increment != first.angle_increment) {
        Fail(path, m.scan_topic, index,
             "beam geometry (" + std::to_string(p.scan.size()) +
                 " beams) differs from the first scan's (" + std::to_string(first.size()) + ")");
      }
      if (p.scan.time < bag->scans.back().scan.time) {
        Fail(path, m.scan_topic, index, "header stamp goes backwards");
      }
    }
    bag->scans.push_back(std::move(p));
  }
  if (bag->scans.empty()) throw core::DataError(path, 0, m.scan_topic + " holds no message");
}

void ConvertOdometry(const msgs::Messages& m, RosBag* bag) {
  const std::vector<msgs::Transform>* samples = nullptr;
  std::vector<msgs::Transform> from_tf;
  if (!m.odometry.empty()) {
    samples = &m.odometry;
    bag->odometry_source = m.odometry_topic + " (nav_msgs/Odometry)";
  } else {
    for (const msgs::Transform& t : m.tf) {
      if (Frame(t.parent) != "odom") continue;
      if (!from_tf.empty() && Frame(t.child) != Frame(from_tf.front().child)) continue;
      from_tf.push_back(t);
    }
    if (from_tf.empty()) return;
    samples = &from_tf;
    bag->odometry_source = "/tf odom -> " + Frame(from_tf.front().child);
  }
  bag->base_frame = Frame(samples->front().child);
  std::vector<CarmenOdometryRecord> records;
  records.reserve(samples->size());
  for (const msgs::Transform& t : *samples) {
    records.push_back({.pose = PlanarPose(t), .timestamp_seconds = Seconds(t.stamp)});
  }
  bag->odometry = OdometryTrack(records);
}

void ConvertMount(const msgs::Messages& m, RosBag* bag) {
  if (bag->base_frame.empty()) return;
  // child → (parent transform, topic): /tf_static first, then the first /tf sample of an edge.
  std::map<std::string, std::pair<msgs::Transform, std::string>> edges;
  for (const auto& [list, topic] : {std::pair{&m.tf_static, "/tf_static"}, {&m.tf, "/tf"}}) {
    for (const msgs::Transform& t : *list) edges.emplace(Frame(t.child), std::pair{t, topic});
  }
  std::string frame = bag->scans.front().frame_id;
  core::Pose2 mount;
  std::string chain = frame;
  std::string topics;
  for (size_t hops = 0; frame != bag->base_frame; ++hops) {
    const auto it = edges.find(frame);
    if (it == edges.end() || hops > edges.size()) return;
    mount = PlanarPose(it->second.first) * mount;
    frame = Frame(it->second.first.parent);
    chain = frame + " -> " + chain;
    if (topics.find(it->second.second) == std::string::npos) {
      topics += (topics.empty() ? "" : "+") + it->second.second;
    }
  }
  bag->laser_mount = mount;
  bag->laser_mount_source = (topics.empty() ? "identity" : topics) + " " + chain;
}

}  // namespace

bool IsRosBagPath(std::string_view path) { return path.ends_with(".bag"); }

RosBag ReadRosBag(const std::string& path, const RosBagReadOptions& options) {
  msgs::Messages m;
  try {
    m = msgs::Read(path, options.scan_topic);
  } catch (const std::runtime_error& e) {
    throw core::DataError(path, 0, e.what());
  }
  RosBag bag;
  bag.path = path;
  for (const msgs::Topic& t : m.topics) bag.topics.push_back({t.name, t.type, t.messages});
  bag.scan_topic = m.scan_topic;
  ConvertScans(path, m, &bag);
  ConvertOdometry(m, &bag);
  ConvertMount(m, &bag);
  return bag;
}

std::string RosBag::Summary() const {
  std::ostringstream out;
  out << path << ": ROS1 bag, " << topics.size() << " topics\n";
  for (const RosBagTopic& t : topics) {
    out << "  " << t.name << "  " << t.type << "  " << t.messages << " messages\n";
  }
  const sensors::LaserScan& first = scans.front().scan;
  out << "uses: scans " << scan_topic << " (" << scans.size() << " scans x " << first.size()
      << " beams, frame " << scans.front().frame_id << ", " << (scans.back().scan.time - first.time)
      << " s)\n";
  out << "uses: odometry " << (odometry_source.empty() ? "none" : odometry_source);
  if (!odometry.empty()) out << " (" << odometry.size() << " poses)";
  out << "\n";
  out << "uses: laser mount ";
  if (laser_mount) {
    out << "(" << laser_mount->x() << ", " << laser_mount->y() << ", " << laser_mount->theta()
        << ") in " << base_frame << " from " << laser_mount_source;
  } else {
    out << "none (identity)";
  }
  return out.str();
}

CarmenLog CarmenLogOf(const RosBag& bag) {
  CarmenLog log;
  log.path = bag.path;
  const core::Pose2 mount = bag.laser_mount.value_or(core::Pose2());
  log.no_return_threshold_meters = std::numeric_limits<double>::infinity();
  for (const PeopleScan& p : bag.scans) {
    CarmenLaserRecord r;
    r.scan = p.scan;
    for (double& range : r.scan.ranges) {
      ++log.total_beams;
      if (!std::isfinite(range) || range < r.scan.range_min || range > r.scan.range_max) {
        range = std::numeric_limits<double>::infinity();
        ++log.no_return_beams;
      }
    }
    const core::Pose2 pose =
        (bag.odometry.empty() ? core::Pose2() : bag.odometry.At(p.scan.time)) * mount;
    r.reported_pose = r.odometry_pose = r.laser_pose = pose;
    r.timestamp_seconds = r.logger_timestamp_seconds = p.scan.time;
    r.line = p.line;
    log.scans.push_back(std::move(r));
  }
  log.odometry_track = bag.odometry;
  log.odometry_from_odom_lines = !bag.odometry.empty();
  log.warnings.push_back("ROS bag: scan poses are odometry (" +
                         (bag.odometry_source.empty() ? std::string("none") : bag.odometry_source) +
                         "), not a reference truth");
  return log;
}

CarmenLog ReadLaserLog(const std::string& path, const CarmenReadOptions& options,
                       const std::string& scan_topic) {
  if (IsRosBagPath(path)) return CarmenLogOf(ReadRosBag(path, {.scan_topic = scan_topic}));
  return ReadCarmenLog(path, options);
}

void WriteRosBag(const std::string& path, const RosBagWriteInput& input) {
  msgs::Messages m;
  m.scan_topic = input.scan_topic;
  for (const PeopleScan& p : input.scans) {
    msgs::Scan s;
    s.stamp = StampOf(p.scan.time);
    s.frame_id = p.frame_id;
    s.angle_min = static_cast<float>(p.scan.angle_min);
    s.angle_increment = static_cast<float>(p.scan.angle_increment);
    s.angle_max = static_cast<float>(p.scan.angle_min + p.scan.angle_increment *
                                                            static_cast<double>(p.scan.size() - 1));
    s.range_min = static_cast<float>(p.scan.range_min);
    s.range_max = static_cast<float>(p.scan.range_max);
    for (double r : p.scan.ranges) s.ranges.push_back(static_cast<float>(r));
    m.scans.push_back(std::move(s));
  }
  for (const auto& [time, pose] : input.odometry) {
    (input.odometry_as_tf ? m.tf : m.odometry)
        .push_back(TransformOf(pose, time, "odom", "base_link"));
  }
  if (!input.odometry.empty() && !input.odometry_as_tf) m.odometry_topic = "/odom";
  if (input.laser_mount && !input.scans.empty()) {
    m.tf_static.push_back(TransformOf(*input.laser_mount, input.scans.front().scan.time,
                                      "base_link", input.scans.front().frame_id));
  }
  try {
    msgs::Write(path, m, input.compression, static_cast<std::uint32_t>(input.chunk_bytes));
  } catch (const std::exception& e) {
    throw core::DataError(path, 0, e.what());
  }
}

}  // namespace omnilrf::experiments::io
