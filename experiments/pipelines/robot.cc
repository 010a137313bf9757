#include "experiments/pipelines/robot.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "models/core/error.h"
#include "models/core/rng.h"
#include "models/core/timer.h"
#include "models/world/scripted_walker.h"
#include "solvers/registry.h"

namespace omnilrf::pipelines {
namespace {

using V = Eigen::Vector2d;

// Distance from a point to a walker's body (its circle at the LRF's height), 0 inside.
double BodyDistance(const V& point, const WalkerTruth& w) {
  return std::max(0.0, (point - w.position).norm() - w.radius_meters);
}

// The beams of the detections of `fr` (the confirmed pedestrians).
std::vector<bool> DetectedBeams(size_t beams, const FrameResult& fr) {
  std::vector<people::PersonCandidate> detected;
  for (const CandidateResult& cr : fr.candidates) {
    if (cr.detected) detected.push_back(cr.candidate);
  }
  return people::CandidateBeamMask(beams, detected);
}

// The corridor's grid: the scene's elements plus a margin, at the options' resolution.
maps::GridBounds SceneBounds(const world::Scene& scene) {
  V lo(1e9, 1e9), hi(-1e9, -1e9);
  const auto add = [&](const V& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  for (const world::Element& e : scene.elements()) {
    for (const V& p : e.points_meters) add(p);
    if (e.points_meters.empty()) add(e.center_meters);
  }
  return {.min_meters = lo - V(1.0, 1.0), .max_meters = hi + V(1.0, 1.0)};
}

}  // namespace

const char* PoseSourceName(PoseSource source) {
  return source == PoseSource::kEstimated ? "estimated" : "truth";
}

maps::DynamicMapOptions RobotOptions::DefaultMapOptions() {
  maps::DynamicMapOptions options;
  // 10 cm: a walker's body (0.4 m) spans a few cells; finer cells make the LMS-100's noise on
  // walls read as free → occupied (false dynamic cells).
  options.grid.resolution_meters = 0.10;
  options.grid.max_range_meters = 10.0;  // the 8 m gate plus the walls beside it
  return options;
}

solvers::IncrementalLocalizerOptions RobotOptions::DefaultLocalizerOptions() {
  solvers::IncrementalLocalizerOptions options;
  options.odometry_sigma_per_meter = 0.05;
  return options;
}

double DynamicMapScore::precision() const {
  return dynamic_cells > 0
             ? static_cast<double>(on_walker_cells) / static_cast<double>(dynamic_cells)
             : 0.0;
}
double DynamicMapScore::recall() const {
  return walkers_in_view > 0
             ? static_cast<double>(walkers_found) / static_cast<double>(walkers_in_view)
             : 0.0;
}
double RobotRun::walker_cell_share() const {
  return static_occupied_cells > 0
             ? static_cast<double>(static_walker_cells) / static_cast<double>(static_occupied_cells)
             : 0.0;
}

RobotRun RunRobot(const PedestrianCase& c, const people::ConfirmationRig& rig,
                  const RobotOptions& options) {
  options.localizer.Validate();
  options.map.Validate();
  PedestrianWorld world_sim(c, {.full_images = options.full_images});
  PedestrianPipeline pipeline(c, rig, options.people, /*keep_crops=*/false);
  solvers::IncrementalLocalizer localizer(
      solvers::CreateScanMatcher(options.solver, options.solver_options), options.localizer,
      c.robot_start);
  world::WheelOdometry odometry(world::DifferentialDriveGeometry::Pioneer3Dx(), options.odometry,
                                c.robot_start, core::DeriveSeed(c.seed, "robot-odometry"));
  RobotRun run{.scenario = c,
               .pose_source = options.pose_source,
               .filter_people = options.filter_people,
               .solver = options.solver,
               .map = maps::DynamicMap(SceneBounds(world_sim.scene()), options.map)};
  maps::DynamicMap& map = *run.map;
  const maps::OccupancyGrid& dynamic = map.dynamic_map();
  const double occupied = options.map.grid.occupied_threshold;
  cv::Mat trail = cv::Mat::zeros(dynamic.height(), dynamic.width(), CV_8UC1);
  // Every cell a walker's body covered at some frame (for the static map's walker share), and
  // every cell the scene's structure returned a beam from at the true pose: a wall a walker
  // brushed past is the wall's cell, not the walker's.
  cv::Mat walked = cv::Mat::zeros(dynamic.height(), dynamic.width(), CV_8UC1);
  cv::Mat structure = cv::Mat::zeros(dynamic.height(), dynamic.width(), CV_8UC1);

  const int frames = options.max_frames > 0 ? std::min(options.max_frames, c.frames) : c.frames;
  const int sheet_every = std::max(1, frames / 8);
  core::Pose2 truth = c.robot_start, estimate = c.robot_start;
  std::optional<V> target;  // the tracker's last estimate of the target (world, robot's frame)
  double pipeline_seconds = 0.0;
  std::vector<double> errors;
  for (int k = 0; k < frames; ++k) {
    // Control: the robot computes its step in its own (estimated) frame; the true robot executes
    // the same motion, and the wheels report it with their errors.
    if (k > 0 && target) {
      const core::Pose2 belief = options.pose_source == PoseSource::kEstimated ? estimate : truth;
      const core::Pose2 command =
          world::FollowStep(belief, *target, c.frame_period_seconds, c.follow);
      const core::Pose2 next = truth * (belief.Inverse() * command);
      odometry.Step(truth, next);
      truth = next;
    }
    PedestrianFrame frame = world_sim.Frame(k, truth);
    const core::Stopwatch watch;
    const core::Pose2 odometry_pose = odometry.pose();
    // The prediction the localiser will start from: the last estimate moved by the odometry.
    const core::Pose2 predicted =
        options.pose_source == PoseSource::kEstimated
            ? (run.frames.empty()
                   ? c.robot_start
                   : estimate * (run.frames.back().odometry.Inverse() * odometry_pose))
            : truth;
    RobotFrame rf{.time_seconds = frame.time_seconds, .truth = truth, .odometry = odometry_pose};

    // Laser candidates: segmentation + size + range gate, then the static-map cue.
    std::vector<people::PersonCandidate> candidates;
    std::vector<bool> on_static;  // kept only for being near a person
    std::vector<V> people_seen = pipeline.ConfirmedPeopleAt(frame.time_seconds);
    if (target) people_seen.push_back(*target);
    for (const people::PersonCandidate& cand :
         people::DetectPeople(frame.scan, options.people.laser)) {
      const V at = predicted.TransformPoint(cand.position);
      const bool on_person = std::any_of(people_seen.begin(), people_seen.end(), [&](const V& p) {
        return (at - p).norm() <= options.person_exempt_radius_m;
      });
      bool static_cells = false;
      if (dynamic.AnyProbabilityWithin(at, options.static_cue_radius_m, occupied)) {
        ++rf.candidates_on_dynamic;
      } else if (options.filter_people &&
                 map.static_map().AnyProbabilityWithin(at, options.static_cue_radius_m, occupied)) {
        if (!on_person) {
          ++rf.candidates_dropped_static;
          continue;
        }
        static_cells = true;
      }
      candidates.push_back(cand);
      on_static.push_back(static_cells);
    }
    FrameResult fr = pipeline.Detect(frame, candidates);
    // Structure the target passes (a pillar it hides behind) is confirmed by the image alone: the
    // target's laser track slides onto it and would carry the label.
    for (size_t i = 0; i < on_static.size(); ++i) fr.candidates[i].static_structure = on_static[i];
    pipeline.ConfirmByTracks(frame, predicted, &fr);
    const std::vector<bool> people_beams =
        options.filter_people ? DetectedBeams(frame.scan.size(), fr) : std::vector<bool>{};

    if (options.pose_source == PoseSource::kEstimated) {
      const solvers::LocalizedPose& p = localizer.AddScan(frame.scan, odometry_pose, people_beams);
      estimate = p.pose;
      rf.matched = p.matched;
    } else {
      estimate = truth;
    }
    rf.estimate = estimate;
    map.InsertScan(frame.scan, estimate, {}, people_beams);
    pipeline.Track(frame, estimate, std::move(fr));
    pipeline_seconds += watch.ElapsedSeconds();
    if (const auto& e = pipeline.result().frames.back().target_estimate) target = *e;

    // Scores (truth side, not timed).
    errors.push_back((V(truth.x(), truth.y()) - V(estimate.x(), estimate.y())).norm());
    std::vector<bool> found(frame.walkers.size(), false);
    for (size_t b = 0; b < frame.scan.size(); ++b) {
      if (!frame.scan.IsValid(b) || frame.scan.ranges[b] > options.map.grid.max_range_meters) {
        continue;
      }
      int i = 0, j = 0;
      const V point = frame.scan.Point(b);
      const V hit = truth.TransformPoint(point);
      if (std::none_of(
              frame.walkers.begin(), frame.walkers.end(),
              [&](const WalkerTruth& w) { return w.present && BodyDistance(hit, w) <= 0.1; }) &&
          dynamic.WorldToCell(hit, &i, &j)) {
        structure.at<std::uint8_t>(j, i) = 255;
      }
      if (!dynamic.WorldToCell(estimate.TransformPoint(point), &i, &j)) continue;
      const double pd = dynamic.Probability(i, j);
      trail.at<std::uint8_t>(j, i) =
          std::max(trail.at<std::uint8_t>(j, i), static_cast<std::uint8_t>(std::lround(255 * pd)));
      if (pd < occupied) continue;
      // In the world the cell truly is (the estimate's error is part of the map's).
      const V cell = dynamic.CellCenter(i, j);
      ++run.dynamic_map.dynamic_cells;
      bool on_walker = false;
      for (size_t w = 0; w < frame.walkers.size(); ++w) {
        if (!frame.walkers[w].present) continue;
        const double d = BodyDistance(cell, frame.walkers[w]);
        on_walker |= d <= 0.2;
        if (d <= 0.3) found[w] = true;
      }
      if (on_walker) ++run.dynamic_map.on_walker_cells;
    }
    for (size_t w = 0; w < frame.walkers.size(); ++w) {
      const WalkerTruth& wt = frame.walkers[w];
      if (!wt.present) continue;
      if (wt.visible) {
        ++run.dynamic_map.walkers_in_view;
        if (found[w]) ++run.dynamic_map.walkers_found;
      }
      dynamic.AnyCellWithin(wt.position, wt.radius_meters + 0.1, [&](int i, int j) {
        walked.at<std::uint8_t>(j, i) = 255;
        return false;
      });
    }
    if (k % sheet_every == 0 && run.contact_panoramas.size() < 8) {
      run.contact_frames.push_back(k);
      run.contact_panoramas.push_back(DrawPedestrianFrame(frame, pipeline.result().frames.back()));
    }
    run.frames.push_back(rf);
    options.progress(static_cast<double>(k + 1) / frames);
  }
  // The structure's cells grown by the map's own blur (the estimate's error and the grid's
  // rasterisation: 0.1 m either side).
  const int grow = std::max(1, static_cast<int>(std::lround(0.1 / dynamic.resolution_meters())));
  cv::dilate(structure, structure,
             cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * grow + 1, 2 * grow + 1)));
  const maps::OccupancyGrid& static_map = map.static_map();
  for (int j = 0; j < static_map.height(); ++j) {
    for (int i = 0; i < static_map.width(); ++i) {
      if (static_map.State(i, j) != maps::CellState::kOccupied) continue;
      ++run.static_occupied_cells;
      if (walked.at<std::uint8_t>(j, i) && !structure.at<std::uint8_t>(j, i)) {
        ++run.static_walker_cells;
      }
    }
  }
  run.people = std::move(pipeline.result());
  run.localisation = world::SummarizeErrors(errors);
  run.dynamic_trail = trail;
  run.pipeline_seconds_per_frame = frames > 0 ? pipeline_seconds / frames : 0.0;
  return run;
}

namespace {

nlohmann::json Median(std::vector<double> values) {
  if (values.empty()) return nullptr;
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

}  // namespace

nlohmann::json ToJson(const RobotRun& run) {
  const auto counts = [](const metrics::ConfusionCounts& k) {
    return nlohmann::json{
        {"tp", k.tp}, {"tn", k.tn}, {"fp", k.fp}, {"fn", k.fn}, {"acc", k.Accuracy()}};
  };
  const auto share = [](std::int64_t part, std::int64_t all) {
    return all > 0 ? static_cast<double>(part) / static_cast<double>(all) : 0.0;
  };
  std::int64_t matched = 0, dropped_static = 0, on_dynamic = 0, missed = 0;
  for (const RobotFrame& f : run.frames) {
    matched += f.matched ? 1 : 0;
    dropped_static += f.candidates_dropped_static;
    on_dynamic += f.candidates_on_dynamic;
  }
  // Why candidates within the range gate were rejected, and the walkers no candidate found.
  nlohmann::json rejected = nlohmann::json::object();
  std::vector<double> person_skin;  // skin fractions of the people the skin test rejected
  for (const FrameResult& f : run.people.frames) {
    missed += f.missed_walkers;
    for (const CandidateResult& c : f.candidates) {
      if (c.detected) continue;
      if (c.walker >= 0 && c.confirmation.reason == people::ConfirmationReason::kNoSkin) {
        person_skin.push_back(c.confirmation.skin_fraction);
      }
      const std::string reason = people::ConfirmationReasonName(c.confirmation.reason);
      const std::string key = reason + (c.walker >= 0 ? " (person)" : " (no person)");
      rejected[key] = rejected.value(key, 0) + 1;
    }
  }
  const auto frames = static_cast<std::int64_t>(run.frames.size());
  return {{"scenario", run.scenario.name},
          {"pose_source", PoseSourceName(run.pose_source)},
          {"filter_people", run.filter_people},
          {"solver", run.solver},
          {"seed", run.scenario.seed},
          {"frames", frames},
          {"localisation",
           {{"mean_error_m", run.localisation.mean_meters},
            {"sd_error_m", run.localisation.sd_meters},
            {"max_error_m", run.localisation.max_meters},
            {"matched_share", share(matched, frames)}}},
          {"detection", counts(run.people.detection)},
          {"candidates",
           {{"dropped_by_static_map", dropped_static},
            {"on_dynamic_cells", on_dynamic},
            {"rejected", rejected},
            {"walkers_without_candidate", missed},
            {"rejected_people_median_skin_fraction", Median(person_skin)}}},
          {"detection_per_frame",
           {{"acc", share(run.people.detection_frames_right, frames)}, {"frames", frames}}},
          {"tracking", counts(run.people.tracking)},
          {"tracking_per_frame",
           {{"acc", share(run.people.tracking_frames_right, run.people.tracked_frames)},
            {"frames", run.people.tracked_frames}}},
          {"dynamic_map",
           {{"precision", run.dynamic_map.precision()},
            {"recall", run.dynamic_map.recall()},
            {"dynamic_cells", run.dynamic_map.dynamic_cells},
            {"walkers_in_view", run.dynamic_map.walkers_in_view}}},
          {"static_map",
           {{"walker_cell_share", run.walker_cell_share()},
            {"occupied_cells", run.static_occupied_cells}}},
          {"ms_per_frame", 1e3 * run.pipeline_seconds_per_frame}};
}

cv::Point MapImagePixel(const maps::OccupancyGrid& grid, const V& p) {
  const V rel = (p - grid.origin()) / grid.resolution_meters();
  return cv::Point(static_cast<int>(std::lround(rel.x() * kMapImageScale)),
                   static_cast<int>(std::lround((grid.height() - rel.y()) * kMapImageScale)));
}

cv::Mat DrawMapImage(const maps::OccupancyGrid& grid, const cv::Mat& dynamic_trail,
                     double dynamic_threshold) {
  cv::Mat gray(grid.height(), grid.width(), CV_8UC1);
  const maps::GrayImage image = grid.ToImage();
  std::copy(image.pixels.begin(), image.pixels.end(), gray.data);
  cv::Mat canvas;
  if (!dynamic_trail.empty()) {
    // Light background: the static map faded, the dynamic trail in red.
    gray.convertTo(gray, -1, 0.35, 160.0);
    cv::cvtColor(gray, canvas, cv::COLOR_GRAY2BGR);
    const auto threshold = static_cast<std::uint8_t>(std::lround(255 * dynamic_threshold));
    for (int j = 0; j < grid.height(); ++j) {
      for (int i = 0; i < grid.width(); ++i) {
        if (dynamic_trail.at<std::uint8_t>(j, i) >= threshold) {
          canvas.at<cv::Vec3b>(grid.height() - 1 - j, i) = cv::Vec3b(30, 30, 220);
        }
      }
    }
  } else {
    cv::cvtColor(gray, canvas, cv::COLOR_GRAY2BGR);
  }
  cv::resize(canvas, canvas, cv::Size(), kMapImageScale, kMapImageScale, cv::INTER_NEAREST);
  return canvas;
}

namespace {

cv::Mat MapCanvas(const RobotRun& run, bool dynamic_overlay) {
  const maps::OccupancyGrid& grid = run.map->static_map();
  cv::Mat canvas = DrawMapImage(grid, dynamic_overlay ? run.dynamic_trail : cv::Mat(),
                                run.map->options().grid.occupied_threshold);
  const auto line = [&](const std::vector<V>& points, const cv::Scalar& colour) {
    for (size_t k = 1; k < points.size(); ++k) {
      cv::line(canvas, MapImagePixel(grid, points[k - 1]), MapImagePixel(grid, points[k]), colour,
               1, cv::LINE_AA);
    }
  };
  for (const world::ScriptedWalker& w : run.scenario.walkers) {
    std::vector<V> path;
    for (const auto& [t, p] : w.keyframes) path.push_back(p);
    line(path, cv::Scalar(230, 180, 90));
  }
  std::vector<V> truth, estimate;
  for (const RobotFrame& f : run.frames) {
    truth.emplace_back(f.truth.x(), f.truth.y());
    estimate.emplace_back(f.estimate.x(), f.estimate.y());
  }
  line(truth, cv::Scalar(0, 170, 0));
  line(estimate, cv::Scalar(0, 0, 255));
  return canvas;
}

}  // namespace

cv::Mat DrawStaticMap(const RobotRun& run) { return MapCanvas(run, false); }
cv::Mat DrawDynamicMap(const RobotRun& run) { return MapCanvas(run, true); }

cv::Mat DrawContactSheet(const RobotRun& run) {
  if (run.contact_panoramas.empty()) return cv::Mat::zeros(16, 16, CV_8UC3);
  std::vector<cv::Mat> rows;
  for (size_t k = 0; k < run.contact_panoramas.size(); ++k) {
    cv::Mat row = run.contact_panoramas[k].clone();
    cv::putText(row, "frame " + std::to_string(run.contact_frames[k]), cv::Point(6, 18),
                cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
    rows.push_back(row);
  }
  cv::Mat sheet;
  cv::vconcat(rows, sheet);
  return sheet;
}

}  // namespace omnilrf::pipelines
