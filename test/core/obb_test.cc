#include "ecgrasp/core/obb.h"

#include <algorithm>
#include <random>

#include <gtest/gtest.h>

#include "../test_util.h"

namespace ecgrasp::core {
namespace {

using test::RandomQuaternion;
using test::RandomVector;

Obb RandomObb(std::mt19937_64& rng, double spread, double min_half, double max_half) {
  return Obb(RandomVector(rng, -spread, spread), RandomQuaternion(rng).toRotationMatrix(),
             RandomVector(rng, min_half, max_half));
}

// Brute force: a grid of points filling `a` (including its faces); any of them inside `b`
// proves that the boxes overlap.
// The six face-normal axes alone (no edge-edge axes): separation found here is real, but
// some separated pairs need a cross axis.
bool FaceAxesSeparate(const Obb& a, const Obb& b) {
  for (const Obb* box : {&a, &b}) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d u = box->rotation().col(k);
      double lo_a = 1e9, hi_a = -1e9, lo_b = 1e9, hi_b = -1e9;
      for (const Eigen::Vector3d& c : a.Corners()) {
        lo_a = std::min(lo_a, u.dot(c));
        hi_a = std::max(hi_a, u.dot(c));
      }
      for (const Eigen::Vector3d& c : b.Corners()) {
        lo_b = std::min(lo_b, u.dot(c));
        hi_b = std::max(hi_b, u.dot(c));
      }
      if (hi_a < lo_b || hi_b < lo_a) return true;
    }
  }
  return false;
}

bool SampledOverlap(const Obb& a, const Obb& b, int n) {
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) {
      for (int k = 0; k <= n; ++k) {
        const Eigen::Vector3d s(2.0 * i / n - 1.0, 2.0 * j / n - 1.0, 2.0 * k / n - 1.0);
        const Eigen::Vector3d p = a.center() + a.rotation() * s.cwiseProduct(a.half_extents());
        if (b.Contains(p, 0.0)) return true;
      }
    }
  }
  return false;
}

TEST(ObbTest, RejectsBadArguments) {
  EXPECT_THROW(Obb(Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(), {-0.1, 1, 1}),
               std::invalid_argument);
  EXPECT_THROW(Obb(Eigen::Vector3d::Zero(), 2.0 * Eigen::Matrix3d::Identity(), {1, 1, 1}),
               std::invalid_argument);
  Eigen::Matrix3d reflection = Eigen::Matrix3d::Identity();
  reflection(2, 2) = -1.0;
  EXPECT_THROW(Obb(Eigen::Vector3d::Zero(), reflection, {1, 1, 1}), std::invalid_argument);
  EXPECT_THROW(Obb({NAN, 0, 0}, Eigen::Matrix3d::Identity(), {1, 1, 1}), std::invalid_argument);
  EXPECT_THROW(Obb::AxisAligned({0, 0, 0}, {1, INFINITY, 1}), std::invalid_argument);
}

TEST(ObbTest, ContainsMatchesBoxFrameTest) {
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Obb box({1, 2, 3}, R, {0.5, 0.2, 0.1});
  EXPECT_TRUE(box.Contains({1, 2, 3}));
  EXPECT_TRUE(box.Contains(box.center() + R * Eigen::Vector3d(0.5, 0.2, 0.1)));  // corner
  EXPECT_FALSE(box.Contains(box.center() + R * Eigen::Vector3d(0.5 + 1e-6, 0, 0)));
  EXPECT_FALSE(box.Contains(box.center() + R * Eigen::Vector3d(0, 0, -0.1001)));
  for (const Eigen::Vector3d& corner : box.Corners()) EXPECT_TRUE(box.Contains(corner));
}

// Thousands of seeded random pairs: the separating-axis test agrees with two independent
// computations, sampling (which can only prove overlap) and the exact half-space vertex
// enumeration of Intersect().
TEST(ObbTest, OverlapsAgreesWithBruteForceOnRandomPairs) {
  std::mt19937_64 rng(20150526);
  int overlapping = 0;
  int separated = 0;
  int separated_by_edge_axis_only = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const Obb a = RandomObb(rng, 1.0, 0.05, 0.6);
    const Obb b = RandomObb(rng, 1.0, 0.05, 0.6);
    const bool sat = a.Overlaps(b);
    ASSERT_EQ(sat, b.Overlaps(a)) << "trial " << trial;
    const bool exact = Intersect(a, b).has_value();
    ASSERT_EQ(sat, exact) << "trial " << trial;
    if (SampledOverlap(a, b, 10) || SampledOverlap(b, a, 10)) {
      ASSERT_TRUE(sat) << "sampling found a shared point, SAT says separated; trial " << trial;
    }
    (sat ? overlapping : separated)++;
    if (!sat && !FaceAxesSeparate(a, b)) ++separated_by_edge_axis_only;
  }
  EXPECT_GT(separated_by_edge_axis_only, 10);
  // Both outcomes are well represented, so neither branch was tested vacuously.
  EXPECT_GT(overlapping, 600);
  EXPECT_GT(separated, 600);
}

// HalfExtentAlong is the support function of the box about its centre: the largest n·(c −
// centre) over its eight corners c, for random boxes and unit directions.
TEST(ObbTest, HalfExtentAlongIsTheFarthestCornerAlongTheDirection) {
  std::mt19937_64 rng(42);
  for (int trial = 0; trial < 200; ++trial) {
    const Obb box = RandomObb(rng, 1.0, 0.01, 0.5);
    const Eigen::Vector3d n = RandomVector(rng, -1.0, 1.0).normalized();
    double farthest = -1.0;
    for (const Eigen::Vector3d& c : box.Corners()) {
      farthest = std::max(farthest, n.dot(c - box.center()));
    }
    EXPECT_NEAR(box.HalfExtentAlong(n), farthest, 1e-12);
  }
}

TEST(ObbTest, TouchingFacesOverlapAndAGapSeparates) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 500; ++trial) {
    const Obb a = RandomObb(rng, 1.0, 0.05, 0.5);
    const int axis = trial % 3;
    const Eigen::Vector3d u = a.rotation().col(axis);
    const Eigen::Vector3d b_half = RandomVector(rng, 0.05, 0.5);
    // Same orientation: every edge of b is parallel to an edge of a (degenerate cross axes).
    const double distance = a.half_extents()[axis] + b_half[axis];
    const Obb touching(a.center() + distance * u, a.rotation(), b_half);
    EXPECT_TRUE(a.Overlaps(touching)) << trial;
    const Obb apart(a.center() + (distance + 1e-6) * u, a.rotation(), b_half);
    EXPECT_FALSE(a.Overlaps(apart)) << trial;
    // Slid along the face and still touching.
    const Eigen::Vector3d along = a.rotation().col((axis + 1) % 3);
    const Obb sliding(touching.center() + 0.3 * b_half[(axis + 1) % 3] * along, a.rotation(),
                      b_half);
    EXPECT_TRUE(a.Overlaps(sliding)) << trial;
  }
}

TEST(ObbTest, NestedBoxesOverlap) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 500; ++trial) {
    const Obb outer = RandomObb(rng, 1.0, 0.3, 0.6);
    // A small box of any orientation at the outer center fits inside (radius < min half).
    const Eigen::Vector3d half = RandomVector(rng, 0.01, 0.1);
    const Obb inner(outer.center(), RandomQuaternion(rng).toRotationMatrix(), half);
    EXPECT_TRUE(outer.Overlaps(inner));
    EXPECT_TRUE(inner.Overlaps(outer));
    const auto both = Intersect(outer, inner);
    ASSERT_TRUE(both.has_value());
    // The intersection is the inner box: its bounds contain all of inner's corners.
    for (const Eigen::Vector3d& c : inner.Corners()) EXPECT_TRUE(both->bounds.Contains(c, 1e-9));
  }
}

TEST(ObbTest, ParallelEdgesCrossingWithoutTouching) {
  // Two thin bars, both along x, one above the other with a gap: every edge of one is
  // parallel to three edges of the other, so 3 of the 9 cross axes are zero vectors.
  const Obb lower = Obb::AxisAligned({0, 0, 0}, {1.0, 0.05, 0.05});
  const Obb upper = Obb::AxisAligned({0.5, 0, 0.1 + 1e-4}, {1.0, 0.05, 0.05});
  EXPECT_FALSE(lower.Overlaps(upper));
  const Obb upper_touching = Obb::AxisAligned({0.5, 0, 0.1}, {1.0, 0.05, 0.05});
  EXPECT_TRUE(lower.Overlaps(upper_touching));
  // Edge on edge: a box rotated 45° about x whose lower edge rests on the bar's top edge line.
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const double h = 0.05 * std::sqrt(2.0);
  const Obb diamond_touching({0.0, 0.05 + h, 0.05 + h}, R, {0.5, 0.1, 0.1});
  const Obb diamond_apart({0.0, 0.05 + h + 1e-4, 0.05 + h + 1e-4}, R, {0.5, 0.05, 0.05});
  EXPECT_FALSE(lower.Overlaps(diamond_apart));
  EXPECT_TRUE(Intersect(lower, diamond_touching).has_value() == lower.Overlaps(diamond_touching));
}

TEST(ObbTest, IntersectionBoundsAreExactOnAxisAlignedBoxes) {
  const Obb a = Obb::AxisAligned({0, 0, 0}, {1, 1, 1});
  const Obb b = Obb::AxisAligned({1.5, 0.5, -0.5}, {1, 1, 1});
  const auto both = Intersect(a, b);
  ASSERT_TRUE(both.has_value());
  // Analytic: x in [0.5, 1], y in [-0.5, 1], z in [-1, 0.5].
  EXPECT_NEAR(both->bounds.center().x(), 0.75, 1e-12);
  EXPECT_NEAR(both->bounds.center().y(), 0.25, 1e-12);
  EXPECT_NEAR(both->bounds.center().z(), -0.25, 1e-12);
  EXPECT_NEAR(both->bounds.half_extents().x(), 0.25, 1e-12);
  EXPECT_NEAR(both->bounds.half_extents().y(), 0.75, 1e-12);
  EXPECT_NEAR(both->bounds.half_extents().z(), 0.75, 1e-12);
  EXPECT_EQ(both->vertices_W.size(), 8u);
  EXPECT_FALSE(Intersect(a, Obb::AxisAligned({3, 0, 0}, {0.5, 0.5, 0.5})).has_value());
}

// Random pairs: every sampled point of a ∩ b lies in the bounds, the bounds are tight (the
// extreme samples come close to every face) and the center estimate is inside both boxes.
TEST(ObbTest, IntersectionBoundsContainSampledIntersection) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Obb a = RandomObb(rng, 0.5, 0.2, 0.6);
    const Obb b = RandomObb(rng, 0.5, 0.2, 0.6);
    const auto both = Intersect(a, b);
    if (!both) continue;
    ++checked;
    EXPECT_TRUE(a.Contains(both->center_estimate_W, 1e-9));
    EXPECT_TRUE(b.Contains(both->center_estimate_W, 1e-9));
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9);
    Eigen::Vector3d hi = -lo;
    int inside = 0;
    for (int s = 0; s < 20000; ++s) {
      const Eigen::Vector3d p =
          a.center() +
          a.rotation() * Eigen::Vector3d(u(rng), u(rng), u(rng)).cwiseProduct(a.half_extents());
      if (!b.Contains(p, 0.0)) continue;
      ++inside;
      EXPECT_TRUE(both->bounds.Contains(p, 1e-9));
      const Eigen::Vector3d p_A = a.rotation().transpose() * p;
      lo = lo.cwiseMin(p_A);
      hi = hi.cwiseMax(p_A);
    }
    if (inside > 2000) {
      const Eigen::Vector3d c_A = a.rotation().transpose() * both->bounds.center();
      const Eigen::Vector3d h = both->bounds.half_extents();
      for (int k = 0; k < 3; ++k) {
        EXPECT_LT(lo[k] - (c_A[k] - h[k]), 0.25 * h[k] + 0.02) << trial;
        EXPECT_LT((c_A[k] + h[k]) - hi[k], 0.25 * h[k] + 0.02) << trial;
      }
    }
  }
  EXPECT_GT(checked, 100);
}

}  // namespace
}  // namespace ecgrasp::core

namespace ecgrasp::core {
namespace {

// A box lying on its side: its y axis (tilted 10 degrees) stands up, so x and z are horizontal
// and z, the larger of them, is the longer; the sign of `up` does not matter.
TEST(ObbTest, IntersectsSegmentAgreesWithDenseSampling) {
  std::mt19937_64 rng(11);
  int hits = 0, misses = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const Obb box = RandomObb(rng, 0.3, 0.02, 0.3);
    const double margin = trial % 3 == 0 ? 0.05 : 0.0;
    const Obb grown(box.center(), box.rotation(), box.half_extents().array() + margin);
    const Eigen::Vector3d a = RandomVector(rng, -1.0, 1.0);
    const Eigen::Vector3d b = RandomVector(rng, -1.0, 1.0);
    // Brute force: 20000 points along the segment, any inside the grown box.
    bool sampled = false;
    for (int i = 0; i <= 20000 && !sampled; ++i) {
      sampled = grown.Contains(a + (b - a) * (i / 20000.0), 0.0);
    }
    const bool hit = box.IntersectsSegment(a, b, margin);
    // A sampled point inside proves a hit; a hit the samples missed must graze the box: the
    // box grown by the sample spacing then holds a sample.
    if (sampled) {
      EXPECT_TRUE(hit) << "trial " << trial;
    }
    if (hit && !sampled) {
      const double step = (b - a).norm() / 20000.0;
      const Obb grazed(box.center(), box.rotation(), grown.half_extents().array() + step);
      bool near = false;
      for (int i = 0; i <= 20000 && !near; ++i) {
        near = grazed.Contains(a + (b - a) * (i / 20000.0), 0.0);
      }
      EXPECT_TRUE(near) << "trial " << trial;
    }
    (hit ? hits : misses)++;
  }
  EXPECT_GT(hits, 200);
  EXPECT_GT(misses, 200);
  // A point segment meets the box iff the box contains it; a segment inside it meets it.
  const Obb unit = Obb::AxisAligned(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones());
  EXPECT_TRUE(unit.IntersectsSegment({0.5, 0.5, 0.5}, {0.5, 0.5, 0.5}));
  EXPECT_FALSE(unit.IntersectsSegment({1.5, 0.5, 0.5}, {1.5, 0.5, 0.5}));
  EXPECT_TRUE(unit.IntersectsSegment({1.5, 0.5, 0.5}, {1.5, 0.5, 0.5}, 0.6));
  // Parallel to a face just outside, then just inside it.
  EXPECT_FALSE(unit.IntersectsSegment({-3, 1.01, 0}, {3, 1.01, 0}));
  EXPECT_TRUE(unit.IntersectsSegment({-3, 0.99, 0}, {3, 0.99, 0}));
}

TEST(UprightAxesTest, VerticalIsTheAxisAlongUpAndTheOthersAreOrderedBySize) {
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.17, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  ASSERT_GT(std::abs(R.col(1).z()), 0.98);
  for (const Eigen::Vector3d& up : {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 0, -9.81)}) {
    const UprightAxes axes = UprightAxesOf(R, Eigen::Vector3d(0.1, 0.2, 0.3), up);
    EXPECT_EQ(axes.vertical, 1);
    EXPECT_EQ(axes.longer, 2);
    EXPECT_EQ(axes.shorter, 0);
    const UprightAxes swapped = UprightAxesOf(R, Eigen::Vector3d(0.3, 0.2, 0.1), up);
    EXPECT_EQ(swapped.longer, 0);
    EXPECT_EQ(swapped.shorter, 2);
  }
  // Equal horizontal sizes: axis (vertical + 1) % 3 counts as the longer.
  const UprightAxes tie =
      UprightAxesOf(R, Eigen::Vector3d(0.2, 0.5, 0.2), Eigen::Vector3d::UnitZ());
  EXPECT_EQ(tie.longer, 2);
  EXPECT_EQ(tie.shorter, 0);
}

}  // namespace
}  // namespace ecgrasp::core
