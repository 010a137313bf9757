// A strict pass over the records of a ROS bag v2.0 file before rosbag_storage reads it:
// rosbag_storage trusts the lengths inside a bag (a corrupt header field length makes it copy
// past its buffer and crash), so every length, header field, chunk and index reference is
// checked here first. What it checks (the format of wiki.ros.org/Bags/Format/2.0):
//   - the version line "#ROSBAG V2.0";
//   - every record (top level and inside each chunk): its header and data fit in what holds
//     them; every header field is a `name=value` whose length fits; the op is known;
//   - chunks: compression none, bz2 or lz4, a size that the decompressed data has exactly;
//   - connection records: their data is a header too;
//   - index data (version 1): count entries of 12 bytes, each offset the start of a record of the
//     chunk before it; chunk info: chunk_pos the start of a chunk; the bag header's index_pos
//     the start of a record (0: unindexed, which rosbag_storage reports itself).
// C++17, for the same translation units as ros_bag_messages.cc.
#pragma once

#include <string>

namespace omnilrf::experiments::io::ros_bag_messages {

// Throws std::runtime_error("record at byte N: <problem>") (or "not a ROS bag v2.0 file ...").
void CheckBagRecords(const std::string& path);

}  // namespace omnilrf::experiments::io::ros_bag_messages
