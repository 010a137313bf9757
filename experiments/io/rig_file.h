// The rig file: one JSON object that the `calibrate` steps fill in, one key per step ("centre",
// "intrinsics", "distance_pixel", "rotation", ...), each step rewriting only its own key.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace omnilrf::experiments::io {

// Parses `text` as a rig file named `name`. Throws core::DataError(name, line, problem) when it
// is not JSON (the line of the first error) or not a JSON object.
nlohmann::json ParseRig(const std::string& name, std::string_view text);

// Reads the rig file at `path`; an empty object when `path` is empty or does not exist yet (the
// first calibration step creates it).
nlohmann::json ReadRigFile(const std::string& path);

}  // namespace omnilrf::experiments::io
