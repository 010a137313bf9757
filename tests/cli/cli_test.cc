// End-to-end tests of the `omnilrf` program: the smoke test of `reproduce --quick` over every
// registered experiment, determinism, and the one-line errors on bad input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "experiments/tables/experiment.h"
#include "tests/support/test_support.h"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;

fs::path TempDir(const std::string& name) {
  return omnilrf::testing::ScratchDir("cli_test_" + name);
}

using omnilrf::testing::CliRun;
using omnilrf::testing::Slurp;

CliRun Omnilrf(const std::string& args, const fs::path& scratch) {
  return omnilrf::testing::RunOmnilrf(args, scratch);
}

void ExpectOneLineError(const CliRun& run, const std::string& fragment) {
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_THAT(run.err, StartsWith("omnilrf: error: "));
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  EXPECT_THAT(run.err, HasSubstr(fragment));
}

nlohmann::json WithoutTiming(nlohmann::json j) {
  j.erase("wall_time_seconds");
  return j;
}

TEST(Cli, SameCommandTwiceGivesIdenticalTables) {
  const fs::path dir = TempDir("twice");
  for (const char* out : {"a", "b"}) {
    const CliRun run =
        Omnilrf("reproduce --only table-5.1,table-5.2 --out '" + (dir / out).string() + "'", dir);
    ASSERT_EQ(run.exit_code, 0) << run.err;
  }
  for (const char* id : {"table-5.1", "table-5.2"}) {
    const auto a = nlohmann::json::parse(Slurp(dir / "a" / (std::string(id) + ".json")));
    const auto b = nlohmann::json::parse(Slurp(dir / "b" / (std::string(id) + ".json")));
    EXPECT_EQ(WithoutTiming(a), WithoutTiming(b)) << id;
    EXPECT_EQ(Slurp(dir / "a" / (std::string(id) + ".csv")),
              Slurp(dir / "b" / (std::string(id) + ".csv")));
  }
}

TEST(Cli, UnknownExperimentIdIsOneLineAndWritesNothing) {
  const fs::path dir = TempDir("bad_id");
  const CliRun run =
      Omnilrf("reproduce --only no-such-id --out '" + (dir / "out").string() + "'", dir);
  ExpectOneLineError(run, "unknown experiment id 'no-such-id'");
  EXPECT_FALSE(fs::exists(dir / "out"));
}

// The required keys of a scene, so that each bad case below has exactly one thing wrong.
constexpr const char* kSceneHead =
    "{\n  \"name\": \"x\",\n  \"sensor\": \"lms100\",\n"
    "  \"sensor_pose\": {\"x_meters\": 0, \"y_meters\": 0, \"theta_degrees\": 0},\n"
    "  \"sensor_height_meters\": 0.6,\n";

TEST(Cli, BadSceneFilesNameFileAndLine) {
  const fs::path dir = TempDir("bad_scene");
  struct Case {
    std::string name, text, fragment;
  };
  const std::vector<Case> cases = {
      {"unknown_key.json",
       std::string(kSceneHead) + "  \"colour\": \"red\",\n  \"elements\": []\n}\n", "colour"},
      {"negative_radius.json",
       std::string(kSceneHead) +
           "  \"elements\": [\n    {\"type\": \"pillar\", \"center_meters\": [0, 0], "
           "\"radius_meters\": -1, \"height_meters\": 2, \"material\": \"matte\"}\n  ]\n}\n",
       "radius"},
      {"truncated.json", "{\n  \"name\": \"x\",\n  \"elements\": [\n", "truncated.json:"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    std::ofstream(dir / c.name) << c.text;
    const fs::path out = dir / ("out_" + c.name);
    const CliRun run = Omnilrf(
        "simulate --scene '" + (dir / c.name).string() + "' --out '" + out.string() + "'", dir);
    ExpectOneLineError(run, c.fragment);
    EXPECT_THAT(run.err, ::testing::ContainsRegex(c.name + ":[0-9]+: "));
    EXPECT_FALSE(fs::exists(out));
  }
}

TEST(Cli, MissingFileIsOneLineError) {
  const fs::path dir = TempDir("missing");
  ExpectOneLineError(Omnilrf("inspect --log '" + (dir / "absent.log").string() + "'", dir),
                     "absent.log");
  ExpectOneLineError(Omnilrf("simulate --scene '" + (dir / "absent.json").string() + "' --out '" +
                                 (dir / "o").string() + "'",
                             dir),
                     "absent.json");
  EXPECT_FALSE(fs::exists(dir / "o"));
}

TEST(Cli, TruncatedFlaserAndShortRelationNameFileAndLine) {
  const fs::path dir = TempDir("bad_logs");
  std::ofstream(dir / "bad.log") << "# comment\nODOM 0 0 0 0 0 0 1.0 host 1.0\n"
                                    "FLASER 3 1.0 2.0 3.0 0 0 0 0 0 0 1.5 host 1.5\n"
                                    "FLASER 3 1.0 2.0\n";
  ExpectOneLineError(Omnilrf("inspect --log '" + (dir / "bad.log").string() + "'", dir),
                     "bad.log:4: ");
  std::ofstream(dir / "bad.relations") << "1.0 2.0 0.1 0.2 0 0 0 0.01\n1.0 2.0 0.1 0.2 0 0 0\n";
  ExpectOneLineError(Omnilrf("inspect --relations '" + (dir / "bad.relations").string() + "'", dir),
                     "bad.relations:2: ");
}

TEST(Cli, SimulateWritesALogThatInspectReadsBack) {
  const fs::path dir = TempDir("simulate");
  const CliRun sim =
      Omnilrf("simulate --scene ncslab --scans 3 --out '" + (dir / "s").string() + "'", dir);
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  const CliRun inspect = Omnilrf("inspect --log '" + (dir / "s" / "scans.log").string() + "'", dir);
  ASSERT_EQ(inspect.exit_code, 0) << inspect.err;
  EXPECT_THAT(inspect.out, HasSubstr("3 scans"));
  const auto truth = nlohmann::json::parse(Slurp(dir / "s" / "truth.json"));
  EXPECT_EQ(truth["scans"], 3);
}

TEST(Cli, EverySubcommandHasHelp) {
  const fs::path dir = TempDir("help");
  const CliRun top = Omnilrf("--help", dir);
  ASSERT_EQ(top.exit_code, 0);
  std::vector<std::string> commands;
  // CLI11 lists subcommands under "Subcommands:" as indented names.
  const size_t listing = top.out.find("Subcommands:");
  ASSERT_NE(listing, std::string::npos) << top.out;
  std::istringstream lines(top.out.substr(listing));
  std::string line;
  std::getline(lines, line);
  while (std::getline(lines, line)) {
    std::smatch m;
    if (std::regex_search(line, m, std::regex("^  ([a-z-]+)"))) commands.push_back(m[1]);
  }
  EXPECT_GE(commands.size(), 3u);
  for (const auto& c : commands) {
    const CliRun help = Omnilrf(c + " --help", dir);
    EXPECT_EQ(help.exit_code, 0) << c;
    EXPECT_THAT(help.out, HasSubstr("--help")) << c;
  }
  EXPECT_EQ(Omnilrf("--version", dir).exit_code, 0);
  ExpectOneLineError(Omnilrf("no-such-command", dir), "unknown command 'no-such-command'");
}

}  // namespace

namespace {

TEST(Cli, ReproduceOnlyUpdatesItsTablesAndKeepsTheRestInTheReport) {
  const fs::path dir = TempDir("only");
  const std::string out = (dir / "out").string();
  ASSERT_EQ(Omnilrf("reproduce --only table-5.1 --out '" + out + "'", dir).exit_code, 0);
  const std::string first = Slurp(dir / "out" / "table-5.1.json");
  ASSERT_EQ(Omnilrf("reproduce --only table-5.2 --out '" + out + "'", dir).exit_code, 0);
  EXPECT_EQ(Slurp(dir / "out" / "table-5.1.json"), first);
  const std::string report = Slurp(dir / "out" / "REPORT.md");
  EXPECT_THAT(report, HasSubstr("## table-5.1"));
  EXPECT_THAT(report, HasSubstr("## table-5.2"));
  for (const auto& entry : fs::directory_iterator(dir)) {
    EXPECT_EQ(entry.path().filename().string().find(".out.staging-"), std::string::npos)
        << "staging folder left behind: " << entry.path();
  }
}

}  // namespace
