#include "models/core/pose2.h"

#include <gtest/gtest.h>

#include <vector>

#include "models/core/angles.h"
#include "models/core/rng.h"

namespace omnilrf::core {
namespace {

// Property-test harness for group types (Sophus/manif style): every property is checked on
// many seeded random elements. Reused for any type with operator*, Inverse, Identity, IsApprox.
template <typename Group, typename Sampler>
class GroupProperties {
 public:
  GroupProperties(Sampler sampler, int samples) : sampler_(sampler), samples_(samples) {}

  void CheckIdentity() {
    Rng rng(1);
    for (int i = 0; i < samples_; ++i) {
      const Group a = sampler_(rng);
      EXPECT_TRUE((a * Group::Identity()).IsApprox(a, 1e-12, 1e-12)) << a;
      EXPECT_TRUE((Group::Identity() * a).IsApprox(a, 1e-12, 1e-12)) << a;
    }
  }
  void CheckInverse() {
    Rng rng(2);
    for (int i = 0; i < samples_; ++i) {
      const Group a = sampler_(rng);
      EXPECT_TRUE((a * a.Inverse()).IsApprox(Group::Identity(), 1e-9, 1e-12)) << a;
      EXPECT_TRUE((a.Inverse() * a).IsApprox(Group::Identity(), 1e-9, 1e-12)) << a;
      EXPECT_TRUE(a.Inverse().Inverse().IsApprox(a, 1e-9, 1e-12)) << a;
    }
  }
  void CheckAssociativity() {
    Rng rng(3);
    for (int i = 0; i < samples_; ++i) {
      const Group a = sampler_(rng), b = sampler_(rng), c = sampler_(rng);
      EXPECT_TRUE(((a * b) * c).IsApprox(a * (b * c), 1e-9, 1e-12));
    }
  }
  void CheckInverseOfProduct() {
    Rng rng(4);
    for (int i = 0; i < samples_; ++i) {
      const Group a = sampler_(rng), b = sampler_(rng);
      EXPECT_TRUE((a * b).Inverse().IsApprox(b.Inverse() * a.Inverse(), 1e-9, 1e-12));
    }
  }

 private:
  Sampler sampler_;
  int samples_;
};

Pose2 RandomPose(Rng& rng) {
  return Pose2(rng.Uniform(-50, 50), rng.Uniform(-50, 50), rng.Uniform(-4 * kPi, 4 * kPi));
}

auto MakeHarness() { return GroupProperties<Pose2, decltype(&RandomPose)>(&RandomPose, 500); }

TEST(Pose2Properties, IdentityIsNeutral) { MakeHarness().CheckIdentity(); }
TEST(Pose2Properties, InverseUndoesThePose) { MakeHarness().CheckInverse(); }
TEST(Pose2Properties, CompositionIsAssociative) { MakeHarness().CheckAssociativity(); }
TEST(Pose2Properties, InverseOfProductReversesOrder) { MakeHarness().CheckInverseOfProduct(); }

TEST(Pose2, ComposesTranslationInTheRotatedFrame) {
  const Pose2 a(1.0, 2.0, kPi / 2);
  const Pose2 b(1.0, 0.0, 0.0);
  EXPECT_TRUE((a * b).IsApprox(Pose2(1.0, 3.0, kPi / 2), 1e-12, 1e-12));
}

TEST(Pose2, TransformPointMatchesComposition) {
  Rng rng(5);
  for (int i = 0; i < 200; ++i) {
    const Pose2 a = RandomPose(rng), b = RandomPose(rng);
    const Eigen::Vector2d p(rng.Uniform(-5, 5), rng.Uniform(-5, 5));
    EXPECT_TRUE((a * b).TransformPoint(p).isApprox(a.TransformPoint(b.TransformPoint(p)), 1e-9));
    EXPECT_TRUE(a.Inverse().TransformPoint(a.TransformPoint(p)).isApprox(p, 1e-9));
  }
}

TEST(Pose2, BetweenRecoversTheRelativePose) {
  Rng rng(6);
  for (int i = 0; i < 200; ++i) {
    const Pose2 a = RandomPose(rng), b = RandomPose(rng);
    EXPECT_TRUE((a * Pose2::Between(a, b)).IsApprox(b, 1e-9, 1e-12));
  }
}

TEST(Pose2, KeepsTheAngleNormalised) {
  EXPECT_NEAR(Pose2(0, 0, 3 * kPi).theta(), -kPi, 1e-12);
  EXPECT_NEAR(Pose2(0, 0, -kPi / 2 - 4 * kPi).theta(), -kPi / 2, 1e-12);
}

TEST(Angles, NormalizeAngleWrapsIntoHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(NormalizeAngle(0.5), 0.5);
  EXPECT_DOUBLE_EQ(NormalizeAngle(kPi), -kPi);
  EXPECT_NEAR(NormalizeAngle(2 * kPi + 0.25), 0.25, 1e-12);
  EXPECT_NEAR(NormalizeAngle(-2 * kPi - 0.25), -0.25, 1e-12);
  EXPECT_NEAR(AngleDifference(kPi - 0.1, -kPi + 0.1), -0.2, 1e-12);
  for (double a = -20; a < 20; a += 0.01) {
    const double n = NormalizeAngle(a);
    EXPECT_GE(n, -kPi);
    EXPECT_LT(n, kPi);
    EXPECT_NEAR(std::sin(n), std::sin(a), 1e-9);
    EXPECT_NEAR(std::cos(n), std::cos(a), 1e-9);
  }
}

}  // namespace
}  // namespace omnilrf::core
