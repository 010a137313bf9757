// Ray casting one LMS-100 scan (361 beams × 5 footprint sub-rays) in a 100-element scene, against
// the same scan in a 10-element scene measured in the same run (report the ratio: the brute-force
// cost per element). Also the built-in thesis scenes, and a single-ray baseline.
#include <benchmark/benchmark.h>

#include <string>

#include "models/core/rng.h"
#include "models/sensors/lrf_simulator.h"
#include "models/world/scene.h"
#include "models/world/scene_io.h"

namespace {

using omnilrf::core::Pose2;
using omnilrf::core::Rng;
using omnilrf::world::Element;
using omnilrf::world::ElementType;
using omnilrf::world::Scene;

// A 20 m × 12 m room (one 4-segment wall) plus `element_count - 1` boxes and pillars.
Scene SyntheticRoom(int element_count) {
  Scene scene;
  Element walls;
  walls.type = ElementType::kWall;
  walls.height_meters = 3.0;
  walls.points_meters = {{-10, -6}, {10, -6}, {10, 6}, {-10, 6}, {-10, -6}};
  scene.AddElement(walls);
  Rng rng(2014);
  for (int i = 1; i < element_count; ++i) {
    Element e;
    e.height_meters = 1.5;
    e.center_meters = {rng.Uniform(-9, 9), rng.Uniform(-5.5, 5.5)};
    if (e.center_meters.norm() < 1.0) e.center_meters *= 2.0;
    if (i % 2 == 0) {
      e.type = ElementType::kBox;
      e.size_meters = {rng.Uniform(0.2, 1.0), rng.Uniform(0.2, 1.0)};
      e.theta_degrees = rng.Uniform(0, 90);
    } else {
      e.type = ElementType::kPillar;
      e.radius_meters = rng.Uniform(0.05, 0.3);
    }
    scene.AddElement(e);
  }
  return scene;
}

void SimulateScan(benchmark::State& state, const Scene& scene) {
  const omnilrf::sensors::LrfSimulator lms(omnilrf::sensors::LrfSpec::Lms100());
  Rng rng(1);
  for (auto _ : state) {
    benchmark::DoNotOptimize(lms.Simulate(scene, scene.sensor_pose(), 0.6, 0.0, rng));
  }
  state.counters["rays_per_second"] = benchmark::Counter(
      361.0 * lms.options().sub_rays_per_beam * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate);
}

void BM_LmsScanSyntheticRoom(benchmark::State& state) {
  SimulateScan(state, SyntheticRoom(static_cast<int>(state.range(0))));
}
// 10 elements is the baseline; 100 the figure of merit.
BENCHMARK(BM_LmsScanSyntheticRoom)->Arg(10)->Arg(100)->Unit(benchmark::kMicrosecond);

void BM_LmsScanBuiltinScene(benchmark::State& state, const std::string& name) {
  SimulateScan(state, omnilrf::world::LoadScene(name));
}
BENCHMARK_CAPTURE(BM_LmsScanBuiltinScene, ming_da_2f, std::string("ming-da-2f"))
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_LmsScanBuiltinScene, ncslab, std::string("ncslab"))
    ->Unit(benchmark::kMicrosecond);

void BM_TraceOneRay(benchmark::State& state) {
  const Scene scene = SyntheticRoom(static_cast<int>(state.range(0)));
  std::vector<omnilrf::sensors::SurfaceHit> hits;
  double angle = 0.0;
  for (auto _ : state) {
    angle += 0.01;
    scene.TraceRay({0.0, 0.0}, {std::cos(angle), std::sin(angle)}, 0.6, 20.0, &hits);
    benchmark::DoNotOptimize(hits.data());
  }
}
BENCHMARK(BM_TraceOneRay)->Arg(10)->Arg(100);

}  // namespace

BENCHMARK_MAIN();
