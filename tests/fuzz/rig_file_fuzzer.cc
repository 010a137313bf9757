// libFuzzer target: calibration::ParseRig (the rig file the `calibrate` steps share): any input is
// a typed rig or a core::Error naming a line; and a rig written back parses again.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "calibration/rig.h"
#include "models/core/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace omnilrf::calibration;
  Rig rig;
  try {
    rig = ParseRig("fuzz.json", std::string_view(reinterpret_cast<const char*>(data), size));
  } catch (const omnilrf::core::Error&) {
    return 0;
  }
  (void)ParseRig("roundtrip.json", ToJson(rig).dump(2));  // must not throw
  return 0;
}
