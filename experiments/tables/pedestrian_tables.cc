#include "experiments/tables/pedestrian_tables.h"

#include <map>
#include <mutex>
#include <opencv2/imgproc.hpp>
#include <tuple>

#include "experiments/figures/plot.h"
#include "experiments/pipelines/rig_source.h"

namespace omnilrf::experiments::tables::pedestrian {

std::string CaseLabel(const std::string& name) {
  if (name == "case-1") return "Case I";
  if (name == "case-2-1") return "Case II-1";
  if (name == "case-2-2") return "Case II-2";
  if (name == "case-2-1-alike") return "Case II-1, dressed alike";
  return name;
}

const pipelines::RobotRun& CachedRobotRun(const RunContext& context, const std::string& name) {
  static std::mutex mutex;
  static std::map<std::uint64_t, pipelines::RigChoice> rigs;
  static std::map<std::tuple<std::string, std::uint64_t, bool>, pipelines::RobotRun> runs;
  std::lock_guard<std::mutex> lock(mutex);
  const auto key = std::make_tuple(name, context.seed, context.quick);
  auto it = runs.find(key);
  if (it == runs.end()) {
    auto rig = rigs.find(context.seed);
    if (rig == rigs.end()) {
      rig = rigs.emplace(context.seed, pipelines::ChooseRig("calibrated", "", context.seed)).first;
    }
    pipelines::RobotOptions options;
    options.full_images = false;
    options.max_frames = context.quick ? kQuickFrames : 0;
    const pipelines::PedestrianCase c = pipelines::PedestrianCaseByName(name, context.seed);
    it = runs.emplace(key, pipelines::RunRobot(c, rig->second.confirmation, options)).first;
  }
  return it->second;
}

// Once per process per (solver, filtering, seed, quick): fig-5.23-5.24 reuses filter-people's.
const pipelines::RobotRun& CachedCrowdedRun(const RunContext& context, const std::string& solver,
                                            bool filter) {
  static std::mutex mutex;
  static std::map<std::tuple<std::string, bool, std::uint64_t, bool>, pipelines::RobotRun> cache;
  std::lock_guard<std::mutex> lock(mutex);
  const auto key = std::make_tuple(solver, filter, context.seed, context.quick);
  if (const auto it = cache.find(key); it != cache.end()) return it->second;
  pipelines::RobotOptions options;
  options.solver = solver;
  options.filter_people = filter;
  options.full_images = false;
  options.max_frames = context.quick ? kQuickFrames : 0;
  const auto c = pipelines::PedestrianCaseByName("crowded", context.seed);
  // The truth rig: this experiment is about matching and mapping; the calibrated rig's part is
  // in table-5.11 … table-5.14.
  return cache.emplace(key, pipelines::RunRobot(c, pipelines::PedestrianRig(), options))
      .first->second;
}

CaseRun RunCase(const RunContext& context, const std::string& name,
                const pipelines::PedestrianPipelineOptions& options, bool keep_crops) {
  const int max_frames = context.quick ? kQuickFrames : 0;
  CaseRun run{.c = pipelines::PedestrianCaseByName(name, context.seed),
              .frames = &pipelines::CachedPedestrianFrames(name, context.seed, max_frames)};
  run.c.frames = static_cast<int>(run.frames->size());
  run.result = pipelines::RunPedestrianPipeline(run.c, *run.frames, options, keep_crops);
  return run;
}

io::Cell MeanHeadDiameter(const pipelines::PipelineResult& result) {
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
  const pipelines::PedestrianPipelineOptions o;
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

std::string WriteStrips(const RunContext& context, const std::string& file, const CaseRun& run,
                        const std::vector<size_t>& frames) {
  std::vector<cv::Mat> strips;
  for (size_t k : frames) {
    if (k >= run.frames->size()) continue;
    cv::Mat pano = pipelines::DrawPedestrianFrame((*run.frames)[k], run.result.frames[k]);
    cv::putText(pano, CaseLabel(run.c.name) + ", frame " + std::to_string(k), cv::Point(8, 22),
                cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(255, 255, 255), 1);
    strips.push_back(pano);
  }
  cv::Mat sheet;
  cv::vconcat(strips, sheet);
  figures::WritePng(context.out_dir + "/" + file, sheet);
  return file;
}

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
                            bool tracking, std::vector<CaseRun>* runs_out) {
  io::ResultTable r;
  r.table.columns = {"case",
                     "run",
                     "frames",
                     "TP",
                     "TN",
                     "FP",
                     "FN",
                     "ACC (%)",
                     "per-frame ACC (%)",
                     "localisation mean error (m)",
                     "mean head diameter (m)",
                     "time per frame (ms)"};
  r.timing_columns = {"time per frame (ms)"};
  std::vector<CaseRun> runs;
  for (size_t i = 0; i < cases.size(); ++i) {
    runs.push_back(RunCase(context, cases[i]));
    const metrics::ConfusionCounts& n =
        tracking ? runs.back().result.tracking : runs.back().result.detection;
    const auto per_frame = [&](const pipelines::PipelineResult& p) {
      const int right = tracking ? p.tracking_frames_right : p.detection_frames_right;
      const int all = tracking ? p.tracked_frames : static_cast<int>(p.frames.size());
      return all > 0 ? 100.0 * right / all : 0.0;
    };
    r.table.AddRow({CaseLabel(cases[i]), std::string("ideal"), std::int64_t{runs.back().c.frames},
                    n.tp, n.tn, n.fp, n.fn, 100.0 * n.Accuracy(), per_frame(runs.back().result),
                    0.0, MeanHeadDiameter(runs.back().result),
                    1e3 * runs.back().result.seconds_per_frame});
    const pipelines::RobotRun& e2e = CachedRobotRun(context, cases[i]);
    const metrics::ConfusionCounts& m = tracking ? e2e.people.tracking : e2e.people.detection;
    r.table.AddRow({CaseLabel(cases[i]), std::string("end to end"),
                    static_cast<std::int64_t>(e2e.frames.size()), m.tp, m.tn, m.fp, m.fn,
                    100.0 * m.Accuracy(), per_frame(e2e.people), e2e.localisation.mean_meters,
                    MeanHeadDiameter(e2e.people), 1e3 * e2e.pipeline_seconds_per_frame});
    r.seeds.push_back(runs.back().c.seed);
    context.progress(static_cast<double>(i + 1) / static_cast<double>(cases.size()));
  }
  r.config = PipelineConfig();
  r.notes = {kSimulationNote, kCountingNote, kThesisSlipNote};
  if (runs_out != nullptr) *runs_out = std::move(runs);
  return r;
}

}  // namespace omnilrf::experiments::tables::pedestrian
