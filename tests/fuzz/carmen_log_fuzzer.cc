// libFuzzer target: ReadCarmenLog on a plain-text log (in memory). Any input must either parse or
// throw core::Error; a crash, sanitizer report, leak or other exception is a finding.
#include <cstddef>
#include <cstdint>

#include "experiments/io/carmen_log.h"
#include "experiments/io/line_reader.h"
#include "models/core/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace omnilrf::experiments::io;
  // The first byte picks the reader options, so that every laser-message and odometry mode is
  // exercised (the byte is part of the file too, usually as a comment or unknown message).
  CarmenReadOptions options;
  if (size > 0) {
    options.laser_messages = static_cast<CarmenLaserMessages>(data[0] % 4);
    options.odometry_source = static_cast<OdometrySource>((data[0] / 4) % 3);
    if (data[0] & 0x40) options.max_range_meters = 30.0;
  }
  try {
    LineReader reader("fuzz.log", std::string_view(reinterpret_cast<const char*>(data), size));
    const CarmenLog log = ReadCarmenLog(reader, options);
    (void)log.Summary();
    for (const auto& record : log.scans) (void)log.odometry_track.At(record.timestamp_seconds);
  } catch (const omnilrf::core::Error&) {
  }
  return 0;
}
