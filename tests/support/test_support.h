// Helpers shared by the test executables: the real-data folder, scratch folders, and running the
// `omnilrf` program. Every test target gets OMNILRF_SOURCE_DIR and OMNILRF_BINARY as compile
// definitions (cmake/omnilrf_helpers.cmake).
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace omnilrf::testing {

// $OMNILRF_DATA, else data/real in the project if present, else ../shared/data beside it (the
// rule of omnilrf's --data-dir).
inline std::filesystem::path RealDataDir() {
  const char* env = std::getenv("OMNILRF_DATA");
  if (env != nullptr && *env != '\0') return std::filesystem::path(env);
  const std::filesystem::path source(OMNILRF_SOURCE_DIR);
  std::error_code ec;
  if (std::filesystem::is_directory(source / "data" / "real", ec)) return source / "data" / "real";
  return source / ".." / "shared" / "data";
}

// An empty folder for one test, under $OMNILRF_TEST_TMP (set by CTest) or the system temp dir.
inline std::filesystem::path ScratchDir(const std::string& name) {
  const char* base = std::getenv("OMNILRF_TEST_TMP");
  std::filesystem::path dir =
      std::filesystem::path(base ? base : std::filesystem::temp_directory_path().string()) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// `text` with every occurrence of `key` replaced by `value` (left to right, not rescanned).
inline std::string ReplaceAll(std::string text, const std::string& key, const std::string& value) {
  for (size_t at = text.find(key); at != std::string::npos; at = text.find(key, at + value.size()))
    text.replace(at, key.size(), value);
  return text;
}

inline std::string Slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

struct CliRun {
  int exit_code = -1;
  int signal = 0;  // the signal that ended the program, 0 if it exited
  std::string out;
  std::string err;
};

// Skips the current test when the build has no `omnilrf` program (OMNILRF_BUILD_PROGRAM off, as
// in the sanitizer preset): the first statement of every test that runs it.
#define OMNILRF_REQUIRE_PROGRAM()                                                  \
  do {                                                                             \
    if (std::string(OMNILRF_BINARY).empty()) {                                     \
      GTEST_SKIP() << "built without the omnilrf program (OMNILRF_BUILD_PROGRAM)"; \
    }                                                                              \
  } while (false)

// Runs `omnilrf <args>` (shell words) with stdin closed, capturing stdout and stderr in `scratch`.
inline CliRun RunOmnilrf(const std::string& args, const std::filesystem::path& scratch) {
  const std::filesystem::path out = scratch / "stdout.txt", err = scratch / "stderr.txt";
  const std::string command = std::string("'") + OMNILRF_BINARY + "' " + args + " >'" +
                              out.string() + "' 2>'" + err.string() + "' </dev/null";
  const int status = std::system(command.c_str());
  CliRun run;
  if (WIFEXITED(status)) {
    run.exit_code = WEXITSTATUS(status);
    // The shell reports a signal of its child as 128 + signal.
    if (run.exit_code > 128) run.signal = run.exit_code - 128;
  } else if (WIFSIGNALED(status)) {
    run.signal = WTERMSIG(status);
  }
  run.out = Slurp(out);
  run.err = Slurp(err);
  return run;
}

}  // namespace omnilrf::testing

// Skips the current test when `folder` (relative to the real-data dir) is absent.
#define OMNILRF_SKIP_WITHOUT_REAL_DATA(folder)                                                 \
  if (!std::filesystem::is_directory(::omnilrf::testing::RealDataDir() / (folder))) {          \
    GTEST_SKIP() << "real data not found: "                                                    \
                 << (::omnilrf::testing::RealDataDir() / (folder)).string()                    \
                 << " (set OMNILRF_DATA to the folder described in ../shared/data/README.md)"; \
  }
