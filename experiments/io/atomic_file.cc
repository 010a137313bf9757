#include "experiments/io/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "models/core/error.h"

namespace omnilrf::experiments::io {
namespace fs = std::filesystem;
namespace {

std::string TempPathFor(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  // The temporary keeps the target's extension so writers that pick a format by extension work.
  return (target.parent_path() / ("." + target.stem().string() + ".tmp" + std::to_string(getpid()) +
                                  "-" + std::to_string(counter++) + target.extension().string()))
      .string();
}

}  // namespace

void WriteFileAtomicallyWith(const std::string& path,
                             const std::function<bool(const std::string& temp_path)>& write) {
  const fs::path target(path);
  std::error_code ec;
  if (target.has_parent_path()) {
    fs::create_directories(target.parent_path(), ec);
    if (ec) {
      throw core::Error("cannot create directory " + target.parent_path().string() + ": " +
                        ec.message());
    }
  }
  const std::string temp = TempPathFor(target);
  bool ok = false;
  try {
    ok = write(temp);
  } catch (...) {
    fs::remove(temp, ec);
    throw;
  }
  if (!ok) {
    fs::remove(temp, ec);
    throw core::Error("cannot write " + path);
  }
  fs::rename(temp, target, ec);
  if (ec) {
    fs::remove(temp, ec);
    throw core::Error("cannot write " + path + ": " + ec.message());
  }
}

void WriteFileAtomically(const std::string& path, const std::string& content) {
  WriteFileAtomicallyWith(path, [&](const std::string& temp) {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) return false;
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.close();
    return static_cast<bool>(out);
  });
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw core::DataError(path, 0, std::string("cannot open: ") + std::strerror(errno));
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

}  // namespace omnilrf::experiments::io
