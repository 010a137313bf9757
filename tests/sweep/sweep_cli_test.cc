// `omnilrf sweep` and `omnilrf merge` end to end on a small simulated log: a sweep split four ways
// through GNU parallel (scripts/sweep-parallel.sh) merges to the unsplit run's tables byte for
// byte (timing files aside), the thread count changes nothing, a re-run task rewrites only its
// own file, and bad input is one line with nothing written.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/support/test_support.h"

namespace {

namespace fs = std::filesystem;
using omnilrf::testing::CliRun;
using omnilrf::testing::RunOmnilrf;
using omnilrf::testing::Slurp;
using ::testing::HasSubstr;
using ::testing::StartsWith;

// The merged files that must not depend on how the sweep ran (sweep-timing.* may).
const char* const kReproducibleFiles[] = {"sweep.json", "sweep.csv", "sweep-trials.csv", "sweep.md",
                                          "sweep-grid-average.png"};

// A simulated stationary log (7 scans) as the data folder, shared by the tests of this process.
// CTest runs each test in its own process, several at once: each process gets its own folder
// (ScratchDir empties the folder it is given).
const fs::path& DataDir() {
  static const fs::path dir = [] {
    const fs::path d = omnilrf::testing::ScratchDir("sweep_cli_data_" + std::to_string(::getpid()));
    const CliRun run =
        RunOmnilrf("simulate --scene ncslab --scans 7 --out '" + (d / "sim").string() + "'", d);
    EXPECT_EQ(run.exit_code, 0) << run.err;
    return d;
  }();
  return dir;
}

// 3 swarm sizes × 2 seeds = 6 tasks of 3 pairs × 36 cells.
std::string WriteSpec(const fs::path& dir) {
  const fs::path path = dir / "spec.json";
  std::ofstream(path) << R"({"protocol": "basin", "logs": [{"file": "sim/scans.log", "stride": 2}],
    "solvers": ["pso[swarm_size=6,10,14,max_iterations=8]"], "seeds": "1-2", "max_pairs": 3})";
  return path.string();
}

CliRun Sweep(const std::string& args, const fs::path& scratch) {
  return RunOmnilrf("sweep --data-dir '" + DataDir().string() + "' " + args, scratch);
}

void ExpectOneLineError(const CliRun& run, const std::string& fragment) {
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_THAT(run.err, StartsWith("omnilrf: error: "));
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  EXPECT_THAT(run.err, HasSubstr(fragment));
}

std::vector<std::string> ListedIds(const std::string& listing) {
  std::vector<std::string> ids;
  std::istringstream in(listing);
  for (std::string line; std::getline(in, line);) ids.push_back(line.substr(0, line.find(' ')));
  return ids;
}

// A task file's result without its timing keys.
nlohmann::json ResultWithoutTiming(const std::string& text) {
  nlohmann::json result = nlohmann::json::parse(text)["result"];
  result.erase("median_ms_per_pair");
  result.erase("mean_ms_per_pair");
  return result;
}
nlohmann::json ResultWithoutTiming(const fs::path& file) {
  return ResultWithoutTiming(Slurp(file));
}

TEST(SweepCli, ListsOneStableLinePerTaskWithoutRunning) {
  const fs::path dir = omnilrf::testing::ScratchDir("sweep_cli_list");
  const std::string spec = WriteSpec(dir);
  const CliRun run = Sweep("--spec '" + spec + "' --list", dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::vector<std::string> ids = ListedIds(run.out);
  ASSERT_EQ(ids.size(), 6u);
  EXPECT_THAT(run.out, HasSubstr("solver=pso[swarm_size=6,max_iterations=8] seed=1\n"));
  EXPECT_EQ(Sweep("--spec '" + spec + "' --list", dir).out, run.out);
  // The flags spell the same sweep.
  const CliRun flags = Sweep(
      "--log sim/scans.log --stride 2 --solver 'pso[swarm_size=6|10|14,max_iterations=8]' "
      "--seeds 1-2 --max-pairs 3 --list",
      dir);
  EXPECT_EQ(flags.out, run.out) << flags.err;
  const CliRun shard = Sweep("--spec '" + spec + "' --list --shard 2/4", dir);
  EXPECT_THAT(ListedIds(shard.out), ::testing::ElementsAre(ids[1], ids[5]));
  EXPECT_FALSE(fs::exists(dir / "tasks"));
}

TEST(SweepCli, FourSlicesThroughGnuParallelMergeToTheUnsplitTables) {
  if (std::system("command -v parallel >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "GNU parallel not found (scripts/install-deps.sh installs it)";
  }
  const fs::path dir = omnilrf::testing::ScratchDir("sweep_cli_parallel");
  const std::string spec = WriteSpec(dir);
  const CliRun whole =
      Sweep("--spec '" + spec + "' --threads 2 --out '" + (dir / "whole").string() + "'", dir);
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  EXPECT_THAT(whole.out, HasSubstr("merge: 6 tasks of sweep"));
  EXPECT_THAT(whole.out, HasSubstr("failures: none"));

  const std::string script = std::string(OMNILRF_SOURCE_DIR) + "/scripts/sweep-parallel.sh";
  const std::string command = "OMNILRF='" + std::string(OMNILRF_BINARY) + "' OMNILRF_DATA='" +
                              DataDir().string() + "' '" + script + "' '" + spec + "' '" +
                              (dir / "split").string() + "' 4 >'" +
                              (dir / "parallel.out").string() + "' 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << Slurp(dir / "parallel.out");
  EXPECT_THAT(Slurp(dir / "parallel.out"), HasSubstr("(shard 4/4)"));
  for (const char* name : kReproducibleFiles) {
    SCOPED_TRACE(name);
    ASSERT_TRUE(fs::exists(dir / "split" / name));
    EXPECT_TRUE(Slurp(dir / "whole" / name) == Slurp(dir / "split" / name));
  }
  EXPECT_TRUE(fs::exists(dir / "split" / "sweep-timing.json"));
  const nlohmann::json table = nlohmann::json::parse(Slurp(dir / "whole" / "sweep.json"));
  EXPECT_EQ(table["rows"].size(), 3u);
  EXPECT_EQ(table["config"]["seeds"], nlohmann::json::parse("[1, 2]"));
  // Merging shards kept in separate folders gives the same again.
  for (int k = 1; k <= 2; ++k) {
    ASSERT_EQ(Sweep("--spec '" + spec + "' --threads 1 --shard " + std::to_string(k) +
                        "/2 --out '" + (dir / ("part" + std::to_string(k))).string() + "'",
                    dir)
                  .exit_code,
              0);
  }
  const CliRun merge =
      RunOmnilrf("merge '" + (dir / "part1").string() + "' '" + (dir / "part2").string() +
                     "' --out '" + (dir / "parts").string() + "'",
                 dir);
  ASSERT_EQ(merge.exit_code, 0) << merge.err;
  EXPECT_THAT(merge.out, HasSubstr("from 2 folders"));
  for (const char* name : kReproducibleFiles) {
    EXPECT_TRUE(Slurp(dir / "whole" / name) == Slurp(dir / "parts" / name)) << name;
  }
}

TEST(SweepCli, ResultsDoNotDependOnTheThreadCount) {
  const fs::path dir = omnilrf::testing::ScratchDir("sweep_cli_threads");
  const std::string spec = WriteSpec(dir);
  for (const char* threads : {"1", "2", "3"}) {
    ASSERT_EQ(Sweep("--spec '" + spec + "' --threads " + threads + " --out '" +
                        (dir / (std::string("t") + threads)).string() + "'",
                    dir)
                  .exit_code,
              0);
  }
  for (const fs::directory_entry& entry : fs::directory_iterator(dir / "t1" / "tasks")) {
    const fs::path name = entry.path().filename();
    EXPECT_EQ(ResultWithoutTiming(entry.path()), ResultWithoutTiming(dir / "t2" / "tasks" / name));
    EXPECT_EQ(ResultWithoutTiming(entry.path()), ResultWithoutTiming(dir / "t3" / "tasks" / name));
    EXPECT_EQ(nlohmann::json::parse(Slurp(dir / "t2" / "tasks" / name))["timing"]["threads"], 2);
  }
  for (const char* name : kReproducibleFiles) {
    EXPECT_TRUE(Slurp(dir / "t1" / name) == Slurp(dir / "t2" / name)) << name;
  }
}

TEST(SweepCli, ARerunTaskOverwritesOnlyItsOwnFile) {
  const fs::path dir = omnilrf::testing::ScratchDir("sweep_cli_rerun");
  const std::string spec = WriteSpec(dir);
  const fs::path out = dir / "out";
  ASSERT_EQ(Sweep("--spec '" + spec + "' --threads 1 --out '" + out.string() + "'", dir).exit_code,
            0);
  std::map<fs::path, std::pair<std::string, fs::file_time_type>> before;
  for (const fs::directory_entry& entry : fs::directory_iterator(out / "tasks")) {
    before[entry.path()] = {Slurp(entry.path()), fs::last_write_time(entry.path())};
  }
  const std::string id = ListedIds(Sweep("--spec '" + spec + "' --list", dir).out)[3];
  const fs::path mine = out / "tasks" / (id + ".json");
  const std::string merged = Slurp(out / "sweep.json");
  fs::remove(mine);
  const CliRun rerun = Sweep("--spec '" + spec + "' --threads 1 --task " +
                                 id.substr(id.size() - 8) + " --out '" + out.string() + "'",
                             dir);
  ASSERT_EQ(rerun.exit_code, 0) << rerun.err;
  EXPECT_THAT(rerun.out, HasSubstr("[1/1] " + id));
  ASSERT_TRUE(fs::exists(mine));
  EXPECT_EQ(ResultWithoutTiming(mine), ResultWithoutTiming(before[mine].first));
  size_t files = 0;
  for (const fs::directory_entry& entry : fs::directory_iterator(out / "tasks")) {
    ++files;
    if (entry.path() == mine) continue;
    EXPECT_EQ(Slurp(entry.path()), before[entry.path()].first) << entry.path();
    EXPECT_EQ(fs::last_write_time(entry.path()), before[entry.path()].second) << entry.path();
  }
  EXPECT_EQ(files, before.size());
  // A --task run does not merge; merging now gives the same tables as before.
  EXPECT_EQ(Slurp(out / "sweep.json"), merged);
  ASSERT_EQ(RunOmnilrf("merge '" + out.string() + "'", dir).exit_code, 0);
  EXPECT_EQ(Slurp(out / "sweep.json"), merged);
}

TEST(SweepCli, MergeNamesTheTasksOfAMissingShard) {
  const fs::path dir = omnilrf::testing::ScratchDir("sweep_cli_missing");
  const std::string spec = WriteSpec(dir);
  const fs::path out = dir / "out";
  for (int k = 1; k <= 3; ++k) {
    ASSERT_EQ(Sweep("--spec '" + spec + "' --threads 1 --shard " + std::to_string(k) +
                        "/4 --out '" + out.string() + "'",
                    dir)
                  .exit_code,
              0);
  }
  const std::vector<std::string> missing =
      ListedIds(Sweep("--spec '" + spec + "' --list --shard 4/4", dir).out);
  ASSERT_EQ(missing.size(), 1u);
  const CliRun merge = RunOmnilrf("merge '" + out.string() + "'", dir);
  ExpectOneLineError(merge, "1 of 6 tasks missing: " + missing[0]);
  EXPECT_FALSE(fs::exists(out / "sweep.json"));
  // A copy of a task in a second folder is a duplicate.
  fs::create_directories(dir / "copy" / "tasks");
  const std::string id = ListedIds(Sweep("--spec '" + spec + "' --list --shard 1/4", dir).out)[0];
  fs::copy_file(out / "tasks" / (id + ".json"), dir / "copy" / "tasks" / (id + ".json"));
  ExpectOneLineError(
      RunOmnilrf("merge '" + out.string() + "' '" + (dir / "copy").string() + "'", dir),
      "task " + id + " is present twice");
}

TEST(SweepCli, BadInputIsOneLineAndWritesNothing) {
  const fs::path dir = omnilrf::testing::ScratchDir("sweep_cli_bad");
  const std::string spec = WriteSpec(dir);
  const std::string out = " --out '" + (dir / "out").string() + "'";
  ExpectOneLineError(Sweep("--spec '" + spec + "' --shard 5/4" + out, dir), "--shard '5/4'");
  ExpectOneLineError(Sweep("--spec '" + spec + "' --shard 0/4" + out, dir), "--shard '0/4'");
  std::ofstream(dir / "broken.json") << "{\"logs\": [";
  ExpectOneLineError(Sweep("--spec '" + (dir / "broken.json").string() + "'" + out, dir),
                     "broken.json: not JSON");
  std::ofstream(dir / "unknown.json")
      << R"({"logs": ["sim/scans.log"], "solvers": ["pso"], "seeds": "1", "seed": 2})";
  ExpectOneLineError(Sweep("--spec '" + (dir / "unknown.json").string() + "'" + out, dir),
                     "unknown.json: unknown key 'seed'");
  ExpectOneLineError(Sweep("--spec '" + (dir / "absent.json").string() + "'" + out, dir),
                     "absent.json");
  ExpectOneLineError(Sweep("--log sim/absent.log --solver pso" + out, dir),
                     "absent.log: log not found");
  ExpectOneLineError(Sweep("--log sim/scans.log --solver 'pso[swarm_sise=4]'" + out, dir),
                     "swarm_sise");
  ExpectOneLineError(Sweep("--spec '" + spec + "' --task nosuchtask" + out, dir),
                     "--task nosuchtask is not a task of this sweep");
  EXPECT_FALSE(fs::exists(dir / "out"));
  ExpectOneLineError(RunOmnilrf("merge '" + (dir / "nothing").string() + "'", dir), "not a folder");
  fs::create_directories(dir / "empty");
  ExpectOneLineError(RunOmnilrf("merge '" + (dir / "empty").string() + "'", dir),
                     "nothing to merge");
}

}  // namespace
