// libFuzzer target: ReadRelations (Kümmerle et al. relation files).
#include <cstddef>
#include <cstdint>

#include "experiments/io/relations.h"
#include "models/core/error.h"
#include "tests/fuzz/fuzz_input_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  const std::string path = omnilrf::fuzz::WriteInputFile(data, size, "relations", ".relations");
  try {
    (void)omnilrf::experiments::io::ReadRelations(path);
  } catch (const omnilrf::core::Error&) {
  }
  return 0;
}
