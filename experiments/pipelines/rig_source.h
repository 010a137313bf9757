// Where the robot pipeline's rig comes from (`omnilrf run --rig`, `--rig-file`): the calibration
// chain run on renders of the simulated rig (experiments/pipelines/rig_calibration.h), a rig file
// made by `omnilrf calibrate`, or the renderer's own numbers (the idealised runs).
#pragma once

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "models/people/image_confirmation.h"

namespace omnilrf::pipelines {

struct RigChoice {
  std::string source;                    // "calibrated", "file" or "truth"
  people::ConfirmationRig confirmation;  // what the boxes and the head test use
  // centre_px, centre_truth_px, rotation_offset_deg, rotation_offset_truth_deg, mirror_a_mm,
  // mirror_b_mm, focal_length_px and their truths, and the rig file's JSON ("rig_file").
  nlohmann::json summary;
};

// `kind`: "calibrated" (calibrates on renders of PedestrianRig(), seeded by `seed`), "truth", or
// "file" (reads `file`; core::DataError naming the file and line for a missing or non-numeric
// key). Throws core::InvalidOptions for another kind.
RigChoice ChooseRig(const std::string& kind, const std::string& file, std::uint64_t seed,
                    const std::function<void(double)>& progress = [](double) {});

}  // namespace omnilrf::pipelines
