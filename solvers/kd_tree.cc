#include "solvers/kd_tree.h"

#include <algorithm>
#include <numeric>

namespace omnilrf::solvers {

KdTree2::KdTree2(std::span<const Eigen::Vector2d> points)
    : points_(points.begin(), points.end()),
      original_index_(points.size()),
      split_axis_(points.size(), 0) {
  std::iota(original_index_.begin(), original_index_.end(), 0);
  Build(0, static_cast<int>(points_.size()));
  // Build permuted only the indices; now lay the points out in tree order.
  for (size_t k = 0; k < points_.size(); ++k) points_[k] = points[original_index_[k]];
}

void KdTree2::Build(int begin, int end) {
  if (end - begin <= 1) return;
  // points_ is still in constructor order here; original_index_ is the permutation being built.
  auto point = [&](int k) -> const Eigen::Vector2d& { return points_[original_index_[k]]; };
  Eigen::Vector2d low = point(begin), high = point(begin);
  for (int i = begin + 1; i < end; ++i) {
    low = low.cwiseMin(point(i));
    high = high.cwiseMax(point(i));
  }
  const int axis = (high.x() - low.x()) >= (high.y() - low.y()) ? 0 : 1;
  const int mid = begin + (end - begin) / 2;
  std::nth_element(original_index_.begin() + begin, original_index_.begin() + mid,
                   original_index_.begin() + end,
                   [&](int a, int b) { return points_[a][axis] < points_[b][axis]; });
  split_axis_[mid] = static_cast<std::uint8_t>(axis);
  Build(begin, mid);
  Build(mid + 1, end);
}

KdTree2::Neighbour KdTree2::Nearest(const Eigen::Vector2d& query,
                                    double max_squared_distance) const {
  Neighbour best;
  best.squared_distance = max_squared_distance;
  Search(0, static_cast<int>(points_.size()), query, &best);
  if (best.index >= 0) best.index = original_index_[best.index];
  return best;
}

void KdTree2::Search(int begin, int end, const Eigen::Vector2d& query, Neighbour* best) const {
  while (end > begin) {
    const int mid = begin + (end - begin) / 2;
    const double d2 = (points_[mid] - query).squaredNorm();
    if (d2 < best->squared_distance) {
      best->squared_distance = d2;
      best->index = mid;  // permuted position; mapped back by Nearest
    }
    if (end - begin == 1) return;
    const int axis = split_axis_[mid];
    const double delta = query[axis] - points_[mid][axis];
    // Near side first (iteratively), far side only if the splitting line is within range.
    const int near_begin = delta < 0.0 ? begin : mid + 1;
    const int near_end = delta < 0.0 ? mid : end;
    const int far_begin = delta < 0.0 ? mid + 1 : begin;
    const int far_end = delta < 0.0 ? end : mid;
    Search(near_begin, near_end, query, best);
    if (delta * delta >= best->squared_distance) return;
    begin = far_begin;
    end = far_end;
  }
}

}  // namespace omnilrf::solvers
