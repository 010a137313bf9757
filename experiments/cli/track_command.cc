// `omnilrf track`: laser people detection and tracking on a scan file, scored with CLEAR-MOT
// when labels are given (experiments/metrics/people_tracking.h).
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <numbers>
#include <nlohmann/json.hpp>

#include "experiments/cli/command.h"
#include "experiments/io/atomic_file.h"
#include "experiments/io/carmen_log.h"
#include "experiments/io/line_reader.h"
#include "experiments/io/people_scans.h"
#include "experiments/io/trajectory.h"
#include "experiments/metrics/basin_json.h"
#include "experiments/metrics/people_tracking.h"
#include "models/core/error.h"
#include "models/core/timer.h"

namespace omnilrf::experiments::cli {
void AddTrackCommand(CLI::App& app) {
  struct Args {
    std::string scans;
    std::string truth;
    std::string json;
    std::string frames;
    bool no_ego_motion = false;
    std::string odom;
    std::vector<double> laser_pose;
    bool refine = false;
    bool no_static_map = false;
    double confirm_motion_meters = 0.0;
    double clearance_meters = people::LegHeightOptions().clearance_meters;
    bool chest_height = false;
    double static_radius_meters = 0.15;
    double max_range_meters = 8.0;
  };
  auto args = std::make_shared<Args>();
  CLI::App* command = app.add_subcommand(
      "track",
      "Detect and track people in laser scans (break-point segmentation, leg clusters, "
      "scan-matched ego-motion, constant-velocity Kalman tracks); with --truth, score them with "
      "CLEAR-MOT (0.75 m match radius, labels matched to scans by equal time)");
  command
      ->add_option("--scans", args->scans,
                   "scan file, one scan per line: t_sec frame_id angle_min angle_increment "
                   "range_min range_max n r1..rn (plain or .gz; ../shared/data/people)")
      ->required();
  command->add_option(
      "--truth", args->truth,
      "labelled people, one per line: t_sec frame_id track_id x y (laser frame, m)");
  command->add_option("--json", args->json,
                      "write the CLEAR-MOT summary as JSON here (needs --truth; atomically)");
  command->add_option("--frames", args->frames,
                      "write every frame's candidates and tracks as JSON here (atomically)");
  command->add_option("--odom", args->odom,
                      "wheel odometry of the base, one pose per line: t_sec x y theta (default: "
                      "odom.txt beside --scans when there is one; none: scan matching alone)");
  command
      ->add_option("--laser-pose", args->laser_pose,
                   "the laser's pose in the base frame: x_m y_m theta_rad (default: the "
                   "'base_link <frame_id>' line of tf_static.txt beside --scans, else 0 0 0)")
      ->expected(3);
  command->add_flag("--refine", args->refine,
                    "refine the odometry ego-motion by scan matching (the scan's static part)");
  command->add_flag("--no-static-map", args->no_static_map,
                    "keep candidates that lie on what the static map holds occupied");
  command
      ->add_option("--confirm-motion", args->confirm_motion_meters,
                   "a track is a person once it has moved this far (m) from where it started "
                   "(0: four sightings suffice, so people who stand still are kept)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  command
      ->add_option("--clearance", args->clearance_meters,
                   "free space (m) a candidate needs around it: no other scan point this close "
                   "(0: off)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  command->add_flag("--chest-height", args->chest_height,
                    "the laser scans at chest height (the thesis' LMS-100 at 0.9 m): one cluster "
                    "as wide as a torso is a person (default: a laser at leg height)");
  command
      ->add_option("--static-radius", args->static_radius_meters,
                   "static-map cue: occupied cells within this distance (m) reject a candidate")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  command->add_flag("--no-ego-motion", args->no_ego_motion,
                    "track in the laser frame (the robot stands still)");
  command
      ->add_option("--max-range", args->max_range_meters,
                   "distance factor: candidates farther than this (m) are dropped")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  command->callback([args] {
    if (!args->json.empty() && args->truth.empty()) {
      throw core::InvalidOptions("--json needs --truth (the summary is a CLEAR-MOT score)");
    }
    const std::vector<io::PeopleScan> scans = io::ReadPeopleScans(args->scans);
    // Read the labels before the work, so a bad file fails at once.
    const std::vector<io::PersonLabel> labels =
        args->truth.empty() ? std::vector<io::PersonLabel>{} : io::ReadPersonLabels(args->truth);
    if (!args->truth.empty()) metrics::LabelsByScan(scans, labels, args->truth);
    metrics::PeopleTrackingOptions options;
    io::OdometryTrack odometry;
    const std::filesystem::path folder = std::filesystem::path(args->scans).parent_path();
    std::string odom_path = args->odom;
    if (odom_path.empty() && std::filesystem::exists(folder / "odom.txt")) {
      odom_path = (folder / "odom.txt").string();
    }
    if (!odom_path.empty() && !args->no_ego_motion) {
      odometry = io::ReadOdometryTrack(odom_path);
      options.odometry = &odometry;
      options.refine_ego_motion = args->refine;
      if (args->laser_pose.size() == 3) {
        options.laser_mount =
            core::Pose2(args->laser_pose[0], args->laser_pose[1], args->laser_pose[2]);
      } else {
        options.laser_mount =
            io::ReadLaserMount((folder / "tf_static.txt").string(), scans.front().frame_id);
      }
      std::cout << "ego-motion: odometry " << odom_path << ", laser at (" << options.laser_mount.x()
                << ", " << options.laser_mount.y() << ", " << options.laser_mount.theta()
                << ") in the base frame" << (args->refine ? ", refined by scan matching" : "")
                << "\n";
    }
    options.ego_motion = !args->no_ego_motion;
    options.static_map_cue = !args->no_static_map;
    options.static_radius_meters = args->static_radius_meters;
    options.tracker.confirm_motion_meters = args->confirm_motion_meters;
    if (args->chest_height) options.detection = people::LaserPeopleOptions{};
    options.detection.clearance_meters = args->clearance_meters;
    options.detection.max_range_meters = args->max_range_meters;
    core::Stopwatch watch;
    const std::vector<metrics::PeopleFrame> frames = metrics::TrackPeople(scans, options);
    const double ms_per_frame = 1e3 * watch.ElapsedSeconds() / static_cast<double>(scans.size());
    size_t candidates = 0, tracks = 0;
    for (const auto& f : frames) {
      candidates += f.candidates.size();
      tracks += f.tracks.size();
    }
    std::cout << args->scans << ": " << scans.size() << " scans x " << scans.front().scan.size()
              << " beams, " << candidates << " candidates, " << tracks << " reported track points, "
              << ms_per_frame << " ms per frame\n";
    if (!args->frames.empty()) {
      nlohmann::json out = nlohmann::json::array();
      for (const auto& f : frames) {
        nlohmann::json c = nlohmann::json::array(), t = nlohmann::json::array();
        for (const auto& p : f.candidates) {
          c.push_back({{"x_m", p.position.x()},
                       {"y_m", p.position.y()},
                       {"legs", p.legs},
                       {"bearing_min_rad", p.bearing_min_radians},
                       {"bearing_max_rad", p.bearing_max_radians}});
        }
        for (const auto& p : f.tracks) {
          t.push_back({{"id", p.id}, {"x_m", p.position.x()}, {"y_m", p.position.y()}});
        }
        out.push_back({{"t_s", f.time_seconds},
                       {"ego", {f.ego.x(), f.ego.y(), f.ego.theta()}},
                       {"ego_matched", f.ego_matched},
                       {"static_rejected", f.static_rejected},
                       {"candidates", c},
                       {"tracks", t}});
      }
      io::WriteFileAtomically(args->frames, out.dump(1) + "\n");
    }
    if (args->truth.empty()) return;
    const metrics::PeopleScore score = metrics::ScorePeople(scans, frames, labels, args->truth);
    const metrics::ClearMotResult& m = score.mot;
    std::cout << "CLEAR-MOT over scans " << score.first_scan << ".." << score.last_scan << " ("
              << m.frames << " frames, " << score.labelled_scans << " labelled, " << m.truth_objects
              << " people): MOTA " << m.mota() << ", MOTP " << m.motp_m() << " m, " << m.id_switches
              << " identity switches, " << m.false_positives << " false positives, " << m.misses
              << " misses, in the annotated field of view (bearings "
              << score.annotated_bearing_min_radians * 180.0 / std::numbers::pi << ".."
              << score.annotated_bearing_max_radians * 180.0 / std::numbers::pi << " deg); "
              << "over the whole scan: MOTA " << score.mot_whole_scan.mota() << ", "
              << score.mot_whole_scan.false_positives << " false positives\n";
    if (!args->json.empty()) {
      const nlohmann::json j = {{"frames", m.frames},
                                {"mota", metrics::NumberOrNull(m.mota())},
                                {"motp_m", metrics::NumberOrNull(m.motp_m())},
                                {"id_switches", m.id_switches},
                                {"false_positives", m.false_positives},
                                {"misses", m.misses},
                                {"matches", m.matches},
                                {"truth_objects", m.truth_objects},
                                {"first_scan", score.first_scan},
                                {"last_scan", score.last_scan},
                                {"annotated_bearing_deg",
                                 {score.annotated_bearing_min_radians * 180.0 / std::numbers::pi,
                                  score.annotated_bearing_max_radians * 180.0 / std::numbers::pi}},
                                {"whole_scan",
                                 {{"mota", metrics::NumberOrNull(score.mot_whole_scan.mota())},
                                  {"false_positives", score.mot_whole_scan.false_positives},
                                  {"misses", score.mot_whole_scan.misses},
                                  {"id_switches", score.mot_whole_scan.id_switches}}},
                                {"ms_per_frame", ms_per_frame}};
      io::WriteFileAtomically(args->json, j.dump(2) + "\n");
    }
  });
}

}  // namespace omnilrf::experiments::cli
