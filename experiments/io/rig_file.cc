#include "experiments/io/rig_file.h"

#include <algorithm>
#include <filesystem>

#include "experiments/io/atomic_file.h"
#include "models/core/error.h"

namespace omnilrf::experiments::io {

nlohmann::json ParseRig(const std::string& name, std::string_view text) {
  nlohmann::json rig;
  try {
    rig = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte is 1-based; the line is one more than the newlines before it.
    const size_t before = std::min(e.byte > 0 ? e.byte - 1 : 0, text.size());
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + before, '\n'));
    throw core::DataError(name, line, std::string("rig file is not valid JSON: ") + e.what());
  } catch (const nlohmann::json::exception& e) {
    // e.g. out_of_range.406 "number overflow" for 3e841 (found by tests/fuzz).
    throw core::DataError(name, 0, std::string("rig file is not valid JSON: ") + e.what());
  }
  if (!rig.is_object()) throw core::DataError(name, 0, "rig file must hold a JSON object");
  return rig;
}

nlohmann::json ReadRigFile(const std::string& path) {
  if (path.empty() || !std::filesystem::exists(path)) return nlohmann::json::object();
  return ParseRig(path, ReadFile(path));
}

}  // namespace omnilrf::experiments::io
