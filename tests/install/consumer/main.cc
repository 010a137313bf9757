#include <cstdio>

#include "models/core/pose2.h"
#include "models/sensors/lrf_simulator.h"
#include "models/world/scene_io.h"

int main() {
  const omnilrf::world::Scene scene = omnilrf::world::LoadScene("ncslab");
  const omnilrf::sensors::LrfSimulator simulator(omnilrf::sensors::LrfSpec::Lms100());
  omnilrf::core::Rng rng(1);
  const auto scan =
      simulator.Simulate(scene, scene.sensor_pose(), scene.sensor_height_meters(), 0.0, rng);
  std::printf("%zu of %zu beams returned\n", scan.ValidCount(), scan.size());
  return scan.ValidCount() > 0 ? 0 : 1;
}
