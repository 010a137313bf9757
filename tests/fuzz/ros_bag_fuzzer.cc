// libFuzzer target: ReadRosBag (the record check, then rosbag_storage) on a bag file. Only
// omnilrf's code is instrumented; rosbag_storage is Debian's build.
#include <cstddef>
#include <cstdint>

#include "experiments/io/ros_bag.h"
#include "models/core/error.h"
#include "tests/fuzz/fuzz_input_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  const std::string path = omnilrf::fuzz::WriteInputFile(data, size, "bag", ".bag");
  try {
    (void)omnilrf::experiments::io::ReadRosBag(path);
  } catch (const omnilrf::core::Error&) {
  }
  return 0;
}
