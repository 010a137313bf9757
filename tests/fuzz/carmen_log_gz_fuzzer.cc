// libFuzzer target: ReadCarmenLog through the gzip path of LineReader. The first byte picks the
// mode: even = the rest is the file as is (corrupt and truncated gzip streams), odd = the rest is
// log text that is gzip-compressed first (valid streams whose content is malformed).
#include <zlib.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "experiments/io/carmen_log.h"
#include "models/core/error.h"
#include "tests/fuzz/fuzz_input_file.h"

namespace {

std::string Gzip(const std::uint8_t* data, size_t size) {
  z_stream stream{};
  if (deflateInit2(&stream, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK) {
    __builtin_trap();
  }
  std::string out(deflateBound(&stream, static_cast<uLong>(size)) + 32, '\0');
  stream.next_in = const_cast<Bytef*>(data);
  stream.avail_in = static_cast<uInt>(size);
  stream.next_out = reinterpret_cast<Bytef*>(out.data());
  stream.avail_out = static_cast<uInt>(out.size());
  if (deflate(&stream, Z_FINISH) != Z_STREAM_END) __builtin_trap();
  out.resize(stream.total_out);
  deflateEnd(&stream);
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  if (size == 0) return 0;
  std::string path;
  if (data[0] & 1) {
    const std::string gz = Gzip(data + 1, size - 1);
    path = omnilrf::fuzz::WriteInputFile(reinterpret_cast<const std::uint8_t*>(gz.data()),
                                         gz.size(), "carmen_gz", ".log.gz");
  } else {
    path = omnilrf::fuzz::WriteInputFile(data + 1, size - 1, "carmen_gz", ".log.gz");
  }
  try {
    (void)omnilrf::experiments::io::ReadCarmenLog(path).Summary();
  } catch (const omnilrf::core::Error&) {
  }
  return 0;
}
