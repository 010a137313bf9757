#include "experiments/io/carmen_log.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string_view>
#include <utility>

#include "experiments/io/line_reader.h"
#include "models/core/angles.h"
#include "models/core/error.h"

namespace omnilrf::experiments::io {
namespace {

constexpr long long kMaxBeamCount = 100000;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Field layouts, for error messages.
constexpr const char* kFlaserLayout =
    "FLASER n r1..rn x y theta odom_x odom_y odom_theta timestamp host logger_timestamp";
constexpr const char* kOdomLayout = "ODOM x y theta tv rv accel timestamp host logger_timestamp";
constexpr const char* kRobotLaserLayout =
    "ROBOTLASER1 laser_type start_angle field_of_view angular_resolution maximum_range accuracy "
    "remission_mode n r1..rn m rem1..remm laser_x laser_y laser_theta robot_x robot_y robot_theta "
    "tv rv forward_safety_dist side_safety_dist turn_axis timestamp host logger_timestamp";

std::string Quote(std::string_view text) {
  constexpr size_t kMaxShown = 40;
  std::string shown(text.substr(0, kMaxShown));
  if (text.size() > kMaxShown) shown += "...";
  return "'" + shown + "'";
}

// Parses one line's fields; every failure names the message, the field and its 1-based position.
class FieldParser {
 public:
  FieldParser(const LineReader& reader, const std::vector<std::string_view>& fields)
      : reader_(reader), fields_(fields) {}

  void ExpectCount(size_t expected, const char* layout) const {
    if (fields_.size() == expected) return;
    reader_.Fail(std::string(fields_[0]) + ": expected " + std::to_string(expected) + " fields (" +
                 layout + "), found " + std::to_string(fields_.size()));
  }

  void ExpectAtLeast(size_t expected, const char* layout) const {
    if (fields_.size() >= expected) return;
    reader_.Fail(std::string(fields_[0]) + ": expected at least " + std::to_string(expected) +
                 " fields (" + layout + "), found " + std::to_string(fields_.size()));
  }

  // A finite number.
  double Number(size_t index, const char* name) const {
    const double value = Parse(index, name);
    if (!std::isfinite(value)) Bad(index, name, "is not a finite number");
    return value;
  }

  // A range reading: finite and >= 0, or +inf (no return).
  double Range(size_t index, size_t beam) const {
    const std::string name = "range " + std::to_string(beam + 1);
    const double value = Parse(index, name.c_str());
    if (std::isnan(value) || value < 0.0) {
      Bad(index, name.c_str(), value < 0.0 ? "is negative" : "is NaN");
    }
    return value;
  }

  // A beam count in [1, kMaxBeamCount], checked before anything is allocated.
  size_t BeamCount(size_t index, const char* name) const {
    long long count = 0;
    if (!ParseInt64(fields_[index], &count)) Bad(index, name, "is not an integer");
    if (count < 1 || count > kMaxBeamCount) {
      Bad(index, name, "is out of range [1, " + std::to_string(kMaxBeamCount) + "]");
    }
    return static_cast<size_t>(count);
  }

  // A count that may be 0 (ROBOTLASER1 num_remissions).
  size_t Count(size_t index, const char* name) const {
    long long count = 0;
    if (!ParseInt64(fields_[index], &count)) Bad(index, name, "is not an integer");
    if (count < 0 || count > kMaxBeamCount) {
      Bad(index, name, "is out of range [0, " + std::to_string(kMaxBeamCount) + "]");
    }
    return static_cast<size_t>(count);
  }

  core::Pose2 Pose(size_t index, const char* x, const char* y, const char* theta) const {
    return core::Pose2(Number(index, x), Number(index + 1, y), Number(index + 2, theta));
  }

 private:
  double Parse(size_t index, const char* name) const {
    double value = 0.0;
    if (!ParseDouble(fields_[index], &value)) Bad(index, name, "is not a number");
    return value;
  }

  [[noreturn]] void Bad(size_t index, const char* name, const std::string& problem) const {
    reader_.Fail(std::string(fields_[0]) + " field " + std::to_string(index + 1) + " (" + name +
                 ") = " + Quote(fields_[index]) + " " + problem);
  }

  const LineReader& reader_;
  const std::vector<std::string_view>& fields_;
};

CarmenLaserRecord ParseFlaser(const LineReader& reader, const std::vector<std::string_view>& f) {
  const FieldParser parse(reader, f);
  parse.ExpectAtLeast(2, kFlaserLayout);
  const size_t n = parse.BeamCount(1, "n");
  parse.ExpectCount(n + 11, kFlaserLayout);
  CarmenLaserRecord record;
  record.kind = CarmenLaserKind::kFlaser;
  record.line = reader.line_number();
  record.scan.ranges.resize(n);
  for (size_t i = 0; i < n; ++i) record.scan.ranges[i] = parse.Range(2 + i, i);
  const size_t p = 2 + n;
  record.reported_pose = parse.Pose(p, "x", "y", "theta");
  record.laser_pose = record.reported_pose;
  record.odometry_pose = parse.Pose(p + 3, "odom_x", "odom_y", "odom_theta");
  record.timestamp_seconds = parse.Number(p + 6, "timestamp");
  record.logger_timestamp_seconds = parse.Number(p + 8, "logger_timestamp");
  SetFlaserGeometry(n, &record.scan);
  return record;
}

CarmenLaserRecord ParseRobotLaser1(const LineReader& reader,
                                   const std::vector<std::string_view>& f) {
  const FieldParser parse(reader, f);
  parse.ExpectAtLeast(10, kRobotLaserLayout);
  const size_t n = parse.BeamCount(8, "num_readings");
  parse.ExpectAtLeast(n + 10, kRobotLaserLayout);
  const size_t m = parse.Count(9 + n, "num_remissions");
  parse.ExpectCount(n + m + 24, kRobotLaserLayout);
  CarmenLaserRecord record;
  record.kind = CarmenLaserKind::kRobotLaser1;
  record.line = reader.line_number();
  const double start_angle = parse.Number(2, "start_angle");
  const double field_of_view = parse.Number(3, "field_of_view");
  const double resolution = parse.Number(4, "angular_resolution");
  const double maximum_range = parse.Number(5, "maximum_range");
  record.scan.ranges.resize(n);
  for (size_t i = 0; i < n; ++i) record.scan.ranges[i] = parse.Range(9 + i, i);
  for (size_t i = 0; i < m; ++i) parse.Number(10 + n + i, "remission");
  const size_t p = 10 + n + m;
  record.laser_pose = parse.Pose(p, "laser_x", "laser_y", "laser_theta");
  record.reported_pose = parse.Pose(p + 3, "robot_x", "robot_y", "robot_theta");
  record.odometry_pose = record.reported_pose;
  for (size_t i = 6; i < 11; ++i) parse.Number(p + i, "velocity or safety field");
  record.timestamp_seconds = parse.Number(p + 11, "timestamp");
  record.logger_timestamp_seconds = parse.Number(p + 13, "logger_timestamp");
  record.scan.angle_min = start_angle;
  // Some writers leave the resolution at 0; the field of view then fixes it (both ends
  // included, as CARMEN's own laser module computes it).
  record.scan.angle_increment =
      resolution > 0.0 ? resolution : (n > 1 ? field_of_view / static_cast<double>(n - 1) : 0.0);
  if (maximum_range > 0.0) record.declared_max_range_meters = maximum_range;
  return record;
}

CarmenOdometryRecord ParseOdom(const LineReader& reader, const std::vector<std::string_view>& f) {
  const FieldParser parse(reader, f);
  parse.ExpectCount(10, kOdomLayout);
  CarmenOdometryRecord record;
  record.line = reader.line_number();
  record.pose = parse.Pose(1, "x", "y", "theta");
  record.translational_velocity_meters_per_second = parse.Number(4, "tv");
  record.rotational_velocity_radians_per_second = parse.Number(5, "rv");
  record.acceleration_meters_per_second2 = parse.Number(6, "accel");
  record.timestamp_seconds = parse.Number(7, "timestamp");
  record.logger_timestamp_seconds = parse.Number(9, "logger_timestamp");
  return record;
}

// The largest finite range over all scans, if it is repeated often enough to be a code.
std::optional<double> DetectNoReturnCode(const std::vector<CarmenLaserRecord>& scans,
                                         int min_repeats) {
  double largest = -kInfinity;
  size_t repeats = 0;
  for (const CarmenLaserRecord& record : scans) {
    for (const double r : record.scan.ranges) {
      if (!std::isfinite(r) || r < largest) continue;
      if (r > largest) {
        largest = r;
        repeats = 0;
      }
      ++repeats;
    }
  }
  if (repeats == 0 || repeats < static_cast<size_t>(min_repeats)) return std::nullopt;
  return largest;
}

bool SamePose(const core::Pose2& a, const core::Pose2& b) {
  return a.x() == b.x() && a.y() == b.y() && a.theta() == b.theta();
}

std::string FormatNumber(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

}  // namespace

const char* ToString(NoReturnSource source) {
  switch (source) {
    case NoReturnSource::kNone:
      return "none";
    case NoReturnSource::kOption:
      return "option";
    case NoReturnSource::kDetected:
      return "detected";
    case NoReturnSource::kRobotLaser1Field:
      return "ROBOTLASER1 maximum_range";
    case NoReturnSource::kParam:
      return "PARAM robot_front_laser_max";
  }
  return "unknown";
}

void CarmenReadOptions::Validate() const {
  if (max_range_meters && !(*max_range_meters > 0.0 && std::isfinite(*max_range_meters))) {
    throw core::InvalidOptions("CarmenReadOptions::max_range_meters = " +
                               FormatNumber(*max_range_meters) + "; must be finite and > 0");
  }
  if (!(min_range_meters >= 0.0 && std::isfinite(min_range_meters))) {
    throw core::InvalidOptions("CarmenReadOptions::min_range_meters = " +
                               FormatNumber(min_range_meters) + "; must be finite and >= 0");
  }
  if (!(odometry_max_time_lag_seconds >= 0.0)) {
    throw core::InvalidOptions("CarmenReadOptions::odometry_max_time_lag_seconds = " +
                               FormatNumber(odometry_max_time_lag_seconds) + "; must be >= 0");
  }
  if (min_no_return_repeats < 1) {
    throw core::InvalidOptions("CarmenReadOptions::min_no_return_repeats = " +
                               std::to_string(min_no_return_repeats) + "; must be >= 1");
  }
}

void SetFlaserGeometry(size_t beam_count, sensors::LaserScan* scan) {
  scan->angle_min = -core::kPi / 2.0;
  switch (beam_count) {
    case 180:
    case 181:
      scan->angle_increment = core::DegreesToRadians(1.0);
      return;
    case 360:
    case 361:
      scan->angle_increment = core::DegreesToRadians(0.5);
      return;
    case 0:
    case 1:
      scan->angle_min = 0.0;
      scan->angle_increment = 0.0;
      return;
    default:
      scan->angle_increment = core::kPi / static_cast<double>(beam_count - 1);
  }
}

std::string CarmenLog::Summary() const {
  std::ostringstream out;
  out << path << ": " << scans.size() << " scans";
  if (!scans.empty()) {
    const size_t first = scans.front().scan.size();
    const bool uniform = std::all_of(scans.begin(), scans.end(), [first](const auto& record) {
      return record.scan.size() == first;
    });
    out << " × " << first << (uniform ? "" : "(varying)") << " beams";
  }
  out << ", " << odometry.size() << " odometry; no-return ";
  if (no_return_source == NoReturnSource::kNone) {
    out << "none";
  } else {
    out << "threshold " << no_return_threshold_meters << " m (" << ToString(no_return_source)
        << "), " << no_return_beams << " of " << total_beams << " beams";
  }
  if (detected_no_return_code_meters && no_return_source != NoReturnSource::kDetected) {
    out << "; detected code " << *detected_no_return_code_meters << " m";
  }
  if (!warnings.empty()) out << "; " << warnings.size() << " warning(s)";
  return out.str();
}

OdometryTrack::OdometryTrack(std::span<const CarmenOdometryRecord> records,
                             double max_time_lag_seconds) {
  std::vector<const CarmenOdometryRecord*> kept;
  kept.reserve(records.size());
  double latest = -kInfinity;
  for (const CarmenOdometryRecord& record : records) {
    if (record.timestamp_seconds < latest - max_time_lag_seconds) {
      ++dropped_;
      continue;
    }
    latest = std::max(latest, record.timestamp_seconds);
    kept.push_back(&record);
  }
  std::stable_sort(kept.begin(), kept.end(), [](const auto* a, const auto* b) {
    return a->timestamp_seconds < b->timestamp_seconds;
  });
  times_.reserve(kept.size());
  poses_.reserve(kept.size());
  for (const CarmenOdometryRecord* record : kept) {
    times_.push_back(record->timestamp_seconds);
    poses_.push_back(record->pose);
  }
}

bool OdometryTrack::Covers(double time_seconds) const {
  return !times_.empty() && time_seconds >= times_.front() && time_seconds <= times_.back();
}

core::Pose2 OdometryTrack::At(double time_seconds) const {
  if (times_.empty()) return core::Pose2();
  if (time_seconds <= times_.front()) return poses_.front();
  if (time_seconds > times_.back()) return poses_.back();
  // First record at or after the time, and the one before it.
  const size_t after = static_cast<size_t>(
      std::lower_bound(times_.begin(), times_.end(), time_seconds) - times_.begin());
  if (times_[after] == time_seconds) return poses_[after];
  const size_t before = after - 1;
  const double span = times_[after] - times_[before];
  const double f = span > 0.0 ? (time_seconds - times_[before]) / span : 1.0;
  const core::Pose2& a = poses_[before];
  const core::Pose2& b = poses_[after];
  return core::Pose2(a.x() + f * (b.x() - a.x()), a.y() + f * (b.y() - a.y()),
                     a.theta() + f * core::AngleDifference(b.theta(), a.theta()));
}

CarmenLog ReadCarmenLog(const std::string& path, const CarmenReadOptions& options) {
  options.Validate();
  LineReader reader(path);
  return ReadCarmenLog(reader, options);
}

CarmenLog ReadCarmenLog(LineReader& reader, const CarmenReadOptions& options) {
  options.Validate();
  CarmenLog log;
  log.path = reader.path();
  const std::string& path = log.path;
  std::vector<std::string_view> fields;
  fields.reserve(512);
  std::string_view line;
  const CarmenLaserRecord* last_laser = nullptr;  // set while the previous message was a laser
  // ODOM anchor lines: (index in log.odometry of the next ODOM record, anchor pose).
  std::vector<std::pair<size_t, core::Pose2>> anchors;
  // Per scan, how many ODOM records came before it in the file.
  std::vector<size_t> odometry_before_scan;
  bool has_robot_laser = false;
  while (reader.Next(&line)) {
    SplitFields(line, &fields);
    if (fields.empty()) {
      ++log.blank_lines;
      continue;
    }
    const std::string_view type = fields[0];
    const CarmenLaserRecord* previous_laser = last_laser;
    const double previous_laser_time =
        previous_laser != nullptr ? previous_laser->timestamp_seconds : 0.0;
    last_laser = nullptr;
    if (type.front() == '#') {
      ++log.comment_lines;
    } else if (type == "FLASER") {
      last_laser = &log.scans.emplace_back(ParseFlaser(reader, fields));
      odometry_before_scan.push_back(log.odometry.size());
    } else if (type == "ROBOTLASER1") {
      last_laser = &log.scans.emplace_back(ParseRobotLaser1(reader, fields));
      odometry_before_scan.push_back(log.odometry.size());
      has_robot_laser = true;
    } else if (type == "ODOM") {
      CarmenOdometryRecord record = ParseOdom(reader, fields);
      // Anchors are stamped 0, or (intel) with a corrupt clock far behind the scan's.
      const bool corrupt_time =
          record.timestamp_seconds == 0.0 ||
          record.timestamp_seconds < previous_laser_time - options.odometry_max_time_lag_seconds;
      if (previous_laser != nullptr && corrupt_time &&
          SamePose(record.pose, previous_laser->reported_pose)) {
        ++log.odometry_anchor_lines_dropped;
        anchors.push_back({log.odometry.size(), record.pose});
      } else {
        log.odometry.push_back(record);
      }
    } else if (type == "PARAM" && fields.size() >= 3) {
      log.params[std::string(fields[1])] = std::string(fields[2]);
    } else {
      ++log.skipped_messages[std::string(type)];
    }
  }
  log.lines = static_cast<size_t>(reader.line_number());

  // Keep the laser messages asked for.
  auto keep = [&](CarmenLaserKind kind) {
    switch (options.laser_messages) {
      case CarmenLaserMessages::kPreferRobotLaser1:
        return has_robot_laser ? kind == CarmenLaserKind::kRobotLaser1 : true;
      case CarmenLaserMessages::kFlaserOnly:
        return kind == CarmenLaserKind::kFlaser;
      case CarmenLaserMessages::kRobotLaser1Only:
        return kind == CarmenLaserKind::kRobotLaser1;
      case CarmenLaserMessages::kBoth:
        return true;
    }
    return true;
  };
  if (options.laser_messages != CarmenLaserMessages::kBoth) {
    std::vector<CarmenLaserRecord> kept;
    std::vector<size_t> kept_odometry_before;
    kept.reserve(log.scans.size());
    for (size_t k = 0; k < log.scans.size(); ++k) {
      CarmenLaserRecord& record = log.scans[k];
      if (keep(record.kind)) {
        kept.push_back(std::move(record));
        kept_odometry_before.push_back(odometry_before_scan[k]);
      } else {
        ++log.skipped_messages[record.kind == CarmenLaserKind::kFlaser ? "FLASER" : "ROBOTLASER1"];
      }
    }
    log.scans = std::move(kept);
    odometry_before_scan = std::move(kept_odometry_before);
  }

  // Declared maximum from PARAM.
  if (const auto it = log.params.find("robot_front_laser_max"); it != log.params.end()) {
    double value = 0.0;
    if (ParseDouble(it->second, &value) && std::isfinite(value) && value > 0.0) {
      log.declared_max_range_meters = value;
    } else {
      log.warnings.push_back("PARAM robot_front_laser_max = '" + it->second +
                             "' is not a positive number; ignored");
    }
  }

  // No-return threshold and beam limits.
  log.detected_no_return_code_meters = DetectNoReturnCode(log.scans, options.min_no_return_repeats);
  auto threshold_for = [&](const CarmenLaserRecord& record) -> std::pair<double, NoReturnSource> {
    if (options.max_range_meters) return {*options.max_range_meters, NoReturnSource::kOption};
    if (log.detected_no_return_code_meters) {
      return {*log.detected_no_return_code_meters, NoReturnSource::kDetected};
    }
    if (record.declared_max_range_meters) {
      return {*record.declared_max_range_meters, NoReturnSource::kRobotLaser1Field};
    }
    if (log.declared_max_range_meters) {
      return {*log.declared_max_range_meters, NoReturnSource::kParam};
    }
    return {kInfinity, NoReturnSource::kNone};
  };
  {
    const auto [threshold, source] = threshold_for(CarmenLaserRecord{});
    log.no_return_threshold_meters = threshold;
    log.no_return_source = source;
  }
  for (CarmenLaserRecord& record : log.scans) {
    const auto [threshold, source] = threshold_for(record);
    if (log.no_return_source == NoReturnSource::kNone) {
      log.no_return_threshold_meters = threshold;  // only ROBOTLASER1 fields declare one
      log.no_return_source = source;
    }
    sensors::LaserScan& scan = record.scan;
    scan.time = record.timestamp_seconds;
    scan.range_min = options.min_range_meters;
    scan.range_max = std::isinf(threshold) ? kInfinity : std::nextafter(threshold, 0.0);
    for (double& r : scan.ranges) {
      if (r >= threshold) {
        r = kInfinity;
        ++log.no_return_beams;
      } else if (std::isinf(r)) {
        ++log.no_return_beams;
      }
    }
    log.total_beams += scan.ranges.size();
  }

  // Odometry: re-chain across anchors, so that each ODOM pose is the previous one moved by the
  // motion between the two lines as written, with the anchor standing in for the line before.
  if (!anchors.empty()) {
    size_t next_anchor = 0;
    core::Pose2 written_before;  // the pose as written of the previous line (or anchor)
    core::Pose2 chained_before;
    for (size_t i = 0; i < log.odometry.size(); ++i) {
      const core::Pose2 written = log.odometry[i].pose;
      while (next_anchor < anchors.size() && anchors[next_anchor].first == i) {
        written_before = anchors[next_anchor++].second;
      }
      if (i > 0) {
        log.odometry[i].pose = chained_before * core::Pose2::Between(written_before, written);
      }
      written_before = written;
      chained_before = log.odometry[i].pose;
    }
    log.odometry_rechained = true;
  }
  log.odometry_track = OdometryTrack(log.odometry, options.odometry_max_time_lag_seconds);
  log.odometry_bad_time_dropped = log.odometry_track.dropped();
  bool use_odom_lines = options.odometry_source == OdometrySource::kOdomLines;
  if (options.odometry_source == OdometrySource::kAuto) {
    use_odom_lines = !log.scans.empty() && !log.odometry_track.empty() &&
                     std::all_of(log.scans.begin(), log.scans.end(), [](const auto& record) {
                       return SamePose(record.odometry_pose, record.reported_pose);
                     });
  }
  if (use_odom_lines) {
    if (log.odometry_track.empty() && !log.scans.empty()) {
      throw core::DataError(path, 0, "odometry from ODOM lines requested, but the log has none");
    }
    for (size_t k = 0; k < log.scans.size(); ++k) {
      CarmenLaserRecord& record = log.scans[k];
      const size_t before = odometry_before_scan[k];
      // A re-chained log's ODOM clock stalls and jumps (intel: seven lines of one 30° turn share
      // a timestamp), while its file order is the order of the motion, each scan following the
      // ODOM line of its own time: take that line's pose rather than interpolating by time.
      record.odometry_pose = log.odometry_rechained && before > 0
                                 ? log.odometry[before - 1].pose
                                 : log.odometry_track.At(record.timestamp_seconds);
    }
    log.odometry_from_odom_lines = true;
  }
  if (log.odometry_anchor_lines_dropped > 0) {
    log.warnings.push_back(std::to_string(log.odometry_anchor_lines_dropped) +
                           " ODOM anchor lines (timestamp 0, the previous scan's pose) dropped; "
                           "ODOM re-chained into continuous raw odometry");
  }
  if (log.odometry_bad_time_dropped > 0) {
    log.warnings.push_back(std::to_string(log.odometry_bad_time_dropped) +
                           " ODOM records with a corrupt timestamp left out of the odometry track");
  }
  if (log.odometry_from_odom_lines && options.odometry_source == OdometrySource::kAuto) {
    log.warnings.push_back(
        "laser odometry fields equal the reported poses; odometry taken from the ODOM lines");
  }

  // Time order.
  for (size_t i = 1; i < log.scans.size(); ++i) {
    if (log.scans[i].timestamp_seconds < log.scans[i - 1].timestamp_seconds) {
      ++log.scan_time_backwards;
      if (log.scan_time_backwards <= 3) {
        log.warnings.push_back(
            path + ":" + std::to_string(log.scans[i].line) + ": scan timestamp goes backwards by " +
            FormatNumber(log.scans[i - 1].timestamp_seconds - log.scans[i].timestamp_seconds) +
            " s");
      }
    }
  }
  for (size_t i = 1; i < log.odometry.size(); ++i) {
    if (log.odometry[i].timestamp_seconds < log.odometry[i - 1].timestamp_seconds) {
      ++log.odometry_time_backwards;
    }
  }
  if (log.scan_time_backwards > 3) {
    log.warnings.push_back(std::to_string(log.scan_time_backwards) +
                           " scan timestamps go backwards in all");
  }
  if (log.odometry_time_backwards > 0) {
    log.warnings.push_back(std::to_string(log.odometry_time_backwards) +
                           " ODOM timestamps go backwards");
  }
  return log;
}

}  // namespace omnilrf::experiments::io
