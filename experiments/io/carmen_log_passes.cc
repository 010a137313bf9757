#include "experiments/io/carmen_log_passes.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <utility>

#include "models/core/error.h"

namespace omnilrf::experiments::io::carmen {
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

bool SamePose(const core::Pose2& a, const core::Pose2& b) {
  return a.x() == b.x() && a.y() == b.y() && a.theta() == b.theta();
}

}  // namespace

std::string FormatNumber(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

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

bool IsOdometryAnchor(const CarmenOdometryRecord& odometry, const CarmenLaserRecord* previous_laser,
                      double max_time_lag_seconds) {
  if (previous_laser == nullptr) return false;
  // Anchors are stamped 0, or (intel) with a corrupt clock far behind the scan's.
  const bool corrupt_time =
      odometry.timestamp_seconds == 0.0 ||
      odometry.timestamp_seconds < previous_laser->timestamp_seconds - max_time_lag_seconds;
  return corrupt_time && SamePose(odometry.pose, previous_laser->reported_pose);
}

LineIndex ParseLines(LineReader& reader, double odometry_max_time_lag_seconds, CarmenLog* log) {
  LineIndex index;
  std::vector<std::string_view> fields;
  fields.reserve(512);
  std::string_view line;
  const CarmenLaserRecord* last_laser = nullptr;  // set while the previous message was a laser
  while (reader.Next(&line)) {
    SplitFields(line, &fields);
    if (fields.empty()) {
      ++log->blank_lines;
      continue;
    }
    const std::string_view type = fields[0];
    const CarmenLaserRecord* previous_laser = last_laser;
    last_laser = nullptr;
    if (type.front() == '#') {
      ++log->comment_lines;
    } else if (type == "FLASER") {
      last_laser = &log->scans.emplace_back(ParseFlaser(reader, fields));
      index.odometry_before_scan.push_back(log->odometry.size());
    } else if (type == "ROBOTLASER1") {
      last_laser = &log->scans.emplace_back(ParseRobotLaser1(reader, fields));
      index.odometry_before_scan.push_back(log->odometry.size());
      index.has_robot_laser = true;
    } else if (type == "ODOM") {
      CarmenOdometryRecord record = ParseOdom(reader, fields);
      if (IsOdometryAnchor(record, previous_laser, odometry_max_time_lag_seconds)) {
        ++log->odometry_anchor_lines_dropped;
        index.anchors.push_back({log->odometry.size(), record.pose});
      } else {
        log->odometry.push_back(record);
      }
    } else if (type == "PARAM" && fields.size() >= 3) {
      log->params[std::string(fields[1])] = std::string(fields[2]);
    } else {
      ++log->skipped_messages[std::string(type)];
    }
  }
  log->lines = static_cast<size_t>(reader.line_number());
  return index;
}

bool KeepsLaserMessage(CarmenLaserMessages messages, bool has_robot_laser, CarmenLaserKind kind) {
  switch (messages) {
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
}

void KeepLaserMessages(CarmenLaserMessages messages, LineIndex* index, CarmenLog* log) {
  if (messages == CarmenLaserMessages::kBoth) return;
  std::vector<CarmenLaserRecord> kept;
  std::vector<size_t> kept_odometry_before;
  kept.reserve(log->scans.size());
  for (size_t k = 0; k < log->scans.size(); ++k) {
    CarmenLaserRecord& record = log->scans[k];
    if (KeepsLaserMessage(messages, index->has_robot_laser, record.kind)) {
      kept.push_back(std::move(record));
      kept_odometry_before.push_back(index->odometry_before_scan[k]);
    } else {
      ++log->skipped_messages[record.kind == CarmenLaserKind::kFlaser ? "FLASER" : "ROBOTLASER1"];
    }
  }
  log->scans = std::move(kept);
  index->odometry_before_scan = std::move(kept_odometry_before);
}

void ReadDeclaredMaxRange(CarmenLog* log) {
  const auto it = log->params.find("robot_front_laser_max");
  if (it == log->params.end()) return;
  double value = 0.0;
  if (ParseDouble(it->second, &value) && std::isfinite(value) && value > 0.0) {
    log->declared_max_range_meters = value;
  } else {
    log->warnings.push_back("PARAM robot_front_laser_max = '" + it->second +
                            "' is not a positive number; ignored");
  }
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

NoReturnThreshold NoReturnThresholdFor(const CarmenReadOptions& options, const CarmenLog& log,
                                       const CarmenLaserRecord& record) {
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
}

void ApplyNoReturnThreshold(const CarmenReadOptions& options, CarmenLog* log) {
  log->detected_no_return_code_meters =
      DetectNoReturnCode(log->scans, options.min_no_return_repeats);
  const NoReturnThreshold common = NoReturnThresholdFor(options, *log, CarmenLaserRecord{});
  log->no_return_threshold_meters = common.meters;
  log->no_return_source = common.source;
  for (CarmenLaserRecord& record : log->scans) {
    const NoReturnThreshold own = NoReturnThresholdFor(options, *log, record);
    if (log->no_return_source == NoReturnSource::kNone) {
      log->no_return_threshold_meters = own.meters;  // only ROBOTLASER1 fields declare one
      log->no_return_source = own.source;
    }
    sensors::LaserScan& scan = record.scan;
    scan.time = record.timestamp_seconds;
    scan.range_min = options.min_range_meters;
    scan.range_max = std::isinf(own.meters) ? kInfinity : std::nextafter(own.meters, 0.0);
    for (double& r : scan.ranges) {
      if (r >= own.meters) {
        r = kInfinity;
        ++log->no_return_beams;
      } else if (std::isinf(r)) {
        ++log->no_return_beams;
      }
    }
    log->total_beams += scan.ranges.size();
  }
}

bool RechainOdometry(const std::vector<std::pair<size_t, core::Pose2>>& anchors,
                     std::vector<CarmenOdometryRecord>* odometry) {
  if (anchors.empty()) return false;
  size_t next_anchor = 0;
  core::Pose2 written_before;  // the pose as written of the previous line (or anchor)
  core::Pose2 chained_before;
  for (size_t i = 0; i < odometry->size(); ++i) {
    const core::Pose2 written = (*odometry)[i].pose;
    while (next_anchor < anchors.size() && anchors[next_anchor].first == i) {
      written_before = anchors[next_anchor++].second;
    }
    if (i > 0) (*odometry)[i].pose = chained_before * core::Pose2::Between(written_before, written);
    written_before = written;
    chained_before = (*odometry)[i].pose;
  }
  return true;
}

bool UsesOdomLines(OdometrySource source, const CarmenLog& log) {
  switch (source) {
    case OdometrySource::kOdomLines:
      return true;
    case OdometrySource::kRecordFields:
      return false;
    case OdometrySource::kAuto:
      return !log.scans.empty() && !log.odometry_track.empty() &&
             std::all_of(log.scans.begin(), log.scans.end(), [](const auto& record) {
               return SamePose(record.odometry_pose, record.reported_pose);
             });
  }
  return false;
}

void ChooseOdometrySource(OdometrySource source, const std::vector<size_t>& odometry_before_scan,
                          CarmenLog* log) {
  if (!UsesOdomLines(source, *log)) return;
  if (log->odometry_track.empty() && !log->scans.empty()) {
    throw core::DataError(log->path, 0, "odometry from ODOM lines requested, but the log has none");
  }
  for (size_t k = 0; k < log->scans.size(); ++k) {
    CarmenLaserRecord& record = log->scans[k];
    const size_t before = odometry_before_scan[k];
    // A re-chained log's ODOM clock stalls and jumps (intel: seven lines of one 30° turn share
    // a timestamp), while its file order is the order of the motion, each scan following the
    // ODOM line of its own time: take that line's pose rather than interpolating by time.
    record.odometry_pose = log->odometry_rechained && before > 0
                               ? log->odometry[before - 1].pose
                               : log->odometry_track.At(record.timestamp_seconds);
  }
  log->odometry_from_odom_lines = true;
}

void AddOdometryWarnings(OdometrySource source, CarmenLog* log) {
  if (log->odometry_anchor_lines_dropped > 0) {
    log->warnings.push_back(std::to_string(log->odometry_anchor_lines_dropped) +
                            " ODOM anchor lines (timestamp 0, the previous scan's pose) dropped; "
                            "ODOM re-chained into continuous raw odometry");
  }
  if (log->odometry_bad_time_dropped > 0) {
    log->warnings.push_back(
        std::to_string(log->odometry_bad_time_dropped) +
        " ODOM records with a corrupt timestamp left out of the odometry track");
  }
  if (log->odometry_from_odom_lines && source == OdometrySource::kAuto) {
    log->warnings.push_back(
        "laser odometry fields equal the reported poses; odometry taken from the ODOM lines");
  }
}

void CheckTimeOrder(CarmenLog* log) {
  const std::vector<CarmenLaserRecord>& scans = log->scans;
  for (size_t i = 1; i < scans.size(); ++i) {
    if (scans[i].timestamp_seconds < scans[i - 1].timestamp_seconds) {
      ++log->scan_time_backwards;
      if (log->scan_time_backwards <= 3) {
        log->warnings.push_back(
            log->path + ":" + std::to_string(scans[i].line) +
            ": scan timestamp goes backwards by " +
            FormatNumber(scans[i - 1].timestamp_seconds - scans[i].timestamp_seconds) + " s");
      }
    }
  }
  for (size_t i = 1; i < log->odometry.size(); ++i) {
    if (log->odometry[i].timestamp_seconds < log->odometry[i - 1].timestamp_seconds) {
      ++log->odometry_time_backwards;
    }
  }
  if (log->scan_time_backwards > 3) {
    log->warnings.push_back(std::to_string(log->scan_time_backwards) +
                            " scan timestamps go backwards in all");
  }
  if (log->odometry_time_backwards > 0) {
    log->warnings.push_back(std::to_string(log->odometry_time_backwards) +
                            " ODOM timestamps go backwards");
  }
}

}  // namespace omnilrf::experiments::io::carmen
