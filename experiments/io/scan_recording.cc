#include "experiments/io/scan_recording.h"

#include <filesystem>

#include "experiments/io/ros_bag.h"

namespace omnilrf::experiments::io {

ScanRecording ReadScanRecording(const std::string& path, const ScanRecordingOptions& options) {
  ScanRecording r;
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  if (IsRosBagPath(path)) {
    RosBag bag = ReadRosBag(path, {.scan_topic = options.scan_topic});
    r.scans = std::move(bag.scans);
    r.odometry = std::move(bag.odometry);
    r.odometry_source = bag.odometry_source.empty() ? "" : path + " " + bag.odometry_source;
    r.laser_mount = bag.laser_mount.value_or(core::Pose2());
  } else {
    r.scans = ReadPeopleScans(path);
    r.laser_mount = ReadLaserMount((folder / "tf_static.txt").string(), r.scans.front().frame_id);
    if (options.odometry_path.empty() && std::filesystem::exists(folder / "odom.txt")) {
      r.odometry_source = (folder / "odom.txt").string();
      r.odometry = ReadOdometryTrack(r.odometry_source);
    }
  }
  if (!options.odometry_path.empty()) {
    r.odometry_source = options.odometry_path;
    r.odometry = ReadOdometryTrack(options.odometry_path);
  }
  return r;
}

}  // namespace omnilrf::experiments::io
