#include "models/core/error.h"

#include <utility>

namespace omnilrf::core {
namespace {
std::string Format(const std::string& file, int line, const std::string& problem) {
  if (line > 0) return file + ":" + std::to_string(line) + ": " + problem;
  return file + ": " + problem;
}
}  // namespace

DataError::DataError(std::string file, int line, const std::string& problem)
    : Error(Format(file, line, problem)), file_(std::move(file)), line_(line), problem_(problem) {}

}  // namespace omnilrf::core
