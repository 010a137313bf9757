// The passes of BuildSweepTables (experiments/sweep/merge_passes.h), one at a time on a sweep
// held in memory; merging from folders is tested in spec_test.cc.
#include "experiments/sweep/merge_passes.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "experiments/metrics/basin_json.h"
#include "experiments/sweep/run.h"
#include "models/core/error.h"

namespace omnilrf::experiments::sweep::merge_passes {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

// 2 logs × pso swarm_size 10, 20, 40 × seeds 1-3: 18 tasks.
SweepSpec Spec() {
  return SweepSpec::FromJson(nlohmann::json::parse(R"({"protocol": "basin",
        "logs": [{"file": "carmen/intel-corrected.log.gz", "stride": 3},
                 {"file": "carmen/aces-corrected.log.gz", "stride": 2}],
        "solvers": ["pso[swarm_size=10,20,40]"], "seeds": "1-3"})"),
                             "test");
}

// What CollectTasks would return, each task's grid average 0.5 + 0.01 · seed and, for the task
// `failing`, two matches that threw.
CollectedSweep Collected(size_t failing = static_cast<size_t>(-1)) {
  CollectedSweep sweep;
  sweep.spec = Spec();
  sweep.tasks = ExpandTasks(sweep.spec);
  for (const SweepTask& task : sweep.tasks) {
    metrics::BasinSolverResult result;
    result.name = task.solver;
    result.pairs = 2;
    result.grid_average = 0.5 + 0.01 * static_cast<double>(task.seed);
    result.cells = {{.t_m = 1.0, .r_deg = 30.0, .trials = 2, .successes = 1, .success_rate = 0.5},
                    {.t_m = 0.3, .r_deg = 10.0, .trials = 2, .successes = 2, .success_rate = 1.0}};
    if (task.index == failing) result.errors = 2;
    sweep.documents.push_back(
        nlohmann::json{{"format", kTaskFormat},
                       {"id", task.id},
                       {"result", metrics::BasinResultToJson(result, task.SolverSpec())},
                       {"first_error", "boom"},
                       {"timing", {{"threads", 2}, {"wall_time_seconds", 0.25}}}});
    sweep.files.push_back("tasks/" + task.id + ".json");
  }
  return sweep;
}

Configuration Config(const std::string& options) { return {"log", "pso", options, {}}; }

TEST(MergeTaskResults, ReadsEveryTaskAndNamesTheFileOfABadOne) {
  CollectedSweep sweep = Collected();
  const auto results = TaskResults(sweep);
  ASSERT_EQ(results.size(), 18u);
  EXPECT_DOUBLE_EQ(results[2].grid_average, 0.53);
  sweep.documents[4]["result"] = nlohmann::json::object();
  try {
    TaskResults(sweep);
    FAIL();
  } catch (const core::DataError& e) {
    EXPECT_THAT(e.what(), HasSubstr(sweep.files[4]));
  }
}

TEST(MergeTaskTables, GivesOneRowPerTaskAndOneLinePerTaskThatThrew) {
  const CollectedSweep sweep = Collected(/*failing=*/4);
  const TaskRows rows = TaskTables(sweep, TaskResults(sweep));
  EXPECT_EQ(rows.trials.rows.size(), 18u);
  EXPECT_EQ(rows.timing.rows.size(), 18u);
  EXPECT_DOUBLE_EQ(rows.total_seconds, 18 * 0.25);
  EXPECT_EQ(std::get<double>(rows.trials.rows[0][8]), 0.5);  // success at (1 m, 30°)
  EXPECT_EQ(std::get<double>(rows.trials.rows[0][9]), 1.0);  // success at (0.3 m, 10°)
  EXPECT_EQ(std::get<std::int64_t>(rows.timing.rows[0][1]), 2);
  EXPECT_THAT(rows.failures,
              ElementsAre(sweep.tasks[4].id + ": 2 of 4 matches threw; first: boom"));
}

TEST(MergeGroupConfigurations, GroupsTheConsecutiveSeedsOfOneConfiguration) {
  const std::vector<Configuration> groups = GroupConfigurations(ExpandTasks(Spec()));
  ASSERT_EQ(groups.size(), 6u);  // 2 logs × 3 swarm sizes
  EXPECT_EQ(groups[0].log, "carmen/intel-corrected.log.gz");
  EXPECT_EQ(groups[0].options, "swarm_size=10");
  EXPECT_THAT(groups[0].tasks, ElementsAre(0u, 1u, 2u));
  EXPECT_THAT(groups[5].tasks, ElementsAre(15u, 16u, 17u));
}

TEST(MergeSummaryTable, TakesMeanSampleStdMinAndMaxOverTheSeeds) {
  const CollectedSweep sweep = Collected(/*failing=*/1);
  const auto results = TaskResults(sweep);
  const io::Table summary = SummaryTable(sweep.tasks, results, GroupConfigurations(sweep.tasks));
  ASSERT_EQ(summary.rows.size(), 6u);
  const std::vector<io::Cell>& row = summary.rows[0];
  EXPECT_EQ(std::get<std::int64_t>(row[1]), 3);  // stride
  EXPECT_EQ(std::get<std::int64_t>(row[4]), 3);  // seeds
  EXPECT_NEAR(std::get<double>(row[6]), 0.52, 1e-12);
  EXPECT_NEAR(std::get<double>(row[7]), 0.01, 1e-12);
  EXPECT_NEAR(std::get<double>(row[8]), 0.51, 1e-12);
  EXPECT_NEAR(std::get<double>(row[9]), 0.53, 1e-12);
  EXPECT_NEAR(std::get<double>(row[10]), 0.5, 1e-12);
  EXPECT_EQ(std::get<std::int64_t>(row[12]), 2);  // matches that threw
  EXPECT_EQ(std::get<std::int64_t>(summary.rows[1][12]), 0);
}

TEST(MergeSweptOption, TakesTheFirstNumericOptionThatVaries) {
  const std::vector<Configuration> groups = {Config("a=x,b=1,c=5"), Config("a=x,b=1,c=7"),
                                             Config("a=x,b=1,c=9")};
  const SweepAxis axis = SweptOption(groups, {0, 1, 2});
  EXPECT_EQ(axis.key, "c");
  EXPECT_THAT(axis.values, ElementsAre(5.0, 7.0, 9.0));
}

TEST(MergeSweptOption, NumbersTheConfigurationsWhenNoOptionQualifies) {
  const std::vector<Configuration> text = {Config("a=x"), Config("a=y")};
  EXPECT_EQ(SweptOption(text, {0, 1}).key, "configuration (number)");
  EXPECT_THAT(SweptOption(text, {0, 1}).values, ElementsAre(1.0, 2.0));
  const std::vector<Configuration> other_keys = {Config("a=1"), Config("b=2")};
  EXPECT_EQ(SweptOption(other_keys, {0, 1}).key, "configuration (number)");
  const std::vector<Configuration> one = {Config("a=1")};
  EXPECT_THAT(SweptOption(one, {0}).values, ElementsAre(1.0));
}

TEST(MergeSweepFigure, DrawsMeanAndSeedsPerLogWithRoomForTheLegend) {
  const CollectedSweep sweep = Collected();
  const figures::PlotSpec figure =
      SweepFigure(sweep.spec, GroupConfigurations(sweep.tasks), TaskResults(sweep));
  EXPECT_EQ(figure.title, "Sweep: grid average per configuration (3 seeds each)");
  EXPECT_EQ(figure.x_label, "swarm_size");
  ASSERT_EQ(figure.series.size(), 4u);
  EXPECT_EQ(figure.series[0].label, "intel-corrected.log.gz pso (mean)");
  EXPECT_THAT(figure.series[0].x, ElementsAre(10.0, 20.0, 40.0));
  EXPECT_NEAR(figure.series[0].y[0], 0.52, 1e-12);
  EXPECT_EQ(figure.series[1].x.size(), 9u);
  ASSERT_TRUE(figure.x_min && figure.x_max && figure.y_min && figure.y_max);
  EXPECT_NEAR(*figure.x_min, 10.0 - 0.06 * 30.0, 1e-12);
  EXPECT_NEAR(*figure.x_max, 40.0 + 0.06 * 30.0, 1e-12);
  EXPECT_NEAR(*figure.y_min, 0.51 - 0.1 * 0.02, 1e-12);
  EXPECT_NEAR(*figure.y_max, 0.53 + (0.15 + 0.09 * 4) * 0.02, 1e-12);
}

TEST(MergeResultsAndTiming, CarryTheSpecAndSayWhetherMatchesThrew) {
  const CollectedSweep sweep = Collected();
  const io::ResultTable ok = ResultsOf(sweep, io::Table{}, io::Table{}, false);
  EXPECT_EQ(ok.id, "sweep");
  EXPECT_EQ(ok.status, "ok");
  EXPECT_THAT(ok.title, HasSubstr("18 tasks (spec " + sweep.spec.Hash() + ")"));
  EXPECT_EQ(ok.config["spec_hash"], sweep.spec.Hash());
  EXPECT_THAT(ok.figures, ElementsAre("sweep-grid-average.png"));
  EXPECT_EQ(ResultsOf(sweep, {}, {}, true).status, "ok (matches that threw: see sweep.md)");
  const io::ResultTable timing = TimingOf(sweep.spec, io::Table{}, 4.5);
  EXPECT_EQ(timing.id, "sweep-timing");
  EXPECT_EQ(timing.wall_time_seconds, 4.5);
  EXPECT_EQ(timing.timing_columns.size(), 3u);
}

TEST(MergeSweepMarkdown, ListsTheFailuresOrSaysThereWereNone) {
  const CollectedSweep sweep = Collected();
  const io::ResultTable results =
      ResultsOf(sweep, io::Table{{"a"}, {}}, io::Table{{"b"}, {}}, false);
  const std::string none = SweepMarkdown(results, {});
  EXPECT_THAT(none, HasSubstr("# " + results.title + "\n\n"));
  EXPECT_THAT(none, HasSubstr("![" + results.figure_captions[0] + "](sweep-grid-average.png)"));
  EXPECT_THAT(none, HasSubstr("## Failures\n\nNo match threw.\n"));
  EXPECT_THAT(SweepMarkdown(results, {"t1: 2 of 4 matches threw"}),
              HasSubstr("## Failures\n\n- t1: 2 of 4 matches threw\n"));
}

}  // namespace
}  // namespace omnilrf::experiments::sweep::merge_passes
