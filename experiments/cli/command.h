// The subcommands of `omnilrf`. Each lives in its own <name>_command.cc and is added to the
// program by one line in main.cc. A subcommand reports a mistake (bad option, malformed file) by
// throwing an omnilrf::core::Error; main prints it as one line "omnilrf: error: ..." and exits 2.
#pragma once

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "calibration/angle_matching.h"

namespace omnilrf::experiments::cli {

// Adds `--data-dir DIR` to `command`, defaulting to $OMNILRF_DATA, else ../shared/data beside the
// project root. The value is resolved (but not required to exist) after parsing.
void AddDataDirOption(CLI::App* command, std::string* data_dir);
std::string DefaultDataDir();

// Adds `--scan-topic TOPIC` (for a ROS1 .bag input: the sensor_msgs/LaserScan topic to read;
// default: the bag's only one).
void AddScanTopicOption(CLI::App* command, std::string* scan_topic);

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
// `calibrate rig`, `calibrate export` and `calibrate import`, added to `calibrate` by
// AddCalibrateCommand.
void AddCalibrateRigCommand(CLI::App& calibrate);
void AddCalibrateFormatCommands(CLI::App& calibrate);
// The LRF corners of the first scan of a CARMEN log (`scan_path`) paired with the vertical lines
// of the panorama of `image_path` about `centre` between the radii (px): the pairs of
// `calibrate rotation --scan`. Prints the feature counts; throws core::DataError naming the file.
std::vector<calibration::AnglePair> AnglePairsFromScanAndImage(const std::string& scan_path,
                                                               const std::string& image_path,
                                                               const Eigen::Vector2d& centre,
                                                               double min_radius_px,
                                                               double max_radius_px);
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
