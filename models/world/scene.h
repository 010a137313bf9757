// A 2.5D indoor scene for LRF simulation: wall polylines, boxes (furniture, square pillars) and
// circular pillars, each spanning a height interval [bottom, bottom + height] above the floor and
// made of a Material. A beam in the horizontal plane at the sensor height only sees the elements
// that span that height (a floor board 1 cm high is invisible to a laser at 0.9 m).
//
// The scenes rebuild the thesis' measurement sites (§5.2.1 Figs. 5.3, 5.5, 5.7; Figs. 1.1, 5.35)
// and carry the sensor and measurement pose the thesis used there. Scene implements
// sensors::RayTracer by brute force over its elements (fine up to ~1000 elements). Rays that
// graze a wall exactly along its line are not reported (measure zero); rays through an end point
// or a shared corner are. A ray starting inside a pillar or box reports the surface it leaves
// through.
//
// Value type; const methods are thread-safe.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "models/core/pose2.h"
#include "models/sensors/ray_tracer.h"
#include "models/world/material.h"

namespace omnilrf::world {

enum class ElementType { kWall, kBox, kPillar };
// "wall", "box", "pillar" (the scene-file spelling).
std::string_view ToString(ElementType type);
std::optional<ElementType> ElementTypeFromString(std::string_view text);

struct Element {
  ElementType type = ElementType::kWall;
  // Optional label ("window-east", "desk-3") for messages and figures.
  std::string name;
  // Name of a built-in or scene material.
  std::string material = "matte";
  // Lower edge above the floor; a table top or a window sill starts above 0.
  double bottom_meters = 0.0;
  // Vertical extent; the element spans [bottom, bottom + height].
  double height_meters = 2.5;
  // kWall: polyline vertices in the world frame, >= 2 (consecutive points form segments).
  std::vector<Eigen::Vector2d> points_meters;
  // kBox, kPillar: centre in the world frame.
  Eigen::Vector2d center_meters = Eigen::Vector2d::Zero();
  // kBox: full extent along its own x and y axes.
  Eigen::Vector2d size_meters = Eigen::Vector2d::Zero();
  // kBox: rotation of its own x axis from the world x axis, counter-clockwise.
  double theta_degrees = 0.0;
  // kPillar: radius.
  double radius_meters = 0.0;
};

class Scene final : public sensors::RayTracer {
 public:
  // An empty scene with the built-in materials, an LMS-100 at the origin 0.6 m above the floor.
  Scene();

  const std::string& name() const { return name_; }
  void set_name(std::string name) { name_ = std::move(name); }
  const std::string& description() const { return description_; }
  void set_description(std::string text) { description_ = std::move(text); }

  // The LRF the thesis used at this site ("lms100" or "urg04lx"; sensors::LrfSpec::ByName).
  const std::string& sensor() const { return sensor_; }
  // Throws core::InvalidInput for an unknown LRF name.
  void set_sensor(std::string name);
  // The thesis' measurement pose (world frame) and the height of the scan plane.
  const core::Pose2& sensor_pose() const { return sensor_pose_; }
  void set_sensor_pose(const core::Pose2& pose) { sensor_pose_ = pose; }
  double sensor_height_meters() const { return sensor_height_meters_; }
  // Throws core::InvalidInput unless finite and > 0.
  void set_sensor_height_meters(double height_meters);

  // Built-in materials first, then the scene's own, in the order added.
  const std::vector<Material>& materials() const { return materials_; }
  const Material* FindMaterial(std::string_view name) const;
  // Throws core::InvalidInput for a broken material or a name that is already defined.
  void AddMaterial(Material material);

  const std::vector<Element>& elements() const { return elements_; }
  // Throws core::InvalidInput (message "<field>: <problem>") for a broken element.
  void AddElement(Element element);
  // The first broken rule of `element` in this scene (unknown material, negative height,
  // a wall with fewer than 2 points, a non-positive size or radius, non-finite numbers).
  std::optional<FieldIssue> FindElementIssue(const Element& element) const;

  void TraceRay(const Eigen::Vector2d& origin, const Eigen::Vector2d& direction,
                double height_meters, double max_range_meters,
                std::vector<sensors::SurfaceHit>* hits) const override;

  // Where the vertical half-plane above a 2D ray cuts an element's outline, whatever the
  // element's height: the 3D rays of the omnidirectional renderer (models/camera/omni_renderer.h)
  // climb or fall along it and check [bottom, top] at each crossing. Same geometry (and the same
  // end-point and tangent rules) as TraceRay.
  struct Crossing {
    double distance_meters = 0.0;  // along the 2D ray
    int element_index = 0;         // into elements()
    double bottom_meters = 0.0;
    double top_meters = 0.0;
    Eigen::Vector2d normal = Eigen::Vector2d::Zero();  // unit outline normal (either side)
  };
  // Fills *crossings (cleared first), nearest first, for t in [0, max_range_meters].
  void TraceCrossings(const Eigen::Vector2d& origin, const Eigen::Vector2d& direction,
                      double max_range_meters, std::vector<Crossing>* crossings) const;

 private:
  struct Segment {
    Eigen::Vector2d start;
    Eigen::Vector2d edge;    // end - start
    Eigen::Vector2d normal;  // unit
    double bottom_meters;
    double top_meters;
    sensors::SurfaceOptics optics;
    int element_index;
  };
  struct Circle {
    Eigen::Vector2d center;
    double radius_meters;
    double bottom_meters;
    double top_meters;
    sensors::SurfaceOptics optics;
    int element_index;
  };
  // The one ray-outline intersection of TraceRay and TraceCrossings: calls
  // visit(t, normal, surface_id, bottom, top, optics, element_index) for every crossing with
  // t in [0, max_range] of the segments and circles for which spans(bottom, top) holds.
  template <class Spans, class Visit>
  void ForEachCrossing(const Eigen::Vector2d& origin, const Eigen::Vector2d& direction,
                       double max_range_meters, const Spans& spans, const Visit& visit) const;

  std::string name_ = "unnamed";
  std::string description_;
  std::string sensor_ = "lms100";
  core::Pose2 sensor_pose_;
  double sensor_height_meters_ = 0.6;
  std::vector<Material> materials_;
  std::vector<Element> elements_;
  std::vector<Segment> segments_;
  std::vector<Circle> circles_;
};

// A flat wall of `material` perpendicular to the sensor's x axis at `distance_meters`, 20 m wide
// and 3 m high, with the sensor at the origin facing it (thesis Figs. 5.6 / 5.9: range error
// against distance). Throws core::InvalidInput for a non-positive distance or unknown material.
Scene MakeWallScene(double distance_meters, const std::string& material = "matte");

}  // namespace omnilrf::world
