// The subcommands of `omnilrf`. Each lives in its own <name>_command.cc and is added to the
// program by one line in main.cc. A subcommand reports a mistake (bad option, malformed file) by
// throwing an omnilrf::core::Error; main prints it as one line "omnilrf: error: ..." and exits 2.
#pragma once

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "calibration/angle_matching.h"
#include "models/core/pose2.h"

namespace omnilrf::experiments::cli {

// Adds `--data-dir DIR` to `command`, defaulting to $OMNILRF_DATA, else ../shared/data beside the
// project root. The value is resolved (but not required to exist) after parsing.
void AddDataDirOption(CLI::App* command, std::string* data_dir);
std::string DefaultDataDir();

// Adds `--scan-topic TOPIC` (for a ROS1 .bag input: the sensor_msgs/LaserScan topic to read;
// default: the bag's only one).
void AddScanTopicOption(CLI::App* command, std::string* scan_topic);

// `--x`, `--y` (m) and `--theta-deg` (deg) on `command`: a pose in a scene's frame, the scene's
// sensor pose unless one of them is given (then the others default to 0).
struct PoseOptions {
  double x_meters = 0.0, y_meters = 0.0, theta_degrees = 0.0;
  void Add(CLI::App* command, const std::string& what);
  core::Pose2 Or(const core::Pose2& sensor_pose) const;
  CLI::App* command = nullptr;
};

// Number checks for options, whose failure says the rule ("--resolution: must be > 0, got -1");
// CLI11's own PositiveNumber prints its whole range up to the largest double instead.
CLI::Validator Positive();
CLI::Validator NonNegative();

// "AxB" (or "AXB") as two positive integers; throws core::InvalidOptions naming `what` and the
// expected form.
std::pair<int, int> ParseTimes(const std::string& text, const std::string& what,
                               const std::string& expected);

// The whole command line as typed, for manifests (set once by main).
std::string& CommandLine();

// True when stderr is a terminal: long work then shows progress there.
bool ShowProgress();

void AddReproduceCommand(CLI::App& app);
void AddSimulateCommand(CLI::App& app);
void AddInspectCommand(CLI::App& app);
void AddLocalizeCommand(CLI::App& app);
void AddEvaluateCommand(CLI::App& app);
// `evaluate ape` and `evaluate rpe`, added to the `evaluate` command by AddEvaluateCommand.
void AddTrajectoryErrorCommands(CLI::App* evaluate);
void AddMapCommand(CLI::App& app);
void AddMatchCommand(CLI::App& app);
void AddSolversCommand(CLI::App& app);
void AddCalibrateCommand(CLI::App& app);
// `calibrate rig`, `calibrate check`, `calibrate export` and `calibrate import`, added to
// `calibrate` by AddCalibrateCommand.
void AddCalibrateRigCommand(CLI::App& calibrate);
void AddCalibrateCheckCommand(CLI::App& calibrate);
void AddCalibrateFormatCommands(CLI::App& calibrate);
// The rotation step of `calibrate rotation --scan` and `calibrate rig --scan`: per rig pose k, the
// LRF corners of the first scan of the CARMEN log scan_paths[k] against the vertical lines of the
// panorama of image_paths[k] about `centre` between the radii (px), found as the rig chain finds
// them (pipelines::FindRotationFeatures, its panorama width and pairing tolerances), pooled over
// the poses and paired automatically. `lrf` names the LRF that took the scans ("" = none: break
// points at the plain midpoint of their jump; a first-echo LRF's are moved back by half its beam
// divergence, pipelines::Lms100CornerOptions). Prints the feature counts; throws core::DataError
// naming the file (no scan, too few pairs) and core::InvalidInput for unequal counts or an
// unknown LRF.
// The help of the rotation step's --lrf option (the names sensors::LrfSpec knows).
std::string LrfOptionHelp();
calibration::AngleMatch AnglePairsFromScansAndImages(std::span<const std::string> scan_paths,
                                                     std::span<const std::string> image_paths,
                                                     const Eigen::Vector2d& centre,
                                                     double min_radius_px, double max_radius_px,
                                                     const std::string& lrf);
void AddSweepCommand(CLI::App& app);
void AddMergeCommand(CLI::App& app);
void AddTrackCommand(CLI::App& app);
void AddRenderCommand(CLI::App& app);
void AddRunCommand(CLI::App& app);
void AddGraphCommand(CLI::App& app);

// What `omnilrf merge DIRS --out OUT_DIR` does (also the end of an unsplit `omnilrf sweep`):
// checks every task is present once, prints a summary of failures, writes the tables.
void MergeSweepFolders(const std::vector<std::string>& dirs, const std::string& out_dir);

}  // namespace omnilrf::experiments::cli
