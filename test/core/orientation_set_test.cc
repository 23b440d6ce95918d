#include "ecgrasp/core/orientation_set.h"

#include <algorithm>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "../test_util.h"

namespace ecgrasp::core {
namespace {

double AngleBetween(const Eigen::Matrix3d& R1, const Eigen::Matrix3d& R2) {
  const double c = std::clamp(((R1.transpose() * R2).trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(c);
}

double AngleBetweenVectors(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

std::set<int> RandomCells(std::mt19937_64& rng, int n, double density) {
  std::bernoulli_distribution take(density);
  std::set<int> cells;
  for (int c = 0; c < n; ++c) {
    if (take(rng)) cells.insert(c);
  }
  return cells;
}

OrientationSet FromSet(const std::set<int>& cells, int level) {
  return OrientationSet::FromCells(std::vector<int>(cells.begin(), cells.end()), level);
}

TEST(OrientationSetTest, AllNoneAndCount) {
  for (int level = 0; level <= 3; ++level) {
    const OrientationSet all = OrientationSet::All(level);
    EXPECT_EQ(all.Count(), So3Grid::CellCount(level));
    EXPECT_FALSE(all.Empty());
    EXPECT_TRUE(OrientationSet::None(level).Empty());
    EXPECT_EQ(OrientationSet::None(level).Count(), 0);
    EXPECT_TRUE(all.Contains(So3Grid::CellCount(level) - 1));
    EXPECT_EQ(static_cast<int>(all.Cells().size()), So3Grid::CellCount(level));
  }
  EXPECT_EQ(OrientationSet().level(), So3Grid::kDefaultLevel);
}

TEST(OrientationSetTest, SetAlgebraMatchesStdSet) {
  std::mt19937_64 rng(17);
  for (int level = 0; level <= 2; ++level) {
    const int n = So3Grid::CellCount(level);
    for (int trial = 0; trial < 50; ++trial) {
      const double density = trial < 10 ? 0.002 : 0.2;
      const std::set<int> a = RandomCells(rng, n, density);
      const std::set<int> b = RandomCells(rng, n, density);
      std::set<int> both;
      std::set<int> either;
      std::set_intersection(a.begin(), a.end(), b.begin(), b.end(),
                            std::inserter(both, both.end()));
      std::set_union(a.begin(), a.end(), b.begin(), b.end(), std::inserter(either, either.end()));
      const OrientationSet sa = FromSet(a, level);
      const OrientationSet sb = FromSet(b, level);
      EXPECT_EQ(sa.Count(), static_cast<int>(a.size()));
      EXPECT_EQ(sa.Cells(), std::vector<int>(a.begin(), a.end()));
      EXPECT_EQ(sa.And(sb).Cells(), std::vector<int>(both.begin(), both.end()));
      EXPECT_EQ(sa.Or(sb).Cells(), std::vector<int>(either.begin(), either.end()));
      EXPECT_EQ(sa.Intersects(sb), !both.empty());
      EXPECT_EQ(sa.And(sb).Empty(), both.empty());
      for (int c = 0; c < n; c += 13) EXPECT_EQ(sa.Contains(c), a.count(c) == 1);
    }
  }
}

TEST(OrientationSetTest, RejectsBadArguments) {
  EXPECT_THROW(OrientationSet(5), std::invalid_argument);
  EXPECT_THROW(OrientationSet::All(1).And(OrientationSet::All(2)), std::invalid_argument);
  EXPECT_THROW(OrientationSet::All(1).Intersects(OrientationSet::All(2)), std::invalid_argument);
  EXPECT_THROW(OrientationSet::FromCells({576}, 1), std::invalid_argument);
  EXPECT_THROW(OrientationSet::FromCells({-1}, 1), std::invalid_argument);
  EXPECT_THROW(OrientationSet::ApproachWithin(Eigen::Vector3d::Zero(), 0.1), std::invalid_argument);
  EXPECT_THROW(OrientationSet::ApproachWithin({0, 0, 1}, -0.1), std::invalid_argument);
  EXPECT_THROW(OrientationSet::ApproachWithin({0, 0, 1}, NAN), std::invalid_argument);
  EXPECT_THROW(OrientationSet::AboutAxis(Eigen::Matrix3d::Identity(), {0, 0, 0}, 0.1),
               std::invalid_argument);
  EXPECT_THROW(OrientationSet::AboutAxis(2 * Eigen::Matrix3d::Identity(), {0, 0, 1}, 0.1),
               std::invalid_argument);
  EXPECT_THROW(OrientationSet::FromRotations({Eigen::Quaterniond(0, 0, 0, 0)}, 0.1),
               std::invalid_argument);
  OrientationSet set(0);
  EXPECT_THROW(set.Insert(72), std::invalid_argument);
  EXPECT_THROW(set.Contains(-1), std::invalid_argument);
}

// ApproachWithin selects exactly the cells whose center's approach axis is within the
// tolerance, by an independent angle computation (atan2 of cross and dot products).
TEST(OrientationSetTest, ApproachWithinSelectsExactlyItsCells) {
  std::mt19937_64 rng(23);
  for (int level = 0; level <= 2; ++level) {
    const So3Grid& grid = So3Grid::ForLevel(level);
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::Vector3d d = test::RandomVector(rng, -1, 1).normalized();
      const double tolerance = 0.05 + 0.1 * trial;
      const OrientationSet set = OrientationSet::ApproachWithin(d, tolerance, level);
      int selected = 0;
      for (int c = 0; c < grid.size(); ++c) {
        const double angle = AngleBetweenVectors(grid.CellRotation(c).col(2), d);
        selected += set.Contains(c);
        if (std::abs(angle - tolerance) < 1e-9) continue;  // numerically on the boundary
        EXPECT_EQ(set.Contains(c), angle <= tolerance) << "level " << level << " cell " << c;
      }
      EXPECT_EQ(set.Count(), selected);
    }
  }
}

// With a tolerance of at least the covering radius, every hand orientation whose approach
// axis is exactly `d` (any roll) has its nearest cell in the set.
TEST(OrientationSetTest, ApproachWithinCoversItsRotationsAtTheCoveringRadius) {
  std::mt19937_64 rng(29);
  for (int level = 0; level <= 2; ++level) {
    const So3Grid& grid = So3Grid::ForLevel(level);
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::Vector3d d = test::RandomVector(rng, -1, 1).normalized();
      const OrientationSet set =
          OrientationSet::ApproachWithin(d, grid.covering_radius_rad(), level);
      const Eigen::Quaterniond align =
          Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), d);
      for (int k = 0; k < 50; ++k) {
        const Eigen::Quaterniond q = align * Eigen::Quaterniond(Eigen::AngleAxisd(
                                                 2 * M_PI * k / 50, Eigen::Vector3d::UnitZ()));
        EXPECT_TRUE(set.ContainsRotation(q)) << "level " << level;
      }
    }
  }
}

// AboutAxis against brute force: the distance from each center to the family
// {Rot(a, α)·R0} minimized over 7200 samples of α.
TEST(OrientationSetTest, AboutAxisMatchesSampledFamily) {
  std::mt19937_64 rng(31);
  const int level = 1;
  const So3Grid& grid = So3Grid::ForLevel(level);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::Matrix3d R0 = test::RandomQuaternion(rng).toRotationMatrix();
    const Eigen::Vector3d axis = test::RandomVector(rng, -1, 1).normalized();
    const double tolerance = 0.3 + 0.1 * trial;
    const OrientationSet set = OrientationSet::AboutAxis(R0, axis, tolerance, level);
    std::vector<Eigen::Matrix3d> family;
    for (int k = 0; k < 7200; ++k) {
      family.push_back(Eigen::AngleAxisd(2 * M_PI * k / 7200, axis).toRotationMatrix() * R0);
    }
    for (int c = 0; c < grid.size(); ++c) {
      const Eigen::Matrix3d Rc = grid.CellRotation(c);
      double best = M_PI;
      for (const Eigen::Matrix3d& R : family) best = std::min(best, AngleBetween(Rc, R));
      // Sampling overestimates the minimum by at most half a step (π/7200).
      if (std::abs(best - tolerance) < 1e-3) continue;
      EXPECT_EQ(set.Contains(c), best <= tolerance) << "cell " << c;
    }
    EXPECT_GT(set.Count(), 0);
  }
}

// Rotating a palm-down pose about the surface normal n sweeps exactly the orientations whose
// approach axis is −n: the two constructors agree cell by cell.
TEST(OrientationSetTest, AboutAxisOfAPalmDownPoseEqualsApproachWithin) {
  std::mt19937_64 rng(37);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Vector3d n = test::RandomVector(rng, -1, 1).normalized();
    const Eigen::Matrix3d R0 =
        Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), -n).toRotationMatrix();
    const double tolerance = 0.2 + 0.05 * trial;
    const OrientationSet about = OrientationSet::AboutAxis(R0, n, tolerance);
    const OrientationSet approach = OrientationSet::ApproachWithin(-n, tolerance);
    const So3Grid& grid = about.grid();
    for (int c = 0; c < grid.size(); ++c) {
      const double angle = AngleBetweenVectors(grid.CellApproachAxis(c), -n);
      if (std::abs(angle - tolerance) < 1e-7) continue;
      EXPECT_EQ(about.Contains(c), approach.Contains(c)) << "cell " << c;
    }
  }
}

TEST(OrientationSetTest, FromRotationsSelectsNearestCellsAndCentersWithinTolerance) {
  std::mt19937_64 rng(41);
  const int level = 2;
  const So3Grid& grid = So3Grid::ForLevel(level);
  std::vector<Eigen::Quaterniond> rotations;
  for (int k = 0; k < 3; ++k) rotations.push_back(test::RandomQuaternion(rng));
  const double tolerance = 0.3;
  const OrientationSet set = OrientationSet::FromRotations(rotations, tolerance, level);
  for (const Eigen::Quaterniond& q : rotations) EXPECT_TRUE(set.ContainsRotation(q));
  for (int c = 0; c < grid.size(); ++c) {
    double best = M_PI;
    for (const Eigen::Quaterniond& q : rotations) {
      best = std::min(best, AngleBetween(grid.CellRotation(c), q.toRotationMatrix()));
    }
    if (std::abs(best - tolerance) < 1e-7) continue;
    const bool nearest = std::any_of(rotations.begin(), rotations.end(),
                                     [&](const auto& q) { return grid.NearestCell(q) == c; });
    EXPECT_EQ(set.Contains(c), best <= tolerance || nearest) << "cell " << c;
  }
  // Tolerance 0: exactly the nearest cells.
  EXPECT_LE(OrientationSet::FromRotations(rotations, 0.0, level).Count(), 3);
  EXPECT_GE(OrientationSet::FromRotations(rotations, 0.0, level).Count(), 1);
}

TEST(OrientationSetTest, EqualityNeedsSameLevelAndCells) {
  EXPECT_EQ(OrientationSet::All(1), OrientationSet::All(1));
  EXPECT_NE(OrientationSet::None(1), OrientationSet::None(2));
  OrientationSet a(1);
  a.Insert(5);
  EXPECT_NE(a, OrientationSet::None(1));
  EXPECT_EQ(a, OrientationSet::FromCells({5}, 1));
}

}  // namespace
}  // namespace ecgrasp::core
