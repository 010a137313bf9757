// libFuzzer target: ReadTumTrajectory (experiments/io/trajectory_formats.h), and the round trip:
// text written by TumTrajectoryToText must read back to as many poses.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "experiments/io/line_reader.h"
#include "experiments/io/trajectory_formats.h"
#include "models/core/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace omnilrf::experiments::io;
  LineReader reader("fuzz.tum", std::string_view(reinterpret_cast<const char*>(data), size));
  std::vector<TrajectoryPose> trajectory;
  try {
    trajectory = ReadTumTrajectory(reader);
  } catch (const omnilrf::core::Error&) {
    return 0;
  }
  LineReader again("roundtrip.tum", TumTrajectoryToText(trajectory));
  if (ReadTumTrajectory(again).size() != trajectory.size()) __builtin_trap();
  return 0;
}
