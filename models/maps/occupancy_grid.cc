#include "models/maps/occupancy_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "models/core/error.h"

namespace omnilrf::maps {
namespace {

[[noreturn]] void Fail(const char* field, double value, const char* rule) {
  std::ostringstream message;
  message << "OccupancyGridOptions::" << field << " = " << value << "; must be " << rule;
  throw core::InvalidOptions(message.str());
}

void RequireProbability(const char* field, double value) {
  if (!(value > 0.0 && value < 1.0)) Fail(field, value, "in (0, 1)");
}

}  // namespace

double LogOddsFromProbability(double probability) {
  return std::log(probability / (1.0 - probability));
}

double ProbabilityFromLogOdds(double log_odds) { return 1.0 / (1.0 + std::exp(-log_odds)); }

void OccupancyGridOptions::Validate() const {
  if (!(resolution_meters > 0.0) || !std::isfinite(resolution_meters)) {
    Fail("resolution_meters", resolution_meters, "finite and > 0");
  }
  RequireProbability("hit_probability", hit_probability);
  RequireProbability("miss_probability", miss_probability);
  RequireProbability("min_probability", min_probability);
  RequireProbability("max_probability", max_probability);
  RequireProbability("free_threshold", free_threshold);
  RequireProbability("occupied_threshold", occupied_threshold);
  if (!(hit_probability > 0.5)) Fail("hit_probability", hit_probability, "> 0.5");
  if (!(miss_probability < 0.5)) Fail("miss_probability", miss_probability, "< 0.5");
  if (!(min_probability < 0.5)) Fail("min_probability", min_probability, "< 0.5");
  if (!(max_probability > 0.5)) Fail("max_probability", max_probability, "> 0.5");
  if (!(free_threshold < occupied_threshold)) {
    Fail("free_threshold", free_threshold, "< occupied_threshold");
  }
  if (!(max_range_meters > 0.0)) Fail("max_range_meters", max_range_meters, "> 0");
  if (!(margin_meters >= 0.0) || !std::isfinite(margin_meters)) {
    Fail("margin_meters", margin_meters, "finite and >= 0");
  }
  if (max_cells < 1) Fail("max_cells", static_cast<double>(max_cells), ">= 1");
}

GridBounds BoundsOfScans(std::span<const sensors::LaserScan> scans,
                         std::span<const core::Pose2> sensor_poses, double max_range_meters,
                         double margin_meters) {
  if (scans.size() != sensor_poses.size()) {
    throw core::InvalidInput("BoundsOfScans: " + std::to_string(scans.size()) + " scans for " +
                             std::to_string(sensor_poses.size()) + " poses");
  }
  Eigen::Vector2d low = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d high = -low;
  auto grow = [&](const Eigen::Vector2d& p) {
    if (!p.allFinite()) return;
    low = low.cwiseMin(p);
    high = high.cwiseMax(p);
  };
  for (size_t k = 0; k < scans.size(); ++k) {
    grow(sensor_poses[k].translation());
    const sensors::LaserScan& scan = scans[k];
    for (size_t i = 0; i < scan.size(); ++i) {
      if (scan.IsValid(i) && scan.ranges[i] <= max_range_meters) {
        grow(sensor_poses[k].TransformPoint(scan.Point(i)));
      }
    }
  }
  if (!(low.x() <= high.x())) throw core::InvalidInput("BoundsOfScans: no finite pose or point");
  const Eigen::Vector2d margin = Eigen::Vector2d::Constant(margin_meters);
  return {low - margin, high + margin};
}

OccupancyGrid::OccupancyGrid(const GridBounds& bounds, const OccupancyGridOptions& options)
    : options_(options) {
  options_.Validate();
  if (!bounds.min_meters.allFinite() || !bounds.max_meters.allFinite() ||
      !(bounds.min_meters.x() <= bounds.max_meters.x()) ||
      !(bounds.min_meters.y() <= bounds.max_meters.y())) {
    throw core::InvalidInput("OccupancyGrid: bounds are not finite or are inverted");
  }
  const double res = options_.resolution_meters;
  const Eigen::Vector2d extent = bounds.max_meters - bounds.min_meters;
  const double cells_x = std::ceil(extent.x() / res) + 1.0;
  const double cells_y = std::ceil(extent.y() / res) + 1.0;
  if (cells_x * cells_y > static_cast<double>(options_.max_cells) || cells_x > 1e9 ||
      cells_y > 1e9) {
    std::ostringstream message;
    message << "occupancy grid of " << extent.x() << " m x " << extent.y() << " m at " << res
            << " m would have " << cells_x << " x " << cells_y
            << " cells, more than max_cells = " << options_.max_cells
            << " (did the poses diverge?)";
    throw core::InvalidInput(message.str());
  }
  width_ = static_cast<int>(cells_x);
  height_ = static_cast<int>(cells_y);
  origin_ = bounds.min_meters;
  log_odds_.assign(static_cast<size_t>(width_) * height_, 0.0f);
  stamp_.assign(log_odds_.size(), 0);
  hit_log_odds_ = LogOddsFromProbability(options_.hit_probability);
  miss_log_odds_ = LogOddsFromProbability(options_.miss_probability);
  min_log_odds_ = static_cast<float>(LogOddsFromProbability(options_.min_probability));
  max_log_odds_ = static_cast<float>(LogOddsFromProbability(options_.max_probability));
}

OccupancyGrid OccupancyGrid::ForScans(std::span<const sensors::LaserScan> scans,
                                      std::span<const core::Pose2> sensor_poses,
                                      const OccupancyGridOptions& options) {
  options.Validate();
  return OccupancyGrid(
      BoundsOfScans(scans, sensor_poses, options.max_range_meters, options.margin_meters), options);
}

bool OccupancyGrid::WorldToCell(const Eigen::Vector2d& point, int* i, int* j) const {
  const double u = (point.x() - origin_.x()) / options_.resolution_meters;
  const double v = (point.y() - origin_.y()) / options_.resolution_meters;
  if (!(u >= 0.0 && v >= 0.0 && u < width_ && v < height_)) return false;
  *i = static_cast<int>(u);
  *j = static_cast<int>(v);
  return true;
}

Eigen::Vector2d OccupancyGrid::CellCenter(int i, int j) const {
  return origin_ + options_.resolution_meters * Eigen::Vector2d(i + 0.5, j + 0.5);
}

double OccupancyGrid::Probability(int i, int j) const {
  return ProbabilityFromLogOdds(log_odds_[Index(i, j)]);
}

CellState OccupancyGrid::State(int i, int j) const {
  const double p = Probability(i, j);
  if (p <= options_.free_threshold) return CellState::kFree;
  if (p >= options_.occupied_threshold) return CellState::kOccupied;
  return CellState::kUnknown;
}

void OccupancyGrid::AddLogOdds(int i, int j, double delta) {
  float& cell = log_odds_[Index(i, j)];
  cell = std::clamp(static_cast<float>(cell + delta), min_log_odds_, max_log_odds_);
}

std::int64_t OccupancyGrid::CountCells(CellState state) const {
  std::int64_t count = 0;
  for (int j = 0; j < height_; ++j) {
    for (int i = 0; i < width_; ++i) count += State(i, j) == state;
  }
  return count;
}

void OccupancyGrid::TraceCells(const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                               std::vector<std::pair<int, int>>* cells) const {
  cells->clear();
  const double res = options_.resolution_meters;
  const double fx = (from.x() - origin_.x()) / res, fy = (from.y() - origin_.y()) / res;
  const double tx = (to.x() - origin_.x()) / res, ty = (to.y() - origin_.y()) / res;
  int x0 = static_cast<int>(std::floor(fx)), y0 = static_cast<int>(std::floor(fy));
  const int x1 = static_cast<int>(std::floor(tx)), y1 = static_cast<int>(std::floor(ty));
  const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
  const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
  int error = dx + dy;
  while (true) {
    if (Contains(x0, y0)) cells->emplace_back(x0, y0);
    if (x0 == x1 && y0 == y1) break;
    const int e2 = 2 * error;
    if (e2 >= dy) {
      error += dy;
      x0 += sx;
    }
    if (e2 <= dx) {
      error += dx;
      y0 += sy;
    }
  }
}

void OccupancyGrid::InsertScan(const sensors::LaserScan& scan, const core::Pose2& sensor_pose,
                               const std::vector<bool>& skip) {
  if (!skip.empty() && skip.size() != scan.size()) {
    throw core::InvalidInput("OccupancyGrid::InsertScan: skip mask has " +
                             std::to_string(skip.size()) + " entries for " +
                             std::to_string(scan.size()) + " beams");
  }
  if (++scan_counter_ == 0) {  // wrapped: restart the stamps
    std::fill(stamp_.begin(), stamp_.end(), 0);
    scan_counter_ = 1;
  }
  const Eigen::Vector2d origin = sensor_pose.translation();
  std::vector<Eigen::Vector2d> ends;
  ends.reserve(scan.size());
  for (size_t b = 0; b < scan.size(); ++b) {
    if (!scan.IsValid(b) || scan.ranges[b] > options_.max_range_meters) continue;
    if (!skip.empty() && skip[b]) continue;
    ends.push_back(sensor_pose.TransformPoint(scan.Point(b)));
  }
  // Hits first, so a cell both crossed and hit in this scan counts as hit.
  for (const Eigen::Vector2d& end : ends) {
    int i, j;
    if (!WorldToCell(end, &i, &j)) continue;
    const size_t index = Index(i, j);
    if (stamp_[index] == scan_counter_) continue;
    stamp_[index] = scan_counter_;
    AddLogOdds(i, j, hit_log_odds_);
  }
  for (const Eigen::Vector2d& end : ends) {
    TraceCells(origin, end, &scratch_);
    int end_i, end_j;
    if (!scratch_.empty() && WorldToCell(end, &end_i, &end_j) &&
        scratch_.back() == std::pair<int, int>(end_i, end_j)) {
      scratch_.pop_back();  // the end cell was hit, not crossed
    }
    for (const auto& [i, j] : scratch_) {
      const size_t index = Index(i, j);
      if (stamp_[index] == scan_counter_) continue;
      stamp_[index] = scan_counter_;
      AddLogOdds(i, j, miss_log_odds_);
    }
  }
}

GrayImage OccupancyGrid::ToImage() const {
  GrayImage image{width_, height_, std::vector<std::uint8_t>(log_odds_.size())};
  for (int j = 0; j < height_; ++j) {
    const int row = height_ - 1 - j;
    for (int i = 0; i < width_; ++i) {
      const CellState state = State(i, j);
      image.pixels[static_cast<size_t>(row) * width_ + i] = state == CellState::kFree       ? 255
                                                            : state == CellState::kOccupied ? 0
                                                                                            : 128;
    }
  }
  return image;
}

}  // namespace omnilrf::maps
