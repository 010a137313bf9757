// Determinism and atomic publication of `omnilrf reproduce` (issue "Reliability", items 6 and 7):
// - every registered experiment, run twice with the same seed in --quick mode, writes the same
//   bytes, apart from the declared timing fields (wall_time_seconds and each table's
//   timing_columns) and the files that carry them (the tables' CSV and REPORT.md);
// - another seed changes the numbers of every experiment whose numbers depend on it;
// - a run interrupted by SIGINT (or killed outright) leaves the output folder exactly as it was,
//   and the next run cleans up after it and publishes complete results.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <thread>

#include "experiments/tables/experiment.h"
#include "tests/support/test_support.h"

namespace {

namespace fs = std::filesystem;
using omnilrf::testing::CliRun;
using omnilrf::testing::RunOmnilrf;
using omnilrf::testing::ScratchDir;
using omnilrf::testing::Slurp;

// The result JSON without its declared timing fields.
nlohmann::json WithoutTimingFields(nlohmann::json j) {
  j.erase("wall_time_seconds");
  const auto timing = j.value("timing_columns", std::vector<std::string>{});
  if (timing.empty()) return j;
  const std::set<std::string> drop(timing.begin(), timing.end());
  std::vector<size_t> keep;
  nlohmann::json columns = nlohmann::json::array();
  for (size_t c = 0; c < j["columns"].size(); ++c) {
    if (drop.count(j["columns"][c].get<std::string>()) == 0) {
      keep.push_back(c);
      columns.push_back(j["columns"][c]);
    }
  }
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& row : j["rows"]) {
    nlohmann::json kept = nlohmann::json::array();
    for (size_t c : keep) kept.push_back(row[c]);
    rows.push_back(kept);
  }
  j["columns"] = columns;
  j["rows"] = rows;
  return j;
}

// Every file of `dir` (name → contents).
std::map<std::string, std::string> Snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    files[entry.path().filename().string()] = Slurp(entry.path());
  }
  return files;
}

void Reproduce(const std::string& args, const fs::path& out, const fs::path& scratch) {
  const CliRun run = RunOmnilrf("reproduce " + args + " --out '" + out.string() + "'", scratch);
  ASSERT_EQ(run.exit_code, 0) << run.err;
}

// What `reproduce --quick` must write for every experiment (the results format of DESIGN.md):
// checked on the first run of the determinism test, so the suite runs the quick reproduction
// three times (twice with one seed, once with another), not four.
void ExpectEveryExperimentInTheResultsFormat(const fs::path& out) {
  using ::testing::HasSubstr;
  using ::testing::StartsWith;
  const std::string report = Slurp(out / "REPORT.md");
  for (const auto& e : omnilrf::experiments::tables::Registry()) {
    SCOPED_TRACE(e.id);
    const fs::path json_path = out / (e.id + ".json");
    ASSERT_TRUE(fs::exists(json_path));
    ASSERT_TRUE(fs::exists(out / (e.id + ".csv")));
    const nlohmann::json j = nlohmann::json::parse(Slurp(json_path));
    for (const char* key :
         {"id", "title", "columns", "rows", "thesis", "notes", "config", "seeds"}) {
      EXPECT_TRUE(j.contains(key)) << key;
    }
    EXPECT_EQ(j["id"], e.id);
    EXPECT_FALSE(j["rows"].empty());
    for (const auto& row : j["rows"]) EXPECT_EQ(row.size(), j["columns"].size());
    for (const auto& figure : j["figures"]) {
      EXPECT_TRUE(fs::exists(out / figure.get<std::string>())) << figure;
      EXPECT_THAT(figure.get<std::string>(), StartsWith(e.id + "-"));
    }
    EXPECT_THAT(report, HasSubstr("## " + e.id));
  }
  EXPECT_TRUE(fs::exists(out / "manifest.json"));
  const auto t51 = nlohmann::json::parse(Slurp(out / "table-5.1.json"));
  const auto t52 = nlohmann::json::parse(Slurp(out / "table-5.2.json"));
  const auto last_share = [](const nlohmann::json& t) {
    return t["rows"].back().back().get<double>();
  };
  EXPECT_GE(last_share(t51), 90.0);
  EXPECT_LE(last_share(t51), 99.0);
  EXPECT_GE(last_share(t52), 40.0);
  EXPECT_LE(last_share(t52), 70.0);
  double total = 0;
  for (const auto& row : t51["rows"]) total += row[2].get<double>();
  EXPECT_NEAR(total, 100.0, 1e-9);
}

TEST(Determinism, EveryExperimentInTheResultsFormatAndTwiceWithTheSameSeedTheSameBytes) {
  const fs::path dir = ScratchDir("determinism_same_seed");
  Reproduce("--quick --seed 7", dir / "a", dir);
  ExpectEveryExperimentInTheResultsFormat(dir / "a");
  Reproduce("--quick --seed 7", dir / "b", dir);
  Reproduce("--quick --seed 8", dir / "c", dir);
  const auto a = Snapshot(dir / "a"), b = Snapshot(dir / "b"), c = Snapshot(dir / "c");
  ASSERT_EQ(a.size(), b.size());
  // Files that carry timing fields: compared through their JSON without those fields.
  std::set<std::string> timed = {"REPORT.md", "manifest.json"};
  for (const auto& e : omnilrf::experiments::tables::Registry()) {
    SCOPED_TRACE(e.id);
    const std::string json = e.id + ".json";
    ASSERT_TRUE(a.count(json) && b.count(json) && c.count(json));
    const auto ja = nlohmann::json::parse(a.at(json)), jb = nlohmann::json::parse(b.at(json)),
               jc = nlohmann::json::parse(c.at(json));
    EXPECT_EQ(WithoutTimingFields(ja), WithoutTimingFields(jb));
    timed.insert(json);
    if (!ja["timing_columns"].empty()) timed.insert(e.id + ".csv");
    // Another seed: the seeds are recorded, and the numbers move wherever a seed is used
    // (table-5.1 counts beams whose class no signal fluctuation flips, so it stays put).
    if (ja["seeds"].empty() || ja["status"] != "ok") continue;
    EXPECT_NE(ja["seeds"], jc["seeds"]);
    if (e.id != "table-5.1") {
      EXPECT_NE(WithoutTimingFields(ja)["rows"], WithoutTimingFields(jc)["rows"])
          << "seed 8 gave the same numbers as seed 7";
    }
  }
  for (const auto& [name, contents] : a) {
    if (timed.count(name)) continue;
    SCOPED_TRACE(name);
    ASSERT_TRUE(b.count(name));
    EXPECT_TRUE(contents == b.at(name)) << "differs between two runs with the same seed";
  }
}

// Starts `omnilrf reproduce ARGS`, waits until its staging folder beside `out` exists and the
// run is under way, and sends `signal`. Returns false if the run finished before the signal.
bool InterruptReproduce(const std::string& args, const fs::path& out, int signal) {
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string command = std::string("exec '") + OMNILRF_BINARY + "' reproduce " + args +
                                " --out '" + out.string() + "' >/dev/null 2>&1";
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  const std::string staging = "." + out.filename().string() + ".staging-" + std::to_string(pid);
  const fs::path staging_path = out.parent_path() / staging;
  bool started = false;
  for (int i = 0; i < 2000 && !started; ++i) {
    if (fs::exists(staging_path)) started = true;
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // halfway through the work
  kill(pid, signal);
  int status = 0;
  waitpid(pid, &status, 0);
  return started && WIFSIGNALED(status);
}

void ExpectInterruptedRunLeavesOutputAsItWas(int signal, const std::string& name) {
  const fs::path dir = ScratchDir("determinism_" + name);
  const fs::path out = dir / "results";
  Reproduce("--only table-5.1", out, dir);
  const auto before = Snapshot(out);
  ASSERT_TRUE(InterruptReproduce("--quick", out, signal))
      << "the run ended before it could be interrupted";
  EXPECT_EQ(Snapshot(out), before) << "an interrupted run changed the published results";
  // The next run removes the leftovers of the interrupted one and publishes complete results.
  Reproduce("--only table-5.2", out, dir);
  for (const auto& entry : fs::directory_iterator(dir)) {
    EXPECT_EQ(entry.path().filename().string().find(".results.staging-"), std::string::npos)
        << entry.path();
  }
  const auto after = Snapshot(out);
  EXPECT_EQ(after.at("table-5.1.json"), before.at("table-5.1.json"));
  EXPECT_TRUE(after.count("table-5.2.json"));
  const std::string report = after.at("REPORT.md");
  EXPECT_NE(report.find("## table-5.1"), std::string::npos);
  EXPECT_NE(report.find("## table-5.2"), std::string::npos);
}

TEST(Determinism, SigintDuringReproduceLeavesResultsAsTheyWere) {
  ExpectInterruptedRunLeavesOutputAsItWas(SIGINT, "sigint");
}

TEST(Determinism, SigkillDuringReproduceLeavesResultsAsTheyWere) {
  ExpectInterruptedRunLeavesOutputAsItWas(SIGKILL, "sigkill");
}

}  // namespace
