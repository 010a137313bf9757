// libFuzzer target: ReadTrajectory (the trajectory files of `omnilrf localize`), and the
// round trip: text written by TrajectoryToText must read back.
#include <cstddef>
#include <cstdint>
#include <string>

#include "experiments/io/line_reader.h"
#include "experiments/io/trajectory.h"
#include "models/core/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace omnilrf::experiments::io;
  LineReader reader("fuzz.txt", std::string_view(reinterpret_cast<const char*>(data), size));
  std::vector<TrajectoryPose> trajectory;
  try {
    trajectory = ReadTrajectory(reader);
  } catch (const omnilrf::core::Error&) {
    return 0;
  }
  const std::string text = TrajectoryToText(trajectory);
  LineReader again("roundtrip.txt", text);
  if (ReadTrajectory(again).size() != trajectory.size()) __builtin_trap();
  return 0;
}
