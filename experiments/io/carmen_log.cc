#include "experiments/io/carmen_log.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string_view>
#include <utility>

#include "experiments/io/carmen_log_passes.h"
#include "experiments/io/line_reader.h"
#include "models/core/angles.h"
#include "models/core/error.h"

namespace omnilrf::experiments::io {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

using carmen::FormatNumber;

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
  carmen::LineIndex index = carmen::ParseLines(reader, options.odometry_max_time_lag_seconds, &log);
  carmen::KeepLaserMessages(options.laser_messages, &index, &log);
  carmen::ReadDeclaredMaxRange(&log);
  carmen::ApplyNoReturnThreshold(options, &log);
  log.odometry_rechained = carmen::RechainOdometry(index.anchors, &log.odometry);
  log.odometry_track = OdometryTrack(log.odometry, options.odometry_max_time_lag_seconds);
  log.odometry_bad_time_dropped = log.odometry_track.dropped();
  carmen::ChooseOdometrySource(options.odometry_source, index.odometry_before_scan, &log);
  carmen::AddOdometryWarnings(options.odometry_source, &log);
  carmen::CheckTimeOrder(&log);
  return log;
}

}  // namespace omnilrf::experiments::io
