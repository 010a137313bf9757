// The people tracker on the labelled leg_tracker recording (../shared/data/people).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "tests/support/test_support.h"

namespace omnilrf {
namespace {

using ::testing::HasSubstr;

TEST(RealPeople, TrackCommandScoresTheLabelledRecording) {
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
}

}  // namespace
}  // namespace omnilrf
