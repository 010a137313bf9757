// `omnilrf localize --loop-closure --graph`: the graph is g2o that `omnilrf graph optimize` reads;
// --graph without --loop-closure is refused before anything is written.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "tests/support/test_support.h"

namespace {

namespace fs = std::filesystem;
using omnilrf::testing::CliRun;
using omnilrf::testing::RunOmnilrf;
using omnilrf::testing::Slurp;
using ::testing::HasSubstr;
using ::testing::StartsWith;

TEST(LocalizeLoopClosure, WritesAGraphThatGraphOptimizeReadsBack) {
  const fs::path dir = omnilrf::testing::ScratchDir("localize_graph");
  const fs::path fixtures = fs::path(OMNILRF_SOURCE_DIR) / "tests" / "bad_inputs" / "fixtures";
  const std::string log = "--log '" + (fixtures / "good.log").string() + "'";
  const CliRun localize =
      RunOmnilrf("localize " + log + " --loop-closure --graph '" + (dir / "graph.g2o").string() +
                     "' --out '" + (dir / "t.txt").string() + "'",
                 dir);
  ASSERT_EQ(localize.exit_code, 0) << localize.err;
  EXPECT_THAT(localize.out, HasSubstr("loop closure: "));
  EXPECT_THAT(Slurp(dir / "graph.g2o"), StartsWith("VERTEX_SE2 0 "));
  const CliRun optimize = RunOmnilrf("graph optimize '" + (dir / "graph.g2o").string() +
                                         "' --out '" + (dir / "optimized.g2o").string() + "'",
                                     dir);
  EXPECT_EQ(optimize.exit_code, 0) << optimize.err;
  EXPECT_TRUE(fs::exists(dir / "optimized.g2o"));
}

TEST(LocalizeLoopClosure, RefusesAGraphWithoutLoopClosureAndWritesNothing) {
  const fs::path dir = omnilrf::testing::ScratchDir("localize_graph_refused");
  const fs::path fixtures = fs::path(OMNILRF_SOURCE_DIR) / "tests" / "bad_inputs" / "fixtures";
  const CliRun run =
      RunOmnilrf("localize --log '" + (fixtures / "good.log").string() + "' --graph '" +
                     (dir / "graph.g2o").string() + "' --out '" + (dir / "t.txt").string() + "'",
                 dir);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_THAT(run.err, StartsWith("omnilrf: error: "));
  EXPECT_THAT(run.err, HasSubstr("--graph and --loop-closure-options need --loop-closure"));
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1);
  EXPECT_FALSE(fs::exists(dir / "graph.g2o"));
  EXPECT_FALSE(fs::exists(dir / "t.txt"));
}

}  // namespace
