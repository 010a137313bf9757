// real-basin-logs on a data folder a user made: every CARMEN log of its carmen/ is measured, each
// at the stride its scan count gives, and a folder without logs is "data not found".
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <variant>

#include "experiments/io/carmen_writer.h"
#include "experiments/tables/experiment.h"
#include "models/sensors/synthetic_scans.h"
#include "tests/support/test_support.h"

namespace omnilrf::experiments::tables {
namespace {

namespace fs = std::filesystem;

// `count` scans of the L-shaped room along a slow arc, poses as the log's corrected poses.
void WriteRoomLog(const fs::path& path, int count) {
  std::vector<io::CarmenScanToWrite> scans;
  const sensors::synthetic::ScanSpec spec{.noise_stddev = 0.01};
  for (int i = 0; i < count; ++i) {
    const core::Pose2 pose(0.3 + 0.002 * i, 0.2 + 0.001 * i, 0.1 + 0.002 * i);
    scans.push_back({.scan = sensors::synthetic::CastScan(sensors::synthetic::LRoom(), pose, spec,
                                                          static_cast<std::uint64_t>(i + 1)),
                     .robot_pose = pose,
                     .laser_pose = pose,
                     .odometry_pose = pose});
  }
  std::ofstream(path) << io::CarmenLogText(scans, "a user's own log");
}

const io::Cell& At(const io::Table& table, size_t row, const std::string& column) {
  for (size_t c = 0; c < table.columns.size(); ++c) {
    if (table.columns[c] == column) return table.rows.at(row).at(c);
  }
  ADD_FAILURE() << "no column " << column;
  return table.rows.at(row).at(0);
}

TEST(RealBasinLogs, EveryLogOfTheFolderAtTheStrideItsScanCountGives) {
  const fs::path data = testing::ScratchDir("real_basin_logs_data");
  fs::create_directories(data / "carmen");
  WriteRoomLog(data / "carmen" / "small.log", 30);   // 29 pairs at stride 1
  WriteRoomLog(data / "carmen" / "large.log", 450);  // stride 2 leaves 225 pairs
  std::ofstream(data / "carmen" / "notes.txt") << "not a log\n";
  const auto selected = SelectExperiments("real-basin-logs");
  ASSERT_EQ(selected.size(), 1u);
  RunContext context;
  context.quick = true;
  context.data_dir = data.string();
  context.out_dir = testing::ScratchDir("real_basin_logs_out").string();
  const io::ResultTable result = selected[0]->run(context);
  ASSERT_EQ(result.status, "ok");
  ASSERT_EQ(result.table.rows.size() % 2, 0u);
  const size_t solvers = result.table.rows.size() / 2;
  ASSERT_GE(solvers, 2u);
  // Name order: large.log first.
  EXPECT_EQ(std::get<std::string>(At(result.table, 0, "log")), "carmen/large.log");
  EXPECT_EQ(std::get<std::int64_t>(At(result.table, 0, "scans")), 450);
  EXPECT_EQ(std::get<std::int64_t>(At(result.table, 0, "stride")), 2);
  EXPECT_EQ(std::get<std::string>(At(result.table, solvers, "log")), "carmen/small.log");
  EXPECT_EQ(std::get<std::int64_t>(At(result.table, solvers, "stride")), 1);
  for (size_t row = 0; row < result.table.rows.size(); ++row) {
    const double grid =
        std::get<double>(At(result.table, row, "grid average (success rate, 36 cells)"));
    EXPECT_GE(grid, 0.0) << row;
    EXPECT_LE(grid, 1.0) << row;
  }
  // correlative, the yardstick, is on every log and its gap to itself is 0; on a clean simulated
  // room it converges from every start.
  for (size_t log = 0; log < 2; ++log) {
    bool found = false;
    for (size_t row = log * solvers; row < (log + 1) * solvers; ++row) {
      if (std::get<std::string>(At(result.table, row, "solver")) != "correlative") continue;
      found = true;
      EXPECT_EQ(std::get<double>(At(result.table, row, "grid average minus correlative's")), 0.0);
      EXPECT_GE(std::get<double>(At(result.table, row, "success at (1.0 m, 30 deg)")), 0.99);
    }
    EXPECT_TRUE(found) << log;
  }
  EXPECT_TRUE(fs::exists(fs::path(context.out_dir) / "real-basin-logs-grid-average.png"));
}

TEST(RealBasinLogs, AFolderWithoutLogsIsDataNotFound) {
  const fs::path data = testing::ScratchDir("real_basin_logs_empty");
  fs::create_directories(data / "carmen");
  std::ofstream(data / "carmen" / "readme.txt") << "no logs here\n";
  RunContext context;
  context.data_dir = data.string();
  context.out_dir = testing::ScratchDir("real_basin_logs_empty_out").string();
  EXPECT_EQ(SelectExperiments("real-basin-logs")[0]->run(context).status, "data not found");
  context.data_dir = (data / "absent").string();
  EXPECT_EQ(SelectExperiments("real-basin-logs")[0]->run(context).status, "data not found");
}

}  // namespace
}  // namespace omnilrf::experiments::tables
