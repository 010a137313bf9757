#include "experiments/io/trajectory.h"

#include <cstdio>
#include <string_view>

#include "experiments/io/atomic_file.h"
#include "experiments/io/line_reader.h"
#include "experiments/io/trajectory_formats.h"
#include "models/core/error.h"

namespace omnilrf::experiments::io {
namespace {

constexpr const char* kColumns[] = {"time_seconds", "x_meters", "y_meters", "theta_radians"};

}  // namespace

TrajectoryFormat TrajectoryFormatForPath(std::string_view path) {
  if (path.ends_with(".gz")) path.remove_suffix(3);
  if (path.ends_with(".tum")) return TrajectoryFormat::kTum;
  if (path.ends_with(".kitti")) return TrajectoryFormat::kKitti;
  return TrajectoryFormat::kOmnilrf;
}

std::string_view TrajectoryFormatName(TrajectoryFormat format) {
  switch (format) {
    case TrajectoryFormat::kTum:
      return "tum";
    case TrajectoryFormat::kKitti:
      return "kitti";
    case TrajectoryFormat::kOmnilrf:
      break;
  }
  return "omnilrf";
}

std::vector<TrajectoryPose> ReadTrajectory(const std::string& path,
                                           const TrajectoryReadOptions& options) {
  LineReader reader(path);
  switch (TrajectoryFormatForPath(path)) {
    case TrajectoryFormat::kTum:
      return ReadTumTrajectory(reader, options.max_tilt_degrees);
    case TrajectoryFormat::kKitti: {
      std::vector<double> times;
      if (!options.kitti_times_path.empty()) {
        LineReader times_reader(options.kitti_times_path);
        times = ReadTimes(times_reader);
      }
      return ReadKittiTrajectory(reader, times, options.max_tilt_degrees);
    }
    case TrajectoryFormat::kOmnilrf:
      break;
  }
  return ReadTrajectory(reader);
}

std::vector<TrajectoryPose> ReadTrajectory(LineReader& reader) {
  std::vector<TrajectoryPose> trajectory;
  std::vector<std::string_view> fields;
  while (internal::NextTrajectoryLine(reader, &fields)) {
    if (fields.size() < 4) {
      reader.Fail("missing column " + std::to_string(fields.size() + 1) + " (" +
                  kColumns[fields.size()] + "); a pose line is '" + kColumns[0] + " " +
                  kColumns[1] + " " + kColumns[2] + " " + kColumns[3] + "'");
    }
    double values[4];
    internal::ParseTrajectoryColumns(reader, fields, kColumns, values);
    trajectory.push_back({values[0], core::Pose2(values[1], values[2], values[3])});
  }
  if (trajectory.empty()) throw core::DataError(reader.path(), 0, "no pose in the trajectory file");
  return trajectory;
}

std::string TrajectoryToText(const std::vector<TrajectoryPose>& trajectory) {
  std::string text = "# omnilrf trajectory: time_seconds x_meters y_meters theta_radians\n";
  std::string line;
  for (const TrajectoryPose& p : trajectory) {
    // Sized per line: "%.9f" of a huge (diverged) coordinate needs hundreds of characters, and a
    // fixed buffer would cut the line and lose its newline (found by tests/fuzz).
    const char* format = "%.9f %.9f %.9f %.9f\n";
    const int n =
        std::snprintf(nullptr, 0, format, p.time_seconds, p.pose.x(), p.pose.y(), p.pose.theta());
    line.resize(static_cast<size_t>(n) + 1);
    std::snprintf(line.data(), line.size(), format, p.time_seconds, p.pose.x(), p.pose.y(),
                  p.pose.theta());
    text.append(line.data(), static_cast<size_t>(n));
  }
  return text;
}

std::string TrajectoryToText(const std::vector<TrajectoryPose>& trajectory,
                             TrajectoryFormat format) {
  switch (format) {
    case TrajectoryFormat::kTum:
      return TumTrajectoryToText(trajectory);
    case TrajectoryFormat::kKitti:
      return KittiTrajectoryToText(trajectory);
    case TrajectoryFormat::kOmnilrf:
      break;
  }
  return TrajectoryToText(trajectory);
}

void WriteTrajectory(const std::string& path, const std::vector<TrajectoryPose>& trajectory) {
  WriteFileAtomically(path, TrajectoryToText(trajectory, TrajectoryFormatForPath(path)));
}

}  // namespace omnilrf::experiments::io
