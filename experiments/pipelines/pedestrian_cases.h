// The target-following cases of thesis §5.5.3 and §5.6 (Fig. 5.35, Tables 5.11–5.14), simulated
// in the 5F corridor (data/scenes/corridor-5f.json, pillars every 5 m), and the pipeline that
// runs on them: laser pre-detection (people/laser_people.h) → image confirmation
// (people/image_confirmation.h) → target tracking (people/target_tracker.h).
//
// Cases (defined in code, printed by `omnilrf track --scenario NAME --out DIR` as scenario.json):
//  - case-1     (126 frames): a newcomer crosses in front of the target, a second one steps out
//                of a door and walks beside it (0.7 m apart);
//  - case-2-1   (148 frames): the target steps into the bay behind pillar-3 where another
//                pedestrian waits; both are hidden, then reappear together;
//  - case-2-2   (159 frames): target and other walk into the same bay behind pillar-3; the other
//                reappears first and walks on for a long time, then the target comes out and walks
//                in front of the robot;
//  - case-2-1-alike: case-2-1 with the other pedestrian dressed as the target (the hard case).
// Walkers follow keyframes (world::ScriptedWalker, models/world/scripted_walker.h).
// Frames are 0.15 s apart (the thesis' frame counts over ~19–24 s).
//
// The robot follows the target with a simple controller on the TRUE target position (not the
// tracker's estimate, so every tracker variant sees the same frames): it drives towards the point
// `follow_distance_meters` short of the target at up to 1.3 m/s, facing the target (turn rate
// limited to 120°/s), standing still while closer than `follow_min_meters`. The LRF and the
// omnidirectional camera are coaxial on the robot (camera 1.80 m, LMS-100 0.90 m).
//
// Images are 1024 × 768 renders (models/camera/omni_renderer.h). To keep the tables cheap only
// the pixels of the laser candidates' boxes (ImageConfirmer::Box, default laser options,
// dilated by 8 px) are ray-traced unless `full_images` is set; the rest of the frame is black.
//
// Truth per frame: each walker's position, whether it is present, the number of LRF beams that
// end on its torso and `visible` (>= 3 beams within 8 m — what the thesis' distance factor and
// cluster size could detect).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "experiments/metrics/confusion_counts.h"
#include "models/camera/omni_renderer.h"
#include "models/core/pose2.h"
#include "models/core/rng.h"
#include "models/people/image_confirmation.h"
#include "models/people/laser_people.h"
#include "models/people/target_tracker.h"
#include "models/sensors/laser_scan.h"
#include "models/sensors/lrf_simulator.h"
#include "models/world/scene.h"
#include "models/world/scripted_walker.h"

namespace omnilrf::pipelines {

namespace metrics = experiments::metrics;

struct PedestrianCase {
  std::string name;
  std::string description;
  std::string scene = "corridor-5f";
  int frames = 0;
  double frame_period_seconds = 0.15;
  size_t target = 0;  // index into walkers
  std::vector<world::ScriptedWalker> walkers;
  core::Pose2 robot_start;
  world::FollowControllerOptions follow;
  std::uint64_t seed = 1;
};

// The built-in cases, in report order.
std::vector<std::string> PedestrianCaseNames();
// Throws core::InvalidInput "unknown scenario 'X'; known: a, b, ..." for an unknown name.
// `seed` (a run's base seed, 1 by default) is mixed into the case's own seed.
PedestrianCase PedestrianCaseByName(const std::string& name, std::uint64_t seed = 1);
nlohmann::json PedestrianCaseToJson(const PedestrianCase& c);

struct WalkerTruth {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // world (m)
  bool present = false;
  int beams = 0;
  bool visible = false;
  double radius_meters = 0.2;  // the body's circle at the LRF's height
};

struct PedestrianFrame {
  double time_seconds = 0.0;
  core::Pose2 robot;  // = LRF = camera axis, world frame
  sensors::LaserScan scan;
  cv::Mat image;  // 1024 × 768 BGR
  std::vector<WalkerTruth> walkers;
};

struct SimulationOptions {
  bool full_images = false;  // ray-trace every pixel (figures) instead of the candidate boxes
};

// The rig every case is rendered and confirmed with (the thesis' calibration values).
people::ConfirmationRig PedestrianRig();

// The world of a case, frame by frame, at whatever pose the robot is driven to: its LRF scan (the
// noise stream in frame order), its omnidirectional image and the walkers' truth. Deterministic
// for a case (its seed) and a sequence of poses.
class PedestrianWorld {
 public:
  explicit PedestrianWorld(const PedestrianCase& c, const SimulationOptions& options = {});
  // Frame k (time k · frame period) with the robot at `robot` (its true pose). Call in frame
  // order: the LRF noise is one stream.
  PedestrianFrame Frame(int k, const core::Pose2& robot);
  const world::Scene& scene() const { return scene_; }
  const PedestrianCase& pedestrian_case() const { return case_; }

 private:
  PedestrianCase case_;
  SimulationOptions options_;
  world::Scene scene_;
  sensors::LrfSimulator lrf_;
  people::ConfirmationRig rig_;
  core::Rng rng_;
  std::vector<std::pair<camera::Bgr, camera::Bgr>> clothing_;
};

// The frames of a case with the robot following the target's TRUE position (the idealised runs).
// Deterministic for a case (its seed).
std::vector<PedestrianFrame> SimulatePedestrianCase(const PedestrianCase& c,
                                                    const SimulationOptions& options = {});
// The frames of a built-in case (PedestrianCaseByName(name, seed), cut to `max_frames` when
// > 0), simulated once per process (a cache shared by the tables).
const std::vector<PedestrianFrame>& CachedPedestrianFrames(const std::string& name,
                                                           std::uint64_t seed = 1,
                                                           int max_frames = 0);

// Which parts of the pipeline run (the ablation's rows).
struct PedestrianPipelineOptions {
  bool image_confirmation = true;  // false: every laser candidate is a detection
  bool colour_tracker = true;      // false: the target is the laser track nearest its last
                                   // position (no appearance)
  people::LaserPeopleOptions laser;
  people::ImageConfirmationOptions confirmation;
  people::TargetTrackerOptions tracker;  // fuse_laser_tracks: + Kalman fusion
  double match_radius_meters = 0.45;     // a candidate within this of a walker is that walker
  // The appearance histograms of a body region scaled to one mean brightness
  // (people::NormaliseRegionGain): the corridor's lamps differ in output, and the thesis'
  // thresholds on raw Y histograms lose a target that steps from a dim stretch into a bright one.
  bool normalise_appearance_gain = true;
  // Beyond the thesis (whose rule is per frame): candidates join laser tracks, and a candidate
  // on a track the image confirmed in an earlier frame is a person when this frame's image shows
  // a head (a circle of the right size and head/body ratio) that fails only the skin test — a
  // person walking away shows hair, not a face. A track that slid onto a pillar while its person
  // hid behind it shows no head there, and is not carried on; nor is a track that stands still
  // longer than track_confirmation_seconds after its last confirmation (a track that slid onto
  // a pillar stops, a followed person walks).
  bool track_confirmation = true;
  double track_confirmation_seconds = 2.0;
  double track_confirmation_min_speed_meters_per_second = 0.3;
  people::PeopleTrackerOptions candidate_tracks{
      .confirm_hits = 1, .confirm_motion_meters = 0.0, .max_misses = 4};
};

struct CandidateResult {
  people::PersonCandidate candidate;
  Eigen::Vector2d world = Eigen::Vector2d::Zero();
  people::Confirmation confirmation;  // crop/box (crop dropped unless keep_crops)
  bool detected = false;              // confirmed (or laser-only)
  bool track_confirmed = false;       // detected through its laser track, not this frame's image
  bool static_structure = false;  // set by the caller: on the static map (never track-confirmed)
  int walker = -1;                // truth: the walker it lies on, or -1
};

struct FrameResult {
  std::vector<CandidateResult> candidates;
  int missed_walkers = 0;        // visible walkers without any candidate (FN of detection)
  std::optional<size_t> target;  // index into candidates labelled as the target
  std::optional<Eigen::Vector2d> target_estimate;
  bool target_visible = false;                   // truth
  bool target_correct = false;                   // labelled the true target
  metrics::ConfusionCounts detection, tracking;  // this frame's contribution
  double seconds = 0.0;                          // Detect + Track (rendering excluded)
};

struct PipelineResult {
  std::vector<FrameResult> frames;
  metrics::ConfusionCounts detection, tracking;
  // Counted per frame as the thesis does: a frame is right when every person in it (and every
  // rejected candidate) is classified right; tracking: when the target label is right.
  int detection_frames_right = 0;  // of frames.size()
  int tracking_frames_right = 0;   // of tracked_frames
  int tracked_frames = 0;          // frames after the initialisation frame
  double seconds_per_frame = 0.0;  // detection + confirmation + tracking (rendering excluded)
};

// The pipeline one frame at a time, in two halves so a caller can localise in between:
// Detect (sensor frame: laser candidates → image confirmation; no pose needed) and Track (the
// detections placed in the world at the robot's pose estimate → target tracker), then scoring
// against the truth (association through the frame's TRUE pose).
class PedestrianPipeline {
 public:
  // `rig` is what the boxes and the confirmation use (calibrated or the truth).
  PedestrianPipeline(const PedestrianCase& c, const people::ConfirmationRig& rig,
                     const PedestrianPipelineOptions& options = {}, bool keep_crops = false);
  // Candidates (usually people::DetectPeople of frame.scan, maybe filtered) → confirmation.
  FrameResult Detect(const PedestrianFrame& frame,
                     const std::vector<people::PersonCandidate>& candidates) const;
  // Track-level confirmation (options.track_confirmation; else nothing): the candidates, placed
  // in the world at `pose` (the odometry's prediction suffices), join laser tracks; one on a
  // track the image confirmed before is detected. Once per frame, between Detect and Track.
  void ConfirmByTracks(const PedestrianFrame& frame, const core::Pose2& pose, FrameResult* fr);
  // Where the candidate tracks the image has confirmed (the people seen so far, target or not)
  // are predicted at `time_seconds` (world; constant velocity from their last update).
  std::vector<Eigen::Vector2d> ConfirmedPeopleAt(double time_seconds) const;
  // The tracker's step at `pose` (world pose of the LRF), the frame's scores added to result().
  void Track(const PedestrianFrame& frame, const core::Pose2& pose, FrameResult fr);
  const PipelineResult& result() const { return result_; }
  PipelineResult& result() { return result_; }
  bool tracker_initialised() const { return tracker_.initialised(); }

 private:
  const PedestrianCase& case_;
  PedestrianPipelineOptions options_;
  people::ImageConfirmer confirmer_;
  people::TargetTracker tracker_;
  people::PeopleTracker candidate_tracks_;
  // Candidate tracks the image confirmed: id → time of the last confirmation (s).
  std::map<int, double> confirmed_tracks_;
  double candidate_tracks_time_ = 0.0;  // of their last Step (s)
  bool keep_crops_ = false;
  PipelineResult result_;
};

// Frame by frame with Detect(DetectPeople(scan)) and Track(frame.robot) (the true pose).
PipelineResult RunPedestrianPipeline(const PedestrianCase& c,
                                     const std::vector<PedestrianFrame>& frames,
                                     const PedestrianPipelineOptions& options = {},
                                     bool keep_crops = false);

// A panorama strip of `frame` with every candidate's box (green: confirmed, red: rejected; the
// target's box thick yellow), for figures and contact sheets.
cv::Mat DrawPedestrianFrame(const PedestrianFrame& frame, const FrameResult& result);

}  // namespace omnilrf::pipelines
