// table-5.11, table-5.12: pedestrian detection accuracy (Eq. 5.9) in the simulated Case I and
// Case II-1/II-2 (thesis §5.5.3); table-5.13, table-5.14: target tracking accuracy in the same
// cases (thesis §5.6.2); pedestrian-ablation: what each part of the pipeline adds, with the hard
// extra case of two people dressed alike. The cases and the pipeline: pedestrian_cases.h.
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
#include <array>
#include <opencv2/imgproc.hpp>

#include "experiments/io/plot.h"
#include "experiments/tables/pedestrian_cases.h"
#include "experiments/tables/registry_entries.h"

namespace omnilrf::experiments::tables {
namespace {

constexpr const char* kCountingNote =
    "Counting (the thesis gives only Fig. 5.38's confusion matrix and 'true : false' pairs): "
    "detection per laser candidate within the 8 m distance factor in every frame — on a walker "
    "(<= 0.45 m from its centre) is P, anything else N, the image confirmation is the test; a "
    "visible walker (>= 3 beams, <= 8 m) without any candidate adds an FN. Tracking per frame "
    "after the one where the target is pointed out: TP the labelled detection is the target, FP "
    "it is not, FN the target is visible but nothing is labelled, TN the target is hidden and "
    "nothing is labelled. ACC = (TP + TN) / (P + N) (Eq. 5.9).";

constexpr const char* kThesisSlipNote =
    "The thesis' pairs are 'true : false' counts whose sum is not the frame count (Case I: 110 + "
    "37 = 147 detections in 126 frames; tracking 84 + 31 = 115 of 126 frames). Its ACC is "
    "true / (true + false) for Tables 5.11, 5.13 and 5.14 (110/147 = 74.8 %, 84/115 = 73.0 %, "
    "29/61 = 47.5 %, 41/77 = 53.2 %) and for Case II-2 of Table 5.12 (85/135 = 63.0 %), but Case "
    "II-1's 88 : 35 gives 71.5 %, not the printed 58 % (88/148 frames = 59.5 % is closer): a "
    "slip in one of the two numbers.";

constexpr const char* kSimulationNote =
    "Simulated in corridor-5f (pillars every 5 m): the robot follows the target on its true "
    "position (1.5-2.0 m behind, facing it), LMS-100 scans at 0.90 m, 1024 x 768 omnidirectional "
    "renders (only the candidates' boxes ray-traced), frames 0.15 s apart; scenario keyframes in "
    "`omnilrf track --scenario NAME --out DIR` (scenario.json).";

std::string CaseLabel(const std::string& name) {
  if (name == "case-1") return "Case I";
  if (name == "case-2-1") return "Case II-1";
  if (name == "case-2-2") return "Case II-2";
  if (name == "case-2-1-alike") return "Case II-1, dressed alike";
  return name;
}

struct CaseRun {
  PedestrianCase c;
  const std::vector<PedestrianFrame>* frames = nullptr;
  PipelineResult result;
};

// Quick runs (smoke tests) take the first frames of each case.
constexpr int kQuickFrames = 30;

CaseRun RunCase(const RunContext& context, const std::string& name,
                const PedestrianPipelineOptions& options = {}, bool keep_crops = false) {
  const int max_frames = context.quick ? kQuickFrames : 0;
  CaseRun run{.c = PedestrianCaseByName(name, context.seed),
              .frames = &CachedPedestrianFrames(name, context.seed, max_frames)};
  run.c.frames = static_cast<int>(run.frames->size());
  run.result = RunPedestrianPipeline(run.c, *run.frames, options, keep_crops);
  return run;
}

// Mean diameter of the confirmed detections' head circles (the renderer's heads: 0.20 m).
io::Cell MeanHeadDiameter(const PipelineResult& result) {
  double sum = 0.0;
  int n = 0;
  for (const auto& f : result.frames) {
    for (const auto& cr : f.candidates) {
      if (cr.detected && cr.confirmation.head) {
        sum += cr.confirmation.head->diameter_meters;
        ++n;
      }
    }
  }
  if (n == 0) return std::monostate{};
  return sum / n;
}

nlohmann::json PipelineConfig() {
  const PedestrianPipelineOptions o;
  const auto& c = o.confirmation;
  return {{"laser_max_range_m", o.laser.max_range_meters},
          {"head_diameter_m", {c.head_diameter_min_meters, c.head_diameter_max_meters}},
          {"head_body_ratio", {c.head_body_ratio_min, c.head_body_ratio_max}},
          {"skin_cb", {c.skin.cb_min, c.skin.cb_max}},
          {"skin_cr", {c.skin.cr_min, c.skin.cr_max}},
          {"min_skin_fraction", c.min_skin_fraction},
          {"bhattacharyya_thresholds_y_cb_cr_lbp", o.tracker.appearance.thresholds},
          {"keep_min_similarity", o.tracker.keep_min_similarity},
          {"match_radius_m", o.match_radius_meters},
          {"image_px", {1024, 768}}};
}

// A figure of a few frames: panorama strips (forward half) with the boxes, target in yellow.
std::string WriteStrips(const RunContext& context, const std::string& file, const CaseRun& run,
                        const std::vector<size_t>& frames) {
  std::vector<cv::Mat> strips;
  for (size_t k : frames) {
    if (k >= run.frames->size()) continue;
    cv::Mat pano = DrawPedestrianFrame((*run.frames)[k], run.result.frames[k]);
    cv::putText(pano, CaseLabel(run.c.name) + ", frame " + std::to_string(k), cv::Point(8, 22),
                cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(255, 255, 255), 1);
    strips.push_back(pano);
  }
  cv::Mat sheet;
  cv::vconcat(strips, sheet);
  io::WritePng(context.out_dir + "/" + file, sheet);
  return file;
}

// Frames where the target is labelled correctly, spread over the run.
std::vector<size_t> TrueFrames(const CaseRun& run, size_t count) {
  std::vector<size_t> good;
  for (size_t k = 0; k < run.result.frames.size(); ++k) {
    if (run.result.frames[k].target_correct) good.push_back(k);
  }
  std::vector<size_t> out;
  for (size_t i = 0; i < count && !good.empty(); ++i) {
    out.push_back(good[(i * (good.size() - 1)) / std::max<size_t>(1, count - 1)]);
  }
  return out;
}

io::ResultTable CountsTable(const RunContext& context, const std::vector<std::string>& cases,
                            bool tracking, std::vector<CaseRun>* runs_out = nullptr) {
  io::ResultTable r;
  r.table.columns = {"case",
                     "frames",
                     "TP",
                     "TN",
                     "FP",
                     "FN",
                     "ACC (%)",
                     "mean head diameter (m)",
                     "time per frame (ms)"};
  r.timing_columns = {"time per frame (ms)"};
  std::vector<CaseRun> runs;
  for (size_t i = 0; i < cases.size(); ++i) {
    runs.push_back(RunCase(context, cases[i]));
    const Counts& n = tracking ? runs.back().result.tracking : runs.back().result.detection;
    r.table.AddRow({CaseLabel(cases[i]), std::int64_t{runs.back().c.frames}, n.tp, n.tn, n.fp, n.fn,
                    100.0 * n.Accuracy(), MeanHeadDiameter(runs.back().result),
                    1e3 * runs.back().result.seconds_per_frame});
    r.seeds.push_back(runs.back().c.seed);
    context.progress(static_cast<double>(i + 1) / static_cast<double>(cases.size()));
  }
  r.config = PipelineConfig();
  r.notes = {kSimulationNote, kCountingNote, kThesisSlipNote};
  if (runs_out != nullptr) *runs_out = std::move(runs);
  return r;
}

io::ResultTable RunTable511(const RunContext& context) {
  std::vector<CaseRun> runs;
  io::ResultTable r = CountsTable(context, {"case-1"}, false, &runs);
  r.thesis = io::Table{{"case", "ACC (%)", "true : false"}, {{"Case I", 74.0, "110 : 37"}}};
  r.thesis_source = "thesis Table 5.11 (§5.5.3)";
  // Fig. 5.37: one frame's boxes with the head test's verdicts.
  const CaseRun& run = runs[0];
  size_t busiest = 0;
  for (size_t k = 0; k < run.result.frames.size(); ++k) {
    if (run.result.frames[k].candidates.size() > run.result.frames[busiest].candidates.size()) {
      busiest = k;
    }
  }
  r.figures = {WriteStrips(context, "table-5.11-fig-5.37.png", run, {busiest})};
  r.figure_captions = {
      "Like Fig. 5.37: the panorama (equalised) of the Case I frame with the "
      "most laser candidates; green = confirmed by the head and skin tests, red "
      "= rejected, yellow = the tracked target (only the boxes are rendered)"};
  return r;
}

io::ResultTable RunTable512(const RunContext& context) {
  io::ResultTable r = CountsTable(context, {"case-2-1", "case-2-2"}, false);
  r.thesis = io::Table{{"case", "ACC (%)", "true : false"},
                       {{"Case II-1", 58.0, "88 : 35"}, {"Case II-2", 63.0, "85 : 50"}}};
  r.thesis_source = "thesis Table 5.12 (§5.5.3)";
  return r;
}

io::ResultTable RunTable513(const RunContext& context) {
  std::vector<CaseRun> runs;
  io::ResultTable r = CountsTable(context, {"case-1"}, true, &runs);
  r.thesis = io::Table{{"case", "ACC (%)", "true : false"}, {{"Case I", 73.0, "84 : 31"}}};
  r.thesis_source = "thesis Table 5.13 (§5.6.2)";
  const CaseRun& run = runs[0];
  r.figures = {WriteStrips(context, "table-5.13-fig-5.39.png", run, TrueFrames(run, 5))};
  r.figure_captions = {"Like Fig. 5.39: Case I frames with the target (yellow) tracked"};
  return r;
}

io::ResultTable RunTable514(const RunContext& context) {
  std::vector<CaseRun> runs;
  io::ResultTable r = CountsTable(context, {"case-2-1", "case-2-2"}, true, &runs);
  r.thesis = io::Table{{"case", "ACC (%)", "true : false"},
                       {{"Case II-1", 48.0, "29 : 32"}, {"Case II-2", 53.0, "41 : 36"}}};
  r.thesis_source = "thesis Table 5.14 (§5.6.2)";
  const CaseRun& a = runs[0];
  const CaseRun& b = runs[1];
  r.figures = {WriteStrips(context, "table-5.14-fig-5.40.png", a, TrueFrames(a, 3)),
               WriteStrips(context, "table-5.14-fig-5.41.png", b, TrueFrames(b, 3))};
  r.figure_captions = {"Like Fig. 5.40: Case II-1 frames with the target (yellow) tracked",
                       "Like Fig. 5.41: Case II-2 frames with the target (yellow) tracked"};
  return r;
}

io::ResultTable RunAblation(const RunContext& context) {
  struct Row {
    const char* name;
    PedestrianPipelineOptions options;
  };
  std::vector<Row> rows;
  PedestrianPipelineOptions o;
  o.image_confirmation = false;
  o.colour_tracker = false;
  o.tracker.fuse_laser_tracks = true;
  rows.push_back({"laser only (candidates + Kalman track)", o});
  o.image_confirmation = true;
  o.confirmation = people::ImageConfirmationOptions::Thesis();
  rows.push_back({"+ head test, thesis skin ranges on raw pixels", o});
  o.confirmation = {};
  rows.push_back({"+ head and skin test", o});
  o.colour_tracker = true;
  o.tracker.fuse_laser_tracks = false;
  rows.push_back({"+ colour tracker (thesis §4.4)", o});
  o.tracker.fuse_laser_tracks = true;
  rows.push_back({"+ Kalman fusion (default)", o});

  io::ResultTable r;
  r.table.columns = {"case",        "pipeline",    "detection ACC (%)",     "tracking ACC (%)",
                     "tracking FP", "tracking FN", "mean head diameter (m)"};
  const auto names = PedestrianCaseNames();
  size_t done = 0;
  for (const auto& name : names) {
    for (const auto& row : rows) {
      const CaseRun run = RunCase(context, name, row.options);
      r.table.AddRow({CaseLabel(name), std::string(row.name),
                      100.0 * run.result.detection.Accuracy(),
                      100.0 * run.result.tracking.Accuracy(), run.result.tracking.fp,
                      run.result.tracking.fn, MeanHeadDiameter(run.result)});
      context.progress(static_cast<double>(++done) /
                       static_cast<double>(names.size() * rows.size()));
    }
    r.seeds.push_back(PedestrianCaseByName(name, context.seed).seed);
  }
  r.config = PipelineConfig();
  r.notes = {kSimulationNote, kCountingNote,
             "The thesis' skin ranges (Cb 111-170, Cr 115-195, Eq. 4.17-4.18) contain the "
             "neutral point Cb = Cr = 128, so on the raw (darkened) pixels walls, pillars and "
             "the floor pass as skin; the default normalises each pixel's brightness and uses "
             "Cb 77-127, Cr 145-173 with a surround test (people/image_confirmation.h).",
             "laser only: every laser candidate is a detection and the target is its laser "
             "track (re-taken by the nearest detection when lost); + head and skin test: the "
             "image confirmation filters the candidates; + colour tracker: the thesis' database "
             "of Y/Cb/Cr/LBP histograms with Bhattacharyya thresholds and a spatial gate, no "
             "laser track; + Kalman fusion: the colour database gated by a constant-velocity "
             "laser track per person (people/target_tracker.h)."};
  return r;
}

}  // namespace

Experiment Table511() {
  return {"table-5.11",
          "Pedestrian detection ACC with a newcomer near the target (Case I, simulated)",
          RunTable511};
}
Experiment Table512() {
  return {"table-5.12",
          "Pedestrian detection ACC with pillar occlusion (Cases II-1, II-2, simulated)",
          RunTable512};
}
Experiment Table513() {
  return {"table-5.13", "Target tracking ACC with a newcomer near the target (Case I, simulated)",
          RunTable513};
}
Experiment Table514() {
  return {"table-5.14", "Target tracking ACC with pillar occlusion (Cases II-1, II-2, simulated)",
          RunTable514};
}
Experiment PedestrianAblation() {
  return {
      "pedestrian-ablation",
      "Pedestrian pipeline ablation: laser only, + head test, + colour tracker, + Kalman fusion",
      RunAblation};
}

}  // namespace omnilrf::experiments::tables
