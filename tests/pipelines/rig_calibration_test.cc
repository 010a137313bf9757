// The calibration chain on renders: the rig file it makes against the truth it rendered, with a
// default and a moved rig; the rig file → confirmation rig conversion and its missing-member
// errors.
#include "experiments/pipelines/rig_calibration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "calibration/rig.h"
#include "models/core/error.h"
#include "models/people/image_confirmation.h"

namespace omnilrf {
namespace {

using pipelines::CalibrateRigOnRenders;
using pipelines::ConfirmationRigFromRig;
using pipelines::RenderedRigTruth;
using pipelines::RigCalibrationOnRenders;

// The done-when bounds of issue 15: centre within 1 px, rotation offset within 0.3°.
constexpr double kCentreBoundPx = 1.0;
constexpr double kOffsetBoundDegrees = 0.3;

void ExpectWithinBounds(const RigCalibrationOnRenders& c) {
  ASSERT_TRUE(c.rig.centre && c.rig.mirror && c.rig.rotation && c.rig.horizon &&
              c.rig.distance_pixel);
  EXPECT_LT(c.CentreErrorPx().norm(), kCentreBoundPx)
      << "centre " << c.rig.centre->centre_px.transpose() << " truth "
      << c.truth.camera.centre_px.transpose();
  EXPECT_LT(std::abs(c.RotationOffsetErrorDegrees()), kOffsetBoundDegrees)
      << "offset " << c.rig.rotation->offset_degrees << " truth " << c.truth.rotation_offset_degrees
      << " from " << c.rig.rotation->pairs << " pairs";
  EXPECT_GE(c.rig.rotation->pairs, 3);
  // The focal length the rig file implies (Eq. 4.11) against the rendered one.
  EXPECT_NEAR(c.Model().Camera().focal_length_px, c.truth.camera.focal_length_px,
              0.01 * c.truth.camera.focal_length_px);
  EXPECT_NEAR(c.rig.mirror->a_mm, c.truth.camera.a_mm, 0.05);
  EXPECT_NEAR(c.rig.mirror->b_mm, c.truth.camera.b_mm, 0.05);
  EXPECT_LT(c.rig.distance_pixel->residual_rms_px, 1.0);
  ::testing::Test::RecordProperty("centre_error_px", std::to_string(c.CentreErrorPx().norm()));
  ::testing::Test::RecordProperty("rotation_offset_error_deg",
                                  std::to_string(c.RotationOffsetErrorDegrees()));
}

// The default rig's chain, run once for the tests that read it.
const RigCalibrationOnRenders& DefaultRun() {
  static const RigCalibrationOnRenders run = CalibrateRigOnRenders(RenderedRigTruth{});
  return run;
}

TEST(CalibrateRigOnRenders, RecoversTheDefaultRigInTheCorridor) {
  ExpectWithinBounds(DefaultRun());
}

TEST(CalibrateRigOnRenders, RecoversAMovedCentreAndANegativeOffset) {
  RenderedRigTruth truth;
  truth.camera.centre_px = {533.4, 390.7};
  truth.rotation_offset_degrees = -7.3;
  ExpectWithinBounds(CalibrateRigOnRenders(truth, {.seed = 7}));
}

TEST(CalibrateRigOnRenders, SameSeedGivesTheSameRigFile) {
  const RigCalibrationOnRenders again = CalibrateRigOnRenders(RenderedRigTruth{});
  EXPECT_EQ(calibration::ToJson(again.rig), calibration::ToJson(DefaultRun().rig));
}

TEST(CalibrateRigOnRenders, RejectsBrokenOptions) {
  EXPECT_THROW(CalibrateRigOnRenders(RenderedRigTruth{}, {.centre_walkers = -1}),
               core::InvalidOptions);
  EXPECT_THROW(CalibrateRigOnRenders(RenderedRigTruth{}, {.rotation_views = {}}),
               core::InvalidOptions);
  EXPECT_THROW(CalibrateRigOnRenders(RenderedRigTruth{}, {.panorama_min_radius_px = 300.0,
                                                          .panorama_max_radius_px = 200.0}),
               core::InvalidOptions);
}

TEST(ConfirmationRigFromRig, TakesTheRigFilesMembersThroughItsJson) {
  const RigCalibrationOnRenders& c = DefaultRun();
  // Through the file format: what `omnilrf run` reads is what the chain wrote.
  const calibration::Rig parsed =
      calibration::ParseRig("rig.json", calibration::ToJson(c.rig).dump(2));
  const people::ConfirmationRig rig =
      ConfirmationRigFromRig(parsed, "rig.json", {.panorama_width_px = 1441});
  EXPECT_EQ(rig.camera.centre_px, c.rig.centre->centre_px);
  EXPECT_EQ(rig.panorama.centre_px, c.rig.centre->centre_px);
  EXPECT_EQ(rig.rotation_offset_degrees, c.rig.rotation->offset_degrees);
  EXPECT_EQ(rig.camera.a_mm, c.rig.mirror->a_mm);
  EXPECT_EQ(rig.panorama.width_px, 1441);
  // The focal length makes the HPVCL radius the measured one (Eq. 4.11).
  EXPECT_NEAR(rig.camera.HorizonRadiusPx(), c.rig.horizon->radius_px, 1e-9);
  EXPECT_NEAR(rig.camera.focal_length_px, c.truth.camera.focal_length_px,
              0.01 * c.truth.camera.focal_length_px);
}

TEST(ConfirmationRigFromRig, NamesTheFileAndTheMissingMember) {
  calibration::Rig rig = DefaultRun().rig;
  rig.rotation.reset();
  try {
    ConfirmationRigFromRig(rig, "rig.json");
    FAIL() << "no error for a rig file without \"rotation\"";
  } catch (const core::DataError& e) {
    EXPECT_EQ(e.file(), "rig.json");
    EXPECT_EQ(std::string(e.what()),
              "rig.json: no \"rotation\" member (run omnilrf calibrate rotation)");
  }
  rig = DefaultRun().rig;
  rig.horizon.reset();
  EXPECT_THROW(ConfirmationRigFromRig(rig, "rig.json"), core::DataError);
  EXPECT_THROW(ConfirmationRigFromRig(calibration::Rig{}, "rig.json"), core::DataError);
}

TEST(ConfirmationRigFromRig, AWrongTypeInTheFileIsReportedWithItsLine) {
  const std::string text = "{\n  \"centre\": \"abc\"\n}\n";
  try {
    ConfirmationRigFromRig(calibration::ParseRig("rig.json", text), "rig.json");
    FAIL() << "no error for \"centre\": \"abc\"";
  } catch (const core::DataError& e) {
    EXPECT_EQ(e.file(), "rig.json");
    EXPECT_EQ(e.line(), 2);
  }
}

}  // namespace
}  // namespace omnilrf
