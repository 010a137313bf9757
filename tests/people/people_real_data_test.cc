// The people tracker on the labelled leg_tracker recording (../shared/data/people).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/test_support.h"

namespace omnilrf {
namespace {

using ::testing::HasSubstr;

TEST(RealPeople, TrackCommandScoresTheLabelledRecording) {
  OMNILRF_REQUIRE_PROGRAM();
  OMNILRF_SKIP_WITHOUT_REAL_DATA("people");
  const auto folder = testing::RealDataDir() / "people" / "general_tracking_moving_1";
  const auto dir = testing::ScratchDir("people_track");
  const auto run = testing::RunOmnilrf("track --scans '" + (folder / "scans.txt.gz").string() +
                                           "' --truth '" + (folder / "people.txt").string() +
                                           "' --json '" + (dir / "mot.json").string() + "'",
                                       dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string json = testing::Slurp(dir / "mot.json");
  for (const char* key : {"\"frames\"", "\"mota\"", "\"motp_m\"", "\"id_switches\"",
                          "\"false_positives\"", "\"misses\""}) {
    EXPECT_THAT(json, HasSubstr(key));
  }
  EXPECT_THAT(run.out, HasSubstr("CLEAR-MOT over scans 133..404 (272 frames, 123 labelled, 153"));
  // The bound, in the annotated field of view (the benchmark paper's trackers: 0.10-0.11).
  const nlohmann::json j = nlohmann::json::parse(json);
  EXPECT_GE(j["mota"].get<double>(), 0.20);
  EXPECT_LT(j["motp_m"].get<double>(), 0.15);
  EXPECT_LT(j["annotated_bearing_deg"][0].get<double>(), -80.0);
  EXPECT_GT(j["annotated_bearing_deg"][1].get<double>(), 20.0);
  EXPECT_LT(j["whole_scan"]["mota"].get<double>(), j["mota"].get<double>());
}

// The recording's original ROS bag gives what its text conversion gives (the check):
// the same frames and MOTA; `inspect` lists its topics and what omnilrf uses.
TEST(RealPeople, TheBagScoresAsItsTextConversion) {
  OMNILRF_REQUIRE_PROGRAM();
  OMNILRF_SKIP_WITHOUT_REAL_DATA("people");
  const auto folder = testing::RealDataDir() / "people" / "general_tracking_moving_1";
  const auto dir = testing::ScratchDir("people_track_bag");
  nlohmann::json score[2];
  const char* inputs[2] = {"general_tracking_moving_1.bag", "scans.txt.gz"};
  for (int k = 0; k < 2; ++k) {
    const auto json = dir / (std::to_string(k) + ".json");
    const auto run = testing::RunOmnilrf("track --scans '" + (folder / inputs[k]).string() +
                                             "' --truth '" + (folder / "people.txt").string() +
                                             "' --json '" + json.string() + "'",
                                         dir);
    if (k == 0 && run.err.find("without ROS bag support") != std::string::npos) {
      GTEST_SKIP() << "built without rosbag_storage";
    }
    ASSERT_EQ(run.exit_code, 0) << run.err;
    score[k] = nlohmann::json::parse(testing::Slurp(json));
  }
  EXPECT_EQ(score[0]["frames"], score[1]["frames"]);
  EXPECT_NEAR(score[0]["mota"].get<double>(), score[1]["mota"].get<double>(), 1e-9);
  const auto inspect =
      testing::RunOmnilrf("inspect --log '" + (folder / inputs[0]).string() + "'", dir);
  ASSERT_EQ(inspect.exit_code, 0) << inspect.err;
  EXPECT_THAT(inspect.out, HasSubstr("/scan  sensor_msgs/LaserScan  873 messages"));
  EXPECT_THAT(inspect.out, HasSubstr("uses: odometry /odom (nav_msgs/Odometry)"));
}

}  // namespace
}  // namespace omnilrf
