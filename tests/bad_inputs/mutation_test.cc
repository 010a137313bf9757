// Malformed inputs nobody here wrote: each valid fixture of fixtures/ is damaged in seeded random
// ways (cut short, bytes overwritten, lines dropped, doubled or swapped, fields dropped or
// replaced by non-numbers, NaN, huge or negative values, binary garbage inserted) and fed to a
// command that reads that kind. Whatever the damage, the program must either accept the file
// (exit 0) or refuse it the way the catalogue demands: status 2, never a signal, exactly one
// stderr line "omnilrf: error: " naming the file, and no output written.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "experiments/io/people_scans.h"
#include "experiments/io/ros_bag.h"
#include "experiments/io/ros_bag_messages.h"
#include "models/core/rng.h"
#include "tests/support/test_support.h"

namespace {

namespace fs = std::filesystem;
using omnilrf::testing::CliRun;
using omnilrf::testing::ReplaceAll;
using omnilrf::testing::RunOmnilrf;
using omnilrf::testing::Slurp;

const fs::path kFixtures = fs::path(OMNILRF_SOURCE_DIR) / "tests" / "bad_inputs" / "fixtures";
// Damaged copies per fixture; OMNILRF_MUTATIONS=N runs more (e.g. 1000 for a deeper search).
int MutationsPerKind() {
  const char* env = std::getenv("OMNILRF_MUTATIONS");
  return env != nullptr && std::atoi(env) > 0 ? std::atoi(env) : 30;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::string Join(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& line : lines) text += line + "\n";
  return text;
}

// Splits at spaces and commas, keeping the separators as their own tokens.
std::vector<std::string> Tokens(const std::string& line) {
  std::vector<std::string> tokens;
  std::string word;
  for (char c : line) {
    if (c == ' ' || c == ',' || c == '\t') {
      if (!word.empty()) tokens.push_back(word);
      tokens.push_back(std::string(1, c));
      word.clear();
    } else {
      word += c;
    }
  }
  if (!word.empty()) tokens.push_back(word);
  return tokens;
}

size_t Pick(omnilrf::core::Rng& rng, size_t n) {
  return n == 0 ? 0 : static_cast<size_t>(rng.NextU64() % n);
}

// One seeded damage of `text`.
std::string Mutate(const std::string& text, omnilrf::core::Rng& rng) {
  static const char* const kValues[] = {"nan",    "-nan",   "inf", "-inf",  "1e308",
                                        "-1e308", "1e-320", "-1",  "0",     "999999999999999999999",
                                        "abc",    "0x1p3",  "",    "1.2.3", "+",
                                        "-",      "1e",     "\"",  "{",     "}",
                                        "[",      "null"};
  std::vector<std::string> lines = Lines(text);
  const size_t at = Pick(rng, lines.size());
  switch (rng.NextU64() % 8) {
    case 0:  // cut short at any byte
      return text.substr(0, Pick(rng, text.size()));
    case 1: {  // a few bytes overwritten by any value
      std::string damaged = text;
      for (int k = 0; k < 3 && !damaged.empty(); ++k) {
        damaged[Pick(rng, damaged.size())] = static_cast<char>(rng.NextU64() & 0xFF);
      }
      return damaged;
    }
    case 2:  // a line dropped
      if (!lines.empty()) lines.erase(lines.begin() + static_cast<long>(at));
      return Join(lines);
    case 3:  // a line doubled
      if (!lines.empty()) lines.insert(lines.begin() + static_cast<long>(at), lines[at]);
      return Join(lines);
    case 4:  // two lines swapped
      if (!lines.empty()) std::swap(lines[at], lines[Pick(rng, lines.size())]);
      return Join(lines);
    case 5:    // a field dropped
    case 6: {  // a field replaced
      if (lines.empty()) return text;
      std::vector<std::string> tokens = Tokens(lines[at]);
      if (tokens.empty()) return text;
      const size_t t = Pick(rng, tokens.size());
      tokens[t] = tokens[t].size() == 1 && (tokens[t] == " " || tokens[t] == ",")
                      ? tokens[t]
                      : (rng.NextU64() % 2 == 0 ? std::string() : kValues[Pick(rng, 22)]);
      std::string line;
      for (const std::string& token : tokens) line += token;
      lines[at] = line;
      return Join(lines);
    }
    default: {  // binary garbage inserted
      std::string garbage;
      for (size_t k = 0, n = 1 + Pick(rng, 40); k < n; ++k) {
        garbage += static_cast<char>(rng.NextU64() & 0xFF);
      }
      const size_t where = Pick(rng, text.size() + 1);
      return text.substr(0, where) + garbage + text.substr(where);
    }
  }
}

struct Kind {
  std::string name;     // test name
  std::string fixture;  // file under fixtures/
  std::string command;  // arguments, {file} = the damaged file, {out} = the output folder
};

// GoogleTest prints a parameter when a test fails.
void PrintTo(const Kind& kind, std::ostream* os) {
  *os << kind.name << " (" << kind.fixture << ")";
}

// A ROS bag is binary, so its fixture is not committed: rosbag_storage's own writer makes it from
// the people-scan fixture (with odometry and a mount, so every record kind is there).
constexpr char kGeneratedBag[] = "people_scans.bag";

std::string GeneratedBag(const fs::path& scratch) {
  omnilrf::experiments::io::RosBagWriteInput input;
  input.scans =
      omnilrf::experiments::io::ReadPeopleScans((kFixtures / "people_scans.txt").string());
  for (const auto& s : input.scans) {
    input.odometry.push_back({s.scan.time, omnilrf::core::Pose2(0.01 * s.line, 0, 0)});
  }
  input.laser_mount = omnilrf::core::Pose2(0.2, 0.1, 0.3);
  const fs::path path = scratch / kGeneratedBag;
  omnilrf::experiments::io::WriteRosBag(path.string(), input);
  return Slurp(path);
}

class DamagedInput : public ::testing::TestWithParam<Kind> {};

TEST_P(DamagedInput, IsAcceptedOrRefusedInOneLineWithNothingWritten) {
  const Kind& kind = GetParam();
  const fs::path scratch = omnilrf::testing::ScratchDir("damaged_input/" + kind.name);
  if (kind.fixture == kGeneratedBag && !omnilrf::experiments::io::ros_bag_messages::Available()) {
    GTEST_SKIP() << "built without rosbag_storage";
  }
  const std::string original =
      kind.fixture == kGeneratedBag ? GeneratedBag(scratch) : Slurp(kFixtures / kind.fixture);
  ASSERT_FALSE(original.empty()) << kind.fixture;
  omnilrf::core::Rng rng(std::hash<std::string>{}(kind.name) % 1000 + 1);
  int refused = 0;
  const int mutations = MutationsPerKind();
  for (int k = 0; k < mutations; ++k) {
    const fs::path file = scratch / ("damaged_" + std::to_string(k) + "_" + kind.fixture);
    const std::string damaged = Mutate(original, rng);
    std::ofstream(file, std::ios::binary) << damaged;
    const fs::path out = scratch / ("out" + std::to_string(k));
    fs::create_directories(out);
    std::string args = ReplaceAll(kind.command, "{file}", "'" + file.string() + "'");
    args = ReplaceAll(args, "{out}", out.string());
    args = ReplaceAll(args, "{fixtures}", kFixtures.string());
    const CliRun run = RunOmnilrf(args, scratch);
    SCOPED_TRACE("mutation " + std::to_string(k) + ": omnilrf " + args);
    ASSERT_EQ(run.signal, 0) << "killed by signal " << run.signal << "\n" << run.err;
    ASSERT_TRUE(run.exit_code == 0 || run.exit_code == 2) << run.exit_code << "\n" << run.err;
    if (run.exit_code == 0) continue;
    ++refused;
    EXPECT_THAT(run.err, ::testing::StartsWith("omnilrf: error: " + file.string()));
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
    EXPECT_TRUE(fs::is_empty(out)) << "a refused input must write nothing";
  }
  // Most damage is detected (a test that always accepted would say nothing).
  EXPECT_GT(refused, mutations / 4);
}

std::string KindName(const ::testing::TestParamInfo<Kind>& info) { return info.param.name; }

INSTANTIATE_TEST_SUITE_P(
    Fixtures, DamagedInput,
    ::testing::Values(
        Kind{"CarmenLog", "good.log", "localize --log {file} --out {out}/trajectory.txt"},
        Kind{"Relations", "good.relations.txt",
             "evaluate relations --trajectory {fixtures}/trajectory.txt --relations {file} "
             "--json {out}/result.json"},
        Kind{"Trajectory", "trajectory.txt",
             "evaluate relations --trajectory {file} --relations {fixtures}/good.relations.txt "
             "--json {out}/result.json"},
        Kind{"Tum", "trajectory.tum",
             "evaluate ape --reference {fixtures}/trajectory.txt --estimate {file} --align se2 "
             "--json {out}/ape.json --csv {out}/ape.csv"},
        Kind{"Kitti", "trajectory.kitti",
             "evaluate ape --reference {fixtures}/trajectory.kitti --estimate {file} --align se2 "
             "--json {out}/ape.json --csv {out}/ape.csv"},
        Kind{"Pairs", "good_pairs.csv",
             "calibrate distance-pixel --pairs {file} --json {out}/result.json"},
        Kind{"PeopleScans", "people_scans.txt", "track --scans {file} --frames {out}/frames.json"},
        Kind{"RosBag", kGeneratedBag, "track --scans {file} --frames {out}/frames.json"},
        Kind{"Scene", "tiny_scene.json", "simulate --scene {file} --out {out}/sim --scans 1"}),
    KindName);

}  // namespace
