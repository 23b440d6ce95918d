#include "ecgrasp/core/so3_grid.h"

#include <algorithm>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "../test_util.h"

namespace ecgrasp::core {
namespace {

// Rotation angle of R1^T R2 from the trace, independent of the quaternion formula under test.
double AngleBetween(const Eigen::Matrix3d& R1, const Eigen::Matrix3d& R2) {
  const double c = std::clamp(((R1.transpose() * R2).trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(c);
}

TEST(So3GridTest, CellCountsPerLevel) {
  const int expected[] = {72, 576, 4608, 36864};
  for (int level = So3Grid::kMinLevel; level <= So3Grid::kMaxLevel; ++level) {
    const So3Grid& grid = So3Grid::ForLevel(level);
    EXPECT_EQ(grid.size(), expected[level]);
    EXPECT_EQ(So3Grid::CellCount(level), expected[level]);
    EXPECT_EQ(So3Grid::LevelForCellCount(expected[level]), level);
    EXPECT_EQ(grid.pixel_count(), 12 << (2 * level));
    EXPECT_EQ(grid.roll_count(), 6 << level);
    EXPECT_EQ(&grid, &So3Grid::ForLevel(level)) << "one global grid per level";
  }
  EXPECT_EQ(So3Grid::kDefaultLevel, 2);
}

TEST(So3GridTest, RejectsBadLevelsAndCounts) {
  EXPECT_THROW(So3Grid::ForLevel(-1), std::invalid_argument);
  EXPECT_THROW(So3Grid::ForLevel(4), std::invalid_argument);
  EXPECT_THROW(So3Grid::LevelForCellCount(100), std::invalid_argument);
  EXPECT_THROW(So3Grid::ForLevel(0).CellQuaternion(72), std::invalid_argument);
  EXPECT_THROW(So3Grid::ForLevel(0).NearestCell(Eigen::Quaterniond(0, 0, 0, 0)),
               std::invalid_argument);
  EXPECT_THROW(HealpixPixelCenters(3), std::invalid_argument);
}

TEST(So3GridTest, HealpixRingsMatchTheirDefinition) {
  // nside = 1: three rings of four pixels at z = 2/3, 0, −2/3 (Gorski et al. 2005, Fig. 3).
  const std::vector<Eigen::Vector3d> base = HealpixPixelCenters(1);
  ASSERT_EQ(base.size(), 12u);
  for (int i = 0; i < 12; ++i) EXPECT_NEAR(base[i].z(), 2.0 / 3.0 * (1 - i / 4), 1e-12);
  for (int nside : {1, 2, 4, 8}) {
    const std::vector<Eigen::Vector3d> centers = HealpixPixelCenters(nside);
    ASSERT_EQ(static_cast<int>(centers.size()), 12 * nside * nside);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& c : centers) {
      EXPECT_NEAR(c.norm(), 1.0, 1e-12);
      sum += c;
    }
    EXPECT_LT(sum.norm(), 1e-9) << "pixel centers are symmetric about the origin";
  }
}

TEST(So3GridTest, CellsAreDistinctUnitRotationsWithTheirApproachAxis) {
  for (int level = 0; level <= 1; ++level) {
    const So3Grid& grid = So3Grid::ForLevel(level);
    double closest = M_PI;
    for (int i = 0; i < grid.size(); ++i) {
      const Eigen::Matrix3d R = grid.CellRotation(i);
      EXPECT_NEAR(grid.CellQuaternion(i).norm(), 1.0, 1e-12);
      EXPECT_LT((grid.CellApproachAxis(i) - R.col(2)).norm(), 1e-12);
      for (int j = i + 1; j < grid.size(); ++j) {
        closest = std::min(closest, AngleBetween(R, grid.CellRotation(j)));
      }
    }
    EXPECT_GT(closest, 0.1 / (1 << level)) << "level " << level;
  }
}

TEST(So3GridTest, NearestCellIsTheExactNearestCenter) {
  std::mt19937_64 rng(3);
  for (int level = 0; level <= 2; ++level) {
    const So3Grid& grid = So3Grid::ForLevel(level);
    for (int trial = 0; trial < 200; ++trial) {
      const Eigen::Quaterniond q = test::RandomQuaternion(rng);
      const Eigen::Matrix3d R = q.toRotationMatrix();
      double best = M_PI;
      for (int c = 0; c < grid.size(); ++c) {
        best = std::min(best, AngleBetween(R, grid.CellRotation(c)));
      }
      const int nearest = grid.NearestCell(q);
      EXPECT_NEAR(AngleBetween(R, grid.CellRotation(nearest)), best, 1e-6);
      // q and −q are the same rotation.
      EXPECT_EQ(grid.NearestCell(Eigen::Quaterniond(-q.w(), -q.x(), -q.y(), -q.z())), nearest);
    }
    for (int c = 0; c < grid.size(); c += 7) EXPECT_EQ(grid.NearestCell(grid.CellQuaternion(c)), c);
  }
}

// Re-measures the covering radius: every random rotation's nearest cell is within the
// documented radius, and the largest distance seen comes close to it (it is not loose).
TEST(So3GridTest, CoveringRadius) {
  std::mt19937_64 rng(2010);
  const int samples[] = {50000, 50000, 50000, 10000};
  for (int level = 0; level <= 3; ++level) {
    const So3Grid& grid = So3Grid::ForLevel(level);
    double worst = 0.0;
    for (int i = 0; i < samples[level]; ++i) {
      const Eigen::Quaterniond q = test::RandomQuaternion(rng);
      worst = std::max(worst, So3Grid::Distance(q, grid.CellQuaternion(grid.NearestCell(q))));
    }
    EXPECT_LE(worst, grid.covering_radius_rad()) << "level " << level;
    const double tightness[] = {0.9, 0.9, 0.85, 0.7};  // fewer samples find less of the worst
    EXPECT_GE(worst, tightness[level] * grid.covering_radius_rad()) << "level " << level;
  }
}

// Equal-volume cells: the Voronoi cells of the centers get about the same share of uniform
// random rotations.
TEST(So3GridTest, CellsAreNearlyUniform) {
  std::mt19937_64 rng(5);
  const So3Grid& grid = So3Grid::ForLevel(1);
  std::vector<int> hits(static_cast<size_t>(grid.size()), 0);
  const int n = 400 * grid.size();
  for (int i = 0; i < n; ++i)
    ++hits[static_cast<size_t>(grid.NearestCell(test::RandomQuaternion(rng)))];
  const auto [lo, hi] = std::minmax_element(hits.begin(), hits.end());
  EXPECT_GT(*lo, 0.7 * 400);
  EXPECT_LT(*hi, 1.3 * 400);
}

TEST(So3GridTest, DistanceIsTheRotationAngle) {
  const Eigen::Quaterniond a(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
  const Eigen::Quaterniond b(Eigen::AngleAxisd(-0.4, Eigen::Vector3d::UnitX()));
  EXPECT_NEAR(So3Grid::Distance(a, b), 0.7, 1e-12);
  EXPECT_NEAR(So3Grid::Distance(a, a), 0.0, 1e-7);
}

}  // namespace
}  // namespace ecgrasp::core
