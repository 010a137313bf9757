#include "experiments/pipelines/rig_calibration.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "calibration/horizon_radius.h"
#include "calibration/polynomial_fit.h"
#include "calibration/rotation_offset.h"
#include "calibration/thesis_centre_search.h"
#include "models/camera/image_ops.h"
#include "models/core/angles.h"
#include "models/core/error.h"
#include "models/core/rng.h"
#include "models/core/timer.h"
#include "models/sensors/lrf_simulator.h"
#include "models/world/scene_io.h"

namespace omnilrf::pipelines {
namespace {

// An 8-bit mask of the camera's size: the annulus [inner, outer] (px) about `centre`.
cv::Mat AnnulusMask(const camera::HyperbolicCamera& camera, const Eigen::Vector2d& centre,
                    double inner, double outer) {
  cv::Mat mask(camera.height_px, camera.width_px, CV_8UC1, cv::Scalar(0));
  const cv::Point c(static_cast<int>(std::lround(centre.x())),
                    static_cast<int>(std::lround(centre.y())));
  cv::circle(mask, c, static_cast<int>(std::ceil(outer)) + 1, cv::Scalar(255), cv::FILLED);
  if (inner > 1.0) {
    cv::circle(mask, c, static_cast<int>(std::floor(inner)) - 1, cv::Scalar(0), cv::FILLED);
  }
  return mask;
}

// Image azimuth (radians) of an LRF beam angle through a rotation offset (omni_renderer.h).
double ImageAzimuth(double lrf_angle_radians, double rotation_offset_degrees) {
  return lrf_angle_radians - core::DegreesToRadians(rotation_offset_degrees);
}

void RequireMember(bool present, const std::string& file_name, const char* member,
                   const char* step) {
  if (!present) {
    throw core::DataError(
        file_name, 0,
        std::string("no \"") + member + "\" member (run omnilrf calibrate " + step + ")");
  }
}

}  // namespace

void RigCalibrationOptions::Validate() const {
  core::CheckRules(*this, "RigCalibrationOptions");
  angle_match.Validate();
  if (rotation_views.empty()) {
    throw core::InvalidOptions("RigCalibrationOptions: rotation_views is empty; need >= 1 pose");
  }
  if (!(panorama_min_radius_px < panorama_max_radius_px)) {
    throw core::InvalidOptions(
        "RigCalibrationOptions: panorama_min_radius_px must be < panorama_max_radius_px");
  }
  if (!(distance_pixel_min_range_meters < distance_pixel_max_range_meters)) {
    throw core::InvalidOptions(
        "RigCalibrationOptions: distance_pixel_min_range_m must be < distance_pixel_max_range_m");
  }
}

void ConfirmationRigOptions::Validate() const {
  core::CheckRules(*this, "ConfirmationRigOptions");
  if (!(inner_radius_px < rim_radius_px)) {
    throw core::InvalidOptions("ConfirmationRigOptions: inner_radius_px must be < rim_radius_px");
  }
}

cv::Mat RenderGrayBoardScene(world::Scene scene, const camera::HyperbolicCamera& camera,
                             const camera::OmniRig& rig, int walkers, std::uint64_t seed,
                             const cv::Mat& render_mask) {
  const Eigen::Vector2d at(rig.pose.x(), rig.pose.y());
  const auto placed = camera::PlaceWalkers(scene, at, walkers, seed);
  camera::AddRoundFloorBoard(&scene, at);
  return camera::RenderOmniImage(scene, placed, camera, rig,
                                 {.seed = seed, .render_mask = render_mask});
}

world::Scene WithDarkBand(const world::Scene& scene, double height_meters) {
  world::Scene banded;
  banded.set_name(scene.name() + "-band");
  banded.set_sensor_pose(scene.sensor_pose());
  for (const world::Material& m : scene.materials()) {
    if (!world::IsBuiltinMaterial(m.name)) banded.AddMaterial(m);
  }
  for (const world::Element& e : scene.elements()) {
    const double top = e.bottom_meters + e.height_meters;
    if (top <= height_meters) {
      world::Element dark = e;
      dark.material = "dark";
      banded.AddElement(dark);
    } else if (e.bottom_meters < height_meters) {
      world::Element dark = e, upper = e;
      dark.material = "dark";
      dark.height_meters = height_meters - e.bottom_meters;
      upper.bottom_meters = height_meters;
      upper.height_meters = top - height_meters;
      banded.AddElement(dark);
      banded.AddElement(upper);
    } else {
      banded.AddElement(e);
    }
  }
  return banded;
}

std::vector<core::Pose2> RigCalibrationOptions::DefaultRotationViews() {
  const auto pose = [](double x, double y, double degrees) {
    return core::Pose2(x, y, core::DegreesToRadians(degrees));
  };
  return {pose(0.0, 0.0, 0.0), pose(0.4, 0.3, 25.0), pose(-0.4, -0.3, -30.0), pose(0.3, -0.4, 60.0),
          pose(-0.3, 0.4, -65.0)};
}

calibration::ScanCornerOptions CornerOptionsFor(const sensors::LrfSpec& spec) {
  return {.near_edge_widening_degrees = 0.5 * core::RadiansToDegrees(spec.beam_divergence_radians)};
}

calibration::ScanCornerOptions Lms100CornerOptions() {
  return CornerOptionsFor(sensors::LrfSpec::ByName("lms100"));
}

RotationFeatures FindRotationFeatures(const cv::Mat& image, const sensors::LaserScan& scan,
                                      const camera::PanoramaOptions& panorama,
                                      const calibration::ScanCornerOptions& corners) {
  RotationFeatures found{.panorama = camera::UnwrapPanorama(image, panorama)};
  found.lines =
      camera::DetectVerticalLines(found.panorama, panorama, {.min_length_fraction = 0.08});
  found.features.lrf_degrees = calibration::ScanCornerDegrees(scan, corners);
  for (const auto& line : found.lines.lines) {
    found.features.camera_degrees.push_back(line.azimuth_degrees);
  }
  return found;
}

std::vector<RotationView> RenderRotationViews(
    const world::Scene& scene, const camera::HyperbolicCamera& camera, const camera::OmniRig& rig,
    std::span<const core::Pose2> offsets, const camera::PanoramaOptions& panorama,
    double lrf_height_meters, std::uint64_t seed, const calibration::ScanCornerOptions& corners,
    bool mask_renders) {
  const sensors::LrfSimulator lrf(sensors::LrfSpec::ByName("lms100"));
  std::vector<RotationView> views;
  for (size_t k = 0; k < offsets.size(); ++k) {
    RotationView view{.rig = rig};
    view.rig.pose = rig.pose * offsets[k];
    camera::OmniRenderOptions render{.seed = core::DeriveSeed(seed, "view", k)};
    if (mask_renders) {
      render.render_mask =
          AnnulusMask(camera, panorama.centre_px, panorama.min_radius_px, panorama.max_radius_px);
    }
    view.image = camera::RenderOmniImage(scene, {}, camera, view.rig, render);
    core::Rng lrf_rng(core::DeriveSeed(seed, "lrf", k));
    view.scan = lrf.Simulate(scene, view.rig.pose, lrf_height_meters, 0.0, lrf_rng);
    RotationFeatures found = FindRotationFeatures(view.image, view.scan, panorama, corners);
    view.panorama = std::move(found.panorama);
    view.lines = std::move(found.lines);
    view.features = std::move(found.features);
    views.push_back(std::move(view));
  }
  return views;
}

Eigen::Vector2d RigCalibrationOnRenders::CentreErrorPx() const {
  return rig.centre->centre_px - truth.camera.centre_px;
}

double RigCalibrationOnRenders::RotationOffsetErrorDegrees() const {
  return calibration::WrapDegrees(rig.rotation->offset_degrees - truth.rotation_offset_degrees);
}

calibration::LowerLineModel RigCalibrationOnRenders::Model() const {
  return LowerLineModelFromRig(rig, "rig on renders (" + scene.name() + ")",
                               truth.viewpoint_height_meters);
}

double RigCalibrationOnRenders::Azimuth(size_t i) const {
  return ImageAzimuth(scan.BeamAngle(i), rig.rotation->offset_degrees);
}

cv::Mat RigCalibrationOnRenders::RenderBand(double height_meters) const {
  return calibration::ToGrayFloat(camera::RenderOmniImage(WithDarkBand(scene, height_meters), {},
                                                          truth.camera, true_rig, render_options));
}

RigCalibrationOnRenders CalibrateRigOnRenders(const RenderedRigTruth& truth,
                                              const RigCalibrationOptions& options) {
  options.Validate();
  truth.camera.Validate();
  const core::Stopwatch stopwatch;
  const std::uint64_t seed = options.seed;
  RigCalibrationOnRenders c{.truth = truth, .scene = world::LoadScene(options.scene)};
  c.true_rig = camera::OmniRig{.pose = c.scene.sensor_pose(),
                               .viewpoint_height_meters = truth.viewpoint_height_meters,
                               .rotation_offset_degrees = truth.rotation_offset_degrees};
  c.render_options = camera::OmniRenderOptions{.seed = core::DeriveSeed(seed, "rig/band")};
  const camera::HyperbolicCamera& camera = truth.camera;

  // Centre: the gray-board search from the image centre. Its cut keeps a disc about the current
  // centre; the render is masked to that disc about the image centre with room for the search
  // to move.
  const calibration::CentreSearchOptions centre_options;
  cv::Mat board_mask;
  if (options.mask_renders) {
    const Eigen::Vector2d image_centre(std::round((camera.width_px - 1) / 2.0),
                                       std::round((camera.height_px - 1) / 2.0));
    board_mask = AnnulusMask(camera, image_centre, 0.0, centre_options.cut_radius_px + 60.0);
  }
  const cv::Mat board = RenderGrayBoardScene(c.scene, camera, c.true_rig, options.centre_walkers,
                                             core::DeriveSeed(seed, "rig/centre"), board_mask);
  ++c.renders;
  const calibration::CentreSearchResult search =
      calibration::SearchProjectionCentre(board, centre_options);
  calibration::RigCentreImage centre_image =
      calibration::CentreImageFromFit("render:gray-board", search.fit);
  for (const auto& step : search.iterations) centre_image.iterations.push_back(step.centre_px);
  c.rig.centre = calibration::RigCentre::Combine("gray-board", {std::move(centre_image)});
  const Eigen::Vector2d centre = c.rig.centre->centre_px;

  // Mirror: the profile fit on a side view.
  c.mirror_fit = calibration::FitMirrorProfile(
      camera::RenderMirrorProfile(camera, options.profile_height_mm, options.profile_px_per_mm,
                                  {960, 520}, {480.0, 470.0}),
      {.px_per_mm = options.profile_px_per_mm});
  c.rig.mirror =
      calibration::MirrorFromFit(c.mirror_fit, options.profile_px_per_mm, "render:mirror-profile");

  // Rotation: LRF corners against vertical lines, pooled over the rig poses.
  const camera::PanoramaOptions panorama{.centre_px = centre,
                                         .min_radius_px = options.panorama_min_radius_px,
                                         .max_radius_px = options.panorama_max_radius_px,
                                         .width_px = options.panorama_width_px};
  const world::Scene rotation_scene =
      options.rotation_scene.empty() ? c.scene : world::LoadScene(options.rotation_scene);
  const camera::OmniRig rotation_rig{.pose = rotation_scene.sensor_pose(),
                                     .viewpoint_height_meters = truth.viewpoint_height_meters,
                                     .rotation_offset_degrees = truth.rotation_offset_degrees};
  for (RotationView& view :
       RenderRotationViews(rotation_scene, camera, rotation_rig, options.rotation_views, panorama,
                           options.lrf_height_meters, core::DeriveSeed(seed, "rig/rotation"),
                           Lms100CornerOptions(), options.mask_renders)) {
    c.rotation_features.push_back(std::move(view.features));
    ++c.renders;
  }
  const std::vector<calibration::AngleFeatures>& features = c.rotation_features;
  // The scan at the sensor pose of `scene` (the other steps' and the tables').
  {
    const sensors::LrfSimulator lrf(sensors::LrfSpec::ByName("lms100"));
    core::Rng lrf_rng(core::DeriveSeed(seed, "rig/lrf"));
    c.scan = lrf.Simulate(c.scene, c.true_rig.pose, options.lrf_height_meters, 0.0, lrf_rng);
  }
  c.rotation_match = calibration::MatchAngles(features, options.angle_match);
  c.rig.rotation = calibration::RotationFromFit(c.rotation_match.offset);

  // Horizon: the band edge at the viewpoint's height about the calibrated centre.
  const auto band = [&](double height, double inner, double outer) {
    camera::OmniRenderOptions render = c.render_options;
    if (options.mask_renders) render.render_mask = AnnulusMask(camera, centre, inner, outer);
    ++c.renders;
    return calibration::ToGrayFloat(
        camera::RenderOmniImage(WithDarkBand(c.scene, height), {}, camera, c.true_rig, render));
  };
  const calibration::BandEdgeOptions horizon_edge{
      .expected_radius_px = options.horizon_expected_radius_px,
      .window_px = options.horizon_window_px};
  const double margin_px = 3.0;
  const cv::Mat horizon_gray =
      band(truth.viewpoint_height_meters,
           options.horizon_expected_radius_px - options.horizon_window_px - margin_px,
           options.horizon_expected_radius_px + options.horizon_window_px + margin_px);
  c.rig.horizon = calibration::HorizonFromMeasurement(
      calibration::MeasureHorizonRadius(horizon_gray, centre, 720, horizon_edge),
      "render:band-at-viewpoint", centre);

  // Distance → pixel: each beam's range against its edge at the LRF's height, searched about
  // the calibrated model's radius (as table-5.5-sim measured them).
  const calibration::LowerLineModel model = c.Model();
  const double lrf_height = options.lrf_height_meters;
  const double window_px = 25.0;
  const double near_px = model.RadiusPx(options.distance_pixel_min_range_meters, lrf_height);
  const double far_px = model.RadiusPx(options.distance_pixel_max_range_meters, lrf_height);
  const cv::Mat lrf_gray = band(lrf_height, std::min(near_px, far_px) - window_px - margin_px,
                                std::max(near_px, far_px) + window_px + margin_px);
  for (size_t i = 0; i < c.scan.size(); ++i) {
    const double range = c.scan.ranges[i];
    if (!c.scan.IsValid(i) || range < options.distance_pixel_min_range_meters ||
        range > options.distance_pixel_max_range_meters) {
      continue;
    }
    const double prior = model.RadiusPx(range, lrf_height);
    if (!std::isfinite(prior) || prior > options.panorama_max_radius_px) continue;
    const double measured = calibration::MeasureBandEdgePx(
        lrf_gray, centre, c.Azimuth(i), {.expected_radius_px = prior, .window_px = window_px});
    if (!std::isfinite(measured)) continue;
    c.pair_ranges_meters.push_back(range);
    c.pair_radii_px.push_back(measured);
  }
  if (c.pair_ranges_meters.size() < 20) {
    throw core::Error("CalibrateRigOnRenders: fewer than 20 distance-pixel pairs measured in " +
                      c.scene.name() + " (" + std::to_string(c.pair_ranges_meters.size()) + ")");
  }
  // One pass of outlier rejection: a beam at an edge of the scene (a door frame, a pillar's
  // silhouette) measures the edge of what is next to it.
  const calibration::PolynomialFit first =
      calibration::FitPolynomial(c.pair_ranges_meters, c.pair_radii_px);
  std::vector<double> ranges, radii;
  for (size_t k = 0; k < first.residuals.size(); ++k) {
    if (std::abs(first.residuals[k]) <= options.distance_pixel_outlier_rms * first.residual_rms) {
      ranges.push_back(c.pair_ranges_meters[k]);
      radii.push_back(c.pair_radii_px[k]);
    }
  }
  c.pair_ranges_meters = std::move(ranges);
  c.pair_radii_px = std::move(radii);
  c.rig.distance_pixel = calibration::DistancePixelFromFit(
      calibration::FitPolynomial(c.pair_ranges_meters, c.pair_radii_px));
  c.seconds = stopwatch.ElapsedSeconds();
  return c;
}

calibration::LowerLineModel LowerLineModelFromRig(const calibration::Rig& rig,
                                                  const std::string& file_name,
                                                  double viewpoint_height_meters) {
  RequireMember(rig.centre.has_value(), file_name, "centre", "centre");
  RequireMember(rig.mirror.has_value(), file_name, "mirror", "mirror");
  RequireMember(rig.horizon.has_value(), file_name, "horizon", "horizon");
  RequireMember(rig.rotation.has_value(), file_name, "rotation", "rotation");
  calibration::LowerLineModel model{.a_mm = rig.mirror->a_mm,
                                    .b_mm = rig.mirror->b_mm,
                                    .centre_px = rig.centre->centre_px,
                                    .horizon_radius_px = rig.horizon->radius_px,
                                    .viewpoint_height_meters = viewpoint_height_meters,
                                    .rotation_offset_degrees = rig.rotation->offset_degrees};
  model.Validate();
  return model;
}

people::ConfirmationRig ConfirmationRigFromRig(const calibration::Rig& rig,
                                               const std::string& file_name,
                                               const ConfirmationRigOptions& options) {
  options.Validate();
  const calibration::LowerLineModel model =
      LowerLineModelFromRig(rig, file_name, options.viewpoint_height_meters);
  people::ConfirmationRig out;
  out.camera = model.Camera();
  out.camera.rim_radius_px = options.rim_radius_px;
  out.camera.inner_radius_px = options.inner_radius_px;
  out.camera.width_px = options.image_width_px;
  out.camera.height_px = options.image_height_px;
  out.camera.Validate();
  out.viewpoint_height_meters = options.viewpoint_height_meters;
  out.rotation_offset_degrees = model.rotation_offset_degrees;
  out.panorama = camera::PanoramaOptions{.centre_px = model.centre_px,
                                         .min_radius_px = options.inner_radius_px,
                                         .max_radius_px = options.rim_radius_px,
                                         .width_px = options.panorama_width_px,
                                         .height_px = options.panorama_height_px};
  return out;
}

}  // namespace omnilrf::pipelines
