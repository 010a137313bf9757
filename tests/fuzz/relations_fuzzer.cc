// libFuzzer target: ReadRelations (Kümmerle et al. relation files), on text in memory.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "experiments/io/line_reader.h"
#include "experiments/io/relations.h"
#include "models/core/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace omnilrf::experiments::io;
  LineReader reader("fuzz.relations", std::string_view(reinterpret_cast<const char*>(data), size));
  try {
    (void)ReadRelations(reader);
  } catch (const omnilrf::core::Error&) {
  }
  return 0;
}
