#include "experiments/io/trajectory_formats.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string_view>

#include "experiments/io/line_reader.h"
#include "models/core/angles.h"
#include "models/core/error.h"

namespace omnilrf::experiments::io {
namespace {

constexpr const char* kTumColumns[] = {"t", "x", "y", "z", "qx", "qy", "qz", "qw"};
constexpr const char* kKittiColumns[] = {"r00", "r01", "r02", "x",   "r10", "r11",
                                         "r12", "y",   "r20", "r21", "r22", "z"};
// How far a quaternion's norm or a KITTI R's columns may be from unit length (and R's columns
// from orthogonal): files written with 6 significant digits are off by ~1e-6.
constexpr double kUnitTolerance = 1e-3;

std::string Joined(std::span<const char* const> names) {
  std::string text;
  for (const char* name : names) text += (text.empty() ? "" : " ") + std::string(name);
  return text;
}

// Parses exactly names.size() finite numbers from `line` into `values`.
void ParseExactly(const LineReader& reader, const std::vector<std::string_view>& fields,
                  std::span<const char* const> names, std::string_view format, double* values) {
  if (fields.size() < names.size()) {
    reader.Fail("missing column " + std::to_string(fields.size() + 1) + " (" +
                names[fields.size()] + "); a " + std::string(format) + " line is '" +
                Joined(names) + "'");
  }
  if (fields.size() > names.size()) {
    reader.Fail("expected " + std::to_string(names.size()) + " columns (" + Joined(names) +
                ") in a " + std::string(format) + " line, found " + std::to_string(fields.size()));
  }
  internal::ParseTrajectoryColumns(reader, fields, names, values);
}

void CheckTilt(const LineReader& reader, double tilt_radians, double max_tilt_degrees) {
  const double tilt_degrees = core::RadiansToDegrees(tilt_radians);
  if (!(tilt_degrees <= max_tilt_degrees)) {
    char text[160];
    std::snprintf(text, sizeof(text),
                  "rotation is not about z: its axis is tilted %.3g° (more than %.3g°); omnilrf "
                  "trajectories are planar (SE(2))",
                  tilt_degrees, max_tilt_degrees);
    reader.Fail(text);
  }
}

}  // namespace

namespace internal {

bool NextTrajectoryLine(LineReader& reader, std::vector<std::string_view>* fields) {
  std::string_view line;
  while (reader.Next(&line)) {
    SplitFields(line, fields);
    if (!fields->empty() && fields->front().front() != '#') return true;
  }
  return false;
}

void ParseTrajectoryColumns(const LineReader& reader, const std::vector<std::string_view>& fields,
                            std::span<const char* const> names, double* values) {
  for (size_t c = 0; c < names.size(); ++c) {
    if (!ParseDouble(fields[c], &values[c]) || !std::isfinite(values[c])) {
      reader.Fail("column " + std::to_string(c + 1) + " (" + names[c] +
                  ") is not a finite number: '" + std::string(fields[c]) + "'");
    }
  }
}

}  // namespace internal

std::vector<TrajectoryPose> ReadTumTrajectory(LineReader& reader, double max_tilt_degrees) {
  std::vector<TrajectoryPose> trajectory;
  std::vector<std::string_view> fields;
  while (internal::NextTrajectoryLine(reader, &fields)) {
    double v[8];
    ParseExactly(reader, fields, kTumColumns, "TUM", v);
    const double norm = std::sqrt(v[4] * v[4] + v[5] * v[5] + v[6] * v[6] + v[7] * v[7]);
    if (!(std::abs(norm - 1.0) <= kUnitTolerance)) {
      reader.Fail("quaternion (qx qy qz qw) has norm " + std::to_string(norm) +
                  "; a TUM rotation is a unit quaternion");
    }
    const double qx = v[4] / norm, qy = v[5] / norm, qz = v[6] / norm, qw = v[7] / norm;
    // The angle between the rotated z axis and z: 2 asin(|(qx, qy)|), exact for small tilts.
    CheckTilt(reader, 2.0 * std::asin(std::min(1.0, std::hypot(qx, qy))), max_tilt_degrees);
    const double r00 = 1.0 - 2.0 * (qy * qy + qz * qz);
    const double r10 = 2.0 * (qx * qy + qz * qw);
    trajectory.push_back({v[0], core::Pose2(v[1], v[2], std::atan2(r10, r00))});
  }
  if (trajectory.empty()) throw core::DataError(reader.path(), 0, "no pose in the TUM file");
  return trajectory;
}

std::string TumTrajectoryToText(const std::vector<TrajectoryPose>& trajectory) {
  std::string text = "# timestamp tx ty tz qx qy qz qw\n";
  for (const TrajectoryPose& p : trajectory) {
    const double half = 0.5 * p.pose.theta();
    for (const double value :
         {p.time_seconds, p.pose.x(), p.pose.y(), 0.0, 0.0, 0.0, std::sin(half), std::cos(half)}) {
      text += ShortestNumber(value);
      text += ' ';
    }
    text.back() = '\n';
  }
  return text;
}

std::vector<TrajectoryPose> ReadKittiTrajectory(LineReader& reader,
                                                std::span<const double> times_seconds,
                                                double max_tilt_degrees) {
  std::vector<TrajectoryPose> trajectory;
  std::vector<std::string_view> fields;
  while (internal::NextTrajectoryLine(reader, &fields)) {
    double m[12];
    ParseExactly(reader, fields, kKittiColumns, "KITTI", m);
    // Columns of R: (m0, m4, m8), (m1, m5, m9), (m2, m6, m10).
    const double c[3][3] = {{m[0], m[4], m[8]}, {m[1], m[5], m[9]}, {m[2], m[6], m[10]}};
    for (int a = 0; a < 3; ++a) {
      for (int b = a; b < 3; ++b) {
        const double dot = c[a][0] * c[b][0] + c[a][1] * c[b][1] + c[a][2] * c[b][2];
        if (!(std::abs(dot - (a == b ? 1.0 : 0.0)) <= kUnitTolerance)) {
          reader.Fail("R (columns 1–3, 5–7, 9–11) is not a rotation: column " +
                      std::to_string(a + 1) + " · column " + std::to_string(b + 1) + " = " +
                      std::to_string(dot));
        }
      }
    }
    CheckTilt(reader, std::atan2(std::hypot(m[2], m[6]), m[10]), max_tilt_degrees);
    const double time = static_cast<double>(trajectory.size());
    trajectory.push_back({time, core::Pose2(m[3], m[7], std::atan2(m[4], m[0]))});
  }
  if (trajectory.empty()) throw core::DataError(reader.path(), 0, "no pose in the KITTI file");
  if (!times_seconds.empty()) {
    if (times_seconds.size() != trajectory.size()) {
      throw core::DataError(reader.path(), 0,
                            std::to_string(trajectory.size()) + " poses but " +
                                std::to_string(times_seconds.size()) +
                                " times in the times file; a KITTI times file has one line "
                                "per pose");
    }
    for (size_t k = 0; k < trajectory.size(); ++k) trajectory[k].time_seconds = times_seconds[k];
  }
  return trajectory;
}

std::string KittiTrajectoryToText(const std::vector<TrajectoryPose>& trajectory) {
  std::string text;
  for (const TrajectoryPose& p : trajectory) {
    const double c = std::cos(p.pose.theta()), s = std::sin(p.pose.theta());
    for (const double value : {c, -s, 0.0, p.pose.x(), s, c, 0.0, p.pose.y(), 0.0, 0.0, 1.0, 0.0}) {
      text += ShortestNumber(value);
      text += ' ';
    }
    text.back() = '\n';
  }
  return text;
}

std::vector<double> ReadTimes(LineReader& reader) {
  static constexpr const char* kTimeColumn[] = {"time_seconds"};
  std::vector<double> times;
  std::vector<std::string_view> fields;
  while (internal::NextTrajectoryLine(reader, &fields)) {
    double time = 0.0;
    ParseExactly(reader, fields, kTimeColumn, "times", &time);
    times.push_back(time);
  }
  if (times.empty()) throw core::DataError(reader.path(), 0, "no time in the times file");
  return times;
}

}  // namespace omnilrf::experiments::io
