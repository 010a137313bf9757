#include "experiments/pipelines/track_people.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>

#include "models/core/error.h"
#include "models/maps/dynamic_map.h"
#include "solvers/incremental_localizer.h"
#include "solvers/registry.h"

namespace omnilrf::pipelines {

namespace {}  // namespace

std::vector<PeopleFrame> TrackPeople(
    const std::vector<io::PeopleScan>& scans, const PeopleTrackingOptions& options,
    const std::function<void(size_t scan, const maps::DynamicMap& map)>& on_map) {
  std::vector<PeopleFrame> frames(scans.size());
  // Pass 1: candidates and the ego-motion (the candidates' beams left out of the match: what
  // walks is not the static world). No odometry: the prediction is the previous pose.
  std::unique_ptr<solvers::IncrementalLocalizer> localizer;
  const bool have_odometry = options.odometry != nullptr && !options.odometry->empty();
  if (options.ego_motion && (!have_odometry || options.refine_ego_motion)) {
    solvers::IncrementalLocalizerOptions localizer_options;
    localizer_options.max_range_meters = options.detection.max_range_meters + 2.0;
    localizer = std::make_unique<solvers::IncrementalLocalizer>(
        solvers::CreateScanMatcher(options.matcher), localizer_options);
  }
  std::vector<sensors::LaserScan> laser;
  std::vector<core::Pose2> poses;
  laser.reserve(scans.size());
  for (size_t k = 0; k < scans.size(); ++k) {
    PeopleFrame& frame = frames[k];
    frame.time_seconds = scans[k].scan.time;
    frame.candidates = people::DetectPeople(scans[k].scan, options.detection);
    const core::Pose2 predicted =
        have_odometry && options.ego_motion
            ? options.odometry->At(frame.time_seconds) * options.laser_mount
            : core::Pose2();
    frame.ego = predicted;
    if (localizer) {
      const solvers::LocalizedPose& pose =
          localizer->AddScan(scans[k].scan, predicted,
                             people::CandidateBeamMask(scans[k].scan.size(), frame.candidates));
      frame.ego = pose.pose;
      frame.ego_matched = pose.matched;
    }
    laser.push_back(scans[k].scan);
    poses.push_back(frame.ego);
  }
  // Pass 2: the static-map cue and the tracker.
  std::optional<maps::DynamicMap> map;
  if (options.static_map_cue && !scans.empty()) {
    maps::DynamicMapOptions map_options;
    map_options.grid.resolution_meters = options.map_resolution_meters;
    map_options.grid.max_range_meters = options.detection.max_range_meters + 2.0;
    map.emplace(maps::BoundsOfScans(laser, poses, map_options.grid.max_range_meters, 1.0),
                map_options);
  }
  people::PeopleTracker tracker(options.tracker);
  const auto near_confirmed = [&](const Eigen::Vector2d& p, double dt, double radius) {
    for (const people::PersonTrack& t : tracker.tracks()) {
      if (t.confirmed && (t.position + dt * t.velocity - p).norm() <= radius) return true;
    }
    return false;
  };
  for (size_t k = 0; k < scans.size(); ++k) {
    PeopleFrame& frame = frames[k];
    const double dt = k == 0 ? 0.0 : scans[k].scan.time - scans[k - 1].scan.time;
    std::vector<Eigen::Vector2d> world;
    std::vector<const people::PersonCandidate*> kept;
    for (const people::PersonCandidate& c : frame.candidates) {
      const Eigen::Vector2d p = frame.ego.TransformPoint(c.position);
      const bool exempt =
          (options.leg_pairs_bypass_static_cue && c.legs == 2) ||
          (options.keep_people_out_of_map && near_confirmed(p, dt, options.keep_radius_meters));
      if (map && !exempt &&
          map->static_map().AnyProbabilityWithin(p, options.static_radius_meters,
                                                 options.static_probability)) {
        ++frame.static_rejected;
        continue;
      }
      world.push_back(p);
      kept.push_back(&c);
    }
    tracker.Step(scans[k].scan.time, world);
    if (map) {
      std::vector<people::PersonCandidate> people_seen;
      if (options.keep_people_out_of_map) {
        for (size_t w = 0; w < world.size(); ++w) {
          // Seen this frame at this candidate: the track's update sits within its measurement.
          for (const people::PersonTrack& t : tracker.tracks()) {
            if (t.confirmed && t.misses == 0 && (t.position - world[w]).norm() <= 0.3) {
              people_seen.push_back(*kept[w]);
              break;
            }
          }
        }
      }
      // The people seen are a moving object in the dynamic map and never static (§4.3.4).
      map->InsertScan(scans[k].scan, frame.ego, {},
                      people_seen.empty()
                          ? std::vector<bool>{}
                          : people::CandidateBeamMask(scans[k].scan.size(), people_seen));
      if (on_map) on_map(k, *map);
    }
    const core::Pose2 to_laser = frame.ego.Inverse();
    for (const people::PersonTrack& t : tracker.Reported()) {
      frame.tracks.push_back({t.id, to_laser.TransformPoint(t.position)});
    }
  }
  return frames;
}

std::vector<std::vector<MotObject>> TracksPerScan(const std::vector<PeopleFrame>& frames) {
  std::vector<std::vector<MotObject>> tracks;
  tracks.reserve(frames.size());
  for (const PeopleFrame& f : frames) tracks.push_back(f.tracks);
  return tracks;
}

}  // namespace omnilrf::pipelines
