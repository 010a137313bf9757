// LRF specs and the ray-cast LRF simulator: physics (glass, range limits, mixed pixels),
// determinism, and the thesis' Table 5.1 / 5.2 acceptance rates and Eq. 5.2 errors.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "models/core/angles.h"
#include "models/core/error.h"
#include "models/core/rng.h"
#include "models/sensors/lrf_simulator.h"
#include "models/sensors/lrf_spec.h"
#include "models/world/scene.h"
#include "models/world/scene_io.h"

namespace omnilrf::sensors {
namespace {

using ::testing::HasSubstr;
using world::Element;
using world::ElementType;
using world::Scene;

Element Wall(std::vector<Eigen::Vector2d> points, std::string material) {
  Element e;
  e.type = ElementType::kWall;
  e.material = std::move(material);
  e.height_meters = 3.0;
  e.points_meters = std::move(points);
  return e;
}

// A glass pane at x = glass_x, turned by `incidence_degrees` about the z axis, with a matte
// wall 2 m behind it.
Scene GlassInFrontOfWall(double glass_x, double incidence_degrees) {
  Scene scene;
  const double a = core::DegreesToRadians(incidence_degrees);
  const Eigen::Vector2d along(-std::sin(a), std::cos(a));
  const Eigen::Vector2d centre(glass_x, 0.0);
  scene.AddElement(Wall({centre - 3.0 * along, centre + 3.0 * along}, "glass"));
  scene.AddElement(Wall({{glass_x + 2.0, -10.0}, {glass_x + 2.0, 10.0}}, "matte"));
  return scene;
}

double BeamAhead(const LrfSimulator& simulator, const RayTracer& world, core::Rng& rng) {
  return simulator.SimulateBeam(world, {0.0, 0.0}, 0.0, 0.6, rng);
}

TEST(LrfSpec, PresetsMatchTheThesisTable53) {
  const LrfSpec lms = LrfSpec::Lms100();
  EXPECT_EQ(lms.beam_count, 361);
  EXPECT_NEAR(core::RadiansToDegrees(lms.angle_min_radians), -90.0, 1e-12);
  EXPECT_NEAR(core::RadiansToDegrees(lms.angle_max_radians()), 90.0, 1e-9);
  EXPECT_DOUBLE_EQ(lms.range_min_meters, 0.05);
  EXPECT_DOUBLE_EQ(lms.range_max_meters, 20.0);
  EXPECT_DOUBLE_EQ(lms.scan_time_seconds, 0.020);
  const LrfSpec urg = LrfSpec::Urg04lx();
  EXPECT_EQ(urg.beam_count, 682);
  EXPECT_NEAR(core::RadiansToDegrees(urg.angle_increment_radians), 0.352, 1e-3);
  EXPECT_NEAR(core::RadiansToDegrees(urg.angle_max_radians() - urg.angle_min_radians), 239.4, 0.1);
  EXPECT_DOUBLE_EQ(urg.range_max_meters, 4.0);
  EXPECT_DOUBLE_EQ(urg.scan_time_seconds, 0.100);
  EXPECT_NO_THROW(lms.Validate());
  EXPECT_NO_THROW(urg.Validate());
}

TEST(LrfSpec, LooksUpPresetsByNameAndListsTheKnownOnes) {
  EXPECT_EQ(LrfSpec::ByName("urg04lx").beam_count, 682);
  EXPECT_THAT([] { LrfSpec::ByName("kinect"); },
              ::testing::ThrowsMessage<core::InvalidInput>(HasSubstr("lms100, urg04lx")));
}

TEST(LrfSpec, ValidateNamesTheBrokenField) {
  LrfSpec spec = LrfSpec::Lms100();
  spec.range_max_meters = 0.01;
  EXPECT_THAT([&] { spec.Validate(); },
              ::testing::ThrowsMessage<core::InvalidOptions>(HasSubstr("range_max_meters = 0.01")));
  spec = LrfSpec::Urg04lx();
  spec.mixed_pixel_drop_probability = 0.9;
  EXPECT_THROW(spec.Validate(), core::InvalidOptions);
  EXPECT_THROW(LrfSimulator(LrfSpec::Lms100(), {.sub_rays_per_beam = 0}), core::InvalidOptions);
}

TEST(LrfSpec, EmptyScanHasTheSpecGeometryAndNoReturns) {
  const LaserScan scan = MakeEmptyScan(LrfSpec::Lms100(), 1.5);
  EXPECT_EQ(scan.size(), 361u);
  EXPECT_DOUBLE_EQ(scan.time, 1.5);
  EXPECT_EQ(scan.ValidCount(), 0u);
  EXPECT_TRUE(std::isinf(scan.ranges[0]));
}

TEST(SurfaceOptics, GlassReflectsStronglyOnlyNearNormalIncidence) {
  const auto scene = Scene();  // kept alive: the material is a reference into it
  const auto& glass = *scene.FindMaterial("glass");
  EXPECT_GT(glass.optics.EffectiveReflectance(0.0), 1.0);
  EXPECT_LT(glass.optics.EffectiveReflectance(core::DegreesToRadians(60.0)), 0.002);
}

TEST(LrfSimulator, GlassAtNormalIncidenceReturnsTheGlass) {
  const LrfSimulator lms(LrfSpec::Lms100());
  const Scene scene = GlassInFrontOfWall(3.0, 0.0);
  core::Rng rng(1);
  for (int shot = 0; shot < 50; ++shot) EXPECT_NEAR(BeamAhead(lms, scene, rng), 3.0, 0.1);
}

TEST(LrfSimulator, GlassAtSixtyDegreesPassesTheBeamToTheWallBehind) {
  const LrfSimulator lms(LrfSpec::Lms100());
  const Scene scene = GlassInFrontOfWall(3.0, 60.0);
  core::Rng rng(1);
  for (int shot = 0; shot < 50; ++shot) EXPECT_NEAR(BeamAhead(lms, scene, rng), 5.0, 0.15);
}

TEST(LrfSimulator, GlassAtSixtyDegreesWithNothingBehindGivesNoReturn) {
  Scene scene;
  scene.AddElement(Wall({{3.0 - 3.0 * 0.866, -1.5}, {3.0 + 3.0 * 0.866, 1.5}}, "glass"));
  const LrfSimulator lms(LrfSpec::Lms100());
  core::Rng rng(1);
  for (int shot = 0; shot < 50; ++shot) EXPECT_TRUE(std::isinf(BeamAhead(lms, scene, rng)));
}

TEST(LrfSimulator, ReportsNoReturnBeyondRangeMax) {
  core::Rng rng(3);
  const LrfSimulator lms(LrfSpec::Lms100());
  const Scene far = world::MakeWallScene(25.0, "white");
  EXPECT_TRUE(std::isinf(BeamAhead(lms, far, rng)));
  const LrfSimulator urg(LrfSpec::Urg04lx());
  const Scene five = world::MakeWallScene(5.0, "white");
  EXPECT_TRUE(std::isinf(BeamAhead(urg, five, rng)));
  const Scene three = world::MakeWallScene(3.0, "white");
  EXPECT_NEAR(BeamAhead(urg, three, rng), 3.0, 0.1);
  EXPECT_TRUE(std::isinf(BeamAhead(lms, Scene(), rng)));  // empty world
}

TEST(LrfSimulator, DoesNotSeeADarkSurfaceBeyondItsDetectionRange) {
  core::Rng rng(3);
  const LrfSimulator urg(LrfSpec::Urg04lx());
  // 5 % reflectance: URG threshold 0.9 / 5.6² → seen to ≈ 1.3 m.
  EXPECT_TRUE(std::isinf(BeamAhead(urg, world::MakeWallScene(2.5, "dark"), rng)));
  EXPECT_NEAR(BeamAhead(urg, world::MakeWallScene(0.8, "dark"), rng), 0.8, 0.05);
}

TEST(LrfSimulator, GivesEveryValidRangeWithinTheSpecLimits) {
  const LrfSimulator urg(LrfSpec::Urg04lx());
  const Scene scene = world::LoadScene("ncslab");
  core::Rng rng(5);
  const LaserScan scan = urg.Simulate(scene, scene.sensor_pose(), 0.6, 2.0, rng);
  EXPECT_EQ(scan.size(), 682u);
  EXPECT_DOUBLE_EQ(scan.time, 2.0);
  for (double r : scan.ranges) {
    EXPECT_TRUE(std::isinf(r) || (r >= scan.range_min && r <= scan.range_max)) << r;
  }
}

TEST(LrfSimulator, IsDeterministicForASeedAndVariesWithIt) {
  const LrfSimulator lms(LrfSpec::Lms100());
  const Scene scene = world::LoadScene("ming-da-2f");
  core::Rng a(11), b(11), c(12);
  const LaserScan sa = lms.Simulate(scene, scene.sensor_pose(), 0.6, 0.0, a);
  const LaserScan sb = lms.Simulate(scene, scene.sensor_pose(), 0.6, 0.0, b);
  const LaserScan sc = lms.Simulate(scene, scene.sensor_pose(), 0.6, 0.0, c);
  EXPECT_EQ(sa.ranges, sb.ranges);
  EXPECT_NE(sa.ranges, sc.ranges);
}

TEST(LrfSimulator, WithoutNoiseMeasuresTheTrueDistance) {
  const LrfSimulator lms(
      LrfSpec::Lms100(),
      {.sub_rays_per_beam = 1, .add_range_noise = false, .add_signal_fluctuation = false});
  core::Rng rng(1);
  const Scene scene = world::MakeWallScene(4.0);
  const LaserScan scan = lms.Simulate(scene, core::Pose2(), 0.6, 0.0, rng);
  EXPECT_DOUBLE_EQ(scan.ranges[180], 4.0);
  EXPECT_NEAR(scan.ranges[0 + 240], 4.0 / std::cos(core::DegreesToRadians(30.0)), 1e-9);
}

// An edge: a matte box corner in front of a matte wall 0.8 m behind it.
Scene EdgeInFrontOfWall() {
  Scene scene;
  Element box;
  box.type = ElementType::kBox;
  box.height_meters = 1.0;
  box.center_meters = {2.0, 0.5};
  box.size_meters = {0.2, 1.0};
  scene.AddElement(box);
  scene.AddElement(Wall({{2.9, -5.0}, {2.9, 5.0}}, "matte"));
  return scene;
}

TEST(LrfSimulator, UrgIsUnstableAtAnEdgeWhileLmsIsStable) {
  const Scene scene = EdgeInFrontOfWall();
  // The beam grazes the box's lower edge at y = 0: half its footprint on the box.
  const double bearing = 0.0;
  core::Rng rng(21);
  const LrfSimulator urg(LrfSpec::Urg04lx());
  const LrfSimulator lms(LrfSpec::Lms100());
  int urg_valid = 0, urg_near = 0, urg_far = 0, lms_near = 0;
  for (int shot = 0; shot < 200; ++shot) {
    const double u = urg.SimulateBeam(scene, {0.0, 0.0}, bearing, 0.6, rng);
    if (std::isfinite(u)) {
      ++urg_valid;
      urg_near += std::abs(u - 1.9) < 0.1;
      urg_far += std::abs(u - 2.9) < 0.1;
    }
    lms_near += std::abs(lms.SimulateBeam(scene, {0.0, 0.0}, bearing, 0.6, rng) - 1.9) < 0.1;
  }
  EXPECT_GT(urg_valid, 50);
  EXPECT_LT(urg_valid, 190);  // some shots dropped
  EXPECT_GT(urg_near, 10);
  EXPECT_GT(urg_far, 10);
  EXPECT_EQ(lms_near, 200);  // the first strong echo, every time
}

// --- The thesis' Table 5.1 / 5.2 acceptance rates, from the model. ---

struct Shares {
  double never_percent;
  double sometimes_percent;
  double always_percent;
};

Shares AcceptanceShares(const std::string& scene_name, const std::string& sensor,
                        std::uint64_t seed) {
  const Scene scene = world::LoadScene(scene_name);
  const LrfSimulator simulator(LrfSpec::ByName(sensor));
  core::Rng rng(seed);
  std::vector<int> returns(static_cast<size_t>(simulator.spec().beam_count), 0);
  for (int scan_index = 0; scan_index < 100; ++scan_index) {
    const LaserScan scan =
        simulator.Simulate(scene, scene.sensor_pose(), scene.sensor_height_meters(), 0.0, rng);
    for (size_t i = 0; i < scan.size(); ++i) returns[i] += scan.IsValid(i) ? 1 : 0;
  }
  const double n = static_cast<double>(returns.size());
  const auto count = [&](auto predicate) {
    return 100.0 * static_cast<double>(std::count_if(returns.begin(), returns.end(), predicate)) /
           n;
  };
  return {count([](int r) { return r == 0; }), count([](int r) { return r > 0 && r < 100; }),
          count([](int r) { return r == 100; })};
}

TEST(ThesisTable51, LmsInMingDa2fReturnsAlmostAllBeamsAlwaysLosingSomeToGlass) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const Shares s = AcceptanceShares("ming-da-2f", "lms100", seed);
    EXPECT_GE(s.always_percent, 90.0);  // thesis 95.6 %
    EXPECT_LE(s.always_percent, 99.0);
    EXPECT_NEAR(s.always_percent, 95.6, 2.0);
    EXPECT_GT(s.never_percent, 1.0);      // thesis 3.3 %: glass at oblique incidence, > 20 m
    EXPECT_GT(s.sometimes_percent, 0.0);  // thesis 1.1 %: edges of the glass' specular lobe
  }
}

TEST(ThesisTable52, UrgInNcslabReturnsAboutHalfTheBeamsAlways) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const Shares s = AcceptanceShares("ncslab", "urg04lx", seed);
    EXPECT_GE(s.always_percent, 40.0);  // thesis 54.8 %
    EXPECT_LE(s.always_percent, 70.0);
    EXPECT_NEAR(s.never_percent, 37.1, 8.0);  // beyond 4 m, dark furniture
    EXPECT_GT(s.sometimes_percent, 3.0);      // thesis 8.1 %: corners, edges, the 4 m limit
    EXPECT_LT(s.sometimes_percent, 15.0);
  }
}

TEST(ThesisSection521, LmsInNcslabReturnsEveryBeamAlways) {
  const Shares s = AcceptanceShares("ncslab", "lms100", 1);
  EXPECT_GE(s.always_percent, 99.0);  // thesis: 100 %
}

// --- Thesis Eq. 5.2 error (mean absolute deviation / mean · 100 %) of a flat wall. ---

double Mean(const std::vector<double>& data) {
  return std::accumulate(data.begin(), data.end(), 0.0) / static_cast<double>(data.size());
}

double Equation52ErrorPercent(const std::vector<double>& data) {
  const double mean = Mean(data);
  double deviation = 0.0;
  for (double d : data) deviation += std::abs(d - mean);
  return deviation / static_cast<double>(data.size()) * 100.0 / mean;
}

std::vector<double> WallErrorsPercent(const LrfSpec& spec) {
  const LrfSimulator simulator(spec);
  std::vector<double> errors;
  // 0.5–5 m in 0.5 m steps, within the sensor's range.
  for (double distance = 0.5; distance <= std::min(5.0, spec.range_max_meters - 0.25) + 1e-9;
       distance += 0.5) {
    const Scene wall = world::MakeWallScene(distance);
    core::Rng rng(core::DeriveSeed(1, "wall", static_cast<std::uint64_t>(distance * 10)));
    std::vector<double> ranges;
    for (int shot = 0; shot < 100; ++shot) {
      const double r = simulator.SimulateBeam(wall, {0.0, 0.0}, 0.0, 0.6, rng);
      if (std::isfinite(r)) ranges.push_back(r);
    }
    if (ranges.size() >= 2) errors.push_back(Equation52ErrorPercent(ranges));
  }
  return errors;
}

TEST(ThesisSection521, LmsFlatWallErrorAveragesNearPointEightPercent) {
  const auto errors = WallErrorsPercent(LrfSpec::Lms100());
  ASSERT_EQ(errors.size(), 10u);
  const double mean = Mean(errors);
  EXPECT_NEAR(mean, 0.81, 0.2);
  EXPECT_LT(*std::max_element(errors.begin(), errors.end()), 3.0);  // thesis max 2.33 %
}

TEST(ThesisSection521, UrgFlatWallErrorIsSmallerButCornersMakeItLarge) {
  const auto errors = WallErrorsPercent(LrfSpec::Urg04lx());
  ASSERT_EQ(errors.size(), 7u);  // 0.5–3.5 m
  const double mean = Mean(errors);
  EXPECT_NEAR(mean, 0.56, 0.2);
  // Over the lab scan, mixed pixels at edges give errors of tens of percent (thesis: 40 %).
  const Scene lab = world::LoadScene("ncslab");
  const LrfSimulator urg(LrfSpec::Urg04lx());
  core::Rng rng(9);
  std::vector<std::vector<double>> beams(682);
  for (int scan_index = 0; scan_index < 100; ++scan_index) {
    const LaserScan scan = urg.Simulate(lab, lab.sensor_pose(), 0.6, 0.0, rng);
    for (size_t i = 0; i < scan.size(); ++i) {
      if (scan.IsValid(i)) beams[i].push_back(scan.ranges[i]);
    }
  }
  double worst = 0.0;
  for (const auto& data : beams) {
    if (data.size() >= 10) worst = std::max(worst, Equation52ErrorPercent(data));
  }
  EXPECT_GT(worst, 10.0);
}

}  // namespace
}  // namespace omnilrf::sensors
