#include "experiments/io/trajectory.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <string_view>

#include "experiments/io/atomic_file.h"
#include "experiments/io/line_reader.h"
#include "models/core/error.h"

namespace omnilrf::experiments::io {
namespace {

constexpr const char* kColumns[] = {"time_seconds", "x_meters", "y_meters", "theta_radians"};

std::vector<std::string_view> SplitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const size_t begin = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > begin) fields.push_back(line.substr(begin, i - begin));
  }
  return fields;
}

}  // namespace

std::vector<TrajectoryPose> ReadTrajectory(const std::string& path) {
  LineReader reader(path);
  return ReadTrajectory(reader);
}

std::vector<TrajectoryPose> ReadTrajectory(LineReader& reader) {
  std::vector<TrajectoryPose> trajectory;
  std::string_view line;
  while (reader.Next(&line)) {
    const std::vector<std::string_view> fields = SplitFields(line);
    if (fields.empty() || fields[0].front() == '#') continue;
    if (fields.size() < 4) {
      reader.Fail("missing column " + std::to_string(fields.size() + 1) + " (" +
                  kColumns[fields.size()] + "); a pose line is '" + kColumns[0] + " " +
                  kColumns[1] + " " + kColumns[2] + " " + kColumns[3] + "'");
    }
    double values[4];
    for (int c = 0; c < 4; ++c) {
      const std::string_view field = fields[c];
      const auto [end, error] =
          std::from_chars(field.data(), field.data() + field.size(), values[c]);
      if (error != std::errc() || end != field.data() + field.size() || !std::isfinite(values[c])) {
        reader.Fail("column " + std::to_string(c + 1) + " (" + kColumns[c] +
                    ") is not a finite number: '" + std::string(field) + "'");
      }
    }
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

void WriteTrajectory(const std::string& path, const std::vector<TrajectoryPose>& trajectory) {
  WriteFileAtomically(path, TrajectoryToText(trajectory));
}

}  // namespace omnilrf::experiments::io
