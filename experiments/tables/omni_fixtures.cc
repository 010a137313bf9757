#include "experiments/tables/omni_fixtures.h"

#include <string>
#include <vector>

#include "calibration/horizon_radius.h"
#include "calibration/lower_line.h"
#include "calibration/mirror_fit.h"
#include "calibration/thesis_centre_search.h"
#include "models/camera/omni_renderer.h"
#include "models/core/angles.h"
#include "models/core/rng.h"
#include "models/sensors/lrf_simulator.h"
#include "models/world/scene_io.h"

namespace omnilrf::experiments::tables {

cv::Mat RenderCentreScene(const camera::HyperbolicCamera& mirror, std::uint64_t seed) {
  world::Scene scene = world::LoadScene("corridor-4f");
  const camera::OmniRig rig{.pose = scene.sensor_pose()};
  const Eigen::Vector2d at(rig.pose.x(), rig.pose.y());
  const auto walkers = camera::PlaceWalkers(scene, at, 3, seed);
  camera::AddRoundFloorBoard(&scene, at);
  return camera::RenderOmniImage(scene, walkers, mirror, rig, {.seed = seed});
}

world::Scene WithDarkBand(const world::Scene& scene, double height_meters) {
  world::Scene banded;
  banded.set_name(scene.name() + "-band");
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

cv::Mat CalibratedRenderedRig::RenderBand(double height) const {
  return calibration::ToGrayFloat(
      camera::RenderOmniImage(WithDarkBand(scene, height), {}, truth, rig, render_options));
}

double CalibratedRenderedRig::Azimuth(size_t i) const {
  return scan.BeamAngle(i) - core::DegreesToRadians(model.rotation_offset_degrees);
}

CalibratedRenderedRig CalibrateRenderedRig(const RunContext& context, const std::string& name) {
  CalibratedRenderedRig c{.scene = world::LoadScene("corridor-4f")};
  c.rig = camera::OmniRig{.pose = c.scene.sensor_pose()};
  c.render_options = camera::OmniRenderOptions{.seed = context.seed};
  const calibration::CentreSearchResult centre = calibration::SearchProjectionCentre(
      RenderCentreScene(c.truth, core::DeriveSeed(context.seed, name + "/centre")));
  c.mirror = calibration::FitMirrorProfile(
      camera::RenderMirrorProfile(c.truth, 18.0, 25.0, {960, 520}, {480.0, 470.0}),
      {.px_per_mm = 25.0});
  const sensors::LrfSimulator lrf(sensors::LrfSpec::ByName("lms100"));
  core::Rng lrf_rng(core::DeriveSeed(context.seed, name + "/lrf"));
  c.scan = lrf.Simulate(c.scene, c.rig.pose, 0.9, 0.0, lrf_rng);
  c.model = calibration::LowerLineModel{.a_mm = c.mirror.a_mm,
                                        .b_mm = c.mirror.b_mm,
                                        .centre_px = centre.fit.circle.centre_px,
                                        .viewpoint_height_meters = c.rig.viewpoint_height_meters,
                                        .rotation_offset_degrees = c.rig.rotation_offset_degrees};
  // HPVCL: every edge at the viewpoint's height lies on one circle; its median radius.
  const cv::Mat gray = c.RenderBand(c.rig.viewpoint_height_meters);
  std::vector<double> azimuths;
  for (size_t i = 0; i < c.scan.size(); ++i) {
    if (c.scan.IsValid(i)) azimuths.push_back(c.Azimuth(i));
  }
  c.model.horizon_radius_px = calibration::MedianBandEdgePx(
      gray, c.model.centre_px, azimuths, {.expected_radius_px = 300.0, .window_px = 40.0});
  return c;
}

}  // namespace omnilrf::experiments::tables
