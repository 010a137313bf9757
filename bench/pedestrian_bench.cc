// One frame of the pedestrian pipeline at 1024 × 768 (experiments/pipelines/pedestrian_cases.h):
// laser detection (break points, leg clusters), image confirmation of every candidate (box,
// local panorama crop, equalisation, Hough head circle, head/body ratio, skin) and target
// tracking (appearance histograms, Bhattacharyya, Kalman fusion) — rendering excluded: the
// frames of Case I are rendered once before timing. Reports ms per frame as the mean over the
// case's frames; the laser-only detection is measured alone as the baseline in the same run.
// Rendering one whole 1024 × 768 frame of Case I (three walkers' bodies, the corridor's clutter
// and lamps) is timed apart, against the same frame without walkers as its baseline.
#include <benchmark/benchmark.h>

#include "experiments/pipelines/pedestrian_cases.h"
#include "experiments/pipelines/robot.h"
#include "models/camera/omni_renderer.h"
#include "models/people/laser_people.h"
#include "models/world/scene_io.h"

namespace {

using omnilrf::pipelines::CachedPedestrianFrames;
using omnilrf::pipelines::PedestrianCaseByName;
using omnilrf::pipelines::RunPedestrianPipeline;

constexpr int kFrames = 40;  // a prefix of Case I keeps the setup short

const std::vector<omnilrf::pipelines::PedestrianFrame>& Frames() {
  static const auto frames = [] {
    auto all = CachedPedestrianFrames("case-1");
    all.resize(std::min<size_t>(all.size(), kFrames));
    return all;
  }();
  return frames;
}

// Whole pipeline over the frames; one iteration = kFrames frames, reported per frame.
void BM_PedestrianPipelinePerFrame(benchmark::State& state) {
  const auto c = PedestrianCaseByName("case-1");
  const auto& frames = Frames();
  for (auto _ : state) {
    auto result = RunPedestrianPipeline(c, frames);
    benchmark::DoNotOptimize(result);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(frames.size()));
  state.counters["ms_per_frame"] = benchmark::Counter(
      static_cast<double>(state.iterations() * frames.size()),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert, benchmark::Counter::kIs1000);
}
BENCHMARK(BM_PedestrianPipelinePerFrame)->Unit(benchmark::kMillisecond);

// The robot end to end (experiments/pipelines/robot.h) on the first frames of Case I: per frame
// the candidates, the map cue, confirmation, localisation, the static/dynamic map, tracking and
// the controller — rendering excluded (manual time: the pipeline's own stopwatch per frame).
void BM_RobotPipelinePerFrame(benchmark::State& state) {
  const auto c = PedestrianCaseByName("case-1");
  omnilrf::pipelines::RobotOptions options;
  options.full_images = false;  // the boxes' pixels are what the confirmation reads
  options.max_frames = kFrames;
  for (auto _ : state) {
    const auto run = omnilrf::pipelines::RunRobot(c, omnilrf::pipelines::PedestrianRig(), options);
    state.SetIterationTime(run.pipeline_seconds_per_frame);
    state.counters["ms_per_frame"] = 1e3 * run.pipeline_seconds_per_frame;
  }
}
BENCHMARK(BM_RobotPipelinePerFrame)->UseManualTime()->Iterations(3)->Unit(benchmark::kMillisecond);

// Baseline: laser detection alone, per frame.
void BM_LaserDetectionPerFrame(benchmark::State& state) {
  const auto& frames = Frames();
  size_t k = 0;
  for (auto _ : state) {
    auto candidates = omnilrf::people::DetectPeople(frames[k++ % frames.size()].scan);
    benchmark::DoNotOptimize(candidates);
  }
}
BENCHMARK(BM_LaserDetectionPerFrame)->Unit(benchmark::kMicrosecond);

// One whole frame of Case I at t = 6 s (all three walkers in view), rendered.
void RenderFrame(benchmark::State& state, bool with_walkers) {
  const auto c = PedestrianCaseByName("case-1");
  const omnilrf::world::Scene scene = omnilrf::world::LoadScene(c.scene);
  const auto rig = omnilrf::pipelines::PedestrianRig();
  const double t = 6.0;
  std::vector<omnilrf::world::Walker> walkers;
  if (with_walkers) {
    for (const auto& w : c.walkers) {
      if (const auto pose = w.PoseAt(t)) walkers.push_back(omnilrf::world::Walker::Still(*pose));
    }
  }
  const omnilrf::camera::OmniRig at{.pose = omnilrf::core::Pose2(4.0, -0.2, 0.0)};
  for (auto _ : state) {
    auto image =
        omnilrf::camera::RenderOmniImage(scene, walkers, rig.camera, at, {.time_seconds = t});
    benchmark::DoNotOptimize(image);
  }
}
void BM_RenderFullFrame(benchmark::State& state) { RenderFrame(state, true); }
BENCHMARK(BM_RenderFullFrame)->Unit(benchmark::kMillisecond);
void BM_RenderFullFrameNoWalkers(benchmark::State& state) { RenderFrame(state, false); }
BENCHMARK(BM_RenderFullFrameNoWalkers)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
