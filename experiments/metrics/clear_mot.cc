#include "experiments/metrics/clear_mot.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

#include "models/core/error.h"

namespace omnilrf::experiments::metrics {

double ClearMotResult::mota() const {
  if (truth_objects == 0) return std::numeric_limits<double>::quiet_NaN();
  return 1.0 - static_cast<double>(misses + false_positives + id_switches) /
                   static_cast<double>(truth_objects);
}

double ClearMotResult::motp_m() const {
  if (matches == 0) return std::numeric_limits<double>::quiet_NaN();
  return distance_sum_meters / static_cast<double>(matches);
}

ClearMot::ClearMot(double match_radius_meters) : radius_(match_radius_meters) {
  if (!(radius_ > 0.0)) throw core::InvalidOptions("ClearMot: match radius must be > 0");
}

void ClearMot::AddFrame(const std::vector<MotObject>& truth,
                        const std::vector<MotObject>& hypotheses) {
  ++result_.frames;
  result_.truth_objects += static_cast<int>(truth.size());
  std::vector<bool> truth_done(truth.size(), false), hypothesis_done(hypotheses.size(), false);
  std::map<int, int> matched;  // this frame
  auto match = [&](size_t i, size_t j, double d) {
    truth_done[i] = hypothesis_done[j] = true;
    matched[truth[i].id] = hypotheses[j].id;
    ++result_.matches;
    result_.distance_sum_meters += d;
    const auto last = last_.find(truth[i].id);
    if (last != last_.end() && last->second != hypotheses[j].id) ++result_.id_switches;
    last_[truth[i].id] = hypotheses[j].id;
  };
  // 1. Keep the previous frame's correspondences that are still valid.
  for (size_t i = 0; i < truth.size(); ++i) {
    const auto previous = current_.find(truth[i].id);
    if (previous == current_.end()) continue;
    for (size_t j = 0; j < hypotheses.size(); ++j) {
      if (hypothesis_done[j] || hypotheses[j].id != previous->second) continue;
      const double d = (truth[i].position - hypotheses[j].position).norm();
      if (d <= radius_) match(i, j, d);
      break;
    }
  }
  // 2. The rest, closest pair first.
  std::vector<std::tuple<double, size_t, size_t>> pairs;
  for (size_t i = 0; i < truth.size(); ++i) {
    if (truth_done[i]) continue;
    for (size_t j = 0; j < hypotheses.size(); ++j) {
      if (hypothesis_done[j]) continue;
      const double d = (truth[i].position - hypotheses[j].position).norm();
      if (d <= radius_) pairs.emplace_back(d, i, j);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  for (const auto& [d, i, j] : pairs) {
    if (!truth_done[i] && !hypothesis_done[j]) match(i, j, d);
  }
  for (bool done : truth_done) result_.misses += done ? 0 : 1;
  for (bool done : hypothesis_done) result_.false_positives += done ? 0 : 1;
  current_ = std::move(matched);
}

}  // namespace omnilrf::experiments::metrics
