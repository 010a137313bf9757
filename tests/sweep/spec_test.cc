// Sweep specs, task ids, slices and the merge's checks (experiments/sweep).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "experiments/io/atomic_file.h"
#include "experiments/metrics/basin_json.h"
#include "experiments/sweep/merge.h"
#include "experiments/sweep/run.h"
#include "experiments/sweep/spec.h"
#include "models/core/error.h"
#include "tests/support/test_support.h"

namespace omnilrf::experiments::sweep {
namespace {

namespace fs = std::filesystem;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

SweepSpec TwoLogSpec() {
  return SweepSpec::FromJson(nlohmann::json::parse(R"({"protocol": "basin",
        "logs": [{"file": "carmen/intel-corrected.log.gz", "stride": 3},
                 {"file": "carmen/aces-corrected.log.gz", "stride": 2}],
        "solvers": ["pso[swarm_size=10,20,40]"], "seeds": "1-5"})"),
                             "test");
}

template <typename F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const core::Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(SolverGrid, ReadsValuesAfterCommasOrBarsAsAlternativesOfTheKeyBefore) {
  const SolverGrid grid = SolverGrid::Parse("pso[swarm_size=10,20|40,max_iterations=30]");
  EXPECT_EQ(grid.name, "pso");
  ASSERT_EQ(grid.options.size(), 2u);
  EXPECT_THAT(grid.options[0].second, ElementsAre("10", "20", "40"));
  EXPECT_EQ(grid.ToString(), "pso[swarm_size=10|20|40,max_iterations=30]");
  EXPECT_THAT(grid.Configurations(),
              ElementsAre("swarm_size=10,max_iterations=30", "swarm_size=20,max_iterations=30",
                          "swarm_size=40,max_iterations=30"));
  EXPECT_THAT(SolverGrid::Parse("nlopt:GN_DIRECT_L").Configurations(), ElementsAre(""));
}

TEST(SolverGrid, FirstKeyVariesSlowest) {
  EXPECT_THAT(SolverGrid::Parse("pso[a=1,2,b=x|y]").Configurations(),
              ElementsAre("a=1,b=x", "a=1,b=y", "a=2,b=x", "a=2,b=y"));
}

TEST(SolverGrid, RejectsMalformedText) {
  for (const char* bad :
       {"pso[10]", "pso[swarm_size=]", "pso[swarm_size=1", "[a=1]", "pso[a=1,a=2]", "pso[a=1,1]"}) {
    SCOPED_TRACE(bad);
    EXPECT_THROW(SolverGrid::Parse(bad), core::InvalidOptions);
  }
}

TEST(ParseSeeds, ReadsRangesAndLists) {
  EXPECT_THAT(ParseSeeds("1-5"), ElementsAre(1u, 2u, 3u, 4u, 5u));
  EXPECT_THAT(ParseSeeds("1,3,7"), ElementsAre(1u, 3u, 7u));
  EXPECT_THAT(ParseSeeds("1-3,10"), ElementsAre(1u, 2u, 3u, 10u));
  for (const char* bad : {"", "5-1", "a", "1,1", "1-3,2", "-1", "1,"}) {
    SCOPED_TRACE(bad);
    EXPECT_THROW(ParseSeeds(bad), core::InvalidOptions);
  }
}

TEST(SweepSpec, ExpandsLogsThenConfigurationsThenSeeds) {
  const std::vector<SweepTask> tasks = ExpandTasks(TwoLogSpec());
  ASSERT_EQ(tasks.size(), 30u);
  EXPECT_EQ(tasks[0].Describe(),
            "log=carmen/intel-corrected.log.gz stride=3 max_pairs=0 solver=pso[swarm_size=10] "
            "seed=1");
  EXPECT_EQ(tasks[4].seed, 5u);
  EXPECT_EQ(tasks[5].options, "swarm_size=20");
  EXPECT_EQ(tasks[15].log, "carmen/aces-corrected.log.gz");
  EXPECT_EQ(tasks[15].stride, 2);
  for (size_t k = 0; k < tasks.size(); ++k) EXPECT_EQ(tasks[k].index, k);
}

TEST(SweepSpec, TaskIdsAreStableAndDependOnlyOnTheTasksOwnParameters) {
  const std::vector<SweepTask> tasks = ExpandTasks(TwoLogSpec());
  // A golden id: changing it breaks every stored sweep, so it is pinned here.
  EXPECT_EQ(tasks[0].id, "intel-corrected-pso-swarm_size=10-seed1-" +
                             tasks[0].id.substr(tasks[0].id.size() - 8));
  EXPECT_EQ(tasks[0].id, "intel-corrected-pso-swarm_size=10-seed1-b6937021");
  std::set<std::string> ids;
  for (const SweepTask& t : tasks) ids.insert(t.id);
  EXPECT_EQ(ids.size(), tasks.size());
  // The same task inside a smaller sweep keeps its id.
  const SweepSpec small = SweepSpec::FromJson(
      nlohmann::json::parse(R"({"logs": [{"file": "carmen/aces-corrected.log.gz", "stride": 2}],
        "solvers": ["pso[swarm_size=40]"], "seeds": [3]})"),
      "test");
  const std::vector<SweepTask> one = ExpandTasks(small);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].id, tasks[15 + 10 + 2].id);
  EXPECT_EQ(one[0].Params(), tasks[27].Params());
}

TEST(SweepSpec, RoundTripsThroughItsCanonicalJsonWithTheSameHash) {
  const SweepSpec spec = TwoLogSpec();
  const SweepSpec again = SweepSpec::FromJson(spec.ToJson(), "again");
  EXPECT_EQ(again.Hash(), spec.Hash());
  EXPECT_EQ(spec.Hash().size(), 16u);
}

TEST(SweepSpec, AcceptsSolverObjectsWithOptionArrays) {
  const SweepSpec spec = SweepSpec::FromJson(nlohmann::json::parse(R"({"logs": ["a.log"],
        "solvers": [{"name": "pso", "options": {"swarm_size": [10, 20], "inertia": 0.5}}],
        "seeds": [1, 2]})"),
                                             "test");
  EXPECT_EQ(spec.solvers[0].ToString(), "pso[inertia=0.5,swarm_size=10|20]");
  EXPECT_EQ(ExpandTasks(spec).size(), 4u);
}

TEST(SweepSpec, NamesTheFileAndTheProblem) {
  const auto error = [](const char* text) {
    return ErrorOf([&] { SweepSpec::FromJson(nlohmann::json::parse(text), "spec.json"); });
  };
  EXPECT_THAT(error(R"({"logs": ["a"], "solvers": ["pso"], "seeds": "1", "sedes": 1})"),
              HasSubstr("spec.json: unknown key 'sedes'; known: protocol, logs"));
  EXPECT_THAT(error(R"({"solvers": ["pso"], "seeds": "1"})"), HasSubstr("'logs' is missing"));
  EXPECT_THAT(error(R"({"protocol": "x", "logs": ["a"], "solvers": ["pso"], "seeds": "1"})"),
              HasSubstr("protocol 'x' is not known"));
  EXPECT_THAT(error(R"({"logs": [{"file": "a", "strde": 2}], "solvers": ["pso"], "seeds": "1"})"),
              HasSubstr("unknown key 'strde'"));
  EXPECT_THAT(error(R"({"logs": ["a"], "solvers": ["pso"], "seeds": "3-1"})"),
              HasSubstr("spec.json: seeds '3-1'"));
  EXPECT_THAT(error(R"({"logs": ["a", "a"], "solvers": ["pso"], "seeds": "1"})"),
              HasSubstr("twice"));
  EXPECT_THAT(error(R"({"logs": ["a"], "solvers": ["pso"], "seeds": [-1]})"),
              HasSubstr("not an unsigned integer"));
  const fs::path dir = omnilrf::testing::ScratchDir("sweep_spec_errors");
  io::WriteFileAtomically((dir / "bad.json").string(), "{\"logs\": [");
  EXPECT_THAT(ErrorOf([&] { SweepSpec::Load((dir / "bad.json").string()); }),
              HasSubstr("bad.json: not JSON"));
}

TEST(Shard, ParsesKOfNAndRejectsTheRest) {
  const Shard shard = ParseShard("2/4");
  EXPECT_EQ(shard.index, 2);
  EXPECT_EQ(shard.count, 4);
  for (const char* bad : {"0/4", "5/4", "1/0", "4", "a/b", "1/4x", "-1/4", ""}) {
    SCOPED_TRACE(bad);
    EXPECT_THAT(ErrorOf([&] { ParseShard(bad); }),
                HasSubstr("--shard '" + std::string(bad) + "': expected K/N"));
  }
}

TEST(Shard, SlicesCoverEveryTaskExactlyOnceByTaskOrder) {
  const std::vector<SweepTask> tasks = ExpandTasks(TwoLogSpec());
  std::vector<int> owner(tasks.size(), 0);
  for (int k = 1; k <= 4; ++k) {
    for (const SweepTask& t : SelectShard(tasks, {k, 4})) {
      EXPECT_EQ(owner[t.index], 0);
      owner[t.index] = k;
      EXPECT_EQ(static_cast<int>(t.index % 4), k - 1);
    }
  }
  for (int o : owner) EXPECT_NE(o, 0);
  EXPECT_EQ(SelectShard(tasks, {1, 4}).size(), 8u);
  EXPECT_EQ(SelectShard(tasks, {4, 4}).size(), 7u);
  EXPECT_EQ(SelectShard(tasks, {1, 1}).size(), tasks.size());
}

// A task file as RunTask writes it, with a made-up result (no log needed).
void WriteFakeTask(const SweepSpec& spec, const SweepTask& task, const std::string& dir) {
  metrics::BasinSolverResult result;
  result.name = task.solver;
  result.pairs = 2;
  result.grid_average = 0.5 + 0.01 * static_cast<double>(task.seed);
  metrics::BasinCell cell{.t_m = 1.0,
                          .r_deg = 30.0,
                          .trials = 2,
                          .successes = 1,
                          .success_rate = 0.5,
                          .mean_error_m = 0.01,
                          .mean_error_deg = 0.1};
  result.cells = {cell};
  const nlohmann::json document = {
      {"format", kTaskFormat},    {"id", task.id},
      {"params", task.Params()},  {"spec", spec.ToJson()},
      {"spec_hash", spec.Hash()}, {"result", metrics::BasinResultToJson(result, task.SolverSpec())},
      {"first_error", ""},        {"timing", {{"threads", 1}, {"wall_time_seconds", 0.1}}}};
  io::WriteFileAtomically(TaskFilePath(dir, task.id), document.dump(2));
}

TEST(Merge, CollectsEveryTaskOnceInSpecOrderAcrossFolders) {
  const fs::path dir = omnilrf::testing::ScratchDir("sweep_merge_ok");
  const SweepSpec spec = TwoLogSpec();
  const std::vector<SweepTask> tasks = ExpandTasks(spec);
  for (const SweepTask& t : tasks) {
    WriteFakeTask(spec, t, (dir / ("shard" + std::to_string(t.index % 3))).string());
  }
  const CollectedSweep sweep = CollectTasks(
      {(dir / "shard0").string(), (dir / "shard1").string(), (dir / "shard2").string()});
  ASSERT_EQ(sweep.documents.size(), tasks.size());
  for (size_t k = 0; k < tasks.size(); ++k) EXPECT_EQ(sweep.documents[k]["id"], tasks[k].id);
  const SweepTables tables = BuildSweepTables(sweep);
  EXPECT_EQ(tables.results.table.rows.size(), 6u);  // 2 logs × 3 swarm sizes
  EXPECT_EQ(tables.results.trials->rows.size(), 30u);
  EXPECT_EQ(tables.figure.series.size(), 2u * 2u);  // per log: mean and each seed
  EXPECT_EQ(tables.figure.x_label, "swarm_size");
}

TEST(Merge, ReportsAMissingShardByItsTaskIds) {
  const fs::path dir = omnilrf::testing::ScratchDir("sweep_merge_missing");
  const SweepSpec spec = TwoLogSpec();
  const std::vector<SweepTask> tasks = ExpandTasks(spec);
  for (int k = 1; k <= 3; ++k) {
    for (const SweepTask& t : SelectShard(tasks, {k, 4})) WriteFakeTask(spec, t, dir.string());
  }
  const std::string error = ErrorOf([&] { CollectTasks({dir.string()}); });
  EXPECT_THAT(error, HasSubstr("7 of 30 tasks missing: " + tasks[3].id + ", " + tasks[7].id));
  EXPECT_THAT(error, ::testing::Not(HasSubstr(tasks[0].id)));
}

TEST(Merge, ReportsADuplicatedTaskWithBothFiles) {
  const fs::path dir = omnilrf::testing::ScratchDir("sweep_merge_duplicate");
  const SweepSpec spec = TwoLogSpec();
  const std::vector<SweepTask> tasks = ExpandTasks(spec);
  for (const SweepTask& t : tasks) WriteFakeTask(spec, t, (dir / "a").string());
  WriteFakeTask(spec, tasks[5], (dir / "b").string());
  const std::string error = ErrorOf([&] {
    CollectTasks({(dir / "a").string(), (dir / "b").string()});
  });
  EXPECT_THAT(error, HasSubstr("task " + tasks[5].id + " is present twice: "));
  EXPECT_THAT(error, HasSubstr(TaskFilePath((dir / "a").string(), tasks[5].id)));
  EXPECT_THAT(error, HasSubstr(TaskFilePath((dir / "b").string(), tasks[5].id)));
}

TEST(Merge, RefusesTasksOfAnotherSweep) {
  const fs::path dir = omnilrf::testing::ScratchDir("sweep_merge_other");
  const SweepSpec spec = TwoLogSpec();
  SweepSpec other = spec;
  other.max_pairs = 5;
  for (const SweepTask& t : ExpandTasks(spec)) WriteFakeTask(spec, t, dir.string());
  WriteFakeTask(other, ExpandTasks(other)[0], dir.string());
  EXPECT_THAT(ErrorOf([&] { CollectTasks({dir.string()}); }), HasSubstr("a task of another sweep"));
  EXPECT_THAT(ErrorOf([&] { CollectTasks({(dir / "absent").string()}); }),
              HasSubstr("absent: not a folder"));
}

}  // namespace
}  // namespace omnilrf::experiments::sweep
