// Built instead of ros_bag_messages.cc when rosbag_storage was not found.
#include <stdexcept>

#include "experiments/io/ros_bag_messages.h"

namespace omnilrf::experiments::io::ros_bag_messages {
namespace {
[[noreturn]] void Unavailable() {
  throw std::runtime_error(
      "this omnilrf was built without ROS bag support (install librosbag-storage-dev and the "
      "message packages with scripts/install-deps.sh, then rebuild)");
}
}  // namespace

bool Available() { return false; }
Messages Read(const std::string&, const std::string&) { Unavailable(); }
void Write(const std::string&, const Messages&, const std::string&, std::uint32_t) {
  Unavailable();
}

}  // namespace omnilrf::experiments::io::ros_bag_messages
