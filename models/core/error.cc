#include "models/core/error.h"

#include <sstream>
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

void RequireOption(bool ok, std::string_view owner, std::string_view field, double value,
                   std::string_view rule) {
  if (ok) return;
  std::ostringstream message;
  message << owner << "::" << field << " = " << value << "; must be " << rule;
  throw InvalidOptions(message.str());
}

}  // namespace omnilrf::core
