// The typed rig file (calibration/rig.h): every member round-trips, and a wrong type, a missing
// key or an unknown key is a core::DataError naming the file and the line.
#include "calibration/rig.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "models/core/error.h"

namespace omnilrf::calibration {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

// The message of the DataError ParseRig throws for `text`, or "" when it parses.
std::string RigError(const std::string& text) {
  try {
    ParseRig("rig.json", text);
  } catch (const core::DataError& e) {
    return e.what();
  }
  return "";
}

Rig FullRig() {
  Rig rig;
  RigCentreImage a{.image = "a.jpg",
                   .centre_px = {516.5, 384.25},
                   .centre_stddev_px = {0.1, 0.2},
                   .radius_px = 375.0,
                   .radius_stddev_px = 0.05,
                   .residual_rms_px = 0.4,
                   .points = 700,
                   .rays_with_rim = 355};
  RigCentreImage b = a;
  b.image = "b.jpg";
  b.centre_px = {517.5, 383.75};
  b.rays_with_rim.reset();
  b.iterations = {{512.0, 384.0}, {517.0, 383.0}, {517.5, 383.75}};
  rig.centre = RigCentre::Combine("rim", {a, b});
  rig.mirror = RigMirror{.a_mm = 8.1,
                         .b_mm = 7.9,
                         .c_mm = 11.3,
                         .conic = {-0.69, 0.02, 0.72, 2.0, -2.36, 0.07},
                         .centre_px = {480.0, 470.0},
                         .residual_rms_px = 0.1,
                         .edge_points = 900,
                         .px_per_mm = 25.0,
                         .image = "side.png"};
  RigIntrinsics intrinsics;
  intrinsics.result.image_size = {640, 480};
  intrinsics.result.fx_px = 1590.0;
  intrinsics.result.fy_px = 1589.0;
  intrinsics.result.cx_px = 331.0;
  intrinsics.result.cy_px = 160.0;
  intrinsics.result.fx_stddev_px = 3.0;
  intrinsics.result.distortion = {0.1, -0.2, 0.001, 0.002, 0.0};
  intrinsics.result.rms_px = 0.12;
  intrinsics.result.per_view_rms_px = {0.1, 0.14};
  intrinsics.result.views = 2;
  intrinsics.board = {.columns = 7, .rows = 5, .square_size_mm = 30.0};
  rig.intrinsics = intrinsics;
  UnifiedModelResult unified;
  unified.image_size = {1024, 768};
  unified.fx_px = 400.0;
  unified.xi = 0.9;
  unified.used_views = {"v1", "v3"};
  unified.given_views = 3;
  rig.unified = unified;
  rig.distance_pixel = RigDistancePixel{.degree = 1,
                                        .coefficients = {160.0, 22.5},
                                        .coefficient_stddev = {1.0, 0.2},
                                        .residual_rms_px = 2.35,
                                        .max_abs_residual_px = 4.0,
                                        .pairs = 20};
  rig.rotation = RigRotation{.offset_degrees = 4.5,
                             .standard_error_degrees = 0.9,
                             .stddev_degrees = 1.8,
                             .arithmetic_mean_degrees = 4.5,
                             .differences_degrees = {1.5, 4.5, 6.5, 5.5},
                             .pairs = 4};
  rig.horizon = RigHorizon{.image = "band.png",
                           .centre_px = {530.0, 394.0},
                           .radius_px = 308.2,
                           .mean_abs_difference_px = 0.1,
                           .max_abs_difference_px = 0.4,
                           .error_percent = 0.03,
                           .azimuths = 720,
                           .measured = 719};
  rig.other["notes"] = "kept as is";
  return rig;
}

TEST(Rig, EveryMemberRoundTripsThroughItsJson) {
  const nlohmann::json json = ToJson(FullRig());
  const Rig back = ParseRig("rig.json", json.dump(2));
  EXPECT_EQ(ToJson(back), json);
  ASSERT_TRUE(back.centre && back.horizon && back.intrinsics && back.unified);
  EXPECT_EQ(back.centre->images.size(), 2u);
  EXPECT_EQ(back.centre->centre_px, Eigen::Vector2d(517.0, 384.0));
  EXPECT_NEAR(back.centre->spread_px.x(), 0.5, 1e-12);
  EXPECT_EQ(back.centre->images[1].iterations.size(), 3u);
  EXPECT_FALSE(back.centre->images[1].rays_with_rim);
  EXPECT_EQ(back.intrinsics->board.columns, 7);
  EXPECT_EQ(back.intrinsics->result.image_size, cv::Size(640, 480));
  EXPECT_EQ(back.unified->used_views, (std::vector<std::string>{"v1", "v3"}));
  EXPECT_EQ(back.other["notes"], "kept as is");
}

TEST(Rig, OneImageCentreKeepsTheFlatFormat) {
  Rig rig = FullRig();
  rig.centre = RigCentre::Combine("rim", {rig.centre->images.front()});
  const nlohmann::json json = ToJson(*rig.centre);
  EXPECT_EQ(json["centre"], nlohmann::json({516.5, 384.25}));
  EXPECT_EQ(json["image"], "a.jpg");
  EXPECT_EQ(json["rays_with_rim"], 355);
  EXPECT_FALSE(json.contains("images"));
  EXPECT_FALSE(json.contains("iterations"));
  const Rig back = ParseRig("rig.json", ToJson(rig).dump(2));
  EXPECT_EQ(back.centre->centre_px, Eigen::Vector2d(516.5, 384.25));
  EXPECT_EQ(back.centre->spread_px, Eigen::Vector2d::Zero());
}

TEST(Rig, EmptyObjectIsAnEmptyRig) {
  const Rig rig = ParseRig("rig.json", "{}");
  EXPECT_FALSE(rig.centre || rig.mirror || rig.intrinsics || rig.rotation || rig.horizon);
  EXPECT_EQ(ToJson(rig), nlohmann::json::object());
}

TEST(Rig, WrongTypesNameTheFileTheLineAndTheKey) {
  EXPECT_THAT(RigError("{\n  \"centre\": \"abc\"\n}"),
              StartsWith("rig.json:2: \"centre\" = \"abc\"; expected an object"));
  EXPECT_THAT(RigError("{\n  \"centre\": {\n    \"centre\": \"x\"\n  }\n}"),
              StartsWith("rig.json:3: \"centre.centre\" = \"x\"; expected [x, y]"));
  EXPECT_THAT(RigError("{\"centre\": {\"centre\": [1,\n \"u\"]}}"),
              StartsWith("rig.json:2: \"centre.centre[1]\" = \"u\"; expected a number"));
  std::string text = ToJson(FullRig()).dump(2);
  text.replace(text.find("\"views\": 2"), 10, "\"views\": 2.5");
  const std::string error = RigError(text);
  EXPECT_THAT(error, HasSubstr("\"intrinsics.views\" = 2.5; expected an integer"));
  const int line = std::stoi(error.substr(error.find(':') + 1));
  EXPECT_EQ(line, 1 + std::count(text.begin(), text.begin() + text.find("\"views\": 2.5"), '\n'));
}

TEST(Rig, KeysWithPointerCharactersAreNamedAsTyped) {
  nlohmann::json json = ToJson(FullRig());
  json["mirror"]["a/b~c"] = 1;
  EXPECT_THAT(RigError(json.dump(2)), HasSubstr("unknown key \"a/b~c\" in \"mirror\""));
  EXPECT_THAT(RigError("{\"centre\": {\"centre\": [1, 2, 3]}}"),
              HasSubstr("\"centre.centre\" = [1,2,3]; expected [x, y] (2 numbers)"));
}

TEST(Rig, MissingAndUnknownKeysAreRefused) {
  EXPECT_THAT(RigError("{\n\"rotation\": {\"offset_degrees\": 4.5}}"),
              StartsWith("rig.json:2: \"rotation\" lacks the key"));
  nlohmann::json json = ToJson(FullRig());
  json["mirror"]["a_nm"] = 8.1;
  EXPECT_THAT(RigError(json.dump(2)), HasSubstr("unknown key \"a_nm\" in \"mirror\""));
}

TEST(Rig, JsonSyntaxErrorsNameTheirLine) {
  EXPECT_THAT(RigError("{\n  \"a\": 1,\n  \"b\": ]\n}"),
              StartsWith("rig.json:3: rig file is not valid JSON"));
  EXPECT_EQ(RigError("[1, 2]"), "rig.json: rig file must hold a JSON object");
}

}  // namespace
}  // namespace omnilrf::calibration
