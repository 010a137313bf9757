#include "models/core/rng.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace omnilrf::core {
namespace {

TEST(Rng, SameSeedGivesSameSequence) {
  Rng a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const double x = a.Normal();
    EXPECT_EQ(x, b.Normal());
    differs |= x != c.Normal();
  }
  EXPECT_TRUE(differs);
}

TEST(Rng, UniformAndNormalHaveTheRightMoments) {
  Rng rng(7);
  const int n = 200000;
  double sum_u = 0, sum_n = 0, sum_n2 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum_u += u;
    const double z = rng.Normal();
    sum_n += z;
    sum_n2 += z * z;
  }
  EXPECT_NEAR(sum_u / n, 0.5, 0.005);
  EXPECT_NEAR(sum_n / n, 0.0, 0.01);
  EXPECT_NEAR(sum_n2 / n, 1.0, 0.01);
}

TEST(Rng, UniformIndexStaysInRange) {
  Rng rng(8);
  std::vector<int> counts(7, 0);
  for (int i = 0; i < 70000; ++i) ++counts[rng.UniformIndex(7)];
  for (int c : counts) EXPECT_NEAR(c, 10000, 500);
}

TEST(DeriveSeed, DependsOnBaseKeyAndIndexOnly) {
  EXPECT_EQ(DeriveSeed(1, "table-5.1", 3), DeriveSeed(1, "table-5.1", 3));
  EXPECT_NE(DeriveSeed(1, "table-5.1", 3), DeriveSeed(1, "table-5.1", 4));
  EXPECT_NE(DeriveSeed(1, "table-5.1", 3), DeriveSeed(2, "table-5.1", 3));
  EXPECT_NE(DeriveSeed(1, "table-5.1", 3), DeriveSeed(1, "table-5.2", 3));
}

// Pins the generator: a change here would silently change every published number.
TEST(Rng, StreamIsStableAcrossBuilds) {
  EXPECT_EQ(DeriveSeed(1, "pin", 0), 15760622463399065765ULL);
  Rng rng(DeriveSeed(1, "pin", 0));
  EXPECT_EQ(rng.NextU64(), 15979603040209427131ULL);
  EXPECT_DOUBLE_EQ(rng.Normal(), 0.11561586974057762);
}

}  // namespace
}  // namespace omnilrf::core
