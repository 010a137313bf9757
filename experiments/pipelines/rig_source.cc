#include "experiments/pipelines/rig_source.h"

#include "calibration/rig.h"
#include "experiments/io/atomic_file.h"
#include "experiments/pipelines/pedestrian_cases.h"
#include "experiments/pipelines/rig_calibration.h"
#include "models/core/error.h"
#include "models/core/rng.h"

namespace omnilrf::pipelines {
namespace {

nlohmann::json Summary(const people::ConfirmationRig& rig, const people::ConfirmationRig& truth) {
  return {{"centre_px", {rig.camera.centre_px.x(), rig.camera.centre_px.y()}},
          {"centre_truth_px", {truth.camera.centre_px.x(), truth.camera.centre_px.y()}},
          {"centre_error_px", (rig.camera.centre_px - truth.camera.centre_px).norm()},
          {"rotation_offset_deg", rig.rotation_offset_degrees},
          {"rotation_offset_truth_deg", truth.rotation_offset_degrees},
          {"mirror_a_mm", rig.camera.a_mm},
          {"mirror_a_truth_mm", truth.camera.a_mm},
          {"mirror_b_mm", rig.camera.b_mm},
          {"mirror_b_truth_mm", truth.camera.b_mm},
          {"focal_length_px", rig.camera.focal_length_px},
          {"focal_length_truth_px", truth.camera.focal_length_px}};
}

// The confirmation rig's geometry that no rig-file member holds (mounting height, the image and
// its annulus, the frame panorama): the simulated rig's.
ConfirmationRigOptions Geometry(const people::ConfirmationRig& truth) {
  return {.viewpoint_height_meters = truth.viewpoint_height_meters,
          .rim_radius_px = truth.camera.rim_radius_px,
          .inner_radius_px = truth.camera.inner_radius_px,
          .image_width_px = truth.camera.width_px,
          .image_height_px = truth.camera.height_px,
          .panorama_width_px = truth.panorama.width_px,
          .panorama_height_px = truth.panorama.height_px};
}

}  // namespace

RigChoice ChooseRig(const std::string& kind, const std::string& file, std::uint64_t seed,
                    const std::function<void(double)>& progress) {
  const people::ConfirmationRig truth = PedestrianRig();
  if (kind == "truth") {
    progress(1.0);
    return {.source = "truth", .confirmation = truth, .summary = Summary(truth, truth)};
  }
  if (kind == "file") {
    const calibration::Rig rig = calibration::ParseRig(file, experiments::io::ReadFile(file));
    RigChoice choice{.source = "file",
                     .confirmation = ConfirmationRigFromRig(rig, file, Geometry(truth))};
    choice.summary = Summary(choice.confirmation, truth);
    choice.summary["rig_file"] = file;
    progress(1.0);
    return choice;
  }
  if (kind != "calibrated") {
    throw core::InvalidOptions("rig source '" + kind + "': calibrated, truth or file");
  }
  RigCalibrationOptions options;
  options.seed = core::DeriveSeed(seed, "rig-calibration");
  const RigCalibrationOnRenders calibrated = CalibrateRigOnRenders(
      RenderedRigTruth{.camera = truth.camera,
                       .rotation_offset_degrees = truth.rotation_offset_degrees,
                       .viewpoint_height_meters = truth.viewpoint_height_meters},
      options);
  RigChoice choice{.source = "calibrated",
                   .confirmation = ConfirmationRigFromRig(calibrated.rig, "the calibrated rig",
                                                          Geometry(truth))};
  choice.summary = Summary(choice.confirmation, truth);
  choice.summary["calibration_seconds"] = calibrated.seconds;
  choice.summary["calibration_renders"] = calibrated.renders;
  choice.summary["rig_file"] = calibration::ToJson(calibrated.rig);
  progress(1.0);
  return choice;
}

}  // namespace omnilrf::pipelines
