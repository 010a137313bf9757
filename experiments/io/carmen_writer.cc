#include "experiments/io/carmen_writer.h"

#include <cmath>
#include <cstdio>

namespace omnilrf::experiments::io {
namespace {

void Append(std::string* out, const char* format, double value) {
  char buffer[40];
  std::snprintf(buffer, sizeof(buffer), format, value);
  *out += buffer;
}

void AppendPose(std::string* out, const core::Pose2& pose) {
  Append(out, " %.6f", pose.x());
  Append(out, " %.6f", pose.y());
  Append(out, " %.6f", pose.theta());
}

}  // namespace

std::string CarmenLogText(const std::vector<CarmenScanToWrite>& scans, const std::string& comment) {
  std::string out = "# " + comment + "\n";
  out +=
      "# message formats: ODOM x y theta tv rv accel timestamp host logger_timestamp; "
      "ROBOTLASER1 (see CARMEN); no-return beams carry the maximum_range value\n";
  for (const auto& s : scans) {
    out += "ODOM";
    AppendPose(&out, s.odometry_pose);
    out += " 0 0 0";
    Append(&out, " %.6f", s.scan.time);
    out += " omnilrf";
    Append(&out, " %.6f", s.scan.time);
    out += '\n';

    const double fov = s.scan.angle_increment * static_cast<double>(s.scan.size() - 1);
    out += "ROBOTLASER1 0";
    Append(&out, " %.9f", s.scan.angle_min);
    Append(&out, " %.9f", fov);
    Append(&out, " %.9f", s.scan.angle_increment);
    Append(&out, " %.4f", s.scan.range_max);
    out += " 0.01 0 " + std::to_string(s.scan.size());
    for (size_t i = 0; i < s.scan.size(); ++i) {
      Append(&out, " %.4f", s.scan.IsValid(i) ? s.scan.ranges[i] : s.scan.range_max);
    }
    out += " 0";
    AppendPose(&out, s.laser_pose);
    AppendPose(&out, s.robot_pose);
    out += " 0 0 0 0 0";
    Append(&out, " %.6f", s.scan.time);
    out += " omnilrf";
    Append(&out, " %.6f", s.scan.time);
    out += '\n';
  }
  return out;
}

}  // namespace omnilrf::experiments::io
