// Shared fixture of the pedestrian tables (table-5.11 … table-5.14, pedestrian-ablation):
// pedestrian detection accuracy (Eq. 5.9) in the simulated Case I and Case II-1/II-2 (thesis
// §5.5.3), target tracking accuracy in the same cases (thesis §5.6.2), and what each part of the
// pipeline adds. The cases and the pipeline: pedestrian_cases.h.
//
// Counting (the thesis defines TP/TN/FP/FN only through Fig. 5.38's confusion matrix and
// reports "true : false" pairs; which units it counts is not stated):
//  - detection, per laser candidate within the 8 m distance factor in every frame: a candidate
//    on a walker (within 0.45 m of its centre) is P, any other (pillar face, plant, wall piece) is
//    N; the image confirmation's verdict is the test outcome. A visible walker (>= 3 beams,
//    <= 8 m) without any candidate is an FN as well (the laser missed a person).
//  - tracking, per frame after the one where the target is pointed out: TP = the detection
//    labelled as the target is on the target; FP = a detection labelled as the target is on
//    someone or something else; FN = the target is visible but nothing is labelled; TN = the
//    target is hidden (pillar) or out of range and nothing is labelled.
//  ACC = (TP + TN) / (TP + TN + FP + FN).
#pragma once

#include <string>
#include <vector>

#include "experiments/io/result_table.h"
#include "experiments/pipelines/pedestrian_cases.h"
#include "experiments/pipelines/robot.h"
#include "experiments/tables/experiment.h"

namespace omnilrf::experiments::tables::pedestrian {

inline constexpr const char* kCountingNote =
    "Counting (the thesis gives only Fig. 5.38's confusion matrix and 'true : false' pairs): "
    "detection per laser candidate within the 8 m distance factor in every frame — on a walker "
    "(<= 0.45 m from its centre) is P, anything else N, the image confirmation is the test; a "
    "visible walker (>= 3 beams, <= 8 m) without any candidate adds an FN. Tracking per frame "
    "after the one where the target is pointed out: TP the labelled detection is the target, FP "
    "it is not, FN the target is visible but nothing is labelled, TN the target is hidden and "
    "nothing is labelled. ACC = (TP + TN) / (P + N) (Eq. 5.9).";

inline constexpr const char* kThesisSlipNote =
    "The thesis' pairs are 'true : false' counts whose sum is not the frame count (Case I: 110 + "
    "37 = 147 detections in 126 frames; tracking 84 + 31 = 115 of 126 frames). Its ACC is "
    "true / (true + false) for Tables 5.11, 5.13 and 5.14 (110/147 = 74.8 %, 84/115 = 73.0 %, "
    "29/61 = 47.5 %, 41/77 = 53.2 %) and for Case II-2 of Table 5.12 (85/135 = 63.0 %), but Case "
    "II-1's 88 : 35 gives 71.5 %, not the printed 58 % (88/148 frames = 59.5 % is closer): a "
    "slip in one of the two numbers.";

inline constexpr const char* kSimulationNote =
    "Simulated in corridor-5f (pillars every 5 m), LMS-100 scans at 0.90 m, 1024 x 768 "
    "omnidirectional renders, frames 0.15 s apart; scenario keyframes in `omnilrf track "
    "--scenario NAME --out DIR` (scenario.json). 'ideal' rows are IDEALISED: the robot follows "
    "the target's true position, the pipeline uses the true pose and the renderer's own rig. "
    "'end to end' rows are the whole system (`omnilrf run --scenario NAME`, "
    "experiments/pipelines/robot.h): slipping odometry, the incremental localiser's pose, the "
    "rig from the calibration chain on renders, the detected pedestrians left out of matching "
    "and mapping, candidates after the static/dynamic-map cue, and the follow controller steered "
    "by the tracker's own estimate. Only the candidates' boxes are ray-traced in both (the "
    "confirmation reads no other pixel: a test checks that whole-frame renders give the same "
    "detections).";

// The end-to-end run of a case with the calibrated rig (cached per process, like the frames).
const pipelines::RobotRun& CachedRobotRun(const RunContext& context, const std::string& name);

// The crowded corridor end to end with `solver`, people filtered or not, the renderer's rig
// (filter-people and fig-5.23-5.24; cached per process).
const pipelines::RobotRun& CachedCrowdedRun(const RunContext& context, const std::string& solver,
                                            bool filter);

// "Case I", "Case II-1", ... for a case name.
std::string CaseLabel(const std::string& name);

struct CaseRun {
  pipelines::PedestrianCase c;
  const std::vector<pipelines::PedestrianFrame>* frames = nullptr;
  pipelines::PipelineResult result;
};

// Quick runs (smoke tests) take the first frames of each case.
constexpr int kQuickFrames = 30;

CaseRun RunCase(const RunContext& context, const std::string& name,
                const pipelines::PedestrianPipelineOptions& options = {}, bool keep_crops = false);

// Mean diameter of the confirmed detections' head circles (the renderer's heads: 0.20 m).
io::Cell MeanHeadDiameter(const pipelines::PipelineResult& result);

nlohmann::json PipelineConfig();

// A figure of a few frames: panorama strips (forward half) with the boxes, target in yellow.
std::string WriteStrips(const RunContext& context, const std::string& file, const CaseRun& run,
                        const std::vector<size_t>& frames);

// Frames where the target is labelled correctly, spread over the run.
std::vector<size_t> TrueFrames(const CaseRun& run, size_t count);

// The TP/TN/FP/FN table of the detection (or, with `tracking`, the target tracking) over the
// cases; the runs behind it go to `runs_out` when given.
io::ResultTable CountsTable(const RunContext& context, const std::vector<std::string>& cases,
                            bool tracking, std::vector<CaseRun>* runs_out = nullptr);

}  // namespace omnilrf::experiments::tables::pedestrian
