// The thesis' robot end to end (thesis Ch. 4 as one system, §5.5.3/§5.6's missions): per frame
//
//   wheel odometry (slipping, the Pioneer 3-DX model of Tables 5.7/5.8)
//   → laser candidates: break-point segmentation, size tests and the 8 m range gate (§4.3.1),
//     minus those on cells the static map holds occupied (unless on the tracked target), each
//     flagged when it lies on the dynamic map's cells (Fig. 5.36)
//   → image confirmation (panorama box, Hough head, head/body ratio, skin; §4.3.2–4.3.3) through
//     the rig given (the calibration chain's, or the truth for the idealised rows)
//   → incremental localiser (any registered solver; the confirmed pedestrians' beams left out of
//     matching, §4.3.4, unless filtering is off)
//   → static + dynamic map (Wolf & Sukhatme; the confirmed pedestrians' beams never become static
//     and are dynamic, §4.3.4; without filtering the plain Table 3.2 model)
//   → target tracker at the estimated pose
//   → the follow controller, steered by the tracker's estimate in the robot's own (estimated)
//     frame: the command it computes is executed by the true robot, so a tracking or localisation
//     error moves the robot as it did the thesis'.
//
// Everything is scored against the simulation's truth (positions of walkers, the true pose),
// never fed back: localisation error (Eq. 5.5), detection and tracking counts (Eq. 5.9) per
// candidate and per frame, dynamic-map precision (share of this frame's dynamic end cells within
// 0.2 m of a walker's body) and recall (share of walkers in view, ≤ 8 m with ≥ 3 beams, with a
// dynamic end cell within 0.3 m of the body), and the share of the static map's occupied cells
// that a walker occupied.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "experiments/pipelines/pedestrian_cases.h"
#include "models/core/option_schema.h"
#include "models/maps/dynamic_map.h"
#include "models/people/image_confirmation.h"
#include "models/world/robot.h"
#include "models/world/scenario.h"
#include "solvers/incremental_localizer.h"

namespace omnilrf::pipelines {

enum class PoseSource { kEstimated, kTruth };
const char* PoseSourceName(PoseSource source);

struct RobotOptions {
  PoseSource pose_source = PoseSource::kEstimated;
  // Leave the confirmed pedestrians out of matching and out of the static map (§4.3.4). Without
  // it the people enter the static map, where the static-map cue would then reject them as
  // structure (the robot loses its target at once): the cue is off too, so that the two runs
  // differ in matching and mapping only.
  bool filter_people = true;
  // Point-to-line ICP. The thesis' choice, PSO (and every solver on the distance field), is
  // biased along this corridor: beyond ~10 m the wall samples at grazing incidence are farther
  // apart than the field's segment gap and stay dots, and a scan taken farther along puts its
  // dots at the same beam angles, so the cost pulls each match forward (measured: `filter-people`
  // and `fig-5.28-5.30` hold the PSO rows). Point-to-line costs follow the wall instead.
  std::string solver = "icp-line";
  std::string solver_options;
  solvers::IncrementalLocalizerOptions localizer = DefaultLocalizerOptions();
  PedestrianPipelineOptions people;
  world::OdometryErrorOptions odometry = world::OdometryErrorOptions::Pioneer3DxMingDa4F();
  maps::DynamicMapOptions map = DefaultMapOptions();
  // The static-map cue: a candidate within this of a cell the static map holds occupied
  // (p ≥ occupied threshold) is structure, not a person — unless it lies within
  // person_exempt_radius_m of the tracked target's estimate or of the prediction of a person the
  // image confirmed before (pipeline.ConfirmedPeopleAt): a person walking along a wall or past a
  // pillar is the same person there.
  double static_cue_radius_m = 0.15;
  double person_exempt_radius_m = 0.6;
  bool full_images = true;  // whole-frame renders (false: only the candidates' boxes)
  int max_frames = 0;       // > 0: stop after this many frames
  std::function<void(double)> progress = [](double) {};

  static maps::DynamicMapOptions DefaultMapOptions();
  // The localiser's defaults plus fusion with the odometry: the simulated Pioneer's odometry
  // (world::OdometryErrorOptions::Pioneer3DxMingDa4F) drifts sideways by a few cm per metre, so
  // 5 cm/m. Without it one bad match in a crowd (a corridor is weak along its length) moves the
  // estimate by 0.2 m and nothing undoes it.
  static solvers::IncrementalLocalizerOptions DefaultLocalizerOptions();
};

struct RobotFrame {
  double time_seconds = 0.0;
  core::Pose2 truth, odometry, estimate;  // the LRF (= robot) pose, world frame
  bool matched = false;
  int candidates_dropped_static = 0;  // by the static-map cue
  int candidates_on_dynamic = 0;      // candidates on the dynamic map's cells
};

struct DynamicMapScore {
  std::int64_t dynamic_cells = 0;    // dynamic end cells counted over all frames
  std::int64_t on_walker_cells = 0;  // ... within 0.2 m of a walker's body
  std::int64_t walkers_in_view = 0;  // (walker, frame) pairs in view
  std::int64_t walkers_found = 0;    // ... with a dynamic end cell within 0.3 m
  double precision() const;
  double recall() const;
};

struct RobotRun {
  PedestrianCase scenario;
  PoseSource pose_source = PoseSource::kEstimated;
  bool filter_people = true;
  std::string solver;
  std::vector<RobotFrame> frames;
  PipelineResult people;             // detection and tracking, per candidate and per frame
  world::ErrorSummary localisation;  // Eq. 5.5 over the frames
  DynamicMapScore dynamic_map;
  std::int64_t static_occupied_cells = 0;
  // Occupied cells a walker's body (+ 0.1 m) covered and no beam of the scene's structure hit
  // (at the true pose, grown by 0.1 m): the cells the walkers put into the static map.
  std::int64_t static_walker_cells = 0;
  double walker_cell_share() const;
  std::optional<maps::DynamicMap> map;
  cv::Mat dynamic_trail;  // per cell the largest p(D) seen over the run (8-bit, map geometry)
  double pipeline_seconds_per_frame = 0.0;  // rendering excluded
  std::vector<int> contact_frames;          // frames drawn on the contact sheet
  std::vector<cv::Mat> contact_panoramas;   // DrawPedestrianFrame of those frames
};

// Runs `c` with its robot driven by the pipeline; `rig` is what the confirmation uses (the
// renders always use the truth). Throws core::InvalidOptions for bad options.
RobotRun RunRobot(const PedestrianCase& c, const people::ConfirmationRig& rig,
                  const RobotOptions& options = {});

// summary.json's keys of a run (`omnilrf run`): scenario, pose_source, filter_people, solver,
// frames, localisation {mean_error_m, sd_error_m, max_error_m, matched_share}, detection and
// tracking {tp, tn, fp, fn, acc}, detection_per_frame and tracking_per_frame {acc, frames},
// dynamic_map {precision, recall, dynamic_cells, walkers_in_view}, static_map
// {walker_cell_share, occupied_cells}, ms_per_frame (the pipeline, rendering excluded).
nlohmann::json ToJson(const RobotRun& run);

// A map picture, kMapImageScale pixels per cell, north up: the static map (free white, occupied
// black, unknown gray) or, with `dynamic_trail` (8-bit p(D) per cell, the map's geometry), the
// static map faded and the cells whose trail reached `dynamic_threshold` in red.
inline constexpr int kMapImageScale = 4;
cv::Mat DrawMapImage(const maps::OccupancyGrid& static_map, const cv::Mat& dynamic_trail = {},
                     double dynamic_threshold = 0.8);
// The pixel of a world point in DrawMapImage's picture.
cv::Point MapImagePixel(const maps::OccupancyGrid& grid, const Eigen::Vector2d& point);

// The static map (free white, occupied black, unknown gray) with the walkers' true paths in
// light blue, the true trajectory green and the estimate red; the dynamic map's trail (p(D) ≥
// occupied threshold in red over the static map in light gray) with the same trajectories.
cv::Mat DrawStaticMap(const RobotRun& run);
cv::Mat DrawDynamicMap(const RobotRun& run);
// Every contact frame's panorama stacked, each labelled with its frame number.
cv::Mat DrawContactSheet(const RobotRun& run);

}  // namespace omnilrf::pipelines
