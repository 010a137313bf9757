// libFuzzer target: ReadTrajectory (the trajectory files of `omnilrf localize`), and the
// round trip: text written by TrajectoryToText must read back.
#include <cstddef>
#include <cstdint>
#include <string>

#include "experiments/io/trajectory.h"
#include "models/core/error.h"
#include "tests/fuzz/fuzz_input_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace omnilrf::experiments::io;
  const std::string path = omnilrf::fuzz::WriteInputFile(data, size, "trajectory", ".txt");
  std::vector<TrajectoryPose> trajectory;
  try {
    trajectory = ReadTrajectory(path);
  } catch (const omnilrf::core::Error&) {
    return 0;
  }
  const std::string text = TrajectoryToText(trajectory);
  const std::string again = omnilrf::fuzz::WriteInputFile(
      reinterpret_cast<const std::uint8_t*>(text.data()), text.size(), "trajectory2", ".txt");
  if (ReadTrajectory(again).size() != trajectory.size()) __builtin_trap();
  return 0;
}
