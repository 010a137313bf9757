#include "models/world/scene.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "models/core/angles.h"
#include "models/core/error.h"
#include "models/sensors/lrf_spec.h"

namespace omnilrf::world {
namespace {

// Relative tolerance for a ray passing exactly through a segment's end point.
constexpr double kEndpointTolerance = 1e-12;

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

double IncidenceFromCosine(double cosine) { return std::acos(std::min(1.0, std::abs(cosine))); }

bool Finite(const Eigen::Vector2d& p) { return std::isfinite(p.x()) && std::isfinite(p.y()); }

std::string Describe(double value, const char* rule) {
  std::ostringstream out;
  out << value << "; " << rule;
  return out.str();
}

}  // namespace

std::string_view ToString(ElementType type) {
  switch (type) {
    case ElementType::kWall:
      return "wall";
    case ElementType::kBox:
      return "box";
    case ElementType::kPillar:
      return "pillar";
  }
  return "unknown";
}

std::optional<ElementType> ElementTypeFromString(std::string_view text) {
  for (ElementType type : {ElementType::kWall, ElementType::kBox, ElementType::kPillar}) {
    if (ToString(type) == text) return type;
  }
  return std::nullopt;
}

Scene::Scene() : materials_(BuiltinMaterials()) {}

void Scene::set_sensor(std::string name) {
  sensors::LrfSpec::ByName(name);  // throws InvalidInput listing the known names
  sensor_ = std::move(name);
}

void Scene::set_sensor_height_meters(double height_meters) {
  if (!std::isfinite(height_meters) || height_meters <= 0.0) {
    throw core::InvalidInput("sensor_height_meters = " + Describe(height_meters, "must be > 0"));
  }
  sensor_height_meters_ = height_meters;
}

const Material* Scene::FindMaterial(std::string_view name) const {
  for (const Material& m : materials_) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

void Scene::AddMaterial(Material material) {
  if (auto issue = FindMaterialIssue(material)) {
    throw core::InvalidInput("material '" + material.name + "': " + issue->field + " = " +
                             issue->problem);
  }
  if (FindMaterial(material.name) != nullptr) {
    throw core::InvalidInput("material '" + material.name + "' is already defined" +
                             (IsBuiltinMaterial(material.name) ? " (built-in)" : ""));
  }
  materials_.push_back(std::move(material));
}

std::optional<FieldIssue> Scene::FindElementIssue(const Element& element) const {
  if (FindMaterial(element.material) == nullptr) {
    std::string known;
    for (const Material& m : materials_) known += (known.empty() ? "" : ", ") + m.name;
    return FieldIssue{"material", "'" + element.material + "' is unknown; known: " + known};
  }
  if (!std::isfinite(element.bottom_meters) || element.bottom_meters < 0.0) {
    return FieldIssue{"bottom_meters", Describe(element.bottom_meters, "must be >= 0")};
  }
  if (!std::isfinite(element.height_meters) || element.height_meters <= 0.0) {
    return FieldIssue{"height_meters", Describe(element.height_meters, "must be > 0")};
  }
  switch (element.type) {
    case ElementType::kWall:
      if (element.points_meters.size() < 2) {
        return FieldIssue{"points_meters", "has " + std::to_string(element.points_meters.size()) +
                                               " points; a wall needs >= 2"};
      }
      for (const Eigen::Vector2d& p : element.points_meters) {
        if (!Finite(p)) return FieldIssue{"points_meters", "contains a non-finite coordinate"};
      }
      break;
    case ElementType::kBox:
      if (!Finite(element.center_meters)) {
        return FieldIssue{"center_meters", "is not finite"};
      }
      if (!(element.size_meters.x() > 0.0 && element.size_meters.y() > 0.0) ||
          !Finite(element.size_meters)) {
        return FieldIssue{"size_meters", "must be two finite numbers > 0"};
      }
      if (!std::isfinite(element.theta_degrees)) {
        return FieldIssue{"theta_degrees", "is not finite"};
      }
      break;
    case ElementType::kPillar:
      if (!Finite(element.center_meters)) {
        return FieldIssue{"center_meters", "is not finite"};
      }
      if (!std::isfinite(element.radius_meters) || element.radius_meters <= 0.0) {
        return FieldIssue{"radius_meters", Describe(element.radius_meters, "must be > 0")};
      }
      break;
  }
  return std::nullopt;
}

void Scene::AddElement(Element element) {
  if (auto issue = FindElementIssue(element)) {
    throw core::InvalidInput(issue->field + ": " + issue->problem);
  }
  const sensors::SurfaceOptics optics = FindMaterial(element.material)->optics;
  const double bottom = element.bottom_meters;
  const double top = element.bottom_meters + element.height_meters;
  const auto add_segment = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const Eigen::Vector2d edge = b - a;
    const double length = edge.norm();
    if (length <= 0.0) return;  // a repeated vertex adds nothing
    segments_.push_back({a, edge, Eigen::Vector2d(-edge.y(), edge.x()) / length, bottom, top,
                         optics, static_cast<int>(elements_.size())});
  };
  switch (element.type) {
    case ElementType::kWall:
      for (size_t i = 0; i + 1 < element.points_meters.size(); ++i) {
        add_segment(element.points_meters[i], element.points_meters[i + 1]);
      }
      break;
    case ElementType::kBox: {
      const double theta = core::DegreesToRadians(element.theta_degrees);
      const Eigen::Vector2d ax =
          0.5 * element.size_meters.x() * Eigen::Vector2d(std::cos(theta), std::sin(theta));
      const Eigen::Vector2d ay =
          0.5 * element.size_meters.y() * Eigen::Vector2d(-std::sin(theta), std::cos(theta));
      const Eigen::Vector2d c = element.center_meters;
      const Eigen::Vector2d corners[4] = {c - ax - ay, c + ax - ay, c + ax + ay, c - ax + ay};
      for (int i = 0; i < 4; ++i) add_segment(corners[i], corners[(i + 1) % 4]);
      break;
    }
    case ElementType::kPillar:
      circles_.push_back({element.center_meters, element.radius_meters, bottom, top, optics,
                          static_cast<int>(elements_.size())});
      break;
  }
  elements_.push_back(std::move(element));
}

template <class Spans, class Visit>
void Scene::ForEachCrossing(const Eigen::Vector2d& origin, const Eigen::Vector2d& direction,
                            double max_range_meters, const Spans& spans, const Visit& visit) const {
  for (const Segment& s : segments_) {
    if (!spans(s.bottom_meters, s.top_meters)) continue;
    const double denominator = Cross(direction, s.edge);
    if (denominator == 0.0) continue;  // parallel, including grazing along the wall
    const Eigen::Vector2d to_start = s.start - origin;
    const double t = Cross(to_start, s.edge) / denominator;
    if (t < 0.0 || t > max_range_meters) continue;
    const double u = Cross(to_start, direction) / denominator;
    if (u < -kEndpointTolerance || u > 1.0 + kEndpointTolerance) continue;
    visit(t, s.normal, static_cast<int>(&s - segments_.data()), s.bottom_meters, s.top_meters,
          s.optics, s.element_index);
  }
  for (const Circle& c : circles_) {
    if (!spans(c.bottom_meters, c.top_meters)) continue;
    const Eigen::Vector2d from_center = origin - c.center;
    const double b = direction.dot(from_center);
    const double q = from_center.squaredNorm() - c.radius_meters * c.radius_meters;
    const double discriminant = b * b - q;
    if (discriminant < 0.0) continue;
    const double root = std::sqrt(discriminant);
    const double near = -b - root;
    const double far = -b + root;
    for (double t : {near, far}) {
      if (t < 0.0 || t > max_range_meters) continue;
      const Eigen::Vector2d normal = (from_center + t * direction) / c.radius_meters;
      visit(t, normal,
            static_cast<int>(segments_.size() + static_cast<size_t>(&c - circles_.data())),
            c.bottom_meters, c.top_meters, c.optics, c.element_index);
      if (root == 0.0) break;  // tangent: one touching point
    }
  }
}

void Scene::TraceRay(const Eigen::Vector2d& origin, const Eigen::Vector2d& direction,
                     double height_meters, double max_range_meters,
                     std::vector<sensors::SurfaceHit>* hits) const {
  hits->clear();
  ForEachCrossing(
      origin, direction, max_range_meters,
      [height_meters](double bottom, double top) {
        return !(height_meters < bottom || height_meters > top);
      },
      [&](double t, const Eigen::Vector2d& normal, int surface_id, double, double,
          const sensors::SurfaceOptics& optics, int) {
        hits->push_back({t, IncidenceFromCosine(direction.dot(normal)), surface_id, optics});
      });
  std::sort(hits->begin(), hits->end(),
            [](const sensors::SurfaceHit& a, const sensors::SurfaceHit& b) {
              return a.distance_meters < b.distance_meters;
            });
}

void Scene::TraceCrossings(const Eigen::Vector2d& origin, const Eigen::Vector2d& direction,
                           double max_range_meters, std::vector<Crossing>* crossings) const {
  crossings->clear();
  ForEachCrossing(
      origin, direction, max_range_meters, [](double, double) { return true; },
      [&](double t, const Eigen::Vector2d& normal, int, double bottom, double top,
          const sensors::SurfaceOptics&, int element_index) {
        crossings->push_back({t, element_index, bottom, top, normal});
      });
  std::sort(crossings->begin(), crossings->end(), [](const Crossing& a, const Crossing& b) {
    return a.distance_meters < b.distance_meters;
  });
}

Scene MakeWallScene(double distance_meters, const std::string& material) {
  if (!std::isfinite(distance_meters) || distance_meters <= 0.0) {
    throw core::InvalidInput("MakeWallScene: distance_meters = " +
                             Describe(distance_meters, "must be > 0"));
  }
  Scene scene;
  std::ostringstream label;
  label << "wall-" << distance_meters << "m";
  scene.set_name(label.str());
  scene.set_description("a flat " + material + " wall perpendicular to the sensor's x axis");
  Element wall;
  wall.type = ElementType::kWall;
  wall.name = "wall";
  wall.material = material;
  wall.height_meters = 3.0;
  wall.points_meters = {{distance_meters, -10.0}, {distance_meters, 10.0}};
  try {
    scene.AddElement(std::move(wall));
  } catch (const core::InvalidInput& e) {
    throw core::InvalidInput(std::string("MakeWallScene: ") + e.what());
  }
  return scene;
}

}  // namespace omnilrf::world
