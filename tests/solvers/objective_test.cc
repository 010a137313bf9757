#include "solvers/objective.h"

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <limits>

#include <cmath>

#include "models/core/error.h"
#include "models/core/rng.h"
#include "models/sensors/synthetic_scans.h"
#include "solvers/batch_kernels.h"

namespace omnilrf::solvers {
namespace {

using sensors::synthetic::LRoom;
using sensors::synthetic::MakePair;

double DistanceToSegment(const Eigen::Vector2d& q, const Eigen::Vector2d& a,
                         const Eigen::Vector2d& b) {
  const Eigen::Vector2d e = b - a;
  const double t = e.squaredNorm() > 0 ? std::clamp((q - a).dot(e) / e.squaredNorm(), 0.0, 1.0) : 0;
  return (q - a - t * e).norm();
}

TEST(DistanceField, BilinearIsExactOnAnAffineField) {
  const int w = 20, h = 15;
  const double res = 0.05;
  const Eigen::Vector2d origin(-0.3, 0.2);
  std::vector<float> values(static_cast<size_t>(w * h));
  auto affine = [&](double x, double y) {
    return 0.2 + 0.3 * (x - origin.x()) + 0.1 * (y - origin.y());
  };
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      values[static_cast<size_t>(j * w + i)] =
          static_cast<float>(affine(origin.x() + i * res, origin.y() + j * res));
    }
  }
  const DistanceField field = DistanceField::FromValues(w, h, res, origin, 10.0, values);
  core::Rng rng(3);
  for (int k = 0; k < 200; ++k) {
    const double x = origin.x() + rng.Uniform(0, (w - 1) * res * 0.999);
    const double y = origin.y() + rng.Uniform(0, (h - 1) * res * 0.999);
    double dx, dy;
    EXPECT_NEAR(field.Interpolate(x, y, Interpolation::kBilinear, &dx, &dy), affine(x, y), 1e-6);
    EXPECT_NEAR(dx, 0.3, 1e-4);
    EXPECT_NEAR(dy, 0.1, 1e-4);
    EXPECT_NEAR(field.InterpolateBilinear(x, y), affine(x, y), 1e-6);
  }
  // Outside the grid: the truncation.
  EXPECT_EQ(field.Interpolate(origin.x() - 1.0, 0.5, Interpolation::kBilinear), 10.0);
}

TEST(DistanceField, NodesHoldTheTruncatedDistanceToTheJoinedReference) {
  const std::vector<Eigen::Vector2d> points = {{1.0, 0.0}, {1.0, 0.1}, {1.0, 0.2}, {3.0, 0.2}};
  const ObjectiveOptions options{
      .resolution_meters = 0.05, .truncation_meters = 0.3, .max_segment_gap_meters = 0.4};
  const DistanceField field(points, options);
  for (int j = 0; j < field.height(); ++j) {
    for (int i = 0; i < field.width(); ++i) {
      const Eigen::Vector2d q = field.origin() + Eigen::Vector2d(i, j) * field.resolution_meters();
      // Segments 0–1 and 1–2 are joined; point 3 is 2 m away, alone.
      const double truth =
          std::min({DistanceToSegment(q, points[0], points[1]),
                    DistanceToSegment(q, points[1], points[2]), (q - points[3]).norm(), 0.3});
      ASSERT_NEAR(field.At(i, j), truth, 1e-5) << i << "," << j;
    }
  }
}

// The field's rasterisation, AVX2 (where the CPU has it) against the portable version: the same
// bits on every node of random capsules, rows and node ranges, segments and points.
TEST(DistanceField, EveryRasterisationKernelWritesTheSameBits) {
  if (!internal::CpuHas(BatchKernel::kAvx2)) GTEST_SKIP() << "this CPU has no AVX2";
  core::Rng rng(7);
  constexpr int kTiles = 5, kSize = DistanceField::kTileSize;
  for (int trial = 0; trial < 2000; ++trial) {
    const bool point = trial % 5 == 0;
    const float ex = point ? 0.0f : static_cast<float>(rng.Uniform(-1.0, 1.0));
    const float ey = point ? 0.0f : static_cast<float>(rng.Uniform(-1.0, 1.0));
    const float e2 = ex * ex + ey * ey;
    const internal::CapsuleRow capsule{.ax = static_cast<float>(rng.Uniform(0.0, 2.0)),
                                       .ex = ex,
                                       .ey = ey,
                                       .inv_e2 = e2 > 0.0f ? 1.0f / e2 : 0.0f,
                                       .res = 0.05f,
                                       .qy = static_cast<float>(rng.Uniform(-0.3, 0.3))};
    const int first = kSize * static_cast<int>(rng.Uniform(0.0, 20.0));
    const int i0 = first + static_cast<int>(rng.Uniform(0.0, kSize));
    const int i1 = std::min(first + kTiles * kSize - 1,
                            i0 + static_cast<int>(rng.Uniform(0.0, kTiles * kSize)));
    const int count = (i1 - first) / kSize + 1;
    std::vector<float> portable(kTiles * kSize), avx2;
    for (float& node : portable) node = static_cast<float>(rng.Uniform(0.0, 0.03));
    avx2 = portable;
    std::vector<size_t> offsets(kTiles);
    for (int t = 0; t < kTiles; ++t)
      offsets[static_cast<size_t>(t)] = static_cast<size_t>(t * kSize);
    internal::CapsuleRowPortable(portable.data(), offsets.data(), count, first, i0, i1, capsule);
    internal::CapsuleRowAvx2(avx2.data(), offsets.data(), count, first, i0, i1, capsule);
    for (size_t k = 0; k < portable.size(); ++k) {
      ASSERT_EQ(std::bit_cast<std::uint32_t>(portable[k]), std::bit_cast<std::uint32_t>(avx2[k]))
          << "trial " << trial << " node " << k;
    }
  }
}

TEST(DistanceField, RejectsReferencesWithoutFinitePoints) {
  const std::vector<Eigen::Vector2d> none = {{NAN, 0.0}};
  EXPECT_THROW(DistanceField(none, {}), core::InvalidInput);
}

TEST(ObjectiveOptions, ValidateNamesFieldValueAndRule) {
  try {
    ObjectiveOptions{.resolution_meters = 0.0}.Validate();
    FAIL();
  } catch (const core::InvalidOptions& e) {
    EXPECT_STREQ(e.what(), "objective: resolution_m = 0 m; must be > 0");
  }
}

class ObjectiveOnRoom : public ::testing::Test {
 protected:
  sensors::synthetic::ScanPair pair_ =
      MakePair(LRoom(), core::Pose2(0.5, 0.3, 0.2), core::Pose2(0.3, -0.2, 0.1));
};

TEST_F(ObjectiveOnRoom, IsSmallAtTheTruthAndLargerAway) {
  const Objective objective(pair_.reference, pair_.source);
  const double at_truth = objective.Evaluate(pair_.truth);
  // Not zero: points seen from one pose only (occlusions) cost up to τ².
  EXPECT_LT(at_truth, 3e-3);
  EXPECT_GT(objective.Evaluate(core::Pose2(0.5, -0.2, 0.1)), 10 * at_truth);
  // Off the field every point costs τ² (single precision in the kernel).
  EXPECT_NEAR(objective.Evaluate(core::Pose2(50, 50, 0)), objective.max_cost(), 1e-7);
}

TEST_F(ObjectiveOnRoom, CountsEveryEvaluationInTheSharedCounter) {
  EvaluationCounter counter;
  const Objective objective(pair_.reference, pair_.source, {}, &counter);
  objective.Evaluate(pair_.truth);
  Eigen::Vector3d g;
  objective.EvaluateWithGradient(pair_.truth, &g);
  std::vector<double> x(5, 0.1), y(5, 0.0), t(5, 0.0), c(5);
  objective.EvaluateBatch(x, y, t, c);
  std::vector<double> lattice(9);
  objective.EvaluateLattice(pair_.truth, 1, lattice);
  Eigen::VectorXd r;
  objective.Residuals(pair_.truth, &r);
  EXPECT_EQ(counter.pose_evaluations, 1 + 1 + 5 + 9 + 1);
  EXPECT_EQ(objective.evaluations(), counter.pose_evaluations);
  EXPECT_EQ(counter.point_evaluations,
            counter.pose_evaluations * static_cast<std::int64_t>(objective.source_size()));
}

TEST_F(ObjectiveOnRoom, BatchAgreesWithSingleEvaluations) {
  for (Interpolation interpolation : {Interpolation::kBilinear, Interpolation::kNearest}) {
    const Objective objective(pair_.reference, pair_.source,
                              ObjectiveOptions{.interpolation = interpolation});
    core::Rng rng(5);
    // Spread poses, then a converged swarm (±1 mm, some poses repeated): in the kernels'
    // tiles neighbouring poses then share most cells, which must not change any cost.
    std::vector<double> x, y, t, costs(128);
    for (int k = 0; k < 128; ++k) {
      const double spread = k < 64 ? 0.5 : (k % 5 == 0 ? 0.0 : 1e-3);
      x.push_back(pair_.truth.x() + rng.Uniform(-spread, spread));
      y.push_back(pair_.truth.y() + rng.Uniform(-spread, spread));
      t.push_back(pair_.truth.theta() + rng.Uniform(-spread, spread));
    }
    objective.EvaluateBatch(x, y, t, costs);
    for (int k = 0; k < 128; ++k) {
      const double single = objective.Evaluate(core::Pose2(x[k], y[k], t[k]));
      EXPECT_EQ(costs[static_cast<size_t>(k)], single) << ToString(interpolation) << " pose " << k;
    }
  }
}

// Poses around the truth, some off the field entirely or partly, some at headings beyond 1e5.
void RandomPoses(const core::Pose2& center, int count, std::vector<double>* x,
                 std::vector<double>* y, std::vector<double>* t) {
  core::Rng rng(11);
  for (int k = 0; k < count; ++k) {
    const double reach = k % 8 == 7 ? 30.0 : 0.6;
    x->push_back(center.x() + rng.Uniform(-reach, reach));
    y->push_back(center.y() + rng.Uniform(-reach, reach));
    t->push_back(center.theta() + rng.Uniform(-3.0, 3.0) + (k % 16 == 5 ? 2e5 : 0.0));
  }
}

TEST_F(ObjectiveOnRoom, EveryBatchKernelAgreesWithThePortableReference) {
  // 37 points: not a multiple of any kernel's width, so the padding is exercised too.
  const std::vector<Eigen::Vector2d> all = pair_.source;
  const std::vector<Eigen::Vector2d> few(all.begin(), all.begin() + 37);
  for (Interpolation interpolation : {Interpolation::kBilinear, Interpolation::kNearest}) {
    for (const std::vector<Eigen::Vector2d>* source : {&all, &few}) {
      const Objective objective(pair_.reference, *source,
                                ObjectiveOptions{.interpolation = interpolation});
      std::vector<double> x, y, t;
      RandomPoses(pair_.truth, 99, &x, &y, &t);  // not a multiple of any tile
      std::vector<double> reference(x.size()), costs(x.size());
      objective.EvaluateBatch(x, y, t, reference, BatchKernel::kPortable);
      for (BatchKernel kernel : {BatchKernel::kAvx2, BatchKernel::kAvx512}) {
        if (!BatchKernelAvailable(kernel)) continue;
        objective.EvaluateBatch(x, y, t, costs, kernel);
        for (size_t k = 0; k < x.size(); ++k) {
          EXPECT_NEAR(costs[k], reference[k], 1e-6 * objective.max_cost())
              << ToString(kernel) << " " << ToString(interpolation) << " pose " << k;
        }
      }
    }
  }
  EXPECT_TRUE(BatchKernelAvailable(ActiveBatchKernel()));
}

// The AVX-512 kernel is compiled into every x86-64 build (function attributes, whatever -march
// says); it runs here where the CPU has AVX-512F + BW, and the skip says so where it has not.
TEST_F(ObjectiveOnRoom, Avx512KernelAgreesWithThePortableOneWhereTheCpuRunsIt) {
  if (!BatchKernelAvailable(BatchKernel::kAvx512)) {
    GTEST_SKIP() << "this CPU has no AVX-512F + BW: the avx512 kernel is compiled, not run";
  }
  const Objective objective(pair_.reference, pair_.source);
  std::vector<double> x, y, t;
  RandomPoses(pair_.truth, 64, &x, &y, &t);
  std::vector<double> portable(x.size()), wide(x.size()), bounded(x.size());
  objective.EvaluateBatch(x, y, t, portable, BatchKernel::kPortable);
  objective.EvaluateBatch(x, y, t, wide, BatchKernel::kAvx512);
  objective.EvaluateBatchBelow(x, y, t, portable, bounded, BatchKernel::kAvx512);
  for (size_t k = 0; k < x.size(); ++k) {
    EXPECT_NEAR(wide[k], portable[k], 1e-6 * objective.max_cost()) << "pose " << k;
    EXPECT_GE(bounded[k], std::min(wide[k], portable[k])) << "pose " << k;
  }
}

TEST_F(ObjectiveOnRoom, BoundedBatchIsExactBelowItsBoundsAndAtLeastTheBoundAbove) {
  // Bounds around each pose's own cost (some just above or below it, some 0, +inf, NaN): a cost
  // below its bound is EvaluateBatch's bit for bit, any other is reported >= its bound.
  const std::vector<Eigen::Vector2d> all = pair_.source;
  const std::vector<Eigen::Vector2d> few(all.begin(), all.begin() + 37);
  for (Interpolation interpolation : {Interpolation::kBilinear, Interpolation::kNearest}) {
    for (const std::vector<Eigen::Vector2d>* source : {&all, &few}) {
      for (BatchKernel kernel :
           {BatchKernel::kPortable, BatchKernel::kAvx2, BatchKernel::kAvx512}) {
        if (!BatchKernelAvailable(kernel)) continue;
        EvaluationCounter counter;
        const Objective objective(pair_.reference, *source,
                                  ObjectiveOptions{.interpolation = interpolation}, &counter);
        std::vector<double> x, y, t;
        RandomPoses(pair_.truth, 99, &x, &y, &t);
        std::vector<double> exact(x.size()), bounded(x.size()), bounds(x.size());
        objective.EvaluateBatch(x, y, t, exact, kernel);
        const double scale[] = {0.5, 0.9, 0.999999, 1.0, 1.000001, 1.1, 2.0};
        for (size_t k = 0; k < x.size(); ++k) {
          bounds[k] = k % 11 == 3   ? 0.0
                      : k % 11 == 4 ? std::numeric_limits<double>::infinity()
                      : k % 11 == 5 ? std::numeric_limits<double>::quiet_NaN()
                      : k % 11 == 6 ? 1e300
                                    : exact[k] * scale[k % 7];
        }
        const std::int64_t before = counter.pose_evaluations;
        objective.EvaluateBatchBelow(x, y, t, bounds, bounded, kernel);
        EXPECT_EQ(counter.pose_evaluations - before, static_cast<std::int64_t>(x.size()));
        for (size_t k = 0; k < x.size(); ++k) {
          const std::string where = std::string(ToString(kernel)) + " " + ToString(interpolation) +
                                    " pose " + std::to_string(k);
          if (exact[k] < bounds[k] || std::isnan(bounds[k])) {
            EXPECT_EQ(bounded[k], exact[k]) << where;
          } else {
            EXPECT_GE(bounded[k], bounds[k]) << where;
            EXPECT_LE(bounded[k], exact[k]) << where;  // a partial sum of the same terms
          }
        }
      }
    }
  }
}

TEST_F(ObjectiveOnRoom, PackingTheFieldChangesNoCost) {
  // A fresh field is read node by node until it has served enough poses, then packed: every
  // kernel must give the same costs, bit for bit, before and after.
  for (Interpolation interpolation : {Interpolation::kBilinear, Interpolation::kNearest}) {
    for (BatchKernel kernel : {BatchKernel::kPortable, BatchKernel::kAvx2, BatchKernel::kAvx512}) {
      if (!BatchKernelAvailable(kernel)) continue;
      const Objective objective(pair_.reference, pair_.source,
                                ObjectiveOptions{.interpolation = interpolation});
      std::vector<double> x, y, t;
      RandomPoses(pair_.truth, 21, &x, &y, &t);
      std::vector<double> before(x.size()), after(x.size());
      objective.EvaluateBatch(x, y, t, before, kernel);
      objective.EvaluateBatch(x, y, t, after, kernel);
      for (size_t k = 0; k < x.size(); ++k) {
        EXPECT_EQ(before[k], after[k])
            << ToString(kernel) << " " << ToString(interpolation) << " pose " << k;
      }
    }
  }
}

TEST_F(ObjectiveOnRoom, BatchAgreesWithTheDoublePrecisionField) {
  // The kernels read the field as 16-bit fractions of τ: each distance within τ / 65535.
  const Objective objective(pair_.reference, pair_.source);
  std::vector<double> x, y, t;
  RandomPoses(pair_.truth, 64, &x, &y, &t);
  std::vector<double> costs(x.size());
  objective.EvaluateBatch(x, y, t, costs, BatchKernel::kPortable);
  for (size_t k = 0; k < x.size(); ++k) {
    Eigen::VectorXd r;
    objective.Residuals(core::Pose2(x[k], y[k], t[k]), &r);
    const double tau = objective.field().truncation_meters();
    EXPECT_NEAR(costs[k], r.squaredNorm() / static_cast<double>(r.size()), 4e-5 * tau * tau)
        << "pose " << k;
  }
}

TEST(DistanceField, PackedCellsHoldTheFourNodesOfEachCellAndAnAllTauBorder) {
  const int w = 5, h = 4;
  std::vector<float> values(static_cast<size_t>(w * h));
  for (size_t k = 0; k < values.size(); ++k) values[k] = 0.01f * static_cast<float>(k);
  const DistanceField field = DistanceField::FromValues(w, h, 0.1, {0, 0}, 0.5, values);
  const std::vector<std::uint64_t>& cells = field.PackedCells();
  ASSERT_EQ(cells.size(), static_cast<size_t>((w + 1) * (h + 1)));
  auto node = [&](std::uint64_t cell, int k) {
    return 0.5 * static_cast<double>((cell >> (16 * k)) & 0xFFFF) / 65535.0;
  };
  for (int r = 0; r <= h; ++r) {
    for (int c = 0; c <= w; ++c) {
      const std::uint64_t cell = cells[static_cast<size_t>(r * (w + 1) + c)];
      const int i = c - 1, j = r - 1;
      if (i < 0 || j < 0 || i + 1 >= w || j + 1 >= h) {
        EXPECT_EQ(cell, ~std::uint64_t{0}) << c << "," << r;
        continue;
      }
      EXPECT_NEAR(node(cell, 0), field.At(i, j), 1e-5);  // one quantum: 0.5 m / 65535
      EXPECT_NEAR(node(cell, 1), field.At(i + 1, j), 1e-5);
      EXPECT_NEAR(node(cell, 2), field.At(i, j + 1), 1e-5);
      EXPECT_NEAR(node(cell, 3), field.At(i + 1, j + 1), 1e-5);
    }
  }
}

TEST_F(ObjectiveOnRoom, LatticeAgreesWithNearestEvaluations) {
  const Objective objective(pair_.reference, pair_.source,
                            ObjectiveOptions{.resolution_meters = 0.1,
                                             .truncation_meters = 0.5,
                                             .interpolation = Interpolation::kNearest});
  const int h = 3;
  std::vector<double> costs((2 * h + 1) * (2 * h + 1));
  const core::Pose2 center(0.27, -0.18, 0.12);
  objective.EvaluateLattice(center, h, costs);
  const double res = objective.field().resolution_meters();
  for (int j = -h; j <= h; ++j) {
    for (int i = -h; i <= h; ++i) {
      const double single = objective.Evaluate(
          core::Pose2(center.x() + i * res, center.y() + j * res, center.theta()));
      EXPECT_NEAR(costs[static_cast<size_t>((j + h) * (2 * h + 1) + i + h)], single, 1e-5);
    }
  }
}

TEST_F(ObjectiveOnRoom, GradientMatchesCentralDifferences) {
  for (Interpolation interpolation : {Interpolation::kBilinear, Interpolation::kBicubic}) {
    const Objective objective(pair_.reference, pair_.source,
                              ObjectiveOptions{.interpolation = interpolation});
    // F in double precision (Evaluate itself uses the single-precision kernel).
    auto f = [&](double x, double y, double t) {
      Eigen::VectorXd r;
      objective.Residuals(core::Pose2(x, y, t), &r);
      return r.squaredNorm() / static_cast<double>(r.size());
    };
    for (const core::Pose2& pose : {core::Pose2(0.33, -0.17, 0.12), core::Pose2(0.2, -0.3, 0.05)}) {
      Eigen::Vector3d g;
      objective.EvaluateWithGradient(pose, &g);
      const double h = 1e-6, x = pose.x(), y = pose.y(), t = pose.theta();
      const Eigen::Vector3d numeric((f(x + h, y, t) - f(x - h, y, t)) / (2 * h),
                                    (f(x, y + h, t) - f(x, y - h, t)) / (2 * h),
                                    (f(x, y, t + h) - f(x, y, t - h)) / (2 * h));
      EXPECT_NEAR((g - numeric).norm(), 0.0, 1e-4 * (1.0 + numeric.norm()))
          << ToString(interpolation) << " analytic " << g.transpose() << " numeric "
          << numeric.transpose();
    }
  }
}

TEST_F(ObjectiveOnRoom, ResidualJacobianMatchesGradient) {
  const Objective objective(pair_.reference, pair_.source);
  const core::Pose2 pose(0.31, -0.16, 0.11);
  Eigen::VectorXd r;
  Eigen::MatrixX3d j;
  objective.Residuals(pose, &r, &j);
  Eigen::Vector3d g;
  const double cost = objective.EvaluateWithGradient(pose, &g);
  EXPECT_NEAR(r.squaredNorm() / static_cast<double>(r.size()), cost, 1e-12);
  EXPECT_NEAR((2.0 / static_cast<double>(r.size()) * j.transpose() * r - g).norm(), 0.0, 1e-10);
}

// The vector residual pass (AVX2 where the CPU has it) against the field's own scalar bilinear
// interpolation, point by point and bit for bit, with some points off the field.
TEST_F(ObjectiveOnRoom, ResidualsEqualTheFieldsBilinearInterpolationBitForBit) {
  const Objective objective(pair_.reference, pair_.source);
  const DistanceField& field = objective.field();
  for (const core::Pose2& pose : {core::Pose2(0.31, -0.16, 0.11), core::Pose2(3.0, -2.5, 1.2),
                                  core::Pose2(-0.02, 0.04, -0.3)}) {
    Eigen::VectorXd r, r_alone;
    Eigen::MatrixX3d j;
    objective.Residuals(pose, &r, &j);
    objective.Residuals(pose, &r_alone);
    const double c = std::cos(pose.theta()), s = std::sin(pose.theta());
    size_t off_field = 0;
    for (size_t i = 0; i < objective.source_size(); ++i) {
      const Eigen::Vector2d& p = objective.source()[i];
      double dx, dy;
      const double d =
          field.Interpolate(c * p.x() - s * p.y() + pose.x(), s * p.x() + c * p.y() + pose.y(),
                            Interpolation::kBilinear, &dx, &dy);
      const auto k = static_cast<Eigen::Index>(i);
      off_field += d == field.truncation_meters();
      ASSERT_EQ(r(k), d) << "point " << i;
      ASSERT_EQ(r_alone(k), d) << "point " << i;
      ASSERT_EQ(j(k, 0), dx) << "point " << i;
      ASSERT_EQ(j(k, 1), dy) << "point " << i;
      ASSERT_EQ(j(k, 2), dx * (-s * p.x() - c * p.y()) + dy * (c * p.x() - s * p.y()));
    }
    if (pose.x() == 3.0) {
      EXPECT_GT(off_field, 0u);
    }
  }
}

// The lattice's nearest nodes (AVX2 where the CPU has it) against std::lround of the same
// coordinates, point by point, with headings that put points off the field.
TEST_F(ObjectiveOnRoom, LatticeNodesAreTheRoundedNodesOfThePointsOnTheField) {
  const Objective objective(pair_.reference, pair_.source);
  const DistanceField& field = objective.field();
  for (const core::Pose2& center : {core::Pose2(0.31, -0.16, 0.11), core::Pose2(4.0, -3.0, 2.0),
                                    core::Pose2(-0.02, 0.04, -0.3)}) {
    std::vector<std::int32_t> u, v;
    float outside = 0.0f;
    objective.LatticeNodes(center, &u, &v, &outside);
    const double c = std::cos(center.theta()), s = std::sin(center.theta());
    const double inv_res = 1.0 / field.resolution_meters();
    size_t stored = 0, off_field = 0;
    for (const Eigen::Vector2d& p : objective.source()) {
      const long iu =
          std::lround((c * p.x() - s * p.y() + center.x() - field.origin().x()) * inv_res);
      const long iv =
          std::lround((s * p.x() + c * p.y() + center.y() - field.origin().y()) * inv_res);
      if (iu < 0 || iv < 0 || iu >= field.width() || iv >= field.height()) {
        ++off_field;
        continue;
      }
      ASSERT_LT(stored, u.size());
      EXPECT_EQ(u[stored], iu);
      EXPECT_EQ(v[stored], iv);
      ++stored;
    }
    EXPECT_EQ(stored, u.size());
    float expected_outside = 0.0f;
    for (size_t k = 0; k < off_field; ++k)
      expected_outside += static_cast<float>(objective.max_cost());
    EXPECT_EQ(outside, expected_outside);
  }
}

}  // namespace
}  // namespace omnilrf::solvers
