#include "experiments/tables/omni_fixtures.h"

#include <string>

#include "models/camera/omni_renderer.h"
#include "models/core/rng.h"
#include "models/world/scene_io.h"

namespace omnilrf::experiments::tables {

cv::Mat RenderCentreScene(const camera::HyperbolicCamera& mirror, std::uint64_t seed) {
  const world::Scene scene = world::LoadScene("corridor-4f");
  return pipelines::RenderGrayBoardScene(scene, mirror,
                                         camera::OmniRig{.pose = scene.sensor_pose()}, 3, seed);
}

pipelines::RigCalibrationOnRenders CalibrateRenderedRig(const RunContext& context,
                                                        const std::string& name) {
  return pipelines::CalibrateRigOnRenders(
      pipelines::RenderedRigTruth{},
      {.scene = "corridor-4f", .seed = core::DeriveSeed(context.seed, name + "/rig")});
}

}  // namespace omnilrf::experiments::tables
