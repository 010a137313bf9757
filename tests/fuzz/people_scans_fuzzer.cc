// libFuzzer target: ReadPeopleScans and ReadPersonLabels (the people-scan text files of
// `omnilrf track`), on text in memory.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "experiments/io/line_reader.h"
#include "experiments/io/people_scans.h"
#include "models/core/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace omnilrf::experiments::io;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    LineReader reader("fuzz.txt", text);
    for (const PeopleScan& s : ReadPeopleScans(reader)) (void)s.scan.ValidCount();
  } catch (const omnilrf::core::Error&) {
  }
  try {
    LineReader reader("fuzz-people.txt", text);
    (void)ReadPersonLabels(reader);
  } catch (const omnilrf::core::Error&) {
  }
  return 0;
}
