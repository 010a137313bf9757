// Experiments whose numbers are the issue's bounds on simulated truth, run in process.
#include <gtest/gtest.h>

#include <filesystem>
#include <variant>

#include "experiments/tables/experiment.h"
#include "tests/support/test_support.h"

namespace omnilrf::experiments::tables {
namespace {

double Column(const io::Table& table, size_t row, const std::string& column) {
  for (size_t c = 0; c < table.columns.size(); ++c) {
    if (table.columns[c] == column) return std::get<double>(table.rows.at(row).at(c));
  }
  ADD_FAILURE() << "no column " << column;
  return 0.0;
}

std::string Text(const io::Table& table, size_t row, const std::string& column) {
  for (size_t c = 0; c < table.columns.size(); ++c) {
    if (table.columns[c] == column) return std::get<std::string>(table.rows.at(row).at(c));
  }
  ADD_FAILURE() << "no column " << column;
  return std::string();
}

TEST(SimulatedBounds, QuarticFittedToRenderedPairsIsWithinAPixel) {
  const auto selected = SelectExperiments("table-5.5-sim");
  ASSERT_EQ(selected.size(), 1u);
  RunContext context;
  context.out_dir = testing::ScratchDir("table-5.5-sim").string();
  const io::ResultTable result = selected[0]->run(context);
  ASSERT_EQ(result.table.rows.size(), 2u);
  for (size_t row = 0; row < 2; ++row) {
    EXPECT_LE(Column(result.table, row, "residual RMS (px)"), 1.0) << row;
    EXPECT_LE(Column(result.table, row, "max |quartic - true curve| over 2.5-10.46 m (px)"), 1.0)
        << row;
  }
  EXPECT_EQ(Column(result.table, 0, "pairs"), 20.0);
  EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(context.out_dir) /
                                      "table-5.5-sim-fig-5.19.png"));
}

// Issue 20's bounds on the image steps of calibrate rig (rig-sim-renders), on the quick run's
// three seeded rigs: every step finds its value, the rim centre within 0.5 px and the rotation
// offset within 0.2 deg and its 3 sigma on each.
TEST(SimulatedBounds, RimCentreAndRotationOffsetOnSeededRendersAreWithinTheIssuesBounds) {
  const auto selected = SelectExperiments("rig-sim-renders");
  ASSERT_EQ(selected.size(), 1u);
  RunContext context;
  context.quick = true;
  context.out_dir = testing::ScratchDir("rig-sim-renders").string();
  const io::ResultTable result = selected[0]->run(context);
  ASSERT_EQ(result.table.rows.size(), 1u);
  EXPECT_EQ(Column(result.table, 0, "trials"), 3.0);
  EXPECT_EQ(Column(result.table, 0, "trials with a step failing"), 0.0);
  EXPECT_EQ(Text(result.table, 0, "rim centre within 0.5 px"), "3 of 3");
  EXPECT_EQ(Text(result.table, 0, "rotation offset within 0.2 deg"), "3 of 3");
  ASSERT_TRUE(result.trials.has_value());
  for (size_t row = 0; row < result.trials->rows.size(); ++row) {
    EXPECT_EQ(Text(*result.trials, row, "rotation offset within 3 sigma"), "yes") << row;
  }
}

}  // namespace
}  // namespace omnilrf::experiments::tables
