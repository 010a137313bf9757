#include "models/camera/omni_renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>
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

// A walker as the renderer sees it: its body parts with their colours.
struct BodyView {
  Eigen::Vector2d centre;
  double reach = 0.0;
  Eigen::Vector2d forward;
  double hair_line_meters = 0.0;  // hair above this on the back of the head
  double head_top_meters = 0.0;
  std::vector<world::BodyPart> parts;
  std::vector<Bgr> colours;
  Bgr hair;
};

struct BodyHit {
  double distance_meters = std::numeric_limits<double>::infinity();  // horizontal
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Bgr colour{};
};

// The nearest body surface along the ray (origin at `height`, horizontal unit direction d,
// `slope` = height gained per metre) nearer than `limit`: cylinder sides and the top (bottom)
// caps a falling (rising) ray reaches inside the footprint.
BodyHit TraceBodies(const std::vector<BodyView>& bodies, const Eigen::Vector2d& origin,
                    double height, const Eigen::Vector2d& d, double slope, double limit) {
  BodyHit best;
  best.distance_meters = limit;
  bool found = false;
  const auto span = [&](const Eigen::Vector2d& centre, double radius, double* t0, double* t1) {
    const Eigen::Vector2d oc = origin - centre;
    const double b = oc.dot(d);
    const double disc = b * b - (oc.squaredNorm() - radius * radius);
    if (disc < 0.0) return false;
    const double root = std::sqrt(disc);
    *t0 = std::max(0.0, -b - root);
    *t1 = -b + root;
    return *t1 >= 0.0 && *t0 < best.distance_meters;
  };
  for (const BodyView& body : bodies) {
    double t0 = 0.0, t1 = 0.0;
    if (!span(body.centre, body.reach, &t0, &t1)) continue;
    for (size_t p = 0; p < body.parts.size(); ++p) {
      const world::BodyPart& part = body.parts[p];
      if (!span(part.center_meters, part.radius_meters, &t0, &t1)) continue;
      const double z0 = height + slope * t0;
      double t = -1.0;
      Eigen::Vector3d normal;
      bool cap = false;
      if (z0 >= part.bottom_meters && z0 <= part.top_meters) {
        t = t0;
        const Eigen::Vector2d n = (origin + t0 * d - part.center_meters) / part.radius_meters;
        normal = Eigen::Vector3d(n.x(), n.y(), 0.0);
      } else if (slope < 0.0 && z0 > part.top_meters) {
        t = (part.top_meters - height) / slope;
        normal = Eigen::Vector3d::UnitZ();
        cap = true;
      } else if (slope > 0.0 && z0 < part.bottom_meters) {
        t = (part.bottom_meters - height) / slope;
        normal = -Eigen::Vector3d::UnitZ();
        cap = true;
      }
      if (t < t0 || t > t1 || t >= best.distance_meters) continue;
      const Eigen::Vector2d at = origin + t * d;
      const double z = height + slope * t;
      Bgr colour = body.colours[p];
      if (part.kind == world::BodyPartKind::kHead) {
        // Hair: the crown, a fringe, and the back of the head above the hair line.
        const double facing = normal.head<2>().dot(body.forward);
        if (cap || z > body.head_top_meters - 0.04 || (z > body.hair_line_meters && facing < 0.1)) {
          colour = body.hair;
        }
      }
      best = BodyHit{.distance_meters = t,
                     .normal = normal,
                     .point = Eigen::Vector3d(at.x(), at.y(), z),
                     .colour = colour};
      found = true;
    }
  }
  if (!found) best.distance_meters = std::numeric_limits<double>::infinity();
  return best;
}

// Ceiling lamps (elements of material "lamp") as seeded point sources.
struct Lamp {
  Eigen::Vector3d position;
  double output = 1.0;
};

std::vector<Lamp> SceneLamps(const world::Scene& scene, const OmniRenderOptions& options) {
  std::vector<Lamp> lamps;
  core::Rng rng(core::DeriveSeed(options.lighting_seed, "omni-lamps"));
  for (const world::Element& e : scene.elements()) {
    if (e.material != "lamp") continue;
    Eigen::Vector2d centre = e.center_meters;
    if (e.type == world::ElementType::kWall && !e.points_meters.empty()) {
      centre = Eigen::Vector2d::Zero();
      for (const auto& p : e.points_meters) centre += p;
      centre /= static_cast<double>(e.points_meters.size());
    }
    // Draw both numbers for every lamp so one lamp's fate does not shift the others'.
    const double off = rng.Uniform(0.0, 1.0);
    const double spread = rng.Normal();
    const double output =
        off < options.lamp_off_probability
            ? 0.0
            : std::max(0.2, 1.0 + options.lamp_variation * std::clamp(spread, -2.5, 2.5));
    lamps.push_back({Eigen::Vector3d(centre.x(), centre.y(), e.bottom_meters), output});
  }
  return lamps;
}

// Irradiance of a surface point with `normal`, relative to the floor straight below a lamp of
// output 1 (the exposure is set for it, as the fixed light's near floor): ambient + direct
// (Lambert, inverse square).
double LampLight(const std::vector<Lamp>& lamps, const Eigen::Vector3d& point,
                 const Eigen::Vector3d& normal, double ambient) {
  double direct = 0.0;
  for (const Lamp& lamp : lamps) {
    if (lamp.output <= 0.0) continue;
    const Eigen::Vector3d to = lamp.position - point;
    const double d2 = std::max(0.25, to.squaredNorm());
    const double cosine = normal.dot(to) / std::sqrt(d2);
    const double reference2 = lamp.position.z() * lamp.position.z();
    if (cosine > 0.0) direct += lamp.output * cosine * reference2 / d2;
  }
  return ambient + (1.0 - ambient) * direct;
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
      {"wood-light", {105, 160, 205}},  // pale oak: a skin-like hue (Cb ≈ 95, Cr ≈ 152)
      {"paper-tan", {140, 180, 210}},   // beige poster paper: skin-like (Cb ≈ 101, Cr ≈ 148)
      {"poster", {150, 90, 60}},        // a blue-dominated printed poster
      {"cork", {90, 130, 180}},         // cork board: skin-like (Cb ≈ 93, Cr ≈ 163)
      {"foliage", {50, 110, 45}},       // green leaves
      {"lamp", {245, 250, 250}},        // a lit diffuser (drawn unshaded)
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
  if (!(lamp_variation >= 0.0 && lamp_variation <= 1.0)) {
    fail("lamp_variation", lamp_variation, "must be in [0, 1]");
  }
  if (!(lamp_off_probability >= 0.0 && lamp_off_probability < 1.0)) {
    fail("lamp_off_probability", lamp_off_probability, "must be in [0, 1)");
  }
  if (!(ambient_light >= 0.0 && ambient_light <= 1.0)) {
    fail("ambient_light", ambient_light, "must be in [0, 1]");
  }
  if (!std::isfinite(time_seconds)) fail("time_seconds", time_seconds, "must be finite");
}

std::pair<Bgr, Bgr> WalkerClothing(size_t walker_index) {
  // Shirts the thesis' walkers wore in Figs. 5.36–5.40 (red, blue, green, yellow, white, black,
  // orange, purple), then: navy, gray marl, beige, pink, teal, maroon, olive, light blue; trousers
  // dark blue, black, khaki, gray, denim, brown.
  static const Bgr shirts[16] = {
      {40, 40, 200},   {190, 90, 30},   {60, 160, 50},   {40, 210, 220},
      {235, 235, 235}, {30, 30, 30},    {20, 120, 235},  {150, 50, 120},
      {80, 30, 20},    {140, 140, 135}, {150, 190, 210}, {180, 150, 235},
      {140, 140, 20},  {40, 30, 110},   {50, 110, 110},  {230, 190, 150}};
  static const Bgr trousers[6] = {{90, 45, 30},    {25, 25, 25},  {110, 160, 180},
                                  {100, 100, 100}, {140, 90, 60}, {40, 60, 90}};
  return {shirts[walker_index % 16], trousers[walker_index % 3 + 3 * (walker_index / 16 % 2)]};
}

Bgr MonkSkinTone(int monk_index) {
  // sRGB swatches of the Monk Skin Tone Scale (skintone.google), stored B, G, R.
  static const Bgr tones[10] = {{228, 237, 246}, {219, 231, 243}, {208, 234, 247}, {186, 218, 234},
                                {150, 189, 215}, {86, 126, 160},  {67, 92, 130},   {52, 65, 96},
                                {42, 49, 58},    {32, 36, 41}};
  if (monk_index < 1 || monk_index > 10) {
    throw core::InvalidOptions("MonkSkinTone: monk_index = " + std::to_string(monk_index) +
                               "; must be in [1, 10]");
  }
  return tones[monk_index - 1];
}

Bgr WalkerSkin(size_t walker_index) {
  static const int order[10] = {5, 6, 4, 7, 3, 8, 2, 9, 1, 10};
  return MonkSkinTone(order[walker_index % 10]);
}

Bgr WalkerHair(size_t walker_index) {
  static const Bgr hair[5] = {
      {15, 15, 18}, {20, 30, 45}, {30, 50, 80}, {140, 140, 145}, {80, 150, 190}};
  return hair[walker_index % 5];
}

namespace {

// The walkers in view at options.time_seconds, as the tracer sees them: body parts and colours.
std::vector<BodyView> DressWalkers(std::span<const world::Walker> walkers,
                                   const OmniRenderOptions& options) {
  std::vector<BodyView> bodies;
  for (size_t k = 0; k < walkers.size(); ++k) {
    walkers[k].Validate();
    const auto pose = walkers[k].PoseAt(options.time_seconds);
    if (!pose) continue;
    const auto [shirt, trousers] =
        k < options.walker_clothing.size() ? options.walker_clothing[k] : WalkerClothing(k);
    const Bgr skin = k < options.walker_skin.size() ? options.walker_skin[k] : WalkerSkin(k);
    BodyView body{.centre = pose->position,
                  .reach = walkers[k].ReachMeters(),
                  .forward = Eigen::Vector2d(std::cos(pose->heading_radians),
                                             std::sin(pose->heading_radians)),
                  .hair_line_meters = walkers[k].body.head_top_meters - 0.12,
                  .head_top_meters = walkers[k].body.head_top_meters,
                  .parts = world::BodyParts(*pose, walkers[k].body, walkers[k].radius_meters),
                  .hair = WalkerHair(k)};
    for (const world::BodyPart& part : body.parts) {
      switch (part.kind) {
        case world::BodyPartKind::kShoe:
          body.colours.push_back({25, 25, 30});
          break;
        case world::BodyPartKind::kLeg:
          body.colours.push_back(trousers);
          break;
        case world::BodyPartKind::kTorso:
        case world::BodyPartKind::kArm:
          body.colours.push_back(shirt);
          break;
        case world::BodyPartKind::kHand:
        case world::BodyPartKind::kHead:
          body.colours.push_back(skin);
          break;
      }
    }
    bodies.push_back(std::move(body));
  }
  return bodies;
}

// Throws core::InvalidOptions when a render mask is given and is not 8-bit at the camera's size.
void RequireRenderMask(const OmniRenderOptions& options, const HyperbolicCamera& camera) {
  if (!options.render_mask.empty() &&
      (options.render_mask.type() != CV_8UC1 || options.render_mask.rows != camera.height_px ||
       options.render_mask.cols != camera.width_px)) {
    throw core::InvalidOptions("OmniRenderOptions::render_mask must be 8-bit, " +
                               std::to_string(camera.width_px) + "x" +
                               std::to_string(camera.height_px));
  }
}

}  // namespace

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
  std::vector<Bgr> colours;
  for (const world::Element& e : scene.elements()) colours.push_back(Colour(e.material));
  const std::vector<BodyView> bodies = DressWalkers(walkers, options);
  const std::vector<Lamp> lamps = SceneLamps(scene, options);
  const world::Scene& world = scene;
  const Bgr floor = SurfaceColours().at("floor");
  const Bgr ceiling = SurfaceColours().at("ceiling");
  const Bgr far = {20, 20, 20};

  const Eigen::Vector2d origin(rig.pose.x(), rig.pose.y());
  Tracer tracer(world, origin, rig.viewpoint_height_meters, options);
  core::Rng rng(core::DeriveSeed(options.seed, "omni-render"));
  cv::Mat image(camera.height_px, camera.width_px, CV_8UC3);
  const int n = options.supersample;
  const double rim2 = camera.rim_radius_px * camera.rim_radius_px;
  const bool masked = !options.render_mask.empty();
  RequireRenderMask(options, camera);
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
            const double horizontal = direction.head<2>().norm();
            BodyHit body;
            if (!bodies.empty() && horizontal > 1e-12) {
              const double limit =
                  hit.element_index == kNothing ? options.max_range_meters : hit.distance_meters;
              body =
                  TraceBodies(bodies, origin, rig.viewpoint_height_meters,
                              direction.head<2>() / horizontal, direction.z() / horizontal, limit);
            }
            double shade = 1.0;
            bool emissive = false;
            Eigen::Vector3d point, normal;
            if (std::isfinite(body.distance_meters)) {
              colour = body.colour;
              point = body.point;
              normal = body.normal;
              shade = 0.55 + 0.45 * std::abs(normal.dot(kLight));
            } else {
              const double t = hit.distance_meters;
              const Eigen::Vector2d at =
                  horizontal > 1e-12
                      ? Eigen::Vector2d(origin + t * direction.head<2>() / horizontal)
                      : origin;
              point =
                  Eigen::Vector3d(at.x(), at.y(),
                                  rig.viewpoint_height_meters +
                                      (horizontal > 1e-12 ? t * direction.z() / horizontal : 0.0));
              normal = hit.normal;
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
                  emissive = world.elements()[hit.element_index].material == "lamp";
                  shade = 0.55 + 0.45 * std::abs(hit.normal.dot(kLight));
              }
            }
            const bool on_body = std::isfinite(body.distance_meters);
            if (!lamps.empty() && (on_body || hit.element_index != kNothing)) {
              // Lit by the scene's lamps instead of the fixed light; the ceiling only by what
              // the floor and walls send back up.
              shade = !on_body && hit.element_index == kCeiling
                          ? options.ambient_light + 0.2
                          : LampLight(lamps, point, normal, options.ambient_light);
            }
            if (emissive && !on_body) shade = 1.0 / options.exposure;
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
