#include "experiments/pipelines/pedestrian_cases.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <tuple>

#include "models/camera/image_ops.h"
#include "models/core/angles.h"
#include "models/core/error.h"
#include "models/core/rng.h"
#include "models/core/timer.h"
#include "models/sensors/lrf_simulator.h"
#include "models/sensors/lrf_spec.h"
#include "models/world/scene_io.h"
#include "models/world/walkers.h"

namespace omnilrf::pipelines {
namespace {

using V = Eigen::Vector2d;

// Clothing palette (B, G, R), the renderer's (camera::WalkerClothing).
camera::Bgr Shirt(size_t k) { return camera::WalkerClothing(k).first; }
camera::Bgr Trousers(size_t k) { return camera::WalkerClothing(k).second; }

world::ScriptedWalker MakeWalker(std::string name, size_t clothing,
                                 std::vector<std::pair<double, V>> keyframes) {
  return world::ScriptedWalker{.name = std::move(name),
                               .keyframes = std::move(keyframes),
                               .shirt = Shirt(clothing),
                               .trousers = Trousers(clothing)};
}

PedestrianCase CaseOne() {
  PedestrianCase c{.name = "case-1",
                   .description =
                       "Case I (thesis Fig. 5.35a, Table 5.11/5.13): the robot follows the target "
                       "east along the corridor; a newcomer crosses 2 m in front of it, a second "
                       "steps out of the south door 2 and walks beside it, 0.7 m away",
                   .frames = 126,
                   .target = 0,
                   .robot_start = core::Pose2(0.0, -0.2, 0.0),
                   .seed = 511};
  world::ScriptedWalker target = MakeWalker("target", 0, {{0.0, V(2.0, 0.0)}});
  target.WalkTo(V(21.0, 0.0));
  world::ScriptedWalker crosser = MakeWalker("newcomer-crossing", 1, {{5.0, V(9.0, 1.75)}});
  crosser.WalkTo(V(8.6, -1.7));
  world::ScriptedWalker beside = MakeWalker("newcomer-beside", 2, {{12.6, V(16.9, -2.1)}});
  beside.WalkTo(V(16.9, -0.7));
  beside.WalkTo(V(22.0, -0.7));
  c.walkers = {target, crosser, beside};
  return c;
}

PedestrianCase CaseTwoOne(bool alike) {
  PedestrianCase c{
      .name = alike ? "case-2-1-alike" : "case-2-1",
      .description = std::string("Case II-1 (thesis Fig. 5.35b, Table 5.12/5.14): the target steps "
                                 "into the bay behind pillar-3, where another pedestrian waits; "
                                 "both are hidden, then reappear together and part") +
                     (alike ? "; the other is dressed as the target (hard extra case)" : ""),
      .frames = 148,
      .target = 0,
      .robot_start = core::Pose2(0.0, 0.0, 0.0),
      .seed = alike ? 5213u : 5121u};
  world::ScriptedWalker target = MakeWalker("target", 0, {{0.0, V(2.0, 0.3)}});
  target.WalkTo(V(11.8, 0.5));
  target.WalkTo(V(13.1, 1.72));
  target.WaitUntil(14.6);
  target.WalkTo(V(14.8, 0.6));
  target.WalkTo(V(21.5, 0.5));
  world::ScriptedWalker other = MakeWalker("other", alike ? 0 : 1, {{8.6, V(16.8, 1.72)}});
  other.WalkTo(V(13.7, 1.72), 0.9);
  other.WaitUntil(14.6);
  other.WalkTo(V(15.3, -0.3));
  other.WalkTo(V(16.9, -2.1));
  c.walkers = {target, other};
  return c;
}

PedestrianCase CaseTwoTwo() {
  PedestrianCase c{.name = "case-2-2",
                   .description =
                       "Case II-2 (thesis Fig. 5.35b, Table 5.12/5.14): target and other walk "
                       "into the bay behind pillar-3 together; the other reappears first and "
                       "walks on along the corridor for a long time, then the target comes out "
                       "and walks in front of the robot",
                   .frames = 159,
                   .target = 0,
                   .robot_start = core::Pose2(0.0, 0.0, 0.0),
                   .seed = 5122};
  world::ScriptedWalker target = MakeWalker("target", 0, {{0.0, V(2.0, 0.2)}});
  target.WalkTo(V(11.8, 0.4));
  target.WalkTo(V(13.0, 1.72));
  target.WaitUntil(16.2);
  target.WalkTo(V(13.2, 0.2));
  target.WalkTo(V(12.9, -1.0), 0.8);
  target.WalkTo(V(17.5, -0.9));
  world::ScriptedWalker other = MakeWalker("other", 1, {{0.0, V(1.6, 0.9)}});
  other.WalkTo(V(11.6, 0.95));
  other.WalkTo(V(13.6, 1.72));
  other.WaitUntil(13.4);
  other.WalkTo(V(15.0, 0.9));
  other.WalkTo(V(26.0, 0.9));
  c.walkers = {target, other};
  return c;
}

PedestrianCase Crowded() {
  PedestrianCase c{.name = "crowded",
                   .description =
                       "A crowded corridor (the §4.3.4 test): the robot follows the target east "
                       "while eight people cross the corridor just ahead of the robot, one after "
                       "the other from alternating sides, and two walk west past it",
                   .frames = 126,
                   .target = 0,
                   .robot_start = core::Pose2(0.0, -0.2, 0.0),
                   .seed = 4343};
  world::ScriptedWalker target = MakeWalker("target", 0, {{0.0, V(2.0, 0.0)}});
  target.WalkTo(V(21.0, 0.0));
  c.walkers.push_back(target);
  for (int i = 0; i < 8; ++i) {
    // Crossing about 1–2.6 m ahead of the robot (which keeps ~2 m behind the target).
    const double t = 1.5 + 2.0 * i;
    const double x = t + 0.6 + 0.8 * (i % 3);
    const double from = i % 2 == 0 ? 1.65 : -1.75, to = -from;
    world::ScriptedWalker w = MakeWalker("crosser-" + std::to_string(i + 1),
                                         1 + static_cast<size_t>(i % 7), {{t, V(x, from)}});
    w.WalkTo(V(x + 0.4, to), 1.1);
    c.walkers.push_back(w);
  }
  world::ScriptedWalker west_1 = MakeWalker("westbound-1", 3, {{3.0, V(22.0, -1.2)}});
  west_1.WalkTo(V(-2.0, -1.2), 1.2);
  world::ScriptedWalker west_2 = MakeWalker("westbound-2", 5, {{8.0, V(24.0, 1.0)}});
  west_2.WalkTo(V(0.0, 1.0), 1.2);
  c.walkers.push_back(west_1);
  c.walkers.push_back(west_2);
  return c;
}

}  // namespace

std::vector<std::string> PedestrianCaseNames() {
  return {"case-1", "case-2-1", "case-2-2", "case-2-1-alike", "crowded"};
}

PedestrianCase PedestrianCaseByName(const std::string& name, std::uint64_t seed) {
  const auto seeded = [seed](PedestrianCase c) {
    if (seed != 1) c.seed = core::DeriveSeed(c.seed, "run-seed", seed);
    return c;
  };
  if (name == "case-1") return seeded(CaseOne());
  if (name == "case-2-1") return seeded(CaseTwoOne(false));
  if (name == "case-2-2") return seeded(CaseTwoTwo());
  if (name == "case-2-1-alike") return seeded(CaseTwoOne(true));
  if (name == "crowded") return seeded(Crowded());
  std::string known;
  for (const auto& n : PedestrianCaseNames()) known += (known.empty() ? "" : ", ") + n;
  throw core::InvalidInput("unknown scenario '" + name + "'; known: " + known);
}

nlohmann::json PedestrianCaseToJson(const PedestrianCase& c) {
  nlohmann::json walkers = nlohmann::json::array();
  for (const auto& w : c.walkers) {
    nlohmann::json keys = nlohmann::json::array();
    for (const auto& [t, p] : w.keyframes) keys.push_back({t, p.x(), p.y()});
    walkers.push_back({{"name", w.name},
                       {"keyframes_t_x_y", keys},
                       {"shirt_bgr", w.shirt},
                       {"trousers_bgr", w.trousers}});
  }
  return {{"name", c.name},
          {"description", c.description},
          {"scene", c.scene},
          {"frames", c.frames},
          {"frame_period_seconds", c.frame_period_seconds},
          {"target", c.target},
          {"robot_start", {c.robot_start.x(), c.robot_start.y(), c.robot_start.theta()}},
          {"follow_distance_meters", c.follow.follow_distance_meters},
          {"follow_min_meters", c.follow.min_distance_meters},
          {"controller", "on the true target position"},
          {"seed", c.seed},
          {"walkers", walkers}};
}

people::ConfirmationRig PedestrianRig() {
  // The thesis' 350 × 721 frame panorama (camera::PanoramaOptions' default): it only places the
  // boxes in figures; the confirmer unwraps each candidate's crop at its own scale.
  return people::ConfirmationRig{};
}

PedestrianWorld::PedestrianWorld(const PedestrianCase& c, const SimulationOptions& options)
    : case_(c),
      options_(options),
      scene_(world::LoadScene(c.scene)),
      lrf_(sensors::LrfSpec::Lms100(), sensors::LrfSimulatorOptions{.sub_rays_per_beam = 1}),
      rig_(PedestrianRig()),
      rng_(core::DeriveSeed(c.seed, "pedestrian-lrf")) {
  if (c.target >= c.walkers.size()) {
    throw core::InvalidInput("pedestrian case '" + c.name + "': target index out of range");
  }
  for (const auto& w : c.walkers) clothing_.emplace_back(w.shirt, w.trousers);
}

PedestrianFrame PedestrianWorld::Frame(int k, const core::Pose2& robot) {
  const PedestrianCase& c = case_;
  const world::Scene& scene = scene_;
  const people::ConfirmationRig& rig = rig_;
  const double t = k * c.frame_period_seconds;
  PedestrianFrame f;
  f.time_seconds = t;
  f.robot = robot;
  // Absent walkers are parked far outside the corridor so indices (clothing) stay fixed.
  std::vector<world::Walker> snapshot;
  for (const auto& w : c.walkers) {
    // The walker's body at t: heading and gait phase from its keyframes.
    const world::WalkerPose pose =
        w.PoseAt(t).value_or(world::WalkerPose{.position = V(-1000.0, -1000.0)});
    WalkerTruth truth;
    truth.present = w.PositionAt(t).has_value();
    truth.position = pose.position;
    snapshot.push_back(world::Walker::Still(pose));
    truth.radius_meters = snapshot.back().radius_meters;
    f.walkers.push_back(truth);
  }
  const world::WalkersInScene world(scene, snapshot, t);
  f.scan = lrf_.Simulate(world, robot, 0.9, t, rng_);
  for (size_t i = 0; i < f.scan.size(); ++i) {
    if (!f.scan.IsValid(i)) continue;
    const V end = robot.TransformPoint(f.scan.Point(i));
    for (size_t w = 0; w < f.walkers.size(); ++w) {
      // On the torso at the scan height (not on a wall just behind it, nor on a hand that
      // sticks out beside a pillar: the person counts as in view when its body is).
      constexpr world::BodyPartKind kTorso[] = {world::BodyPartKind::kTorso};
      const auto on = snapshot[w].SurfaceDistance(t, end, 0.9, kTorso);
      if (f.walkers[w].present && on && *on <= 0.1) {
        ++f.walkers[w].beams;
      }
    }
  }
  for (auto& w : f.walkers) {
    const double range = (w.position - V(robot.x(), robot.y())).norm();
    w.visible = w.present && w.beams >= 3 && range <= 8.0;
  }
  camera::OmniRenderOptions render{
      .time_seconds = t,
      .seed = core::DeriveSeed(c.seed, "pedestrian-image", static_cast<std::uint64_t>(k)),
      .lighting_seed = core::DeriveSeed(c.seed, "pedestrian-lighting")};
  render.walker_clothing = clothing_;
  if (!options_.full_images) {
    cv::Mat mask = cv::Mat::zeros(rig.camera.height_px, rig.camera.width_px, CV_8UC1);
    for (const auto& cand : people::DetectPeople(f.scan)) {
      const people::PanoramaBox box = people::ImageConfirmer(rig).Box(cand);
      if (box.azimuth_span_degrees <= 0.0) continue;
      // The annular sector, as a polygon, dilated by 8 px.
      std::vector<cv::Point> polygon;
      const int steps = 8;
      for (int s = 0; s <= steps; ++s) {
        const double a = core::DegreesToRadians(box.azimuth_start_degrees +
                                                box.azimuth_span_degrees * s / steps);
        polygon.emplace_back(cv::Point(
            static_cast<int>(rig.camera.centre_px.x() + (box.radius_top_px + 8) * std::cos(a)),
            static_cast<int>(rig.camera.centre_px.y() + (box.radius_top_px + 8) * std::sin(a))));
      }
      for (int s = steps; s >= 0; --s) {
        const double a = core::DegreesToRadians(box.azimuth_start_degrees +
                                                box.azimuth_span_degrees * s / steps);
        const double r = std::max(0.0, box.radius_bottom_px - 8);
        polygon.emplace_back(
            cv::Point(static_cast<int>(rig.camera.centre_px.x() + r * std::cos(a)),
                      static_cast<int>(rig.camera.centre_px.y() + r * std::sin(a))));
      }
      cv::fillConvexPoly(mask, polygon, cv::Scalar(255));
      cv::polylines(mask, polygon, true, cv::Scalar(255), 17);
    }
    render.render_mask = mask;
  }
  f.image =
      camera::RenderOmniImage(scene, snapshot, rig.camera, camera::OmniRig{.pose = robot}, render);
  return f;
}

std::vector<PedestrianFrame> SimulatePedestrianCase(const PedestrianCase& c,
                                                    const SimulationOptions& options) {
  PedestrianWorld simulator(c, options);
  std::vector<PedestrianFrame> frames;
  core::Pose2 robot = c.robot_start;
  for (int k = 0; k < c.frames; ++k) {
    if (k > 0) {
      if (const auto p = c.walkers[c.target].PositionAt(k * c.frame_period_seconds)) {
        robot = world::FollowStep(robot, *p, c.frame_period_seconds, c.follow);
      }
    }
    frames.push_back(simulator.Frame(k, robot));
  }
  return frames;
}

const std::vector<PedestrianFrame>& CachedPedestrianFrames(const std::string& name,
                                                           std::uint64_t seed, int max_frames) {
  static std::mutex mutex;
  static std::map<std::tuple<std::string, std::uint64_t, int>, std::vector<PedestrianFrame>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  const auto key = std::make_tuple(name, seed, max_frames);
  auto it = cache.find(key);
  if (it == cache.end()) {
    PedestrianCase c = PedestrianCaseByName(name, seed);
    if (max_frames > 0) c.frames = std::min(c.frames, max_frames);
    it = cache.emplace(key, SimulatePedestrianCase(c)).first;
  }
  return it->second;
}

namespace {

people::TargetTrackerOptions TrackerOptions(const PedestrianPipelineOptions& options) {
  people::TargetTrackerOptions tracker = options.tracker;
  if (!options.colour_tracker) {
    // No appearance: every detection passes, and the laser track (or, without fusion, the
    // nearest detection within the gate) decides.
    tracker.appearance.thresholds = {0.0, 0.0, 0.0, 0.0};
    tracker.keep_min_similarity = 0.0;
  }
  return tracker;
}

}  // namespace

PedestrianPipeline::PedestrianPipeline(const PedestrianCase& c, const people::ConfirmationRig& rig,
                                       const PedestrianPipelineOptions& options, bool keep_crops)
    : case_(c),
      options_(options),
      confirmer_(rig, options.confirmation),
      tracker_(TrackerOptions(options)),
      candidate_tracks_(options.candidate_tracks),
      keep_crops_(keep_crops) {
  options_.laser.Validate();
  options_.candidate_tracks.Validate();
}

FrameResult PedestrianPipeline::Detect(
    const PedestrianFrame& frame, const std::vector<people::PersonCandidate>& candidates) const {
  FrameResult fr;
  core::Stopwatch watch;
  for (const auto& cand : candidates) {
    CandidateResult cr;
    cr.candidate = cand;
    if (options_.image_confirmation || options_.colour_tracker) {
      cr.confirmation = confirmer_.Confirm(frame.image, cand);
    }
    cr.detected = options_.image_confirmation
                      ? cr.confirmation.confirmed
                      : cand.range_meters <= options_.laser.max_range_meters;
    fr.candidates.push_back(std::move(cr));
  }
  fr.seconds = watch.ElapsedSeconds();
  return fr;
}

void PedestrianPipeline::ConfirmByTracks(const PedestrianFrame& frame, const core::Pose2& pose,
                                         FrameResult* fr) {
  if (!options_.track_confirmation || !options_.image_confirmation) return;
  core::Stopwatch watch;
  std::vector<V> positions;
  for (const CandidateResult& cr : fr->candidates) {
    positions.push_back(pose.TransformPoint(cr.candidate.position));
  }
  candidate_tracks_.Step(frame.time_seconds, positions);
  candidate_tracks_time_ = frame.time_seconds;
  const std::vector<int>& ids = candidate_tracks_.candidate_tracks();
  std::map<int, double> speed;
  for (const people::PersonTrack& t : candidate_tracks_.tracks()) speed[t.id] = t.velocity.norm();
  for (size_t i = 0; i < fr->candidates.size(); ++i) {
    CandidateResult& cr = fr->candidates[i];
    if (cr.detected) {
      confirmed_tracks_[ids[i]] = frame.time_seconds;
      continue;
    }
    const auto it = confirmed_tracks_.find(ids[i]);
    if (it == confirmed_tracks_.end() || cr.static_structure ||
        cr.confirmation.reason != people::ConfirmationReason::kNoSkin) {
      continue;
    }
    const bool recent = frame.time_seconds - it->second <= options_.track_confirmation_seconds;
    const bool walking = speed[ids[i]] >= options_.track_confirmation_min_speed_meters_per_second;
    if (recent || walking) cr.detected = cr.track_confirmed = true;
  }
  // Forget the tracks that ended.
  std::map<int, double> live;
  for (const people::PersonTrack& t : candidate_tracks_.tracks()) {
    if (const auto it = confirmed_tracks_.find(t.id); it != confirmed_tracks_.end()) {
      live.insert(*it);
    }
  }
  confirmed_tracks_ = std::move(live);
  fr->seconds += watch.ElapsedSeconds();
}

std::vector<V> PedestrianPipeline::ConfirmedPeopleAt(double time_seconds) const {
  std::vector<V> people;
  const double dt = std::max(0.0, time_seconds - candidate_tracks_time_);
  for (const people::PersonTrack& t : candidate_tracks_.tracks()) {
    if (confirmed_tracks_.contains(t.id)) people.push_back(t.position + dt * t.velocity);
  }
  return people;
}

void PedestrianPipeline::Track(const PedestrianFrame& frame, const core::Pose2& pose,
                               FrameResult fr) {
  const PedestrianCase& c = case_;
  const PedestrianPipelineOptions& options = options_;
  core::Stopwatch watch;
  std::vector<people::TargetObservation> observations;
  std::vector<size_t> observation_candidate;
  for (size_t i = 0; i < fr.candidates.size(); ++i) {
    CandidateResult& cr = fr.candidates[i];
    cr.world = pose.TransformPoint(cr.candidate.position);
    if (cr.detected) {
      people::TargetObservation o{.position = cr.world};
      if (!cr.confirmation.crop.empty() && cr.confirmation.body_region.area() > 0) {
        const cv::Mat& crop = cr.confirmation.crop;
        const cv::Rect& body = cr.confirmation.body_region;
        o.appearance = people::DescribeRegion(
            options.normalise_appearance_gain ? people::NormaliseRegionGain(crop, body) : crop,
            body);
      }
      observations.push_back(o);
      observation_candidate.push_back(i);
    }
    if (!keep_crops_) cr.confirmation.crop.release();
  }
  people::TargetDecision decision;
  const bool first = !tracker_.initialised();
  if (first) {
    // The user points at the target: of the detections on it in the first frame it is detected,
    // the one nearest its centre (an arm's own cluster lies beside the body).
    const auto& truth = frame.walkers[c.target];
    std::optional<size_t> pointed;
    double nearest = options.match_radius_meters;
    for (size_t i = 0; i < observations.size() && truth.present; ++i) {
      const V truth_world =
          frame.robot.TransformPoint(fr.candidates[observation_candidate[i]].candidate.position);
      const double d = (truth_world - truth.position).norm();
      if (d <= nearest) {
        nearest = d;
        pointed = i;
      }
    }
    if (pointed) {
      tracker_.Initialise(frame.time_seconds, observations, *pointed);
      decision.observation = *pointed;
      decision.estimate = observations[*pointed].position;
    }
  } else {
    decision = tracker_.Step(frame.time_seconds, observations);
  }
  fr.seconds += watch.ElapsedSeconds();

  // Truth and scores: candidates are associated with walkers through the TRUE pose.
  std::vector<bool> has_candidate(frame.walkers.size(), false);
  for (auto& cr : fr.candidates) {
    const V truth_world = frame.robot.TransformPoint(cr.candidate.position);
    double best = options.match_radius_meters;
    for (size_t w = 0; w < frame.walkers.size(); ++w) {
      if (!frame.walkers[w].present) continue;
      const double d = (truth_world - frame.walkers[w].position).norm();
      if (d <= best) {
        best = d;
        cr.walker = static_cast<int>(w);
      }
    }
    if (cr.candidate.range_meters > options.laser.max_range_meters) continue;
    if (cr.walker >= 0) has_candidate[cr.walker] = true;
    const bool person = cr.walker >= 0;
    if (person && cr.detected) ++fr.detection.tp;
    if (person && !cr.detected) ++fr.detection.fn;
    if (!person && cr.detected) ++fr.detection.fp;
    if (!person && !cr.detected) ++fr.detection.tn;
  }
  for (size_t w = 0; w < frame.walkers.size(); ++w) {
    if (frame.walkers[w].visible && !has_candidate[w]) {
      ++fr.missed_walkers;
      ++fr.detection.fn;
    }
  }
  fr.target_visible = frame.walkers[c.target].visible;
  if (decision.observation) fr.target = observation_candidate[*decision.observation];
  fr.target_estimate = decision.estimate;
  if (tracker_.initialised() && !first) {
    ++result_.tracked_frames;
    if (fr.target) {
      fr.target_correct = fr.candidates[*fr.target].walker == static_cast<int>(c.target);
      ++(fr.target_correct ? fr.tracking.tp : fr.tracking.fp);
    } else {
      ++(fr.target_visible ? fr.tracking.fn : fr.tracking.tn);
    }
    if (fr.tracking.tp + fr.tracking.tn > 0) ++result_.tracking_frames_right;
  }
  if (fr.detection.fp == 0 && fr.detection.fn == 0) ++result_.detection_frames_right;
  result_.detection += fr.detection;
  result_.tracking += fr.tracking;
  const double n = static_cast<double>(result_.frames.size());
  result_.seconds_per_frame = (result_.seconds_per_frame * n + fr.seconds) / (n + 1.0);
  result_.frames.push_back(std::move(fr));
}

PipelineResult RunPedestrianPipeline(const PedestrianCase& c,
                                     const std::vector<PedestrianFrame>& frames,
                                     const PedestrianPipelineOptions& options, bool keep_crops) {
  PedestrianPipeline pipeline(c, PedestrianRig(), options, keep_crops);
  for (const PedestrianFrame& frame : frames) {
    FrameResult fr = pipeline.Detect(frame, people::DetectPeople(frame.scan, options.laser));
    pipeline.ConfirmByTracks(frame, frame.robot, &fr);
    pipeline.Track(frame, frame.robot, std::move(fr));
  }
  return std::move(pipeline.result());
}

cv::Mat DrawPedestrianFrame(const PedestrianFrame& frame, const FrameResult& result) {
  const people::ConfirmationRig rig = PedestrianRig();
  // Brightened by a fixed gain (equalising a frame whose unrendered part is black would wash
  // it out) and rolled by half a turn so the robot's forward direction is in the middle.
  cv::Mat bright;
  frame.image.convertTo(bright, -1, 2.2, 0.0);
  const cv::Mat unrolled = camera::UnwrapPanorama(bright, rig.panorama);
  const int half = (rig.panorama.width_px - 1) / 2;
  cv::Mat pano;
  cv::hconcat(unrolled.colRange(half, unrolled.cols), unrolled.colRange(0, half), pano);
  for (size_t i = 0; i < result.candidates.size(); ++i) {
    const auto& cr = result.candidates[i];
    cv::Rect2d b = cr.confirmation.box.panorama;
    b.x = std::fmod(b.x + (rig.panorama.width_px - half), rig.panorama.width_px - 1.0);
    if (b.width <= 0.0) continue;
    const bool is_target = result.target && *result.target == i;
    const cv::Scalar colour = is_target     ? cv::Scalar(0, 255, 255)
                              : cr.detected ? cv::Scalar(0, 220, 0)
                                            : cv::Scalar(0, 0, 230);
    if (const auto& head = cr.confirmation.head; head && cr.detected) {
      const double x = std::fmod(head->panorama_column + (rig.panorama.width_px - half),
                                 rig.panorama.width_px - 1.0);
      cv::circle(pano, cv::Point(static_cast<int>(x), static_cast<int>(head->panorama_row)),
                 std::max(2, static_cast<int>(std::lround(head->panorama_radius_px))),
                 cv::Scalar(255, 200, 0), 1);
    }
    for (double shift : {0.0, -static_cast<double>(rig.panorama.width_px - 1)}) {
      cv::rectangle(pano,
                    cv::Rect(cv::Point(static_cast<int>(b.x + shift), static_cast<int>(b.y)),
                             cv::Size(static_cast<int>(b.width), static_cast<int>(b.height))),
                    colour, is_target ? 3 : 1);
    }
  }
  return pano;
}

}  // namespace omnilrf::pipelines
