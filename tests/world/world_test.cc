// Scene geometry (ray casting against brute force and hand values) and the scene file format.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "models/core/angles.h"
#include "models/core/error.h"
#include "models/core/rng.h"
#include "models/world/scene.h"
#include "models/world/scene_io.h"

namespace omnilrf::world {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

Element Wall(std::vector<Eigen::Vector2d> points, std::string material = "matte") {
  Element e;
  e.type = ElementType::kWall;
  e.material = std::move(material);
  e.height_meters = 3.0;
  e.points_meters = std::move(points);
  return e;
}

Element Pillar(Eigen::Vector2d center, double radius) {
  Element e;
  e.type = ElementType::kPillar;
  e.height_meters = 3.0;
  e.center_meters = center;
  e.radius_meters = radius;
  return e;
}

Element Box(Eigen::Vector2d center, Eigen::Vector2d size, double theta_degrees) {
  Element e;
  e.type = ElementType::kBox;
  e.height_meters = 3.0;
  e.center_meters = center;
  e.size_meters = size;
  e.theta_degrees = theta_degrees;
  return e;
}

std::vector<sensors::SurfaceHit> Trace(const Scene& scene, Eigen::Vector2d origin, double angle,
                                       double height = 1.0, double max_range = 100.0) {
  std::vector<sensors::SurfaceHit> hits;
  scene.TraceRay(origin, {std::cos(angle), std::sin(angle)}, height, max_range, &hits);
  return hits;
}

TEST(SceneTraceRay, HitsAWallHeadOnAtItsDistanceWithZeroIncidence) {
  Scene scene;
  scene.AddElement(Wall({{3.0, -1.0}, {3.0, 1.0}}));
  const auto hits = Trace(scene, {0.0, 0.0}, 0.0);
  ASSERT_EQ(hits.size(), 1u);
  EXPECT_DOUBLE_EQ(hits[0].distance_meters, 3.0);
  EXPECT_NEAR(hits[0].incidence_radians, 0.0, 1e-12);
}

TEST(SceneTraceRay, ReportsSixtyDegreeIncidenceOnAnObliqueWall) {
  Scene scene;
  scene.AddElement(Wall({{2.0, -5.0}, {2.0, 5.0}}));
  const auto hits = Trace(scene, {0.0, 0.0}, core::DegreesToRadians(60.0));
  ASSERT_EQ(hits.size(), 1u);
  EXPECT_NEAR(hits[0].distance_meters, 4.0, 1e-12);
  EXPECT_NEAR(hits[0].incidence_radians, core::DegreesToRadians(60.0), 1e-12);
}

TEST(SceneTraceRay, HitsASegmentExactlyAtItsEndPoints) {
  Scene scene;
  scene.AddElement(Wall({{1.0, 0.0}, {1.0, 1.0}}));
  EXPECT_EQ(Trace(scene, {0.0, 0.0}, 0.0).size(), 1u);
  EXPECT_EQ(Trace(scene, {0.0, 0.0}, core::kPi / 4).size(), 1u);
  EXPECT_TRUE(Trace(scene, {0.0, 0.0}, core::kPi / 4 + 1e-6).empty());
  EXPECT_TRUE(Trace(scene, {0.0, 0.0}, -1e-6).empty());
}

TEST(SceneTraceRay, IgnoresSurfacesBehindTheOriginAndBeyondMaxRange) {
  Scene scene;
  scene.AddElement(Wall({{-2.0, -1.0}, {-2.0, 1.0}}));
  scene.AddElement(Wall({{5.0, -1.0}, {5.0, 1.0}}));
  EXPECT_TRUE(Trace(scene, {0.0, 0.0}, 0.0, 1.0, 4.9).empty());
  EXPECT_EQ(Trace(scene, {0.0, 0.0}, 0.0, 1.0, 5.1).size(), 1u);
}

TEST(SceneTraceRay, SeesOnlyElementsSpanningTheBeamHeight) {
  Scene scene;
  Element board = Box({2.0, 0.0}, {0.6, 0.6}, 0.0);
  board.height_meters = 0.01;
  scene.AddElement(board);
  Element window = Wall({{4.0, -1.0}, {4.0, 1.0}});
  window.bottom_meters = 1.0;
  window.height_meters = 1.0;
  scene.AddElement(window);
  EXPECT_TRUE(Trace(scene, {0.0, 0.0}, 0.0, 0.9).empty());
  EXPECT_EQ(Trace(scene, {0.0, 0.0}, 0.0, 0.005).size(), 2u);  // both faces of the board
  EXPECT_EQ(Trace(scene, {0.0, 0.0}, 0.0, 1.5).size(), 1u);
}

TEST(SceneTraceRay, HitsBothSidesOfACircleSortedByDistance) {
  Scene scene;
  scene.AddElement(Pillar({5.0, 0.0}, 1.0));
  const auto hits = Trace(scene, {0.0, 0.0}, 0.0);
  ASSERT_EQ(hits.size(), 2u);
  EXPECT_NEAR(hits[0].distance_meters, 4.0, 1e-12);
  EXPECT_NEAR(hits[1].distance_meters, 6.0, 1e-12);
  EXPECT_NEAR(hits[0].incidence_radians, 0.0, 1e-6);
}

TEST(SceneTraceRay, ReportsTheExitOfACircleForARayStartingInside) {
  Scene scene;
  scene.AddElement(Pillar({0.5, 0.0}, 1.0));
  const auto hits = Trace(scene, {0.0, 0.0}, 0.0);
  ASSERT_EQ(hits.size(), 1u);
  EXPECT_NEAR(hits[0].distance_meters, 1.5, 1e-12);
}

TEST(SceneTraceRay, MissesACircleJustOutsideItsTangent) {
  Scene scene;
  scene.AddElement(Pillar({5.0, 1.0}, 1.0));
  EXPECT_TRUE(Trace(scene, {0.0, 0.0}, -1e-3).empty());
  EXPECT_FALSE(Trace(scene, {0.0, 0.0}, 1e-3).empty());
}

// Oracle: march along the ray in small steps and find where inside/outside changes.
double MarchToRotatedBox(const Eigen::Vector2d& origin, double angle, const Eigen::Vector2d& c,
                         const Eigen::Vector2d& size, double theta) {
  const Eigen::Vector2d d(std::cos(angle), std::sin(angle));
  const auto inside = [&](const Eigen::Vector2d& p) {
    const Eigen::Vector2d q = p - c;
    const double lx = std::cos(theta) * q.x() + std::sin(theta) * q.y();
    const double ly = -std::sin(theta) * q.x() + std::cos(theta) * q.y();
    return std::abs(lx) <= size.x() / 2 && std::abs(ly) <= size.y() / 2;
  };
  for (double t = 0.0; t < 30.0; t += 1e-4) {
    if (inside(origin + t * d)) return t;
  }
  return std::numeric_limits<double>::infinity();
}

TEST(SceneTraceRay, AgreesWithRayMarchingOnRandomRotatedBoxes) {
  core::Rng rng(7);
  for (int trial = 0; trial < 40; ++trial) {
    const Eigen::Vector2d center(rng.Uniform(-5, 5), rng.Uniform(-5, 5));
    const Eigen::Vector2d size(rng.Uniform(0.3, 3), rng.Uniform(0.3, 3));
    const double theta_degrees = rng.Uniform(-180, 180);
    Scene scene;
    scene.AddElement(Box(center, size, theta_degrees));
    const Eigen::Vector2d origin(rng.Uniform(-8, 8), rng.Uniform(-8, 8));
    const double toward = std::atan2(center.y() - origin.y(), center.x() - origin.x());
    const double angle = toward + rng.Uniform(-0.3, 0.3);
    const double expected =
        MarchToRotatedBox(origin, angle, center, size, core::DegreesToRadians(theta_degrees));
    const auto hits = Trace(scene, origin, angle);
    if (!std::isfinite(expected)) {
      EXPECT_TRUE(hits.empty() || expected == 0.0);
      continue;
    }
    ASSERT_FALSE(hits.empty()) << "trial " << trial;
    if (expected > 0.0) {
      EXPECT_NEAR(hits[0].distance_meters, expected, 2e-4) << "trial " << trial;
    }
  }
}

TEST(Scene, RejectsAnElementWithAnUnknownMaterialOrNegativeRadius) {
  Scene scene;
  EXPECT_THROW(scene.AddElement(Wall({{0, 0}, {1, 0}}, "unobtainium")), core::InvalidInput);
  EXPECT_THROW(scene.AddElement(Pillar({0, 0}, -0.2)), core::InvalidInput);
  EXPECT_THROW(scene.AddElement(Wall({{0, 0}})), core::InvalidInput);
}

TEST(Scene, BuiltinMaterialsArePhysicallyConsistent) {
  for (const Material& m : BuiltinMaterials()) {
    EXPECT_FALSE(FindMaterialIssue(m).has_value()) << m.name;
    EXPECT_FALSE(m.description.empty()) << m.name;
  }
}

TEST(MakeWallScene, PutsAWallAtTheGivenDistanceAlongTheSensorAxis) {
  const Scene scene = MakeWallScene(2.5);
  const auto hits = Trace(scene, {0.0, 0.0}, 0.0, 0.6);
  ASSERT_EQ(hits.size(), 1u);
  EXPECT_DOUBLE_EQ(hits[0].distance_meters, 2.5);
  EXPECT_THROW(MakeWallScene(-1.0), core::InvalidInput);
  EXPECT_THROW(MakeWallScene(1.0, "unobtainium"), core::InvalidInput);
}

// --- Scene files. ---

const char* kGoodScene = R"({
  "name": "tiny",
  "description": "a test room",
  "sensor": "urg04lx",
  "sensor_pose": {"x_meters": 1.0, "y_meters": -0.5, "theta_degrees": 90},
  "sensor_height_meters": 0.6,
  "materials": [
    {"name": "tinted-glass", "diffuse_reflectance": 0.01, "specular_reflectance": 0.06,
     "specular_lobe_width_degrees": 2, "transmittance": 0.5, "description": "test"}
  ],
  "elements": [
    {"type": "wall", "name": "w", "material": "matte", "height_meters": 2.5,
     "points_meters": [[-3, -3], [3, -3], [3, 3]]},
    {"type": "box", "material": "wood", "bottom_meters": 0.1, "height_meters": 0.7,
     "center_meters": [1, 1], "size_meters": [0.5, 0.4], "theta_degrees": 30},
    {"type": "pillar", "material": "tinted-glass", "height_meters": 3,
     "center_meters": [-1, 1], "radius_meters": 0.3}
  ]
})";

TEST(SceneIo, ParsesEveryFieldOfAGoodScene) {
  const Scene scene = ParseScene(kGoodScene, "tiny.json");
  EXPECT_EQ(scene.name(), "tiny");
  EXPECT_EQ(scene.sensor(), "urg04lx");
  EXPECT_NEAR(scene.sensor_pose().x(), 1.0, 1e-12);
  EXPECT_NEAR(scene.sensor_pose().theta(), core::kPi / 2, 1e-12);
  EXPECT_DOUBLE_EQ(scene.sensor_height_meters(), 0.6);
  ASSERT_EQ(scene.elements().size(), 3u);
  EXPECT_EQ(scene.elements()[0].points_meters.size(), 3u);
  EXPECT_DOUBLE_EQ(scene.elements()[1].theta_degrees, 30.0);
  EXPECT_DOUBLE_EQ(scene.elements()[2].radius_meters, 0.3);
  ASSERT_NE(scene.FindMaterial("tinted-glass"), nullptr);
  EXPECT_DOUBLE_EQ(scene.FindMaterial("tinted-glass")->optics.transmittance, 0.5);
}

TEST(SceneIo, RoundTripsThroughJson) {
  const Scene scene = ParseScene(kGoodScene, "tiny.json");
  const std::string json = SceneToJson(scene);
  const Scene again = ParseScene(json, "again.json");
  EXPECT_EQ(SceneToJson(again), json);
  EXPECT_EQ(again.elements().size(), scene.elements().size());
  EXPECT_TRUE(again.sensor_pose().IsApprox(scene.sensor_pose()));
}

// Replaces the first occurrence of `from` in the good scene.
std::string GoodSceneWith(const std::string& from, const std::string& to) {
  std::string text = kGoodScene;
  const size_t pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return text.replace(pos, from.size(), to);
}

struct BadScene {
  const char* what;
  std::string text;
  int line;             // expected line
  const char* message;  // expected part of the message
};

void PrintTo(const BadScene& bad, std::ostream* os) { *os << bad.what; }

class SceneIoRejects : public ::testing::TestWithParam<BadScene> {};

TEST_P(SceneIoRejects, WithADataErrorNamingSourceAndLine) {
  const BadScene& bad = GetParam();
  try {
    ParseScene(bad.text, "bad.json");
    FAIL() << bad.what << ": no error";
  } catch (const core::DataError& e) {
    EXPECT_THAT(e.what(), StartsWith("bad.json:" + std::to_string(bad.line) + ": ")) << bad.what;
    EXPECT_THAT(e.what(), HasSubstr(bad.message)) << bad.what;
    EXPECT_EQ(e.line(), bad.line);
  }
}

INSTANTIATE_TEST_SUITE_P(
    BadScenes, SceneIoRejects,
    ::testing::Values(
        BadScene{"unknown key", GoodSceneWith("\"description\": \"a test", "\"colour\": \"a test"),
                 3, "colour: unknown key"},
        BadScene{"unknown element key",
                 GoodSceneWith("\"radius_meters\": 0.3", "\"radius_meters\": 0.3, \"size\": 1"), 17,
                 "elements[2].size: unknown key"},
        BadScene{"negative radius",
                 GoodSceneWith("\"radius_meters\": 0.3", "\"radius_meters\": -0.3"), 17,
                 "elements[2].radius_meters: -0.3; must be > 0"},
        BadScene{"negative sensor height",
                 GoodSceneWith("\"sensor_height_meters\": 0.6", "\"sensor_height_meters\": -1"), 6,
                 "must be > 0"},
        BadScene{"negative height",
                 GoodSceneWith("\"height_meters\": 2.5", "\"height_meters\": -2.5"), 12,
                 "elements[0].height_meters"},
        BadScene{"unknown material",
                 GoodSceneWith("\"material\": \"wood\"", "\"material\": \"jade\""), 14,
                 "'jade' is unknown"},
        BadScene{"wrong type",
                 GoodSceneWith("\"height_meters\": 0.7", "\"height_meters\": \"0.7\""), 14,
                 "expected a number, got a string"},
        BadScene{"missing field", GoodSceneWith("\"sensor\": \"urg04lx\",", ""), 1,
                 "missing required key 'sensor'"},
        BadScene{"unknown sensor", GoodSceneWith("\"urg04lx\"", "\"kinect\""), 4,
                 "lms100, urg04lx"},
        BadScene{"bad point", GoodSceneWith("[3, 3]]", "[3]]"), 13, "expected [x, y]"},
        BadScene{"duplicate key",
                 GoodSceneWith("\"name\": \"w\",", "\"name\": \"w\", \"name\": \"v\","), 12,
                 "duplicated key"},
        BadScene{"bad material", GoodSceneWith("\"transmittance\": 0.5", "\"transmittance\": 1.5"),
                 9, "materials[0].transmittance"},
        BadScene{"redefined built-in material",
                 GoodSceneWith("\"name\": \"tinted-glass\"", "\"name\": \"glass\""), 8,
                 "already defined (built-in)"},
        BadScene{"truncated JSON", std::string(kGoodScene).substr(0, 300), 9, "invalid JSON"},
        BadScene{"syntax error", GoodSceneWith("\"y_meters\": -0.5,", "\"y_meters\": -0.5,,"), 5,
                 "invalid JSON"}));

TEST(SceneIo, ReportsAMissingFileWithItsPath) {
  EXPECT_THAT([] { LoadSceneFile("/nonexistent/room.json"); },
              ::testing::ThrowsMessage<core::DataError>(StartsWith("/nonexistent/room.json: ")));
}

TEST(SceneIo, LoadsEveryBuiltinSceneWithItsThesisSensor) {
  const auto names = BuiltinSceneNames();
  EXPECT_THAT(names,
              ::testing::IsSupersetOf({"corridor-4f", "corridor-5f", "ming-da-2f", "ncslab"}));
  for (const std::string& name : names) {
    const Scene scene = LoadScene(name);
    EXPECT_EQ(scene.name(), name);
    EXPECT_GE(scene.elements().size(), 10u) << name;
    EXPECT_LE(scene.elements().size(), 200u) << name;
    EXPECT_FALSE(scene.description().empty()) << name;
    // The embedded text is the repository file, and writes back to an equivalent scene.
    EXPECT_EQ(SceneToJson(ParseScene(SceneToJson(scene), "x")), SceneToJson(scene)) << name;
  }
  EXPECT_EQ(LoadScene("ncslab").sensor(), "urg04lx");
  EXPECT_EQ(LoadScene("ming-da-2f").sensor(), "lms100");
  EXPECT_DOUBLE_EQ(LoadScene("corridor-4f").sensor_height_meters(), 0.9);
}

TEST(SceneIo, LoadsARepositorySceneFileByPath) {
  const Scene scene = LoadScene(std::string(OMNILRF_SOURCE_DIR) + "/data/scenes/ncslab.json");
  EXPECT_EQ(SceneToJson(scene), SceneToJson(LoadScene("ncslab")));
}

TEST(SceneIo, RejectsAnUnknownSceneNameListingTheBuiltinOnes) {
  EXPECT_THAT([] { LoadScene("atlantis"); },
              ::testing::ThrowsMessage<core::InvalidInput>(HasSubstr("ming-da-2f")));
}

}  // namespace
}  // namespace omnilrf::world
