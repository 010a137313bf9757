// `omnilrf localize --loop-closure --graph`: the graph is g2o that `omnilrf graph optimize` reads;
// --graph without --loop-closure is refused before anything is written; `--scans` writes the front
// end's per-scan record, one row per trajectory pose.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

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

// The lines of `text` (without their newlines).
std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(LocalizeScans, WritesOneRecordPerTrajectoryPoseWithTheSameEstimate) {
  const fs::path dir = omnilrf::testing::ScratchDir("localize_scans");
  const fs::path fixtures = fs::path(OMNILRF_SOURCE_DIR) / "tests" / "bad_inputs" / "fixtures";
  const CliRun run =
      RunOmnilrf("localize --log '" + (fixtures / "good.log").string() + "' --scans '" +
                     (dir / "scans.csv").string() + "' --out '" + (dir / "t.txt").string() + "'",
                 dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::vector<std::string> scans = Lines(Slurp(dir / "scans.csv"));
  std::vector<std::string> poses;
  for (const std::string& line : Lines(Slurp(dir / "t.txt"))) {
    if (!line.empty() && line[0] != '#') poses.push_back(line);
  }
  ASSERT_GE(poses.size(), 2u);
  ASSERT_EQ(scans.size(), poses.size() + 1);
  EXPECT_EQ(scans[0],
            "time_s,x_m,y_m,theta_rad,matched,keyframe,degenerate,doubtful,retried,overlap,"
            "mahalanobis_sigma,cost_m2,presearched");
  for (size_t k = 0; k < poses.size(); ++k) {
    std::istringstream pose(poses[k]), record(scans[k + 1]);
    double t = 0, x = 0, y = 0, theta = 0, rt = 0, rx = 0, ry = 0, rtheta = 0;
    char comma = 0;
    pose >> t >> x >> y >> theta;
    record >> rt >> comma >> rx >> comma >> ry >> comma >> rtheta;
    ASSERT_FALSE(record.fail()) << scans[k + 1];
    EXPECT_NEAR(rt, t, 1e-6);
    EXPECT_NEAR(rx, x, 1e-6);  // incremental: the trajectory is the front end's estimate
    EXPECT_NEAR(ry, y, 1e-6);
    EXPECT_NEAR(rtheta, theta, 1e-6);
  }
  // The first scan is the first keyframe and is not matched.
  EXPECT_THAT(scans[1], HasSubstr(",0,1,0,0,0,"));
}

}  // namespace
