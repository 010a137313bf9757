// Rendered rigs shared by the experiments that calibrate on omnidirectional renders with known
// truth (models/camera/omni_renderer.h): table-5.4, table-5.5-sim, table-5.10, fig-5.16 and
// fig-5.17. The calibration chain itself is experiments/pipelines/rig_calibration.h.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>

#include "experiments/pipelines/rig_calibration.h"
#include "experiments/tables/experiment.h"
#include "models/camera/hyperbolic_camera.h"

namespace omnilrf::experiments::tables {

// The rendered rig of Table 5.4: corridor-4f at the scene's pose with a round gray board under
// the robot, walkers around it.
cv::Mat RenderCentreScene(const camera::HyperbolicCamera& mirror, std::uint64_t seed);

// The rendered rig of Table 5.10 and the simulated Table 5.5: the default rig in corridor-4f,
// calibrated by the whole chain on renders (pipelines::CalibrateRigOnRenders) — centre, mirror,
// rotation offset, HPVCL radius, quartic — never from the truth. Seeds derive from
// `context.seed` and `name` (the experiment id).
pipelines::RigCalibrationOnRenders CalibrateRenderedRig(const RunContext& context,
                                                        const std::string& name);

}  // namespace omnilrf::experiments::tables
