#include "models/maps/dynamic_map.h"

#include <algorithm>
#include <sstream>

#include "models/core/error.h"

namespace omnilrf::maps {

void DynamicMapOptions::Validate() const {
  grid.Validate();
  auto require = [](const char* field, double value, bool ok, const char* rule) {
    if (ok) return;
    std::ostringstream message;
    message << "DynamicMapOptions::" << field << " = " << value << "; must be " << rule;
    throw core::InvalidOptions(message.str());
  };
  require("dynamic_prior", dynamic_prior, dynamic_prior > 0.0 && dynamic_prior < 1.0, "in (0, 1)");
  require("dynamic_high_probability", dynamic_high_probability,
          dynamic_high_probability > dynamic_prior && dynamic_high_probability < 1.0,
          "in (dynamic_prior, 1)");
  require("dynamic_low_probability", dynamic_low_probability,
          dynamic_low_probability > 0.0 && dynamic_low_probability < dynamic_prior,
          "in (0, dynamic_prior)");
  require("static_margin_cells", static_margin_cells, static_margin_cells >= 0, ">= 0");
}

bool DynamicMap::FreeForDynamic(int i, int j) const {
  if (static_.State(i, j) != CellState::kFree) return false;
  const int m = options_.static_margin_cells;
  for (int dj = -m; dj <= m; ++dj) {
    for (int di = -m; di <= m; ++di) {
      if (static_.Contains(i + di, j + dj) &&
          static_.State(i + di, j + dj) == CellState::kOccupied) {
        return false;
      }
    }
  }
  return true;
}

DynamicMap::DynamicMap(const GridBounds& bounds, const DynamicMapOptions& options)
    : options_((options.Validate(), options)),
      static_(bounds, options.grid),
      dynamic_(bounds, options.grid) {
  stamp_.assign(static_cast<size_t>(static_.width()) * static_.height(), 0);
  const double prior = LogOddsFromProbability(options_.dynamic_prior);
  high_delta_ = LogOddsFromProbability(options_.dynamic_high_probability) - prior;
  low_delta_ = LogOddsFromProbability(options_.dynamic_low_probability) - prior;
  // Start every dynamic cell at the prior.
  for (int j = 0; j < dynamic_.height(); ++j) {
    for (int i = 0; i < dynamic_.width(); ++i) dynamic_.AddLogOdds(i, j, prior);
  }
}

void DynamicMap::InsertScan(const sensors::LaserScan& scan, const core::Pose2& sensor_pose,
                            const std::vector<bool>& skip, const std::vector<bool>& people) {
  for (const auto* mask : {&skip, &people}) {
    if (!mask->empty() && mask->size() != scan.size()) {
      throw core::InvalidInput(std::string("DynamicMap::InsertScan: ") +
                               (mask == &skip ? "skip" : "people") + " mask has " +
                               std::to_string(mask->size()) + " entries for " +
                               std::to_string(scan.size()) + " beams");
    }
  }
  if (++scan_counter_ == 0) {
    std::fill(stamp_.begin(), stamp_.end(), 0);
    scan_counter_ = 1;
  }
  const int width = static_.width();
  auto first_visit = [&](int i, int j) {
    std::uint32_t& stamp = stamp_[static_cast<size_t>(j) * width + i];
    if (stamp == scan_counter_) return false;
    stamp = scan_counter_;
    return true;
  };
  std::vector<Eigen::Vector2d> ends;
  std::vector<bool> on_person;
  ends.reserve(scan.size());
  for (size_t b = 0; b < scan.size(); ++b) {
    if (!scan.IsValid(b) || scan.ranges[b] > options_.grid.max_range_meters) continue;
    if (!skip.empty() && skip[b]) continue;
    ends.push_back(sensor_pose.TransformPoint(scan.Point(b)));
    on_person.push_back(!people.empty() && people[b]);
  }
  const double hit = static_.hit_log_odds();
  const double miss = static_.miss_log_odds();
  for (size_t e = 0; e < ends.size(); ++e) {
    int i, j;
    if (!static_.WorldToCell(ends[e], &i, &j) || !first_visit(i, j)) continue;
    const bool was_free = FreeForDynamic(i, j);
    if (was_free || on_person[e]) {
      dynamic_.AddLogOdds(i, j, high_delta_);  // free → occupied: a moving object
    } else {
      dynamic_.AddLogOdds(i, j, low_delta_);
      static_.AddLogOdds(i, j, hit);  // unknown/occupied → occupied: static
    }
  }
  const Eigen::Vector2d origin = sensor_pose.translation();
  for (const Eigen::Vector2d& end : ends) {
    static_.TraceCells(origin, end, &scratch_);
    int end_i, end_j;
    if (!scratch_.empty() && static_.WorldToCell(end, &end_i, &end_j) &&
        scratch_.back() == std::pair<int, int>(end_i, end_j)) {
      scratch_.pop_back();
    }
    for (const auto& [i, j] : scratch_) {
      if (!first_visit(i, j)) continue;
      static_.AddLogOdds(i, j, miss);
      dynamic_.AddLogOdds(i, j, low_delta_);
    }
  }
}

}  // namespace omnilrf::maps
