#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "experiments/cli/command.h"
#include "experiments/cli/progress.h"
#include "experiments/io/atomic_file.h"
#include "experiments/io/carmen_writer.h"
#include "models/core/angles.h"
#include "models/core/error.h"
#include "models/core/rng.h"
#include "models/sensors/lrf_simulator.h"
#include "models/world/scene_io.h"

namespace omnilrf::experiments::cli {

void AddSimulateCommand(CLI::App& app) {
  struct Args {
    std::string scene;
    std::string out;
    std::string sensor;
    int scans = 100;
    std::uint64_t seed = 1;
    PoseOptions pose;
    bool list = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* command = app.add_subcommand(
      "simulate",
      "Simulate a stationary LRF in a scene: DIR/scans.log (CARMEN, ROBOTLASER1 + ODOM) and "
      "DIR/truth.json (scene, sensor, poses, seed)");
  command->add_option("--scene", args->scene,
                      "built-in scene name (see --list) or a scene JSON file");
  command->add_option("--out", args->out, "output directory");
  command->add_option("--sensor", args->sensor,
                      "lms100 or urg04lx (default: the scene's own sensor)");
  command->add_option("--scans", args->scans, "number of scans")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  command->add_option("--seed", args->seed, "seed of the noise")->capture_default_str();
  args->pose.Add(command, "sensor");
  command->add_flag("--list", args->list, "list the built-in scenes and exit");
  command->callback([args] {
    if (args->list) {
      for (const auto& name : world::BuiltinSceneNames()) std::cout << name << "\n";
      return;
    }
    if (args->scene.empty()) throw core::InvalidInput("simulate: --scene is required");
    if (args->out.empty()) throw core::InvalidInput("simulate: --out is required");
    const world::Scene scene = world::LoadScene(args->scene);
    const std::string sensor = args->sensor.empty() ? scene.sensor() : args->sensor;
    const sensors::LrfSimulator simulator(sensors::LrfSpec::ByName(sensor));
    core::Rng rng(core::DeriveSeed(args->seed, "simulate/" + scene.name() + "/" + sensor));
    Progress progress(ShowProgress());
    std::vector<io::CarmenScanToWrite> records;
    nlohmann::json poses = nlohmann::json::array();
    const core::Pose2 pose = args->pose.Or(scene.sensor_pose());
    for (int i = 0; i < args->scans; ++i) {
      const double time = i * simulator.spec().scan_time_seconds;
      records.push_back(
          {.scan = simulator.Simulate(scene, pose, scene.sensor_height_meters(), time, rng),
           .robot_pose = pose,
           .laser_pose = pose,
           .odometry_pose = pose});
      poses.push_back({{"time_seconds", time},
                       {"x_meters", pose.x()},
                       {"y_meters", pose.y()},
                       {"theta_radians", pose.theta()}});
      progress.Set("simulate " + scene.name(), static_cast<double>(i + 1) / args->scans);
    }
    progress.Finish();
    const std::filesystem::path dir(args->out);
    const std::string comment = "omnilrf simulate --scene " + args->scene + " --sensor " + sensor +
                                " --scans " + std::to_string(args->scans) + " --seed " +
                                std::to_string(args->seed);
    io::WriteFileAtomically((dir / "scans.log").string(), io::CarmenLogText(records, comment));
    const nlohmann::json truth = {{"scene", scene.name()},
                                  {"sensor", sensor},
                                  {"sensor_height_meters", scene.sensor_height_meters()},
                                  {"seed", args->seed},
                                  {"scans", args->scans},
                                  {"poses", poses}};
    io::WriteFileAtomically((dir / "truth.json").string(), truth.dump(2) + "\n");
    std::cout << "wrote " << (dir / "scans.log").string() << " and "
              << (dir / "truth.json").string() << "\n";
  });
}

}  // namespace omnilrf::experiments::cli
