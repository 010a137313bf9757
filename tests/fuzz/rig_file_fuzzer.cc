// libFuzzer target: ParseRig (the rig file the `calibrate` steps share): any input is a JSON
// object or a core::Error naming a line; and an object written back parses again.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "experiments/io/rig_file.h"
#include "models/core/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace omnilrf::experiments::io;
  nlohmann::json rig;
  try {
    rig = ParseRig("fuzz.json", std::string_view(reinterpret_cast<const char*>(data), size));
  } catch (const omnilrf::core::Error&) {
    return 0;
  }
  if (!rig.is_object()) __builtin_trap();
  (void)ParseRig("roundtrip.json", rig.dump(2));  // must not throw
  return 0;
}
