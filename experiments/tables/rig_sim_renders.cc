// rig-sim-renders: the image steps of `omnilrf calibrate rig` on renders of a rig whose truth is
// known, over seeded trials — the projection centre from the mirror rim (calibration/
// rim_detector.h, as calibrate rig finds it in a user's images) and the LRF ↔ camera rotation
// offset from LRF corners against the panorama's vertical lines unwrapped about that centre, by
// the code `calibrate rig --scan ... --scan-image ... --lrf lms100` runs on a user's files
// (pipelines::FindRotationFeatures per rig pose, pooled by calibration::MatchAngles with the
// chain's tolerances). rig-sim is the camera model's part on projected corners; this is the part
// a model cannot give.
//
// Each trial draws its own rig, so nothing can lean on the renderer's defaults: the camera's
// centre moved by up to 4 px on each axis from (530, 394), a rotation offset anywhere in ±10°,
// the rig anywhere within 0.2 m of the scene's sensor pose and at any heading. The rim image is a
// whole frame with the renderer's sensor noise and low-light exposure and three walkers around
// the rig (the clutter a user's photographs have); the rotation views are the chain's five rig
// poses without walkers (a user calibrates in an empty room). The scene is the chain's rotation
// scene, corridor-5f (door recesses, pillars and the corridor's ends give corners and vertical
// lines at many azimuths).
//
// Idealised, and said so in the notes: the rendered rim is an exact circle about the true
// projection centre (a real mirror's rim and its optical axis can differ by a pixel or more:
// VMR's rim centre and cv::omnidir's principal point are 1–2 px apart, real-omni-centre), and the
// LRF corners come from the LMS-100 simulator's beams on the same walls the renderer draws.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "calibration/angle_matching.h"
#include "calibration/rim_detector.h"
#include "calibration/rotation_offset.h"
#include "experiments/pipelines/rig_calibration.h"
#include "experiments/tables/registry_entries.h"
#include "models/camera/omni_renderer.h"
#include "models/core/error.h"
#include "models/core/rng.h"
#include "models/world/scene_io.h"

namespace omnilrf::experiments::tables {
namespace {

constexpr double kRigCentreJitterPx = 4.0;     // per axis, about the default camera's centre
constexpr double kRigMaxOffsetDegrees = 10.0;  // the true rotation offset lies in ± this
constexpr double kRigPoseJitterMeters = 0.2;   // per axis, about the scene's sensor pose
constexpr int kRimWalkers = 3;                 // around the rig in the rim image
constexpr double kRimCentreBoundPx = 0.5;      // issue 20's bounds
constexpr double kRigRotationBoundDegrees = 0.2;

// One trial's outcome; `status` is "ok" or why a step gave no value.
struct RenderTrial {
  Eigen::Vector2d centre_error_px = Eigen::Vector2d::Constant(NAN);
  Eigen::Vector2d centre_sigma_px = Eigen::Vector2d::Constant(NAN);
  double offset_error_degrees = NAN, offset_sigma_degrees = NAN;
  int pairs = 0;
  std::string status = "ok";
};

RenderTrial RunRenderTrial(const world::Scene& scene, std::uint64_t seed) {
  core::Rng rng(seed);
  camera::HyperbolicCamera camera;
  camera.centre_px += Eigen::Vector2d(rng.Uniform(-kRigCentreJitterPx, kRigCentreJitterPx),
                                      rng.Uniform(-kRigCentreJitterPx, kRigCentreJitterPx));
  const pipelines::RenderedRigTruth truth{
      .camera = camera,
      .rotation_offset_degrees = rng.Uniform(-kRigMaxOffsetDegrees, kRigMaxOffsetDegrees)};
  const core::Pose2 at =
      scene.sensor_pose() * core::Pose2(rng.Uniform(-kRigPoseJitterMeters, kRigPoseJitterMeters),
                                        rng.Uniform(-kRigPoseJitterMeters, kRigPoseJitterMeters),
                                        rng.Uniform(-std::numbers::pi, std::numbers::pi));
  const camera::OmniRig rig{.pose = at,
                            .viewpoint_height_meters = truth.viewpoint_height_meters,
                            .rotation_offset_degrees = truth.rotation_offset_degrees};
  RenderTrial trial;
  // The centre: the rim of a whole cluttered frame, as calibrate rig finds it.
  calibration::RimDetection rim;
  try {
    const std::uint64_t rim_seed = core::DeriveSeed(seed, "rim");
    const auto walkers =
        camera::PlaceWalkers(scene, Eigen::Vector2d(at.x(), at.y()), kRimWalkers, rim_seed);
    rim = calibration::DetectRim(
        camera::RenderOmniImage(scene, walkers, camera, rig, {.seed = rim_seed}));
  } catch (const core::Error& e) {
    trial.status = std::string("rim: ") + e.what();
    return trial;
  }
  trial.centre_error_px = rim.fit.circle.centre_px - camera.centre_px;
  trial.centre_sigma_px = rim.fit.centre_stddev_px;
  // The rotation offset about the rim's centre, as calibrate rig --scan --lrf lms100 finds it.
  const pipelines::RigCalibrationOptions chain;
  const camera::PanoramaOptions panorama{.centre_px = rim.fit.circle.centre_px,
                                         .min_radius_px = chain.panorama_min_radius_px,
                                         .max_radius_px = chain.panorama_max_radius_px,
                                         .width_px = chain.panorama_width_px};
  std::vector<calibration::AngleFeatures> features;
  for (pipelines::RotationView& view : pipelines::RenderRotationViews(
           scene, camera, rig, chain.rotation_views, panorama, chain.lrf_height_meters,
           core::DeriveSeed(seed, "rotation"), pipelines::Lms100CornerOptions())) {
    features.push_back(std::move(view.features));
  }
  try {
    const calibration::AngleMatch match = calibration::MatchAngles(features, chain.angle_match);
    trial.offset_error_degrees =
        calibration::WrapDegrees(match.offset.offset_degrees - truth.rotation_offset_degrees);
    trial.offset_sigma_degrees = match.offset.standard_error_degrees;
    trial.pairs = static_cast<int>(match.pairs.size());
  } catch (const core::Error& e) {
    trial.status = std::string("rotation: ") + e.what();
  }
  return trial;
}

// Within 3σ on every axis; a missing value or σ counts as outside.
bool WithinThreeSigma(double error, double sigma) {
  return std::isfinite(error) && std::isfinite(sigma) && std::abs(error) <= 3 * sigma;
}

io::ResultTable RunRigSimRenders(const RunContext& context) {
  const pipelines::RigCalibrationOptions chain;
  const world::Scene scene = world::LoadScene(chain.rotation_scene);
  const int trials = context.quick ? 3 : 20;
  io::ResultTable r;
  io::Table per_trial;
  per_trial.columns = {"trial",
                       "rim centre error x (px)",
                       "rim centre error y (px)",
                       "rim centre sigma x (px)",
                       "rim centre sigma y (px)",
                       "rim centre within 3 sigma",
                       "rotation offset error (deg)",
                       "rotation offset sigma (deg)",
                       "rotation offset within 3 sigma",
                       "corner/line pairs",
                       "status"};
  int centre_bound = 0, centre_3sigma = 0, rotation_bound = 0, rotation_3sigma = 0, failed = 0;
  double centre_sq = 0, centre_sigma = 0, centre_max = 0, rotation_sq = 0, rotation_sigma = 0;
  double rotation_max = 0;
  int centres = 0, rotations = 0;
  std::vector<double> pairs;
  for (int k = 0; k < trials; ++k) {
    const std::uint64_t seed = core::DeriveSeed(context.seed, "rig-sim-renders", k);
    r.seeds.push_back(seed);
    const RenderTrial t = RunRenderTrial(scene, seed);
    const bool centre_ok = WithinThreeSigma(t.centre_error_px.x(), t.centre_sigma_px.x()) &&
                           WithinThreeSigma(t.centre_error_px.y(), t.centre_sigma_px.y());
    const bool rotation_ok = WithinThreeSigma(t.offset_error_degrees, t.offset_sigma_degrees);
    if (t.centre_error_px.allFinite()) {
      ++centres;
      centre_sq += t.centre_error_px.squaredNorm();
      centre_sigma += t.centre_sigma_px.norm();
      centre_max = std::max(centre_max, t.centre_error_px.norm());
      centre_bound += t.centre_error_px.norm() <= kRimCentreBoundPx ? 1 : 0;
      centre_3sigma += centre_ok ? 1 : 0;
    }
    if (std::isfinite(t.offset_error_degrees)) {
      ++rotations;
      rotation_sq += t.offset_error_degrees * t.offset_error_degrees;
      rotation_sigma += t.offset_sigma_degrees;
      rotation_max = std::max(rotation_max, std::abs(t.offset_error_degrees));
      rotation_bound += std::abs(t.offset_error_degrees) <= kRigRotationBoundDegrees ? 1 : 0;
      rotation_3sigma += rotation_ok ? 1 : 0;
      pairs.push_back(t.pairs);
    }
    failed += t.status == "ok" ? 0 : 1;
    per_trial.AddRow({static_cast<double>(k), t.centre_error_px.x(), t.centre_error_px.y(),
                      t.centre_sigma_px.x(), t.centre_sigma_px.y(),
                      std::string(centre_ok ? "yes" : "no"), t.offset_error_degrees,
                      t.offset_sigma_degrees, std::string(rotation_ok ? "yes" : "no"),
                      static_cast<double>(t.pairs), t.status});
    context.progress(static_cast<double>(k + 1) / trials);
  }
  const auto fraction = [&](int count) {
    return std::to_string(count) + " of " + std::to_string(trials);
  };
  const auto mean = [](double sum, int n) { return n > 0 ? sum / n : NAN; };
  std::sort(pairs.begin(), pairs.end());
  r.table.columns = {"scene",
                     "trials",
                     "trials with a step failing",
                     "rim centre error RMS (px)",
                     "mean rim centre sigma (px)",
                     "largest rim centre error (px)",
                     "rim centre within 0.5 px",
                     "rim centre within 3 sigma",
                     "rotation offset error RMS (deg)",
                     "mean rotation offset sigma (deg)",
                     "largest rotation offset error (deg)",
                     "rotation offset within 0.2 deg",
                     "rotation offset within 3 sigma",
                     "median corner/line pairs"};
  r.table.AddRow({scene.name(), static_cast<double>(trials), static_cast<double>(failed),
                  std::sqrt(mean(centre_sq, centres)), mean(centre_sigma, centres), centre_max,
                  fraction(centre_bound), fraction(centre_3sigma),
                  std::sqrt(mean(rotation_sq, rotations)), mean(rotation_sigma, rotations),
                  rotation_max, fraction(rotation_bound), fraction(rotation_3sigma),
                  pairs.empty() ? NAN : pairs[pairs.size() / 2]});
  r.trials = std::move(per_trial);
  r.notes = {
      "Per seeded trial (each in the trials table): a rig of its own — the camera's centre moved "
      "up to 4 px per axis from (530, 394), a rotation offset in +-10 deg, the rig within 0.2 m "
      "of the scene's sensor pose at any heading. Centre: the mirror rim (DetectRim, the "
      "defaults calibrate rig uses) on one whole frame with sensor noise, the low-light exposure "
      "and three walkers; its sigma is the circle fit's. Rotation: the rig chain's five poses "
      "(pipelines::RigCalibrationOptions), LMS-100 corners against vertical lines of the "
      "panorama unwrapped about the rim's centre, paired automatically; its sigma is the circular "
      "standard error of the pairs. The error RMS beside the mean sigma: an honest sigma makes "
      "the two alike (the centre's as the Euclidean norm of both axes).",
      "Idealised: the rendered rim is an exact circle about the true projection centre, which a "
      "real mirror's is not to a pixel (real-omni-centre); a trial where a step finds nothing "
      "counts as outside every bound."};
  r.config = {{"trials", trials},
              {"scene", scene.name()},
              {"centre_jitter_px", kRigCentreJitterPx},
              {"max_offset_deg", kRigMaxOffsetDegrees},
              {"pose_jitter_m", kRigPoseJitterMeters},
              {"rim_walkers", kRimWalkers},
              {"rotation_views", chain.rotation_views.size()},
              {"panorama_radii_px", {chain.panorama_min_radius_px, chain.panorama_max_radius_px}}};
  r.config["quick"] = context.quick;
  return r;
}

}  // namespace

Experiment RigSimRenders() {
  return {"rig-sim-renders",
          "The rim centre and the LRF to camera rotation offset of calibrate rig on renders of "
          "seeded rigs with known truth: error, sigma and 3-sigma coverage",
          RunRigSimRenders, /*cost_seconds=*/40};
}

}  // namespace omnilrf::experiments::tables
