// `omnilrf calibrate center|intrinsics|distance-pixel|rotation`: calibrate a new LRF +
// omnidirectional-camera rig (thesis §4.2, §5.2.2, §5.5.1). Each subcommand prints its result
// with its uncertainty, writes it as JSON (--json OUT), merges it into a rig file (--rig FILE, one
// JSON object with one key per calibration step) and, where there is an image, writes an overlay
// PNG for a person to check. Every output is written atomically and only after the whole
// computation succeeded, so a failure never damages an existing rig file.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "calibration/circle_fit.h"
#include "calibration/rim_detector.h"
#include "experiments/cli/command.h"
#include "experiments/io/atomic_file.h"
#include "experiments/io/plot.h"
#include "models/camera/image_io.h"
#include "models/core/error.h"

namespace omnilrf::experiments::cli {
namespace {

std::string Fixed(double value, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", digits, value);
  return buffer;
}

// Reads the rig file (an empty object when it does not exist yet); throws core::DataError when
// it exists but is not a JSON object, before anything is computed or written.
nlohmann::json ReadRig(const std::string& path) {
  if (path.empty() || !std::filesystem::exists(path)) return nlohmann::json::object();
  const std::string text = io::ReadFile(path);
  nlohmann::json rig;
  try {
    rig = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw core::DataError(path, 0, std::string("rig file is not valid JSON: ") + e.what());
  }
  if (!rig.is_object()) throw core::DataError(path, 0, "rig file must hold a JSON object");
  return rig;
}

// Writes --json and --rig outputs; `key` names the step in the rig file.
void WriteOutputs(const std::string& json_path, const std::string& rig_path, nlohmann::json rig,
                  const std::string& key, const nlohmann::json& value) {
  if (!json_path.empty()) io::WriteFileAtomically(json_path, value.dump(2) + "\n");
  if (!rig_path.empty()) {
    rig[key] = value;
    io::WriteFileAtomically(rig_path, rig.dump(2) + "\n");
  }
}

nlohmann::json CircleJson(const calibration::CircleFitResult& fit) {
  return {{"centre", {fit.circle.center_px.x(), fit.circle.center_px.y()}},
          {"centre_stddev_px", {fit.center_stddev_px.x(), fit.center_stddev_px.y()}},
          {"radius_px", fit.circle.radius_px},
          {"radius_stddev_px", fit.radius_stddev_px},
          {"residual_rms_px", fit.residual_rms_px},
          {"points", fit.residuals_px.size()}};
}

void AddCenterCommand(CLI::App& calibrate) {
  struct Args {
    std::vector<std::string> images;
    std::string json;
    std::string rig;
    std::string overlay;
    std::string feature = "rim";
  };
  auto args = std::make_shared<Args>();
  CLI::App* command = calibrate.add_subcommand(
      "center",
      "Projection centre of omnidirectional images from the circular mirror rim (or the inner "
      "black disc): centre ± 1σ, radius, residual RMS");
  command->add_option("--image", args->images, "omnidirectional image(s)")->required();
  command->add_option("--json", args->json,
                      "write {\"centre\": [u, v], \"radius_px\": r, \"residual_rms_px\": e, ...}");
  command->add_option("--rig", args->rig, "merge the result into this rig file (key \"centre\")");
  command->add_option("--overlay", args->overlay,
                      "write the first image with the circle and its edge points (PNG)");
  command->add_option("--feature", args->feature,
                      "rim (outer mirror boundary) or inner-disc (the camera's reflection)")
      ->capture_default_str()
      ->check(CLI::IsMember({"rim", "inner-disc"}));
  command->callback([args] {
    nlohmann::json rig = ReadRig(args->rig);
    const calibration::RimDetectorOptions options =
        args->feature == "rim" ? calibration::RimDetectorOptions{}
                               : calibration::RimDetectorOptions::InnerDisc();
    nlohmann::json per_image = nlohmann::json::array();
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    double radius_sum = 0.0, rms_sq_sum = 0.0;
    cv::Mat overlay;
    for (const auto& path : args->images) {
      const cv::Mat image = camera::LoadColorImage(path);
      calibration::RimDetection detection;
      try {
        detection = calibration::DetectRim(image, options);
      } catch (const core::InvalidInput& e) {
        throw core::DataError(path, 0, e.what());
      } catch (const core::InvalidOptions&) {
        throw;
      } catch (const core::Error& e) {
        throw core::DataError(path, 0, e.what());
      }
      const auto& fit = detection.fit;
      std::cout << path << ": centre (" << Fixed(fit.circle.center_px.x(), 2) << " ± "
                << Fixed(fit.center_stddev_px.x(), 2) << ", " << Fixed(fit.circle.center_px.y(), 2)
                << " ± " << Fixed(fit.center_stddev_px.y(), 2) << ") px, radius "
                << Fixed(fit.circle.radius_px, 2) << " px, residual RMS "
                << Fixed(fit.residual_rms_px, 3) << " px, " << detection.rays_with_rim
                << " rays\n";
      nlohmann::json entry = CircleJson(fit);
      entry["image"] = path;
      entry["rays_with_rim"] = detection.rays_with_rim;
      per_image.push_back(entry);
      sum += fit.circle.center_px;
      radius_sum += fit.circle.radius_px;
      rms_sq_sum += fit.residual_rms_px * fit.residual_rms_px;
      if (overlay.empty() && !args->overlay.empty()) {
        overlay = calibration::DrawRimOverlay(image, detection);
      }
    }
    nlohmann::json result;
    const double n = static_cast<double>(per_image.size());
    if (per_image.size() == 1) {
      result = per_image.front();
    } else {
      const Eigen::Vector2d mean = sum / n;
      double var_x = 0.0, var_y = 0.0;
      for (const auto& e : per_image) {
        var_x += std::pow(e["centre"][0].get<double>() - mean.x(), 2);
        var_y += std::pow(e["centre"][1].get<double>() - mean.y(), 2);
      }
      result = {{"centre", {mean.x(), mean.y()}},
                {"centre_spread_px", {std::sqrt(var_x / n), std::sqrt(var_y / n)}},
                {"radius_px", radius_sum / n},
                {"residual_rms_px", std::sqrt(rms_sq_sum / n)},
                {"images", per_image}};
      std::cout << "mean centre (" << Fixed(mean.x(), 2) << ", " << Fixed(mean.y(), 2)
                << ") px, spread (" << Fixed(std::sqrt(var_x / n), 2) << ", "
                << Fixed(std::sqrt(var_y / n), 2) << ") px over " << per_image.size()
                << " images\n";
    }
    result["feature"] = args->feature;
    if (!args->overlay.empty()) io::WritePng(args->overlay, overlay);
    WriteOutputs(args->json, args->rig, std::move(rig), "centre", result);
  });
}

}  // namespace

void AddCalibrateCommand(CLI::App& app) {
  CLI::App* calibrate = app.add_subcommand(
      "calibrate", "Calibrate an LRF + omnidirectional-camera rig, one step at a time");
  calibrate->require_subcommand(1);
  AddCenterCommand(*calibrate);
}

}  // namespace omnilrf::experiments::cli
