// libFuzzer target: ReadPairsCsv (the two-column tables of `calibrate distance-pixel` and
// `calibrate rotation`), on text in memory: every input parses into finite pairs or throws
// core::Error.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "experiments/io/line_reader.h"
#include "experiments/io/pairs_csv.h"
#include "models/core/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace omnilrf::experiments::io;
  LineReader reader("fuzz.csv", std::string_view(reinterpret_cast<const char*>(data), size));
  try {
    for (const auto& [a, b] : ReadPairsCsv(reader)) {
      if (!std::isfinite(a) || !std::isfinite(b)) __builtin_trap();
    }
  } catch (const omnilrf::core::Error&) {
  }
  return 0;
}
