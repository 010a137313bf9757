// The CLEAR-MOT score of laser people tracks on labelled scans (the leg_tracker benchmark of
// Leigh et al. 2015, ../shared/data/people); the tracking itself is
// experiments/pipelines/track_people.h.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "experiments/io/people_scans.h"
#include "experiments/metrics/clear_mot.h"

namespace omnilrf::experiments::metrics {

struct PeopleScore {
  // Within the annotated field of view: tracks at bearings outside it are neither right nor
  // wrong (MOT benchmarks' "don't care" regions). The field of view is the bearing interval that
  // holds every label, widened by the score's margin: the leg_tracker annotators labelled only
  // people in front of the wheelchair (labels span −81° … 22° of the laser's −135° … 135°; a
  // labelled walker who passes the robot is tracked on, unlabelled, behind it).
  ClearMotResult mot;
  ClearMotResult mot_whole_scan;  // every track scored, as if the whole scan were annotated
  double annotated_bearing_min_radians = 0.0;
  double annotated_bearing_max_radians = 0.0;
  int first_scan = 0;  // the evaluated window: first to last labelled scan (0-based)
  int last_scan = -1;
  int labelled_scans = 0;
};

// The labelled people of each scan (0-based scan index → people). Throws
// core::DataError(labels_path, line, ...) for a label whose time equals no scan's time, and
// (labels_path, 0, ...) when there is no label at all.
std::map<int, std::vector<MotObject>> LabelsByScan(const std::vector<io::PeopleScan>& scans,
                                                   const std::vector<io::PersonLabel>& labels,
                                                   const std::string& labels_path);

// Scores the confirmed tracks of each scan of `scans` (laser frame, one list per scan) against
// `labels` over the labelled window; a scan of the window without a label has nobody visible (in
// the annotated field of view, widened by `margin_radians` on each side). Throws
// core::DataError(labels_path, line,
// ...) for a label whose time equals no scan's time.
PeopleScore ScorePeople(const std::vector<io::PeopleScan>& scans,
                        const std::vector<std::vector<MotObject>>& tracks_per_scan,
                        const std::vector<io::PersonLabel>& labels, const std::string& labels_path,
                        double match_radius_meters = 0.75,
                        double margin_radians = 5.0 * std::numbers::pi / 180.0);

// The score as `omnilrf track --json` and `omnilrf run` write it: frames, mota, motp_m,
// id_switches, false_positives, misses, matches, truth_objects, first_scan, last_scan,
// annotated_bearing_deg and whole_scan {mota, false_positives, misses, id_switches}.
nlohmann::json ToJson(const PeopleScore& score);

}  // namespace omnilrf::experiments::metrics
