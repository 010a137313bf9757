// Helpers for libFuzzer targets whose reader takes a path: the input is written to a per-process
// temporary file (fuzzers run one input at a time per process, so one file per process suffices).
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace omnilrf::fuzz {

// Writes `size` bytes to <tmp>/omnilrf_fuzz_<pid>_<tag><suffix> and returns the path.
inline std::string WriteInputFile(const std::uint8_t* data, size_t size, const std::string& tag,
                                  const std::string& suffix) {
  static const std::string base = (std::filesystem::temp_directory_path() /
                                   ("omnilrf_fuzz_" + std::to_string(::getpid()) + "_"))
                                      .string();
  const std::string path = base + tag + suffix;
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) __builtin_trap();
  if (size > 0 && std::fwrite(data, 1, size, file) != size) __builtin_trap();
  std::fclose(file);
  return path;
}

}  // namespace omnilrf::fuzz
