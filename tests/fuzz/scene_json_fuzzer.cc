// libFuzzer target: ParseScene (strict scene JSON), and the round trip: a scene that parses is
// written by SceneToJson and must parse again.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "models/core/error.h"
#include "models/world/scene_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::optional<omnilrf::world::Scene> scene;
  try {
    scene.emplace(omnilrf::world::ParseScene(text, "fuzz.json"));
  } catch (const omnilrf::core::Error&) {
    return 0;
  }
  const std::string json = omnilrf::world::SceneToJson(*scene);
  (void)omnilrf::world::ParseScene(json, "roundtrip.json");  // must not throw
  return 0;
}
