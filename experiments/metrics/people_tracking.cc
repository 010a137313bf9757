#include "experiments/metrics/people_tracking.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>

#include "experiments/metrics/basin_json.h"
#include "models/core/error.h"

namespace omnilrf::experiments::metrics {

std::map<int, std::vector<MotObject>> LabelsByScan(const std::vector<io::PeopleScan>& scans,
                                                   const std::vector<io::PersonLabel>& labels,
                                                   const std::string& labels_path) {
  std::map<double, int> scan_of_time;
  for (size_t k = 0; k < scans.size(); ++k) {
    scan_of_time.emplace(scans[k].scan.time, static_cast<int>(k));
  }
  std::map<int, std::vector<MotObject>> truth;
  for (const io::PersonLabel& label : labels) {
    const auto it = scan_of_time.find(label.time_seconds);
    if (it == scan_of_time.end()) {
      throw core::DataError(labels_path, label.line,
                            "t_sec = " + std::to_string(label.time_seconds) +
                                " equals the time of no scan (labels match scans by equal time)");
    }
    truth[it->second].push_back({label.track_id, {label.x_meters, label.y_meters}});
  }
  if (truth.empty()) throw core::DataError(labels_path, 0, "no labelled person: nothing to score");
  return truth;
}

PeopleScore ScorePeople(const std::vector<io::PeopleScan>& scans,
                        const std::vector<std::vector<MotObject>>& tracks_per_scan,
                        const std::vector<io::PersonLabel>& labels, const std::string& labels_path,
                        double match_radius_meters, double margin_radians) {
  if (tracks_per_scan.size() != scans.size()) {
    throw core::InvalidInput("ScorePeople: one track list per scan expected");
  }
  const std::map<int, std::vector<MotObject>> truth = LabelsByScan(scans, labels, labels_path);
  PeopleScore score;
  score.first_scan = truth.begin()->first;
  score.last_scan = truth.rbegin()->first;
  score.labelled_scans = static_cast<int>(truth.size());
  const auto bearing = [](const MotObject& o) {
    return std::atan2(o.position.y(), o.position.x());
  };
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& [scan, people] : truth) {
    for (const MotObject& o : people) {
      lo = std::min(lo, bearing(o));
      hi = std::max(hi, bearing(o));
    }
  }
  score.annotated_bearing_min_radians = lo - margin_radians;
  score.annotated_bearing_max_radians = hi + margin_radians;
  ClearMot mot(match_radius_meters), whole(match_radius_meters);
  static const std::vector<MotObject> kNobody;
  for (int k = score.first_scan; k <= score.last_scan; ++k) {
    const auto it = truth.find(k);
    const std::vector<MotObject>& people = it == truth.end() ? kNobody : it->second;
    const std::vector<MotObject>& tracks = tracks_per_scan[static_cast<size_t>(k)];
    std::vector<MotObject> in_view;
    for (const MotObject& t : tracks) {
      const double b = bearing(t);
      if (b >= score.annotated_bearing_min_radians && b <= score.annotated_bearing_max_radians) {
        in_view.push_back(t);
      }
    }
    mot.AddFrame(people, in_view);
    whole.AddFrame(people, tracks);
  }
  score.mot = mot.result();
  score.mot_whole_scan = whole.result();
  return score;
}

nlohmann::json ToJson(const PeopleScore& score) {
  const ClearMotResult& m = score.mot;
  const double to_deg = 180.0 / std::numbers::pi;
  return {{"frames", m.frames},
          {"mota", NumberOrNull(m.mota())},
          {"motp_m", NumberOrNull(m.motp_m())},
          {"id_switches", m.id_switches},
          {"false_positives", m.false_positives},
          {"misses", m.misses},
          {"matches", m.matches},
          {"truth_objects", m.truth_objects},
          {"first_scan", score.first_scan},
          {"last_scan", score.last_scan},
          {"annotated_bearing_deg",
           {score.annotated_bearing_min_radians * to_deg,
            score.annotated_bearing_max_radians * to_deg}},
          {"whole_scan",
           {{"mota", NumberOrNull(score.mot_whole_scan.mota())},
            {"false_positives", score.mot_whole_scan.false_positives},
            {"misses", score.mot_whole_scan.misses},
            {"id_switches", score.mot_whole_scan.id_switches}}}};
}

}  // namespace omnilrf::experiments::metrics
