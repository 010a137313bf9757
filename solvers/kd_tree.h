// A static 2D kd-tree for nearest-neighbour queries (Bentley 1975; Friedman, Bentley & Finkel
// 1977). Built once per reference scan in O(n log n); a query visits O(log n) nodes on typical
// scans. Implicit layout: the points are permuted so that each node is the median of its index
// range, split on the wider axis of the range, so no node objects are allocated.
//
// Threading (nanoflann's contract): after construction all queries are const and may run
// concurrently; the tree keeps a copy of the points.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace omnilrf::solvers {

class KdTree2 {
 public:
  struct Neighbour {
    int index = -1;  // index into the points given to the constructor; -1: none within range
    double squared_distance = std::numeric_limits<double>::infinity();
  };

  KdTree2() = default;
  explicit KdTree2(std::span<const Eigen::Vector2d> points);

  size_t size() const { return points_.size(); }
  // The nearest point to `query` with squared distance < max_squared_distance.
  Neighbour Nearest(const Eigen::Vector2d& query,
                    double max_squared_distance = std::numeric_limits<double>::infinity()) const;

 private:
  void Build(int begin, int end);
  void Search(int begin, int end, const Eigen::Vector2d& query, Neighbour* best) const;

  std::vector<Eigen::Vector2d> points_;   // permuted
  std::vector<int> original_index_;       // permuted position → constructor index
  std::vector<std::uint8_t> split_axis_;  // at each node's median position
};

}  // namespace omnilrf::solvers
