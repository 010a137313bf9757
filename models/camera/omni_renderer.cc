#include "models/camera/omni_renderer.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "models/core/angles.h"
#include "models/core/error.h"
#include "models/core/rng.h"

namespace omnilrf::camera {
namespace {

// A surface the ray stopped at.
struct Hit {
  int element_index = -1;  // -1: floor, -2: ceiling, -3: nothing within range
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double distance_meters = 0.0;  // horizontal
};

constexpr int kFloor = -1;
constexpr int kCeiling = -2;
constexpr int kNothing = -3;

// Diffuse light from above and one side: walls facing different ways get different shades, so
// door frames and corners make vertical edges as in the thesis' corridors.
const Eigen::Vector3d kLight = Eigen::Vector3d(0.45, 0.3, 0.84).normalized();

bool HasFootprint(const world::Element& element) {
  return element.type != world::ElementType::kWall;
}

class Tracer {
 public:
  Tracer(const world::Scene& scene, const Eigen::Vector2d& origin, double height,
         const OmniRenderOptions& options)
      : scene_(scene), origin_(origin), height_(height), options_(options) {
    // Footprints the viewpoint stands in (a floor mat under the robot): parity of the crossings
    // of a probe ray, per element.
    std::vector<world::Scene::Crossing> probe;
    scene.TraceCrossings(origin, Eigen::Vector2d(0.8, 0.6), 1e6, &probe);
    std::vector<int> count(scene.elements().size(), 0);
    for (const auto& c : probe) ++count[c.element_index];
    for (size_t e = 0; e < count.size(); ++e) {
      if (HasFootprint(scene.elements()[e]) && count[e] % 2 == 1) {
        origin_inside_.push_back(static_cast<int>(e));
      }
    }
  }

  Hit Trace(const Eigen::Vector3d& direction_world) {
    const double horizontal = direction_world.head<2>().norm();
    Hit hit;
    if (horizontal < 1e-12) {
      hit.element_index = direction_world.z() < 0 ? kFloor : kCeiling;
      return hit;
    }
    const Eigen::Vector2d d2 = direction_world.head<2>() / horizontal;
    const double slope = direction_world.z() / horizontal;  // height gained per metre
    double t_end = options_.max_range_meters;
    int end_kind = kNothing;
    if (slope < 0.0 && height_ / -slope < t_end) {
      t_end = height_ / -slope;
      end_kind = kFloor;
    } else if (slope > 0.0 && (options_.ceiling_height_meters - height_) / slope < t_end) {
      t_end = (options_.ceiling_height_meters - height_) / slope;
      end_kind = kCeiling;
    }
    scene_.TraceCrossings(origin_, d2, t_end, &crossings_);
    inside_ = origin_inside_;
    double t_previous = 0.0;
    const auto face_hit = [&](double t_to) -> bool {
      // A top (bottom) face of a footprint the ray is over (under) between t_previous and t_to.
      double best = t_to + 1.0;
      int best_element = -1;
      double best_normal = 1.0;
      for (int e : inside_) {
        const world::Element& element = scene_.elements()[e];
        const double top = element.bottom_meters + element.height_meters;
        const double face = slope < 0.0 ? top : element.bottom_meters;
        if (slope == 0.0 || (slope < 0.0 ? height_ < face : height_ > face)) continue;
        const double t = (face - height_) / slope;
        if (t >= t_previous && t <= t_to && t < best) {
          best = t;
          best_element = e;
          best_normal = slope < 0.0 ? 1.0 : -1.0;
        }
      }
      if (best_element < 0) return false;
      hit.element_index = best_element;
      hit.normal = Eigen::Vector3d(0.0, 0.0, best_normal);
      hit.distance_meters = best;
      return true;
    };
    for (const world::Scene::Crossing& c : crossings_) {
      if (face_hit(c.distance_meters)) return hit;
      const double z = height_ + slope * c.distance_meters;
      if (z >= c.bottom_meters && z <= c.top_meters) {
        hit.element_index = c.element_index;
        hit.normal = Eigen::Vector3d(c.normal.x(), c.normal.y(), 0.0);
        hit.distance_meters = c.distance_meters;
        return hit;
      }
      if (HasFootprint(scene_.elements()[c.element_index])) {
        const auto it = std::find(inside_.begin(), inside_.end(), c.element_index);
        if (it == inside_.end()) {
          inside_.push_back(c.element_index);
        } else {
          inside_.erase(it);
        }
      }
      t_previous = c.distance_meters;
    }
    if (face_hit(t_end)) return hit;
    hit.element_index = end_kind;
    hit.normal = Eigen::Vector3d(0.0, 0.0, end_kind == kCeiling ? -1.0 : 1.0);
    hit.distance_meters = t_end;
    return hit;
  }

 private:
  const world::Scene& scene_;
  Eigen::Vector2d origin_;
  double height_;
  const OmniRenderOptions& options_;
  std::vector<int> origin_inside_;
  std::vector<int> inside_;
  std::vector<world::Scene::Crossing> crossings_;
};

Bgr Colour(const std::string& name) {
  const auto& colours = SurfaceColours();
  const auto it = colours.find(name);
  return it != colours.end() ? it->second : colours.at("unknown");
}

}  // namespace

const std::map<std::string, Bgr>& SurfaceColours() {
  static const std::map<std::string, Bgr> colours = {
      {"matte", {190, 205, 215}},  // off-white painted plaster
      {"white", {235, 235, 235}},
      {"gray", {128, 128, 128}},  // the gray floor board of §5.2.2 II: equal channels
      {"dark", {30, 30, 32}},
      {"wood", {45, 85, 140}},  // doors
      {"fabric", {120, 70, 55}},
      {"screen", {25, 22, 20}},
      {"metal", {150, 150, 140}},  // door frames
      {"painted-metal", {175, 165, 120}},
      {"glass", {120, 130, 110}},
      {"floor", {95, 125, 155}},  // beige terrazzo: warm, never equal channels
      {"ceiling", {225, 228, 228}},
      {"skin", {125, 160, 215}},
      {"unknown", {160, 160, 160}},
  };
  return colours;
}

Eigen::Vector3d OmniRig::MirrorToWorld(const Eigen::Vector3d& d) const {
  const double yaw = pose.theta() + core::DegreesToRadians(rotation_offset_degrees);
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {c * d.x() - s * d.y(), s * d.x() + c * d.y(), d.z()};
}

Eigen::Vector3d OmniRig::WorldToMirror(const Eigen::Vector3d& v) const {
  const double yaw = pose.theta() + core::DegreesToRadians(rotation_offset_degrees);
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {c * v.x() + s * v.y(), -s * v.x() + c * v.y(), v.z()};
}

std::optional<Eigen::Vector2d> OmniRig::ProjectWorldPoint(const HyperbolicCamera& camera,
                                                          const Eigen::Vector3d& point) const {
  return camera.Project(WorldToMirror(Eigen::Vector3d(point.x() - pose.x(), point.y() - pose.y(),
                                                      point.z() - viewpoint_height_meters)));
}

void OmniRenderOptions::Validate() const {
  const auto fail = [](const std::string& field, double value, const char* rule) {
    throw core::InvalidOptions("OmniRenderOptions::" + field + " = " + std::to_string(value) +
                               "; " + rule);
  };
  if (!(exposure > 0.0 && exposure <= 4.0)) fail("exposure", exposure, "must be in (0, 4]");
  if (!(vignetting >= 0.0 && vignetting < 1.0)) fail("vignetting", vignetting, "must be in [0, 1)");
  if (!(noise_stddev >= 0.0) || !std::isfinite(noise_stddev)) {
    fail("noise_stddev", noise_stddev, "must be finite and >= 0");
  }
  if (supersample < 1 || supersample > 8) fail("supersample", supersample, "must be in [1, 8]");
  if (!(ceiling_height_meters > 0.0)) {
    fail("ceiling_height_meters", ceiling_height_meters, "must be > 0");
  }
  if (!(max_range_meters > 0.0)) fail("max_range_meters", max_range_meters, "must be > 0");
  if (!(walker_hip_meters > 0.0 && walker_shoulder_meters > walker_hip_meters &&
        walker_head_radius_meters > 0.0)) {
    fail("walker_shoulder_meters", walker_shoulder_meters,
         "needs 0 < walker_hip_meters < walker_shoulder_meters and a head radius > 0");
  }
  if (!std::isfinite(time_seconds)) fail("time_seconds", time_seconds, "must be finite");
}

std::pair<Bgr, Bgr> WalkerClothing(size_t walker_index) {
  // Shirts the thesis' walkers wore in Figs. 5.36–5.40 (red, blue, green, yellow, white, black,
  // orange, purple), trousers dark blue, black, khaki alternating.
  static const Bgr shirts[8] = {{40, 40, 200},   {190, 90, 30}, {60, 160, 50},  {40, 210, 220},
                                {235, 235, 235}, {30, 30, 30},  {20, 120, 235}, {150, 50, 120}};
  static const Bgr trousers[3] = {{90, 45, 30}, {25, 25, 25}, {110, 160, 180}};
  return {shirts[walker_index % 8], trousers[walker_index % 3]};
}

cv::Mat RenderOmniImage(const world::Scene& scene, std::span<const world::Walker> walkers,
                        const HyperbolicCamera& camera, const OmniRig& rig,
                        const OmniRenderOptions& options) {
  camera.Validate();
  options.Validate();
  if (!(rig.viewpoint_height_meters > 0.0 &&
        rig.viewpoint_height_meters < options.ceiling_height_meters)) {
    throw core::InvalidOptions(
        "OmniRig::viewpoint_height_meters = " + std::to_string(rig.viewpoint_height_meters) +
        "; must be between the floor and the ceiling");
  }
  // The walkers join a copy of the scene as stacked pillars with their own colours.
  world::Scene world = scene;
  std::vector<Bgr> colours;
  for (const world::Element& e : scene.elements()) colours.push_back(Colour(e.material));
  for (size_t k = 0; k < walkers.size(); ++k) {
    walkers[k].Validate();
    const auto centre = walkers[k].PositionAt(options.time_seconds);
    if (!centre) continue;
    const auto [shirt, trousers] =
        k < options.walker_clothing.size() ? options.walker_clothing[k] : WalkerClothing(k);
    const std::string prefix = "walker-" + std::to_string(k) + "-";
    const world::Material material{.name = prefix + "body",
                                   .description = "a walker (colour from the renderer)",
                                   .optics = walkers[k].optics};
    world.AddMaterial(material);
    const auto add_part = [&](double bottom, double top, double radius, const Bgr& colour) {
      world.AddElement(world::Element{.type = world::ElementType::kPillar,
                                      .name = prefix + "part",
                                      .material = material.name,
                                      .bottom_meters = bottom,
                                      .height_meters = top - bottom,
                                      .center_meters = *centre,
                                      .radius_meters = radius});
      colours.push_back(colour);
    };
    const double r = walkers[k].radius_meters;
    add_part(0.0, options.walker_hip_meters, 0.8 * r, trousers);
    add_part(options.walker_hip_meters, options.walker_shoulder_meters, r, shirt);
    add_part(options.walker_shoulder_meters,
             options.walker_shoulder_meters + 2.5 * options.walker_head_radius_meters,
             options.walker_head_radius_meters, SurfaceColours().at("skin"));
  }
  const Bgr floor = SurfaceColours().at("floor");
  const Bgr ceiling = SurfaceColours().at("ceiling");
  const Bgr far = {20, 20, 20};

  Tracer tracer(world, Eigen::Vector2d(rig.pose.x(), rig.pose.y()), rig.viewpoint_height_meters,
                options);
  core::Rng rng(core::DeriveSeed(options.seed, "omni-render"));
  cv::Mat image(camera.height_px, camera.width_px, CV_8UC3);
  const int n = options.supersample;
  const double rim2 = camera.rim_radius_px * camera.rim_radius_px;
  const bool masked = !options.render_mask.empty();
  if (masked &&
      (options.render_mask.type() != CV_8UC1 || options.render_mask.rows != camera.height_px ||
       options.render_mask.cols != camera.width_px)) {
    throw core::InvalidOptions("OmniRenderOptions::render_mask must be 8-bit, " +
                               std::to_string(camera.width_px) + "x" +
                               std::to_string(camera.height_px));
  }
  for (int v = 0; v < camera.height_px; ++v) {
    auto* row = image.ptr<cv::Vec3b>(v);
    const std::uint8_t* mask_row = masked ? options.render_mask.ptr<std::uint8_t>(v) : nullptr;
    for (int u = 0; u < camera.width_px; ++u) {
      if (masked && mask_row[u] == 0) {
        if (options.noise_stddev > 0.0) {
          for (int k = 0; k < 3; ++k) rng.Normal();
        }
        row[u] = cv::Vec3b(0, 0, 0);
        continue;
      }
      Bgr sum = {0.0, 0.0, 0.0};
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          const Eigen::Vector2d pixel(u + (j + 0.5) / n - 0.5, v + (i + 0.5) / n - 0.5);
          const double r = (pixel - camera.centre_px).norm();
          Bgr colour;
          if (r > camera.rim_radius_px) {
            colour = {14, 14, 14};  // the mirror's black housing
          } else if (r < camera.inner_radius_px) {
            colour = {6, 6, 6};  // the camera's own dark reflection
          } else {
            const Eigen::Vector3d direction = rig.MirrorToWorld(*camera.BackProject(pixel));
            const Hit hit = tracer.Trace(direction);
            double shade = 1.0;
            switch (hit.element_index) {
              case kFloor:
                colour = floor;
                // Ceiling lamps above the robot light the near floor best.
                shade = 1.0 / (1.0 + std::pow(hit.distance_meters / 12.0, 2));
                break;
              case kCeiling:
                colour = ceiling;
                break;
              case kNothing:
                colour = far;
                break;
              default:
                colour = colours[hit.element_index];
                shade = 0.55 + 0.45 * std::abs(hit.normal.dot(kLight));
            }
            const double gain =
                options.exposure * shade * (1.0 - options.vignetting * r * r / rim2);
            for (double& channel : colour) channel *= gain;
          }
          for (int k = 0; k < 3; ++k) sum[k] += colour[k];
        }
      }
      for (int k = 0; k < 3; ++k) {
        const double value =
            sum[k] / (n * n) +
            (options.noise_stddev > 0.0 ? options.noise_stddev * rng.Normal() : 0.0);
        row[u][k] = cv::saturate_cast<std::uint8_t>(value);
      }
    }
  }
  return image;
}

void AddRoundFloorBoard(world::Scene* scene, const Eigen::Vector2d& centre, double radius_meters) {
  scene->AddElement(world::Element{.type = world::ElementType::kPillar,
                                   .name = "gray-board-round",
                                   .material = "gray",
                                   .height_meters = 0.01,
                                   .center_meters = centre,
                                   .radius_meters = radius_meters});
}

std::vector<world::Walker> PlaceWalkers(const world::Scene& scene, const Eigen::Vector2d& position,
                                        int count, std::uint64_t seed) {
  core::Rng rng(core::DeriveSeed(seed, "omni-walkers"));
  std::vector<world::Walker> walkers;
  std::vector<sensors::SurfaceHit> hits;
  for (int attempt = 0; attempt < 1000 && static_cast<int>(walkers.size()) < count; ++attempt) {
    const double bearing = rng.Uniform(0.0, 2.0 * std::numbers::pi);
    const Eigen::Vector2d direction(std::cos(bearing), std::sin(bearing));
    scene.TraceRay(position, direction, 0.9, 50.0, &hits);
    const double free = hits.empty() ? 50.0 : hits.front().distance_meters;
    if (free < 2.3) continue;
    const double distance = rng.Uniform(1.5, std::min(6.0, free - 0.8));
    const Eigen::Vector2d at = position + distance * direction;
    bool clear = true;
    for (const auto& w : walkers) clear &= (w.waypoints_meters.front() - at).norm() > 0.7;
    if (!clear) continue;
    const double heading = rng.Uniform(0.0, 2.0 * std::numbers::pi);
    walkers.push_back(world::Walker{
        .waypoints_meters = {at, at + Eigen::Vector2d(std::cos(heading), std::sin(heading))}});
  }
  return walkers;
}

cv::Mat RenderMirrorProfile(const HyperbolicCamera& camera, double height_mm, double px_per_mm,
                            const cv::Size& size, const Eigen::Vector2d& centre_px) {
  camera.Validate();
  if (!(height_mm > camera.b_mm) || !(px_per_mm > 0.0)) {
    throw core::InvalidOptions("RenderMirrorProfile: height_mm = " + std::to_string(height_mm) +
                               " must exceed b_mm and px_per_mm = " + std::to_string(px_per_mm) +
                               " must be > 0");
  }
  constexpr int kSamples = 4;
  const double a = camera.a_mm, b = camera.b_mm;
  cv::Mat image(size, CV_8U);
  for (int v = 0; v < size.height; ++v) {
    for (int u = 0; u < size.width; ++u) {
      int inside = 0;
      for (int i = 0; i < kSamples; ++i) {
        for (int j = 0; j < kSamples; ++j) {
          const double x = (u + (j + 0.5) / kSamples - 0.5 - centre_px.x()) / px_per_mm;
          const double z = (centre_px.y() - (v + (i + 0.5) / kSamples - 0.5)) / px_per_mm;
          if (z >= b && z <= height_mm && x * x <= a * a * (z * z / (b * b) - 1.0)) ++inside;
        }
      }
      image.at<std::uint8_t>(v, u) =
          static_cast<std::uint8_t>(std::lround(30.0 + 190.0 * inside / (kSamples * kSamples)));
    }
  }
  return image;
}

}  // namespace omnilrf::camera
