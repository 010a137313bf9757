// real-people-tracking: the laser people tracker on the hand-labelled leg_tracker recording
// general_tracking_moving_1 (../shared/data/people), scored with CLEAR-MOT as the benchmark does
// (0.75 m match radius, labels matched to scans by equal time, the labelled window), with an
// ablation: each row adds one part of the pipeline.
#include <filesystem>

#include "experiments/io/people_scans.h"
#include "experiments/metrics/people_tracking.h"
#include "experiments/pipelines/track_people.h"
#include "experiments/tables/real_data.h"
#include "experiments/tables/registry_entries.h"
#include "models/core/timer.h"

namespace omnilrf::experiments::tables {
namespace {

namespace fs = std::filesystem;

constexpr const char* kFolder = "people/general_tracking_moving_1";

io::ResultTable RunRealPeopleTracking(const RunContext& context) {
  if (!RealDataPresent(context, kFolder)) return RealDataNotFound(context, kFolder);
  const fs::path folder = fs::path(context.data_dir) / kFolder;
  const auto scans = io::ReadPeopleScans((folder / "scans.txt.gz").string());
  const std::string labels_path = (folder / "people.txt").string();
  const auto labels = io::ReadPersonLabels(labels_path);
  const io::OdometryTrack odometry = io::ReadOdometryTrack((folder / "odom.txt").string());
  const core::Pose2 mount =
      io::ReadLaserMount((folder / "tf_static.txt").string(), scans.front().frame_id);

  struct Row {
    const char* name;
    pipelines::PeopleTrackingOptions options;
  };
  std::vector<Row> rows;
  pipelines::PeopleTrackingOptions o;
  o.detection = people::LaserPeopleOptions{};
  o.ego_motion = false;
  o.static_map_cue = false;
  rows.push_back({"laser candidates + tracker (laser frame)", o});
  o.ego_motion = true;
  o.odometry = &odometry;
  o.laser_mount = mount;
  rows.push_back({"+ odometry ego-motion (world frame)", o});
  o.detection = people::LegHeightOptions();
  rows.push_back({"+ leg-height rules (legs <= 0.18 m, 0.4 m clear)", o});
  o.static_map_cue = true;
  o.keep_people_out_of_map = false;
  o.leg_pairs_bypass_static_cue = false;
  rows.push_back({"+ static-map cue, people's returns mapped too", o});
  o.keep_people_out_of_map = true;
  o.leg_pairs_bypass_static_cue = true;
  rows.push_back({"+ confirmed people kept out of the map, leg pairs exempt (default)", o});
  o.tracker.confirm_motion_meters = 0.4;
  rows.push_back({"default + motion test (confirm after 0.4 m)", o});
  o.tracker.confirm_motion_meters = 0.0;
  o.tracker.report_misses = 1;
  rows.push_back({"default + coasting tracks reported one missed scan", o});
  o.tracker.report_misses = pipelines::PeopleTrackingOptions{}.tracker.report_misses;
  o.odometry = nullptr;
  rows.push_back({"default, ego-motion by scan matching only", o});

  io::ResultTable r;
  r.table.columns = {"pipeline",           "MOTA",   "MOTP (m)", "identity switches",
                     "false positives",    "misses", "matches",  "MOTA whole scan",
                     "time per frame (ms)"};
  r.timing_columns = {"time per frame (ms)"};
  for (size_t k = 0; k < rows.size(); ++k) {
    core::Stopwatch watch;
    const auto frames = pipelines::TrackPeople(scans, rows[k].options);
    const double ms = 1e3 * watch.ElapsedSeconds() / static_cast<double>(scans.size());
    const metrics::PeopleScore score =
        metrics::ScorePeople(scans, pipelines::TracksPerScan(frames), labels, labels_path);
    const auto& m = score.mot;
    r.table.AddRow({std::string(rows[k].name), m.mota(), m.motp_m(), std::int64_t{m.id_switches},
                    std::int64_t{m.false_positives}, std::int64_t{m.misses},
                    std::int64_t{m.matches}, score.mot_whole_scan.mota(), ms});
    context.progress(static_cast<double>(k + 1) / static_cast<double>(rows.size()));
  }
  r.notes = {
      "CLEAR-MOT (Bernardin & Stiefelhagen 2008) over the labelled window of "
      "general_tracking_moving_1 (scans 133..404, 153 labelled people in 123 of 272 scans; a scan "
      "of the window without a label has nobody visible), match radius 0.75 m, as the leg_tracker "
      "benchmark scores trackers (Leigh et al., ICRA 2015).",
      "Published over all of that benchmark's moving-robot recordings (indicative only for one "
      "recording): MOTA -22.5 % (ROS leg_detector), 11.2 % and 10.2 % (the paper's two trackers), "
      "MOTP 0.15-0.27 m. The issue's bound is MOTA >= 0.20.",
      "Scored in the annotated field of view (MOT benchmarks' don't-care region): the labels "
      "span bearings -81..22 deg of the laser's -135..135 deg, widened by 5 deg; tracks outside "
      "are neither right nor wrong. Evidence that the annotators labelled only the front: "
      "labelled walkers who pass the wheelchair are tracked on, unlabelled, behind it. 'MOTA "
      "whole scan' scores every track as if the whole scan were annotated.",
      "About two thirds of the labels (ids 1000-1006) are people standing still (0.1-0.4 m of "
      "motion in 2-4 s) while the robot passes them: a motion test loses them, and a static map "
      "that takes in their returns turns them into furniture within a few scans. Keeping "
      "confirmed people out of the map (thesis section 4.3.4, turned on the cue itself) and "
      "exempting leg pairs keeps them; the free-space test and leg-only clusters keep furniture "
      "and wall pieces out.",
      "A track is reported in the scans that saw it (a coasting track lives on, predicted, but is "
      "not reported): the benchmark labels exactly the people a scan shows, so a prediction "
      "through a miss either duplicates a person the scan did not show or sits beside one it "
      "did (the coasting row).",
      "No thesis table: the thesis measures detection on its own recordings (Tables 5.11-5.14)."};
  r.config = {{"folder", kFolder},
              {"match_radius_m", 0.75},
              {"max_range_m", pipelines::PeopleTrackingOptions{}.detection.max_range_meters}};
  return r;
}

}  // namespace

Experiment RealPeopleTracking() {
  return {"real-people-tracking",
          "Laser people tracking on the labelled leg_tracker recording (CLEAR-MOT, ablation)",
          RunRealPeopleTracking};
}

}  // namespace omnilrf::experiments::tables
