// `omnilrf track`: laser people detection and tracking on a scan file, scored with CLEAR-MOT
// when labels are given (experiments/pipelines/track_people.h); or, with --scenario, the
// simulated target-following cases (experiments/pipelines/pedestrian_cases.h): laser detection,
// image confirmation and target tracking per frame as JSON and a contact sheet PNG.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <opencv2/imgproc.hpp>

#include "experiments/cli/command.h"
#include "experiments/figures/plot.h"
#include "experiments/io/atomic_file.h"
#include "experiments/io/carmen_log.h"
#include "experiments/io/line_reader.h"
#include "experiments/io/people_scans.h"
#include "experiments/io/scan_recording.h"
#include "experiments/io/trajectory.h"
#include "experiments/metrics/basin_json.h"
#include "experiments/metrics/people_tracking.h"
#include "experiments/pipelines/pedestrian_cases.h"
#include "experiments/pipelines/track_people.h"
#include "models/core/error.h"
#include "models/core/option_schema.h"
#include "models/core/timer.h"
#include "models/people/image_confirmation.h"

namespace omnilrf::experiments::cli {
namespace {

// --scenario NAME --out DIR: frames.json, scenario.json, summary.json, contact-sheet.png.
void TrackScenario(const std::string& name, const std::string& out_dir, bool full_images,
                   std::uint64_t seed) {
  const pipelines::PedestrianCase c = pipelines::PedestrianCaseByName(name, seed);
  if (out_dir.empty()) throw core::InvalidOptions("--scenario needs --out DIR");
  std::filesystem::create_directories(out_dir);
  const auto frames = pipelines::SimulatePedestrianCase(c, {.full_images = full_images});
  const pipelines::PipelineResult r = pipelines::RunPedestrianPipeline(c, frames);
  nlohmann::json out = nlohmann::json::array();
  for (size_t k = 0; k < frames.size(); ++k) {
    const auto& f = frames[k];
    const auto& fr = r.frames[k];
    nlohmann::json detections = nlohmann::json::array();
    for (const auto& cr : fr.candidates) {
      nlohmann::json d = {
          {"x_m", cr.world.x()},
          {"y_m", cr.world.y()},
          {"range_m", cr.candidate.range_meters},
          {"bearing_min_rad", cr.candidate.bearing_min_radians},
          {"bearing_max_rad", cr.candidate.bearing_max_radians},
          {"confirmed", cr.detected},
          {"reason", people::ConfirmationReasonName(cr.confirmation.reason)},
          {"truth_walker", cr.walker},
          {"box_panorama_px",
           {cr.confirmation.box.panorama.x, cr.confirmation.box.panorama.y,
            cr.confirmation.box.panorama.width, cr.confirmation.box.panorama.height}},
          {"skin_fraction", cr.confirmation.skin_fraction},
          {"head_body_ratio", cr.confirmation.head_body_ratio}};
      if (cr.confirmation.head) d["head_diameter_m"] = cr.confirmation.head->diameter_meters;
      detections.push_back(d);
    }
    nlohmann::json walkers = nlohmann::json::array();
    for (const auto& w : f.walkers) {
      walkers.push_back({{"x_m", w.position.x()},
                         {"y_m", w.position.y()},
                         {"present", w.present},
                         {"beams", w.beams},
                         {"visible", w.visible}});
    }
    nlohmann::json target = nullptr;
    if (fr.target_estimate) {
      target = {{"x_m", fr.target_estimate->x()},
                {"y_m", fr.target_estimate->y()},
                {"detection", fr.target ? nlohmann::json(*fr.target) : nlohmann::json(nullptr)},
                {"correct", fr.target_correct}};
    }
    out.push_back({{"frame", k},
                   {"t_s", f.time_seconds},
                   {"robot", {f.robot.x(), f.robot.y(), f.robot.theta()}},
                   {"detections", detections},
                   {"target", target},
                   {"truth_walkers", walkers}});
  }
  const std::filesystem::path dir(out_dir);
  io::WriteFileAtomically((dir / "frames.json").string(), out.dump(1) + "\n");
  io::WriteFileAtomically((dir / "scenario.json").string(),
                          pipelines::PedestrianCaseToJson(c).dump(2) + "\n");
  const auto counts = [](const metrics::ConfusionCounts& k) {
    return nlohmann::json{
        {"tp", k.tp}, {"tn", k.tn}, {"fp", k.fp}, {"fn", k.fn}, {"acc", k.Accuracy()}};
  };
  const nlohmann::json summary = {{"scenario", c.name},
                                  {"frames", frames.size()},
                                  {"detection", counts(r.detection)},
                                  {"tracking", counts(r.tracking)},
                                  {"ms_per_frame", 1e3 * r.seconds_per_frame}};
  io::WriteFileAtomically((dir / "summary.json").string(), summary.dump(2) + "\n");
  // Contact sheet: every 8th frame's panorama strip (robot's forward half), 2 columns.
  std::vector<cv::Mat> strips;
  for (size_t k = 0; k < frames.size(); k += 8) {
    cv::Mat pano = pipelines::DrawPedestrianFrame(frames[k], r.frames[k]);
    cv::Mat strip;
    cv::resize(pano, strip, cv::Size(pano.cols / 2, pano.rows / 2));
    cv::putText(strip, "frame " + std::to_string(k), cv::Point(6, 16), cv::FONT_HERSHEY_SIMPLEX,
                0.45, cv::Scalar(255, 255, 255), 1);
    strips.push_back(strip);
  }
  if (strips.size() % 2 == 1) strips.push_back(cv::Mat::zeros(strips[0].size(), strips[0].type()));
  std::vector<cv::Mat> rows;
  for (size_t k = 0; k < strips.size(); k += 2) {
    cv::Mat row;
    cv::hconcat(strips[k], strips[k + 1], row);
    rows.push_back(row);
  }
  cv::Mat sheet;
  cv::vconcat(rows, sheet);
  figures::WritePng((dir / "contact-sheet.png").string(), sheet);
  std::cout << c.name << ": " << frames.size() << " frames; detection TP " << r.detection.tp
            << " TN " << r.detection.tn << " FP " << r.detection.fp << " FN " << r.detection.fn
            << " ACC " << r.detection.Accuracy() << "; tracking TP " << r.tracking.tp << " TN "
            << r.tracking.tn << " FP " << r.tracking.fp << " FN " << r.tracking.fn << " ACC "
            << r.tracking.Accuracy() << "; " << 1e3 * r.seconds_per_frame
            << " ms per frame (rendering excluded); wrote " << out_dir << "\n";
}

}  // namespace

void AddTrackCommand(CLI::App& app) {
  struct Args {
    std::string scans;
    std::string truth;
    std::string json;
    std::string frames;
    bool no_ego_motion = false;
    std::string odom;
    std::string scan_topic;
    std::vector<double> laser_pose;
    bool refine = false;
    bool no_static_map = false;
    double confirm_motion_meters = 0.0;
    double clearance_meters = people::LegHeightOptions().clearance_meters;
    bool chest_height = false;
    double static_radius_meters = 0.15;
    double max_range_meters = 8.0;
    std::string scenario;
    std::string out;
    bool full_images = false;
    std::uint64_t seed = 1;
    std::string detector_options;
    std::string tracker_options;
  };
  auto args = std::make_shared<Args>();
  CLI::App* command = app.add_subcommand(
      "track",
      "Detect and track people in laser scans (break-point segmentation, leg clusters, "
      "scan-matched ego-motion, constant-velocity Kalman tracks); with --truth, score them with "
      "CLEAR-MOT (0.75 m match radius, labels matched to scans by equal time)");
  command->add_option("--scans", args->scans,
                      "scan file, one scan per line: t_sec frame_id angle_min angle_increment "
                      "range_min range_max n r1..rn (plain or .gz; ../shared/data/people), or a "
                      "ROS1 .bag (its LaserScan topic, odometry and /tf_static laser mount)");
  AddScanTopicOption(command, &args->scan_topic);
  command->add_option(
      "--scenario", args->scenario, "a simulated target-following case instead of --scans: " + [] {
        std::string known;
        for (const auto& n : pipelines::PedestrianCaseNames()) {
          known += (known.empty() ? "" : ", ") + n;
        }
        return known;
      }());
  command->add_option("--out", args->out,
                      "with --scenario: write frames.json, scenario.json, summary.json and "
                      "contact-sheet.png here");
  command->add_flag("--full-images", args->full_images,
                    "with --scenario: ray-trace whole images (slow) instead of the boxes only");
  command
      ->add_option("--seed", args->seed,
                   "with --scenario: base seed mixed into the case's (1 = the case's own, as in "
                   "omnilrf reproduce)")
      ->capture_default_str();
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
      ->check(NonNegative())
      ->capture_default_str();
  command
      ->add_option("--clearance", args->clearance_meters,
                   "free space (m) a candidate needs around it: no other scan point this close "
                   "(0: off)")
      ->check(NonNegative())
      ->capture_default_str();
  command->add_flag("--chest-height", args->chest_height,
                    "the laser scans at chest height (the thesis' LMS-100 at 0.9 m): one cluster "
                    "as wide as a torso is a person (default: a laser at leg height)");
  command
      ->add_option("--static-radius", args->static_radius_meters,
                   "static-map cue: occupied cells within this distance (m) reject a candidate")
      ->check(NonNegative())
      ->capture_default_str();
  command->add_option("--detector-options", args->detector_options,
                      "key=value,... for the laser person detector, over the flags above "
                      "(listed below)");
  command->add_option("--tracker-options", args->tracker_options,
                      "key=value,... for the Kalman tracker (listed below)");
  command->footer(
      "Detector options (--scans defaults; key=default unit (rule): what it does):\n" +
      core::FormatOptionDocs(core::DocumentOptions(people::LegHeightOptions())) +
      "Tracker options:\n" +
      core::FormatOptionDocs(core::DocumentOptions(pipelines::PeopleTrackingOptions{}.tracker)));
  command->add_flag("--no-ego-motion", args->no_ego_motion,
                    "track in the laser frame (the robot stands still)");
  command
      ->add_option("--max-range", args->max_range_meters,
                   "distance factor: candidates farther than this (m) are dropped")
      ->check(Positive())
      ->capture_default_str();
  command->callback([args] {
    if (!args->scenario.empty()) {
      if (!args->scans.empty()) throw core::InvalidOptions("give --scans or --scenario, not both");
      TrackScenario(args->scenario, args->out, args->full_images, args->seed);
      return;
    }
    if (args->scans.empty())
      throw core::InvalidOptions("track needs --scans FILE or --scenario NAME");
    if (!args->json.empty() && args->truth.empty()) {
      throw core::InvalidOptions("--json needs --truth (the summary is a CLEAR-MOT score)");
    }
    io::ScanRecording recording = io::ReadScanRecording(
        args->scans, {.odometry_path = args->odom, .scan_topic = args->scan_topic});
    const std::vector<io::PeopleScan>& scans = recording.scans;
    // Read the labels before the work, so a bad file fails at once.
    const std::vector<io::PersonLabel> labels =
        args->truth.empty() ? std::vector<io::PersonLabel>{} : io::ReadPersonLabels(args->truth);
    if (!args->truth.empty()) metrics::LabelsByScan(scans, labels, args->truth);
    pipelines::PeopleTrackingOptions options;
    if (!recording.odometry.empty() && !args->no_ego_motion) {
      options.odometry = &recording.odometry;
      options.refine_ego_motion = args->refine;
      options.laser_mount =
          args->laser_pose.size() == 3
              ? core::Pose2(args->laser_pose[0], args->laser_pose[1], args->laser_pose[2])
              : recording.laser_mount;
      std::cout << "ego-motion: odometry " << recording.odometry_source << ", laser at ("
                << options.laser_mount.x() << ", " << options.laser_mount.y() << ", "
                << options.laser_mount.theta() << ") in the base frame"
                << (args->refine ? ", refined by scan matching" : "") << "\n";
    }
    options.ego_motion = !args->no_ego_motion;
    options.static_map_cue = !args->no_static_map;
    options.static_radius_meters = args->static_radius_meters;
    options.tracker.confirm_motion_meters = args->confirm_motion_meters;
    if (args->chest_height) options.detection = people::LaserPeopleOptions{};
    options.detection.clearance_meters = args->clearance_meters;
    options.detection.max_range_meters = args->max_range_meters;
    options.detection =
        core::ParseOptions(args->detector_options, options.detection, "the detector");
    options.tracker = core::ParseOptions(args->tracker_options, options.tracker, "the tracker");
    core::Stopwatch watch;
    const std::vector<pipelines::PeopleFrame> frames = pipelines::TrackPeople(scans, options);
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
    const metrics::PeopleScore score =
        metrics::ScorePeople(scans, pipelines::TracksPerScan(frames), labels, args->truth);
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
      nlohmann::json j = metrics::ToJson(score);
      j["ms_per_frame"] = ms_per_frame;
      io::WriteFileAtomically(args->json, j.dump(2) + "\n");
    }
  });
}

}  // namespace omnilrf::experiments::cli
