// `omnilrf run`: the thesis' robot end to end (experiments/pipelines/robot.h) on a simulated
// mission, or the laser part of it (localisation, static + dynamic maps, people tracks) on a
// real recording.
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "experiments/cli/command.h"
#include "experiments/cli/progress.h"
#include "experiments/figures/plot.h"
#include "experiments/io/atomic_file.h"
#include "experiments/io/people_scans.h"
#include "experiments/io/scan_recording.h"
#include "experiments/io/trajectory.h"
#include "experiments/metrics/people_tracking.h"
#include "experiments/pipelines/pedestrian_cases.h"
#include "experiments/pipelines/rig_source.h"
#include "experiments/pipelines/robot.h"
#include "experiments/pipelines/track_people.h"
#include "models/core/error.h"
#include "models/core/option_schema.h"
#include "models/core/timer.h"

namespace omnilrf::experiments::cli {
namespace {

namespace fs = std::filesystem;

struct Args {
  std::string scenario;
  std::string scans;
  std::string scan_topic;
  std::string odom;
  std::string truth;
  std::string out;
  std::string pose;  // empty: the mode's default
  std::string rig = "calibrated";
  std::string rig_file;
  bool no_filter_people = false;
  std::string solver = pipelines::RobotOptions{}.solver;
  std::string solver_options;
  std::string localizer_options;
  std::uint64_t seed = 1;
  int max_frames = 0;
  bool box_renders = false;
};

std::vector<io::TrajectoryPose> Trajectory(const std::vector<double>& times,
                                           const std::vector<core::Pose2>& poses) {
  std::vector<io::TrajectoryPose> t;
  for (size_t k = 0; k < poses.size(); ++k) t.push_back({times[k], poses[k]});
  return t;
}

void RunScenario(const Args& args) {
  const pipelines::PedestrianCase c = pipelines::PedestrianCaseByName(args.scenario, args.seed);
  pipelines::RobotOptions options;
  const std::string pose = args.pose.empty() ? "estimated" : args.pose;
  options.pose_source =
      pose == "truth" ? pipelines::PoseSource::kTruth : pipelines::PoseSource::kEstimated;
  options.filter_people = !args.no_filter_people;
  options.solver = args.solver;
  options.solver_options = args.solver_options;
  options.localizer =
      core::ParseOptions(args.localizer_options, options.localizer, "the localizer");
  options.max_frames = args.max_frames;
  options.full_images = !args.box_renders;
  // The rig first: a bad rig file fails before any work.
  Progress progress(ShowProgress());
  const pipelines::RigChoice rig =
      pipelines::ChooseRig(args.rig_file.empty() ? args.rig : "file", args.rig_file, c.seed,
                           [&](double f) { progress.Set("calibrate", f); });
  options.progress = [&](double f) { progress.Set(c.name, f); };
  const pipelines::RobotRun run = pipelines::RunRobot(c, rig.confirmation, options);
  progress.Finish();

  nlohmann::json summary = pipelines::ToJson(run);
  summary["rig_source"] = rig.source;
  summary["rig"] = rig.summary;
  std::vector<double> times;
  std::vector<core::Pose2> poses, truth, odometry;
  for (const pipelines::RobotFrame& f : run.frames) {
    times.push_back(f.time_seconds);
    poses.push_back(f.estimate);
    truth.push_back(f.truth);
    odometry.push_back(f.odometry);
  }
  fs::create_directories(args.out);
  const fs::path dir(args.out);
  io::WriteTrajectory((dir / "trajectory.txt").string(), Trajectory(times, poses));
  io::WriteTrajectory((dir / "truth.txt").string(), Trajectory(times, truth));
  io::WriteTrajectory((dir / "odometry.txt").string(), Trajectory(times, odometry));
  io::WriteFileAtomically((dir / "scenario.json").string(),
                          pipelines::PedestrianCaseToJson(c).dump(2) + "\n");
  figures::WritePng((dir / "static-map.png").string(), pipelines::DrawStaticMap(run));
  figures::WritePng((dir / "dynamic-map.png").string(), pipelines::DrawDynamicMap(run));
  figures::WritePng((dir / "contact-sheet.png").string(), pipelines::DrawContactSheet(run));
  if (rig.summary.contains("rig_file") && rig.summary["rig_file"].is_object()) {
    // The calibrated rig file, for `--rig-file` and `omnilrf calibrate`'s steps.
    io::WriteFileAtomically((dir / "rig.json").string(), rig.summary["rig_file"].dump(2) + "\n");
    summary["rig"]["rig_file"] = "rig.json";
  }
  io::WriteFileAtomically((dir / "summary.json").string(), summary.dump(2) + "\n");
  std::cout << c.name << " (" << summary["pose_source"].get<std::string>() << " pose, "
            << rig.source << " rig, filtering " << (options.filter_people ? "on" : "off") << ", "
            << run.frames.size() << " frames): localisation mean " << run.localisation.mean_meters
            << " m; detection ACC " << run.people.detection.Accuracy() << "; tracking ACC "
            << run.people.tracking.Accuracy() << "; dynamic map precision "
            << run.dynamic_map.precision() << " recall " << run.dynamic_map.recall()
            << "; walker cells in the static map " << run.walker_cell_share() << "; "
            << 1e3 * run.pipeline_seconds_per_frame << " ms per frame; wrote " << args.out << "\n";
}

void RunRecording(const Args& args) {
  if (args.pose == "truth") {
    throw core::InvalidOptions("--pose truth: a recording has no true poses (use --scenario)");
  }
  // Odometry: --odom, else the recording's own (odom.txt beside the scans, a bag's odometry), as
  // `omnilrf track`.
  io::ScanRecording recording = io::ReadScanRecording(
      args.scans, {.odometry_path = args.odom, .scan_topic = args.scan_topic});
  if (args.pose == "estimated" && recording.odometry.empty()) {
    throw core::InvalidOptions(
        "--pose estimated: " + args.scans +
        " has no odometry (no --odom, no odom.txt beside it, none in the bag) to refine by scan "
        "matching; leave --pose out for scan matching alone");
  }
  const std::vector<io::PeopleScan>& scans = recording.scans;
  const std::vector<io::PersonLabel> labels =
      args.truth.empty() ? std::vector<io::PersonLabel>{} : io::ReadPersonLabels(args.truth);
  if (!args.truth.empty()) metrics::LabelsByScan(scans, labels, args.truth);
  pipelines::PeopleTrackingOptions options;
  std::string pose_source = "scan-matching";
  if (!recording.odometry.empty()) {
    options.odometry = &recording.odometry;
    // Default: the wheel odometry as it is (what `omnilrf track` does; measured on the shared
    // recordings, refining it by scan matching against their crowded scans tracks worse);
    // --pose estimated refines it.
    options.refine_ego_motion = args.pose == "estimated";
    pose_source = options.refine_ego_motion ? "estimated" : "odometry";
    options.laser_mount = recording.laser_mount;
  }
  // The dynamic map's trail: per cell the largest p(D) seen, and the last map.
  cv::Mat trail;
  std::optional<maps::DynamicMap> last;
  Progress progress(ShowProgress());
  const core::Stopwatch watch;
  const std::vector<pipelines::PeopleFrame> frames =
      pipelines::TrackPeople(scans, options, [&](size_t k, const maps::DynamicMap& map) {
        const maps::OccupancyGrid& d = map.dynamic_map();
        if (trail.empty()) trail = cv::Mat::zeros(d.height(), d.width(), CV_8UC1);
        const double threshold = d.options().occupied_threshold;
        for (int j = 0; j < d.height(); ++j) {
          for (int i = 0; i < d.width(); ++i) {
            if (d.Probability(i, j) >= threshold) trail.at<std::uint8_t>(j, i) = 255;
          }
        }
        if (k + 1 == scans.size()) last = map;
        progress.Set("track", static_cast<double>(k + 1) / static_cast<double>(scans.size()));
      });
  const double ms_per_frame = 1e3 * watch.ElapsedSeconds() / static_cast<double>(scans.size());
  progress.Finish();
  nlohmann::json summary = {{"scans", args.scans},
                            {"pose_source", pose_source},
                            {"frames", scans.size()},
                            {"ms_per_frame", ms_per_frame}};
  std::int64_t matched = 0, candidates = 0;
  for (const auto& f : frames) {
    matched += f.ego_matched ? 1 : 0;
    candidates += static_cast<std::int64_t>(f.candidates.size());
  }
  summary["localisation"] = {
      {"matched_share", static_cast<double>(matched) / static_cast<double>(frames.size())}};
  summary["people"] = {{"candidates", candidates}};
  if (!labels.empty()) {
    summary["clear_mot"] = metrics::ToJson(
        metrics::ScorePeople(scans, pipelines::TracksPerScan(frames), labels, args.truth));
  }
  fs::create_directories(args.out);
  const fs::path dir(args.out);
  std::vector<double> times;
  std::vector<core::Pose2> poses;
  for (const auto& f : frames) {
    times.push_back(f.time_seconds);
    poses.push_back(f.ego);
  }
  io::WriteTrajectory((dir / "trajectory.txt").string(), Trajectory(times, poses));
  if (last) {
    const maps::OccupancyGrid& grid = last->static_map();
    cv::Mat dynamic = pipelines::DrawMapImage(grid, trail, 0.5);
    // The confirmed tracks' paths in the world, one colour per track.
    std::map<int, Eigen::Vector2d> last_seen;
    for (const auto& f : frames) {
      for (const auto& t : f.tracks) {
        const Eigen::Vector2d w = f.ego.TransformPoint(t.position);
        const auto it = last_seen.find(t.id);
        if (it != last_seen.end() && (it->second - w).norm() < 1.0) {
          cv::Mat bgr, hsv(1, 1, CV_8UC3, cv::Scalar((t.id * 47) % 180, 220, 200));
          cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
          const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
          cv::line(dynamic, pipelines::MapImagePixel(grid, it->second),
                   pipelines::MapImagePixel(grid, w), cv::Scalar(c[0], c[1], c[2]), 2, cv::LINE_AA);
        }
        last_seen[t.id] = w;
      }
    }
    figures::WritePng((dir / "static-map.png").string(), pipelines::DrawMapImage(grid));
    figures::WritePng((dir / "dynamic-map.png").string(), dynamic);
  }
  io::WriteFileAtomically((dir / "summary.json").string(), summary.dump(2) + "\n");
  std::cout << args.scans << ": " << scans.size() << " scans";
  if (summary.contains("clear_mot")) std::cout << ", MOTA " << summary["clear_mot"]["mota"];
  std::cout << "; wrote " << args.out << "\n";
}

}  // namespace

void AddRunCommand(CLI::App& app) {
  auto args = std::make_shared<Args>();
  CLI::App* command = app.add_subcommand(
      "run",
      "The thesis' robot end to end: slipping odometry, incremental localisation with the "
      "detected pedestrians left out, static and dynamic maps, laser candidates confirmed in "
      "the omnidirectional image through a calibrated rig, the target tracker and the follow "
      "controller it steers — on a simulated mission (--scenario), or the laser part on a real "
      "recording (--scans)");
  std::string known;
  for (const auto& n : pipelines::PedestrianCaseNames()) known += (known.empty() ? "" : ", ") + n;
  command->add_option("--scenario", args->scenario, "a simulated mission: " + known);
  command->add_option("--scans", args->scans,
                      "a real recording instead: scan file (t_sec frame_id angle_min "
                      "angle_increment range_min range_max n r1..rn; plain or .gz) or a ROS1 "
                      ".bag");
  AddScanTopicOption(command, &args->scan_topic);
  command->add_option("--odom", args->odom,
                      "with --scans: wheel odometry (t_sec x y theta; default odom.txt beside the "
                      "scans, with the laser's mount from tf_static.txt there)");
  command->add_option("--truth", args->truth,
                      "with --scans: labelled people (t_sec frame_id track_id x y) for CLEAR-MOT");
  command
      ->add_option(
          "--out", args->out,
          "folder for summary.json, trajectory.txt, static-map.png, dynamic-map.png "
          "(and, for a scenario, truth.txt, odometry.txt, scenario.json, contact-sheet.png and, "
          "calibrated, the rig file rig.json)")
      ->required();
  command
      ->add_option("--pose", args->pose,
                   "estimated: the localiser's pose (the scenario default; with --scans, the "
                   "odometry refined by scan matching); truth: the simulation's (an idealised "
                   "run). With --scans the default is the odometry (--odom or odom.txt beside "
                   "the scans) or, without any, scan matching alone")
      ->check(CLI::IsMember({"estimated", "truth"}));
  command
      ->add_option("--rig", args->rig,
                   "calibrated: the calibration chain run on renders of this rig (default); "
                   "truth: the renderer's own numbers (an idealised run)")
      ->check(CLI::IsMember({"calibrated", "truth"}))
      ->capture_default_str();
  command->add_option("--rig-file", args->rig_file,
                      "confirm through this rig file (`omnilrf calibrate`'s JSON) instead");
  command->add_flag("--no-filter-people", args->no_filter_people,
                    "keep the detected pedestrians in matching and in the static map");
  command->add_option("--solver", args->solver, "localiser's solver (see `omnilrf solvers`)")
      ->capture_default_str();
  command->add_option("--solver-options", args->solver_options, "key=value,... for the solver");
  command->add_option("--localizer-options", args->localizer_options,
                      "key=value,... for the localiser (see `omnilrf localize --help`)");
  command
      ->add_option("--seed", args->seed,
                   "base seed mixed into the scenario's (1 = the scenario's own, as in "
                   "omnilrf reproduce)")
      ->capture_default_str();
  command->add_option("--max-frames", args->max_frames, "stop after this many frames (0: all)")
      ->check(NonNegative())
      ->capture_default_str();
  command->add_flag("--box-renders", args->box_renders,
                    "render only the laser candidates' boxes, on black (the idealised tables' "
                    "images; faster)");
  command->callback([args] {
    if (args->scenario.empty() == args->scans.empty()) {
      throw core::InvalidOptions("run needs --scenario NAME or --scans FILE (one of them)");
    }
    if (!args->scenario.empty()) {
      if (!args->odom.empty() || !args->truth.empty()) {
        throw core::InvalidOptions("--odom and --truth go with --scans, not --scenario");
      }
      RunScenario(*args);
    } else {
      RunRecording(*args);
    }
  });
}

}  // namespace omnilrf::experiments::cli
