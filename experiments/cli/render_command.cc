// `omnilrf render`: a ray-traced omnidirectional image of a scene (models/camera/omni_renderer.h)
// and its truth beside it — the projection centre, mirror, rig pose and rotation offset that the
// calibrate commands should recover.
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "experiments/cli/command.h"
#include "experiments/figures/plot.h"
#include "experiments/io/atomic_file.h"
#include "models/camera/omni_renderer.h"
#include "models/core/angles.h"
#include "models/core/error.h"
#include "models/core/timer.h"
#include "models/world/scene_io.h"

namespace omnilrf::experiments::cli {

void AddRenderCommand(CLI::App& app) {
  struct Args {
    std::string scene = "corridor-4f";
    std::string out;
    std::string truth;
    PoseOptions pose;
    double time_seconds = 0.0;
    int walkers = 3;
    double board_radius_meters = 1.1;
    double exposure = camera::OmniRenderOptions{}.exposure;
    double noise = camera::OmniRenderOptions{}.noise_stddev;
    int supersample = 1;
    std::uint64_t seed = 1;
    std::string mirror_photo;
  };
  auto args = std::make_shared<Args>();
  CLI::App* command = app.add_subcommand(
      "render",
      "Render a 1024x768 omnidirectional image of a scene (hyperbolic mirror at 180 cm) and its "
      "truth JSON (projection centre, mirror a/b/c, rotation offset to the LRF)");
  command->add_option("--scene", args->scene, "built-in scene name or a scene JSON file")
      ->capture_default_str();
  command->add_option("--out", args->out, "output PNG")->required();
  command->add_option("--truth", args->truth, "truth JSON (default: OUT with .json)");
  args->pose.Add(command, "rig");
  command->add_option("--time", args->time_seconds, "walkers' instant (s)")->capture_default_str();
  command->add_option("--walkers", args->walkers, "seeded walkers around the rig")
      ->capture_default_str()
      ->check(CLI::Range(0, 20));
  command
      ->add_option("--board-radius", args->board_radius_meters,
                   "round gray floor board under the rig (m; 0 = none)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 10.0));
  command->add_option("--exposure", args->exposure, "low-light darkening (fraction)")
      ->capture_default_str();
  command->add_option("--noise", args->noise, "sensor noise (gray levels, 1 sigma)")
      ->capture_default_str();
  command->add_option("--supersample", args->supersample, "rays per pixel along each axis")
      ->capture_default_str();
  command->add_option("--seed", args->seed, "seed of the walkers and the noise")
      ->capture_default_str();
  command->add_option("--mirror-photo", args->mirror_photo,
                      "also write a side photograph of the mirror at 25 px/mm (PNG; for "
                      "`calibrate mirror --px-per-mm 25`)");
  command->callback([args, command] {
    world::Scene scene = world::LoadScene(args->scene);
    const core::Pose2 pose = args->pose.Or(scene.sensor_pose());
    const Eigen::Vector2d position(pose.x(), pose.y());
    const std::vector<world::Walker> walkers =
        camera::PlaceWalkers(scene, position, args->walkers, args->seed);
    if (args->board_radius_meters > 0.0) {
      camera::AddRoundFloorBoard(&scene, position, args->board_radius_meters);
    }
    const camera::HyperbolicCamera mirror;
    const camera::OmniRig rig{.pose = pose};
    const camera::OmniRenderOptions options{.time_seconds = args->time_seconds,
                                            .exposure = args->exposure,
                                            .noise_stddev = args->noise,
                                            .seed = args->seed,
                                            .supersample = args->supersample};
    core::Stopwatch timer;
    const cv::Mat image = camera::RenderOmniImage(scene, walkers, mirror, rig, options);
    const double seconds = timer.ElapsedSeconds();
    nlohmann::json walker_json = nlohmann::json::array();
    for (const auto& w : walkers) {
      if (const auto p = w.PositionAt(args->time_seconds)) walker_json.push_back({p->x(), p->y()});
    }
    const nlohmann::json truth = {
        {"image", std::filesystem::path(args->out).filename().string()},
        {"scene", scene.name()},
        {"width_px", mirror.width_px},
        {"height_px", mirror.height_px},
        {"projection_centre_px", {mirror.centre_px.x(), mirror.centre_px.y()}},
        {"mirror",
         {{"a_mm", mirror.a_mm},
          {"b_mm", mirror.b_mm},
          {"c_mm", mirror.c_mm()},
          {"focal_length_px", mirror.focal_length_px},
          {"rim_radius_px", mirror.rim_radius_px},
          {"inner_radius_px", mirror.inner_radius_px},
          {"horizon_radius_px", mirror.HorizonRadiusPx()}}},
        {"rig",
         {{"x_meters", pose.x()},
          {"y_meters", pose.y()},
          {"theta_degrees", core::RadiansToDegrees(pose.theta())},
          {"viewpoint_height_meters", rig.viewpoint_height_meters},
          {"rotation_offset_degrees", rig.rotation_offset_degrees}}},
        {"gray_board_radius_meters", args->board_radius_meters},
        {"walkers_xy_meters", walker_json},
        {"time_seconds", args->time_seconds},
        {"exposure", args->exposure},
        {"noise_stddev", args->noise},
        {"seed", args->seed},
        {"mirror_photo_px_per_mm", 25.0}};
    std::string truth_path = args->truth;
    if (truth_path.empty()) {
      truth_path = std::filesystem::path(args->out).replace_extension(".json").string();
    }
    figures::WritePng(args->out, image);
    if (!args->mirror_photo.empty()) {
      figures::WritePng(args->mirror_photo, camera::RenderMirrorProfile(
                                                mirror, 18.0, 25.0, {960, 520}, {480.0, 470.0}));
    }
    io::WriteFileAtomically(truth_path, truth.dump(2) + "\n");
    std::cout << "wrote " << args->out << " and " << truth_path << " (rendered in " << seconds
              << " s)\n";
  });
}

}  // namespace omnilrf::experiments::cli
