#include "experiments/figures/plot.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <vector>

#include "models/core/error.h"

namespace omnilrf::experiments::figures {
namespace {

TEST(Plot, NiceTicksCoverTheRangeInRoundSteps) {
  const auto unit = NiceTicks(0.0, 1.0, 5);
  ASSERT_EQ(unit.size(), 6u);
  for (size_t i = 0; i < unit.size(); ++i)
    EXPECT_NEAR(unit[i], 0.2 * static_cast<double>(i), 1e-12);
  const auto ticks = NiceTicks(-90.0, 90.0, 6);
  EXPECT_EQ(ticks, (std::vector<double>{-50.0, 0.0, 50.0}));
}

TEST(Plot, RendersAndRejectsMismatchedSeries) {
  PlotSpec spec{.title = "t", .x_label = "x (m)", .y_label = "y (%)"};
  spec.series.push_back({.label = "a", .x = {0, 1, 2}, .y = {1, 3, 2}});
  const cv::Mat image = RenderPlot(spec);
  EXPECT_EQ(image.cols, spec.width_pixels);
  EXPECT_EQ(image.rows, spec.height_pixels);
  spec.series.push_back({.label = "b", .x = {0, 1}, .y = {1}});
  EXPECT_THROW(RenderPlot(spec), core::InvalidInput);
}

}  // namespace
}  // namespace omnilrf::experiments::figures
