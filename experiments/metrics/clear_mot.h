// CLEAR-MOT (Bernardin & Stiefelhagen 2008), as the leg_tracker benchmark scores trackers: per
// frame, correspondences of the previous frame are kept while both objects are present and
// within the match radius; the remaining truth objects and hypotheses are matched closest pair
// first within the radius; a truth object matched to another hypothesis than before is an
// identity switch. MOTA = 1 − (misses + false positives + identity switches) / truth objects;
// MOTP = mean distance of the matches (m).
#pragma once

#include <Eigen/Core>
#include <map>
#include <vector>

namespace omnilrf::experiments::metrics {

struct MotObject {
  int id = 0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
};

struct ClearMotResult {
  int frames = 0;
  int truth_objects = 0;
  int matches = 0;
  int misses = 0;
  int false_positives = 0;
  int id_switches = 0;
  double distance_sum_meters = 0.0;
  double mota() const;    // NaN when there is no truth object
  double motp_m() const;  // NaN when there is no match
};

class ClearMot {
 public:
  explicit ClearMot(double match_radius_meters = 0.75);
  // Scores one frame; ids identify objects across frames (truth and hypotheses separately).
  void AddFrame(const std::vector<MotObject>& truth, const std::vector<MotObject>& hypotheses);
  const ClearMotResult& result() const { return result_; }

 private:
  double radius_;
  std::map<int, int> current_;  // truth id → hypothesis id matched in the last frame it was
  std::map<int, int> last_;     // truth id → hypothesis id it was last matched to (switches)
  ClearMotResult result_;
};

}  // namespace omnilrf::experiments::metrics
