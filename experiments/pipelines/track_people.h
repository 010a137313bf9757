// The laser people-tracking pipeline (scored by experiments/metrics/people_tracking.h on the
// leg_tracker benchmark of Leigh et al. 2015, ../shared/data/people):
//   per scan: laser pre-detection (models/people/laser_people.h) → ego-motion by incremental
//   scan matching against the scan's static part (the candidates' beams left out; no odometry
//   needed, so it works for any scan file) → candidates moved into that world frame → the
//   static-map cue (candidates on what the map holds static are dropped) → the
//   constant-velocity Kalman tracker (models/people/people_tracker.h) → confirmed tracks moved
//   back into the laser frame, where the truth is.
#pragma once

#include <functional>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "experiments/io/carmen_log.h"
#include "experiments/io/people_scans.h"
#include "experiments/metrics/clear_mot.h"
#include "models/core/pose2.h"
#include "models/maps/dynamic_map.h"
#include "models/people/laser_people.h"
#include "models/people/people_tracker.h"

namespace omnilrf::pipelines {

namespace io = experiments::io;
namespace metrics = experiments::metrics;
using metrics::MotObject;

struct PeopleTrackingOptions {
  people::LaserPeopleOptions detection = people::LegHeightOptions();
  // Reported per scan: the confirmed tracks this scan saw (report_misses 0). A track coasting
  // through a miss lives on (it is predicted and re-associated), but what the scan does not show
  // is not reported as seen — the leg_tracker benchmark labels exactly the people a scan shows
  // (three points within 0.13 m), and a follower that needs the prediction reads tracks().
  people::PeopleTrackerOptions tracker = {
      .confirm_hits = 4, .confirm_motion_meters = 0.0, .report_misses = 0};
  bool ego_motion = true;  // false: track in the laser frame (a standing robot)
  // Wheel odometry of the robot base (optional): with it, the ego-motion is odometry(t) ·
  // laser_mount, refined by scan matching when refine_ego_motion is set; without it, scan
  // matching alone (the prediction being the previous pose).
  const io::OdometryTrack* odometry = nullptr;
  core::Pose2 laser_mount;  // the laser's pose in the base frame
  bool refine_ego_motion = false;
  // The dynamic-map cue (thesis §3.3.2, Wolf & Sukhatme 2004): a candidate within
  // static_radius_meters of a cell the static map holds occupied (before this scan) is furniture,
  // not a person. People walk through space the map has seen free.
  bool static_map_cue = true;
  double static_radius_meters = 0.15;
  double static_probability = 0.8;  // a cell this sure is static
  double map_resolution_meters = 0.10;
  // The remedy of thesis §4.3.4 turned on the cue itself: the beams of candidates on confirmed
  // tracks are not inserted into the map, and a candidate within keep_radius_meters of a
  // confirmed track's prediction is not tested against it — a person who stops stays a person
  // instead of becoming furniture under their own returns.
  bool keep_people_out_of_map = true;
  double keep_radius_meters = 0.6;
  // Two legs side by side are strong evidence of a person: leg pairs bypass the static-map cue.
  bool leg_pairs_bypass_static_cue = true;
  std::string matcher = "icp-line";   // ego-motion scan matcher (registry name)
  double match_radius_meters = 0.75;  // CLEAR-MOT
};

struct PeopleFrame {
  double time_seconds = 0.0;
  std::vector<people::PersonCandidate> candidates;  // laser frame
  std::vector<MotObject> tracks;                    // confirmed tracks, laser frame
  core::Pose2 ego;                                  // laser pose in the world frame
  bool ego_matched = false;
  int static_rejected = 0;  // candidates dropped by the static-map cue
};

// Runs the pipeline over `scans` in order. `on_map` (optional) sees the static/dynamic map after
// each scan's insertion (only when the static-map cue is on: that is when there is a map).
std::vector<PeopleFrame> TrackPeople(
    const std::vector<io::PeopleScan>& scans, const PeopleTrackingOptions& options = {},
    const std::function<void(size_t scan, const maps::DynamicMap& map)>& on_map = nullptr);

// The confirmed tracks of each frame (laser frame), as metrics::ScorePeople takes them.
std::vector<std::vector<MotObject>> TracksPerScan(const std::vector<PeopleFrame>& frames);

}  // namespace omnilrf::pipelines
