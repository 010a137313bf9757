#include "experiments/io/people_scans.h"

#include <cmath>
#include <filesystem>
#include <string_view>

#include "experiments/io/line_reader.h"
#include "experiments/io/trajectory.h"
#include "models/core/error.h"

namespace omnilrf::experiments::io {
namespace {

constexpr long long kMaxBeams = 100'000;

double Number(const LineReader& reader, std::string_view field, const char* name) {
  double value = 0.0;
  if (!ParseDouble(field, &value) || !std::isfinite(value)) {
    reader.Fail(std::string(name) + " = '" + std::string(field.substr(0, 40)) +
                "' is not a finite number");
  }
  return value;
}

}  // namespace

std::vector<PeopleScan> ReadPeopleScans(const std::string& path) {
  LineReader reader(path);
  return ReadPeopleScans(reader);
}

std::vector<PeopleScan> ReadPeopleScans(LineReader& reader) {
  std::vector<PeopleScan> scans;
  std::vector<std::string_view> fields;
  std::string_view line;
  while (reader.Next(&line)) {
    SplitFields(line, &fields);
    if (fields.empty() || fields[0].front() == '#') continue;
    if (fields.size() < 8) {
      reader.Fail(
          "expected 't_sec frame_id angle_min angle_increment range_min range_max n r1 "
          "... rn', found " +
          std::to_string(fields.size()) + " fields");
    }
    PeopleScan s;
    s.line = reader.line_number();
    s.scan.time = Number(reader, fields[0], "t_sec");
    s.frame_id = std::string(fields[1]);
    s.scan.angle_min = Number(reader, fields[2], "angle_min");
    s.scan.angle_increment = Number(reader, fields[3], "angle_increment");
    s.scan.range_min = Number(reader, fields[4], "range_min");
    s.scan.range_max = Number(reader, fields[5], "range_max");
    long long n = 0;
    if (!ParseInt64(fields[6], &n) || n < 1 || n > kMaxBeams) {
      reader.Fail("n = '" + std::string(fields[6].substr(0, 40)) + "' is not a beam count in [1, " +
                  std::to_string(kMaxBeams) + "]");
    }
    if (static_cast<long long>(fields.size()) - 7 != n) {
      reader.Fail("n = " + std::to_string(n) + " but the line holds " +
                  std::to_string(fields.size() - 7) + " ranges");
    }
    if (s.scan.angle_increment <= 0.0) reader.Fail("angle_increment must be > 0");
    if (s.scan.range_min < 0.0 || s.scan.range_min >= s.scan.range_max) {
      reader.Fail("range_min must be >= 0 and < range_max");
    }
    s.scan.ranges.resize(static_cast<size_t>(n));
    for (size_t i = 0; i < s.scan.ranges.size(); ++i) {
      const std::string_view field = fields[7 + i];
      double r = 0.0;
      if (!ParseDouble(field, &r)) {
        reader.Fail("range " + std::to_string(i + 1) + " = '" + std::string(field.substr(0, 40)) +
                    "' is not a number or nan");
      }
      s.scan.ranges[i] = r;  // nan and out-of-range readings are invalid beams (LaserScan)
    }
    if (!scans.empty()) {
      const sensors::LaserScan& first = scans.front().scan;
      if (s.scan.size() != first.size() || s.scan.angle_min != first.angle_min ||
          s.scan.angle_increment != first.angle_increment) {
        reader.Fail("beam geometry (n = " + std::to_string(n) +
                    ") differs from the first scan's (n = " + std::to_string(first.size()) +
                    ", line " + std::to_string(scans.front().line) + ")");
      }
      if (s.scan.time < scans.back().scan.time) reader.Fail("t_sec goes backwards");
    }
    scans.push_back(std::move(s));
  }
  if (scans.empty()) throw core::DataError(reader.path(), 0, "no scan in the file");
  return scans;
}

std::vector<PersonLabel> ReadPersonLabels(const std::string& path) {
  LineReader reader(path);
  return ReadPersonLabels(reader);
}

std::vector<PersonLabel> ReadPersonLabels(LineReader& reader) {
  std::vector<PersonLabel> labels;
  std::vector<std::string_view> fields;
  std::string_view line;
  while (reader.Next(&line)) {
    SplitFields(line, &fields);
    if (fields.empty() || fields[0].front() == '#') continue;
    if (fields.size() != 5) {
      reader.Fail("expected 't_sec frame_id track_id x y', found " + std::to_string(fields.size()) +
                  " fields");
    }
    PersonLabel label;
    label.line = reader.line_number();
    label.time_seconds = Number(reader, fields[0], "t_sec");
    long long id = 0;
    if (!ParseInt64(fields[2], &id) || id < 0 || id > 1'000'000'000) {
      reader.Fail("track_id = '" + std::string(fields[2].substr(0, 40)) +
                  "' is not a non-negative integer");
    }
    label.track_id = static_cast<int>(id);
    label.x_meters = Number(reader, fields[3], "x");
    label.y_meters = Number(reader, fields[4], "y");
    labels.push_back(label);
  }
  return labels;
}

core::Pose2 ReadLaserMount(const std::string& path, const std::string& frame_id) {
  if (!std::filesystem::exists(path)) return core::Pose2();
  LineReader reader(path);
  std::string_view line;
  std::vector<std::string_view> fields;
  while (reader.Next(&line)) {
    SplitFields(line, &fields);
    if (fields.size() != 10 || fields[0] != "base_link" || fields[1] != frame_id) continue;
    return core::Pose2(Number(reader, fields[2], "tx"), Number(reader, fields[3], "ty"),
                       Number(reader, fields[9], "yaw_rad"));
  }
  return core::Pose2();
}

OdometryTrack ReadOdometryTrack(const std::string& path) {
  std::vector<CarmenOdometryRecord> records;
  for (const TrajectoryPose& p : ReadTrajectory(path)) {
    records.push_back({.pose = p.pose, .timestamp_seconds = p.time_seconds});
  }
  return OdometryTrack(records);
}

}  // namespace omnilrf::experiments::io
