// Rendered rigs shared by the experiments that calibrate on omnidirectional renders with known
// truth (models/camera/omni_renderer.h): table-5.4, table-5.5-sim, table-5.10, fig-5.16 and
// fig-5.17.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>

#include "calibration/lower_line.h"
#include "calibration/mirror_fit.h"
#include "experiments/tables/experiment.h"
#include "models/camera/hyperbolic_camera.h"
#include "models/camera/omni_renderer.h"
#include "models/sensors/laser_scan.h"
#include "models/world/scene.h"

namespace omnilrf::experiments::tables {

// The rendered rig of Table 5.4: corridor-4f at the scene's pose with a round gray board under
// the robot, walkers around it.
cv::Mat RenderCentreScene(const camera::HyperbolicCamera& mirror, std::uint64_t seed);

// `scene` with every element dark from the floor to `height_meters`: a horizontal colour edge at
// that height on every wall, door and pillar (the thesis' gray board at a known height, Fig. 5.33).
world::Scene WithDarkBand(const world::Scene& scene, double height_meters);

// The rendered rig of Table 5.10 and the simulated Table 5.5: corridor-4f, one LMS-100 scan at
// 0.9 m, and the lower-line model built from the calibration chain on renders — centre (Table
// 5.4's search), mirror (Eq. 5.7's fit), HPVCL radius (the band edge at the viewpoint's height,
// Fig. 5.15–5.16) — never from the truth.
struct CalibratedRenderedRig {
  world::Scene scene;
  camera::HyperbolicCamera truth;
  camera::OmniRig rig;
  camera::OmniRenderOptions render_options;
  sensors::LaserScan scan;
  calibration::MirrorFit mirror;
  calibration::LowerLineModel model;

  // Gray (float) render with every element dark from the floor to `height`.
  cv::Mat RenderBand(double height) const;
  // The image azimuth of beam i (through the rig's rotation offset).
  double Azimuth(size_t i) const;
};

// Seeds derive from `context.seed` and `name` (the experiment id).
CalibratedRenderedRig CalibrateRenderedRig(const RunContext& context, const std::string& name);

}  // namespace omnilrf::experiments::tables
