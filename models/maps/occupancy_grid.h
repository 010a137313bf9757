// Occupancy grid map with the log-odds Bayes filter (thesis §3.3.1, Eq. 3.5–3.6; Moravec & Elfes
// 1985; Thrun, Burgard & Fox 2005, §9.2, Table 9.1).
//
// Eq. 3.6, Bel(S^t) = α · p(S^t | Z^t) · Bel(S^{t−1}), in log-odds form (the normaliser α drops
// out and the prior is 0.5): l_t = l_{t−1} + log(p(S|Z) / (1 − p(S|Z))). The inverse sensor model
// is ray tracing: every cell a beam crosses before its end point is observed free (p = miss),
// the end point's cell occupied (p = hit); a beam without a return (range +inf) adds nothing,
// since it cannot tell free space from a surface that swallowed the beam (glass, §3.1.2). Each
// cell takes at most one update per scan (an occupied one wins), so the many beams crossing the
// cells next to the sensor do not make them overconfident. Log-odds are clamped so a cell can
// still change when the world does.
//
// States by the thresholds of thesis Table 3.1: free p ≤ 0.2, occupied p ≥ 0.8, unknown between;
// the image shows free white, occupied black, unknown gray (Fig. 5.22).
//
// Cells are indexed (i, j) with cell (i, j) covering [origin + i·res, origin + (i+1)·res) in x
// and likewise in y. Value type; not thread-safe for writes.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "models/core/pose2.h"
#include "models/sensors/laser_scan.h"

namespace omnilrf::maps {

enum class CellState { kUnknown, kFree, kOccupied };

struct OccupancyGridOptions {
  // 5 cm: the thesis' maps resolve the 15 cm door recesses of the Ming-Da corridors; finer cells
  // exceed the LMS-100's ~1 cm noise only by their count.
  double resolution_meters = 0.05;
  // p(S | Z = hit) of the cell at a beam's end point (Thrun et al. Table 9.1 use 0.7).
  double hit_probability = 0.7;
  // p(S | Z = free) of a cell a beam crossed; closer to 0.5 than hit so a wall survives being
  // grazed by a few beams.
  double miss_probability = 0.4;
  // Log-odds are clamped to these probabilities so a cell can change when the world does.
  double min_probability = 0.12;
  double max_probability = 0.97;
  // Thesis Table 3.1.
  double free_threshold = 0.2;
  double occupied_threshold = 0.8;
  // Beams longer than this are not inserted (the LMS-100's rated range is 20 m; farther
  // readings are too sparse to map).
  double max_range_meters = 30.0;
  // Automatic sizing adds this much around the data.
  double margin_meters = 1.0;
  // Grids above this many cells are refused (1 byte + 4 bytes each): 4·10⁷ cells ≈ 200 MB,
  // 316 m × 316 m at 5 cm.
  std::int64_t max_cells = 40'000'000;
  // Throws core::InvalidOptions("OccupancyGridOptions::<field> = <value>; must be ...").
  void Validate() const;
};

// An 8-bit grayscale image, row-major, row 0 at the top (largest y), for writing as PNG.
struct GrayImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  // width × height
};

struct GridBounds {
  Eigen::Vector2d min_meters = Eigen::Vector2d::Zero();
  Eigen::Vector2d max_meters = Eigen::Vector2d::Zero();
};

// The bounds of every sensor position and every valid beam end point (up to max_range) of scans
// taken at `sensor_poses`, grown by `margin_meters`. Throws core::InvalidInput when the sizes
// differ or nothing is finite.
GridBounds BoundsOfScans(std::span<const sensors::LaserScan> scans,
                         std::span<const core::Pose2> sensor_poses, double max_range_meters,
                         double margin_meters);

class OccupancyGrid {
 public:
  // A grid covering `bounds`. Throws core::InvalidInput naming the size when it would exceed
  // options.max_cells (e.g. poses diverged to kilometres), core::InvalidOptions for bad options.
  OccupancyGrid(const GridBounds& bounds, const OccupancyGridOptions& options = {});
  // A grid sized to these scans (BoundsOfScans with the options' range and margin).
  static OccupancyGrid ForScans(std::span<const sensors::LaserScan> scans,
                                std::span<const core::Pose2> sensor_poses,
                                const OccupancyGridOptions& options = {});

  // Ray-traces `scan` from `sensor_pose` (world frame). Beams with skip[i] true are left out
  // (e.g. pedestrian points); `skip` is empty or has one entry per beam.
  void InsertScan(const sensors::LaserScan& scan, const core::Pose2& sensor_pose,
                  const std::vector<bool>& skip = {});

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution_meters() const { return options_.resolution_meters; }
  const Eigen::Vector2d& origin() const { return origin_; }
  const OccupancyGridOptions& options() const { return options_; }
  bool Contains(int i, int j) const { return i >= 0 && j >= 0 && i < width_ && j < height_; }
  // The cell containing `point`; false when outside the grid.
  bool WorldToCell(const Eigen::Vector2d& point, int* i, int* j) const;
  Eigen::Vector2d CellCenter(int i, int j) const;
  // Calls f(i, j) for every cell of the grid whose centre lies within `radius` of `point`, until
  // f returns true; returns whether it did.
  template <typename F>
  bool AnyCellWithin(const Eigen::Vector2d& point, double radius, F&& f) const {
    int ci = 0, cj = 0;
    if (!WorldToCell(point, &ci, &cj)) return false;
    const int reach = static_cast<int>(std::ceil(radius / resolution_meters()));
    for (int j = cj - reach; j <= cj + reach; ++j) {
      for (int i = ci - reach; i <= ci + reach; ++i) {
        if (Contains(i, j) && (CellCenter(i, j) - point).norm() <= radius && f(i, j)) return true;
      }
    }
    return false;
  }
  // True when a cell within `radius` of `point` has a probability of at least `probability`.
  bool AnyProbabilityWithin(const Eigen::Vector2d& point, double radius, double probability) const {
    return AnyCellWithin(point, radius,
                         [&](int i, int j) { return Probability(i, j) >= probability; });
  }

  float LogOdds(int i, int j) const { return log_odds_[Index(i, j)]; }
  double Probability(int i, int j) const;
  CellState State(int i, int j) const;
  // Adds `delta` log-odds to a cell, clamped (for DynamicMap's own inverse model).
  void AddLogOdds(int i, int j, double delta);
  // Counts of cells in each state.
  std::int64_t CountCells(CellState state) const;

  // Free white (255), occupied black (0), unknown gray (128).
  GrayImage ToImage() const;

  // The cells a beam from `from` to `to` crosses (Bresenham), the last one being `to`'s cell;
  // clipped to the grid. For DynamicMap and tests.
  void TraceCells(const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                  std::vector<std::pair<int, int>>* cells) const;

  double hit_log_odds() const { return hit_log_odds_; }
  double miss_log_odds() const { return miss_log_odds_; }

 private:
  size_t Index(int i, int j) const { return static_cast<size_t>(j) * width_ + i; }

  OccupancyGridOptions options_;
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  int width_ = 0;
  int height_ = 0;
  std::vector<float> log_odds_;
  std::vector<std::uint32_t> stamp_;  // scan counter of the cell's last update
  std::uint32_t scan_counter_ = 0;
  double hit_log_odds_ = 0.0;
  double miss_log_odds_ = 0.0;
  float min_log_odds_ = 0.0f;
  float max_log_odds_ = 0.0f;
  std::vector<std::pair<int, int>> scratch_;
};

// log(p / (1 − p)).
double LogOddsFromProbability(double probability);
double ProbabilityFromLogOdds(double log_odds);

}  // namespace omnilrf::maps
