// The calibration chain of the thesis' rig on renders (thesis §4.2, §5.2.2, §4.3.2, §5.5.1):
// every number of the rig file (calibration/rig.h) measured on ray-traced images and simulated
// scans of a rig whose truth is known, never copied from the renderer.
//
//   centre          the gray-board search (Table 5.4, calibration/thesis_centre_search.h) on a
//                   render with a round gray board under the rig and walkers around it
//   mirror          the SVD hyperbola fit (Eq. 5.7, calibration/mirror_fit.h) to a side view of
//                   the mirror (camera::RenderMirrorProfile)
//   rotation        LRF corners (break and angular points) against the panorama's vertical lines
//                   from several rig poses, paired automatically (Table 5.6,
//                   calibration/angle_matching.h); the panorama unwrapped about the calibrated
//                   centre; by default in corridor-5f, whatever `scene` is
//   horizon         the HPVCL radius (Fig. 5.15–5.16): every element dark up to the viewpoint's
//                   height, the band edge's median radius about the calibrated centre; with the
//                   mirror's a, b it gives the focal length f = R_HPVCL · 2bc / a² (Eq. 4.11)
//   distance_pixel  the quartic (Table 5.5, Fig. 5.19): every element dark up to the LRF's
//                   height, each beam's range against its edge's image radius along the beam's
//                   image azimuth through the calibrated offset
//
// The renders whose pixels a step does not read are masked (OmniRenderOptions::render_mask):
// a traced pixel has the value it has in the full image, so masking changes cost, not results.
// Deterministic for a fixed seed; thread-safe (pure function of its inputs).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <span>
#include <string>
#include <vector>

#include "calibration/angle_matching.h"
#include "calibration/lower_line.h"
#include "calibration/mirror_fit.h"
#include "calibration/rig.h"
#include "models/camera/hyperbolic_camera.h"
#include "models/camera/image_ops.h"
#include "models/camera/omni_renderer.h"
#include "models/core/option_schema.h"
#include "models/core/pose2.h"
#include "models/people/image_confirmation.h"
#include "models/sensors/laser_scan.h"
#include "models/sensors/lrf_spec.h"
#include "models/world/scene.h"

namespace omnilrf::pipelines {

// What the renders are made with: the truth the calibrated rig file is compared with.
struct RenderedRigTruth {
  camera::HyperbolicCamera camera;
  double rotation_offset_degrees = 4.75;  // LRF azimuth − camera azimuth (thesis Table 5.6)
  double viewpoint_height_meters = 1.8;   // thesis: camera at 180 cm
};

struct RigCalibrationOptions {
  // The scene the rig stands in for the centre, horizon and quartic steps (data/scenes); the rig
  // at its sensor pose. corridor-4f: in the lamp-lit corridor-5f the gray board's outline merges
  // with the floor and walls around it and the centre search finds no circle.
  std::string scene = "corridor-4f";
  std::uint64_t seed = 1;
  double lrf_height_meters = 0.9;  // the thesis' LMS-100 at 90 cm
  // Walkers around the gray board (the centre search must survive feet on the board).
  int centre_walkers = 3;
  // The rotation step's site: the pedestrian corridor, whose door recesses, pillars and ends give
  // LRF corners and vertical lines at many azimuths (measured: corridor-4f has too few pairs for
  // an offset; in ncslab, the thesis' 6F lab, the offset came out a few tenths of a degree low
  // with the LMS-100 corner correction); empty: `scene`.
  std::string rotation_scene = "corridor-5f";
  // Its rig poses, relative to that scene's sensor pose (x, y in m, heading): more poses, more
  // corner/line pairs.
  std::vector<core::Pose2> rotation_views = DefaultRotationViews();
  // The panorama of the vertical lines: the annulus between the camera's own reflection and the
  // mirror rim as a person picks it on the image (px about the calibrated centre; the defaults of
  // `omnilrf calibrate rotation`).
  double panorama_min_radius_px = 65.0;
  double panorama_max_radius_px = 375.0;
  // Its columns over 360° (+1): 0.25° columns, half the thesis' 721, place the lines finer.
  int panorama_width_px = 1441;
  // The corner/line association (not key=value options).
  calibration::AngleMatchOptions angle_match{.final_tolerance_degrees = 0.5};
  // The side view of the mirror: how far up the profile is photographed and its scale.
  double profile_height_mm = 18.0;
  double profile_px_per_mm = 25.0;
  // Where the HPVCL edge is searched (px about the calibrated centre).
  double horizon_expected_radius_px = 300.0;
  double horizon_window_px = 40.0;
  // Beams whose range lies in this interval give distance → pixel pairs (m).
  double distance_pixel_min_range_meters = 2.0;
  double distance_pixel_max_range_meters = 11.0;
  // Pairs farther from the first quartic than this many residual RMS are dropped and the quartic
  // refitted.
  double distance_pixel_outlier_rms = 3.0;
  // Render only the pixels a step reads (false: whole frames, for figures).
  bool mask_renders = true;

  template <typename Visitor>
  void Visit(Visitor& v) {
    v("scene", scene, "", "scene the rig stands in");
    v("seed", seed, "", "seed of renders, noise and walkers");
    v("lrf_height_m", lrf_height_meters, "m", "LRF plane above the floor", core::GreaterThan(0.0));
    v("centre_walkers", centre_walkers, "walkers", "walkers around the gray board",
      core::AtLeast(0));
    v("rotation_scene", rotation_scene, "", "scene of the rotation step (empty: scene)");
    v("panorama_min_radius_px", panorama_min_radius_px, "px", "panorama inner radius",
      core::AtLeast(0.0));
    v("panorama_max_radius_px", panorama_max_radius_px, "px", "panorama outer radius",
      core::GreaterThan(0.0));
    v("panorama_width_px", panorama_width_px, "px", "panorama columns over 360 deg (+1)",
      core::AtLeast(2));
    v("profile_height_mm", profile_height_mm, "mm", "mirror profile photographed up to",
      core::GreaterThan(0.0));
    v("profile_px_per_mm", profile_px_per_mm, "px/mm", "scale of the mirror profile",
      core::GreaterThan(0.0));
    v("horizon_expected_radius_px", horizon_expected_radius_px, "px", "HPVCL edge searched about",
      core::GreaterThan(0.0));
    v("horizon_window_px", horizon_window_px, "px", "± search window of the HPVCL edge",
      core::GreaterThan(0.0));
    v("distance_pixel_min_range_m", distance_pixel_min_range_meters, "m",
      "shortest range of a distance-pixel pair", core::GreaterThan(0.0));
    v("distance_pixel_max_range_m", distance_pixel_max_range_meters, "m",
      "longest range of a distance-pixel pair", core::GreaterThan(0.0));
    v("distance_pixel_outlier_rms", distance_pixel_outlier_rms, "RMS",
      "pairs farther from the first quartic are dropped", core::GreaterThan(0.0));
    v("mask_renders", mask_renders, "", "render only the pixels a step reads");
  }
  // Throws core::InvalidOptions naming the key.
  void Validate() const;
  // Five poses within half a metre of the sensor pose, turned by up to 65°.
  static std::vector<core::Pose2> DefaultRotationViews();
};

// One rig pose of the rotation step: a render without walkers, its panorama and vertical lines,
// one LRF scan and its corners.
struct RotationView {
  camera::OmniRig rig;  // the true pose and offset rendered
  cv::Mat image;        // BGR; only the panorama's annulus is traced when masked
  cv::Mat panorama;
  camera::VerticalLineResult lines;
  sensors::LaserScan scan;
  calibration::AngleFeatures features;  // LRF corners and line azimuths (degrees)
};

// The rotation step of one rig pose from what a user has, an omnidirectional image and the LRF
// scan taken with it: the panorama unwrapped with `panorama` (about the calibrated centre), its
// vertical lines, and the feature azimuths — the scan's corners (found with `corners`) and the
// lines'. `omnilrf calibrate rig --scan` and `calibrate rotation --scan` run it on the user's
// files, RenderRotationViews on renders.
struct RotationFeatures {
  cv::Mat panorama;
  camera::VerticalLineResult lines;
  calibration::AngleFeatures features;
};
RotationFeatures FindRotationFeatures(const cv::Mat& image, const sensors::LaserScan& scan,
                                      const camera::PanoramaOptions& panorama,
                                      const calibration::ScanCornerOptions& corners);

// The rotation step's views at `rig.pose` · each of `offsets`, unwrapped with `panorama` (whose
// centre is the calibrated one), LMS-100 corners found with `corners`. Seeds derive from `seed`
// and the view index.
std::vector<RotationView> RenderRotationViews(
    const world::Scene& scene, const camera::HyperbolicCamera& camera, const camera::OmniRig& rig,
    std::span<const core::Pose2> offsets, const camera::PanoramaOptions& panorama,
    double lrf_height_meters, std::uint64_t seed, const calibration::ScanCornerOptions& corners,
    bool mask_renders = true);

// The corner options for scans of `spec`'s LRF: break points moved by half the spec's beam
// divergence (a datasheet value; measured on renders of corridor-5f with the LMS-100, the plain
// midpoint lies that far out towards the far side of each jump). Lms100CornerOptions: the chain's.
calibration::ScanCornerOptions CornerOptionsFor(const sensors::LrfSpec& spec);
calibration::ScanCornerOptions Lms100CornerOptions();

struct RigCalibrationOnRenders {
  calibration::Rig rig;  // the rig file: centre, mirror, rotation, horizon, distance_pixel
  RenderedRigTruth truth;
  world::Scene scene;
  camera::OmniRig true_rig;  // the scene's sensor pose with the true offset (what was rendered)
  camera::OmniRenderOptions render_options;  // of the band renders (seeded)
  sensors::LaserScan scan;                   // the LMS-100 scan at the sensor pose
  calibration::MirrorFit mirror_fit;
  // Per rig pose of the rotation step (in options.rotation_scene): its LRF corners and vertical
  // lines (degrees), and the corner/line pairs matched among them.
  std::vector<calibration::AngleFeatures> rotation_features;
  calibration::AngleMatch rotation_match;
  // The distance → pixel pairs the quartic was fitted to (outliers dropped): beam range (m),
  // edge radius (px).
  std::vector<double> pair_ranges_meters;
  std::vector<double> pair_radii_px;
  double seconds = 0.0;  // wall time of the whole chain
  int renders = 0;       // omnidirectional renders made

  // Calibrated − true projection centre (px).
  Eigen::Vector2d CentreErrorPx() const;
  // Calibrated − true rotation offset, wrapped (degrees).
  double RotationOffsetErrorDegrees() const;
  // The lower-line model of the calibrated rig (LowerLineModelFromRig).
  calibration::LowerLineModel Model() const;
  // The image azimuth of scan beam `i` through the calibrated rotation offset (radians).
  double Azimuth(size_t i) const;
  // Gray (float) whole-frame render of the scene, no walkers, every element dark from the floor
  // to `height_meters` (the thesis' gray board at a known height, Fig. 5.33).
  cv::Mat RenderBand(double height_meters) const;
};

// Runs the chain. Throws core::InvalidOptions for broken options or truth camera, and core::Error
// from the step that fails (no gray board found, too few corner/line pairs, ...).
RigCalibrationOnRenders CalibrateRigOnRenders(const RenderedRigTruth& truth,
                                              const RigCalibrationOptions& options = {});

// A render of `scene` with a round gray board (camera::AddRoundFloorBoard) under `rig` and
// `walkers` walkers around it: the input of the gray-board centre search. Only the pixels where
// `render_mask` is non-zero are traced when it is given (OmniRenderOptions::render_mask).
cv::Mat RenderGrayBoardScene(world::Scene scene, const camera::HyperbolicCamera& camera,
                             const camera::OmniRig& rig, int walkers, std::uint64_t seed,
                             const cv::Mat& render_mask = {});

// `scene` with every element dark from the floor to `height_meters`: a horizontal colour edge at
// that height on every wall, door and pillar (the thesis' gray board at a known height, Fig. 5.33).
world::Scene WithDarkBand(const world::Scene& scene, double height_meters);

// The lower-line model (calibration/lower_line.h) of a rig file's "centre", "mirror", "horizon"
// and "rotation" members. Throws core::DataError(file_name, 0, ...) naming the first missing
// member and the step that makes it, e.g. `rig.json: no "rotation" member (run omnilrf calibrate
// rotation)`; core::InvalidOptions when the members' values break the model.
calibration::LowerLineModel LowerLineModelFromRig(const calibration::Rig& rig,
                                                  const std::string& file_name,
                                                  double viewpoint_height_meters = 1.8);

struct ConfirmationRigOptions {
  // Mounting height of the mirror's viewpoint (measured by tape; no rig-file member holds it).
  double viewpoint_height_meters = 1.8;
  // The mirror's useful annulus (px about the centre) and the image size: the camera's, as the
  // rig's photographs show them.
  double rim_radius_px = camera::HyperbolicCamera{}.rim_radius_px;
  double inner_radius_px = camera::HyperbolicCamera{}.inner_radius_px;
  int image_width_px = 1024;
  int image_height_px = 768;
  // The frame panorama boxes are reported in (the thesis' 350 × 721).
  int panorama_width_px = 721;
  int panorama_height_px = 350;

  template <typename Visitor>
  void Visit(Visitor& v) {
    v("viewpoint_height_m", viewpoint_height_meters, "m", "mirror viewpoint above the floor",
      core::GreaterThan(0.0));
    v("rim_radius_px", rim_radius_px, "px", "mirror rim about the centre", core::GreaterThan(0.0));
    v("inner_radius_px", inner_radius_px, "px", "camera's own reflection about the centre",
      core::AtLeast(0.0));
    v("image_width_px", image_width_px, "px", "image width", core::AtLeast(1));
    v("image_height_px", image_height_px, "px", "image height", core::AtLeast(1));
    v("panorama_width_px", panorama_width_px, "px", "frame panorama columns", core::AtLeast(2));
    v("panorama_height_px", panorama_height_px, "px", "frame panorama rows", core::AtLeast(1));
  }
  void Validate() const;
};

// The pedestrian confirmation's rig (people/image_confirmation.h) from a rig file: camera and
// rotation offset from LowerLineModelFromRig (same errors), the panorama about the calibrated
// centre between the inner reflection and the rim.
people::ConfirmationRig ConfirmationRigFromRig(const calibration::Rig& rig,
                                               const std::string& file_name,
                                               const ConfirmationRigOptions& options = {});

}  // namespace omnilrf::pipelines
