#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#include "experiments/cli/command.h"

namespace omnilrf::experiments::cli {

std::string DefaultDataDir() {
  if (const char* env = std::getenv("OMNILRF_DATA"); env && *env) return env;
  return (std::filesystem::path(OMNILRF_SOURCE_DIR) / ".." / "shared" / "data")
      .lexically_normal()
      .string();
}

void AddDataDirOption(CLI::App* command, std::string* data_dir) {
  *data_dir = DefaultDataDir();
  command
      ->add_option("--data-dir", *data_dir,
                   "real public data (default: $OMNILRF_DATA, else ../shared/data beside the "
                   "project root)")
      ->capture_default_str();
}

std::string& CommandLine() {
  static std::string line;
  return line;
}

bool ShowProgress() { return isatty(STDERR_FILENO) == 1; }

}  // namespace omnilrf::experiments::cli
