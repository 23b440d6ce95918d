#include "ecgrasp/control/motion_check.h"

#include <vector>

#include <gtest/gtest.h>

#include "ecgrasp/control/jump_condition.h"

namespace ecgrasp::control {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

// Palm down: a half turn about W's x (H's z = -W's z, H's y = -W's y: F3 toward -W y).
Isometry3d PalmDown(const Vector3d& p) {
  Isometry3d X = Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(M_PI, Vector3d::UnitX()).toRotationMatrix();
  X.translation() = p;
  return X;
}

// approach at the start, then a positioning move 30 cm down along -z, fingers open at q.
HybridAutomaton Descend(double q) {
  HybridAutomaton a;
  a.X_WH_start = PalmDown(Vector3d(0.0, 0.0, 1.0));
  ControlMode approach;
  approach.name = "approach";
  approach.hand.proximal_rad = q;
  ControlMode down = approach;
  down.name = "positioning";
  down.kind = ModeKind::kPositioning;
  down.palm.waypoints = {Waypoint{PalmDown(Vector3d(0.0, 0.0, 0.7)), false}};
  a.modes = {approach, down};
  a.switches = {ControlSwitch{"a", 0, 1, {Clock{0.0}}, 0.0, ""},
                ControlSwitch{"b", 1, kSucceeded, {Clock{0.0}}, 0.0, ""}};
  return a;
}

const core::Obb kFarObject =
    core::Obb::AxisAligned(Vector3d(5.0, 5.0, 5.0), Vector3d::Ones() * 0.01);

TEST(MotionCheckTest, PointOnTheFingertipPathIsHitByThatFinger) {
  const HandGeometry hand;
  const double q = 0.3;
  const Eigen::Vector2d tip = hand.TipAt(q);  // (lateral, depth) in F3's plane
  // Halfway down, F3's tip centre is at W (0, -lateral, z_palm - depth).
  const Vector3d on_f3(0.0, -tip.x(), 0.85 - tip.y());
  const HybridAutomaton a = Descend(q);
  MotionHit hit = CheckFreeSpaceMotions(a, hand, {on_f3}, kFarObject);
  ASSERT_TRUE(hit.hit);
  EXPECT_EQ(hit.part, "F3");
  EXPECT_EQ(hit.mode, "positioning");
  EXPECT_TRUE(hit.p_W.isApprox(on_f3));
  EXPECT_EQ(DescribeHit(hit).rfind("F3 would touch the measured surface at (", 0), 0u)
      << DescribeHit(hit);
  EXPECT_EQ(DescribeHit(MotionHit{}), "");
  EXPECT_LT(std::abs(hit.p_WH.z() - 0.85), 0.02);
  // F1 and F2 at H's -y (W's +y) and x = -/+ finger_offset_x_m (H's x = W's x).
  const Vector3d on_f2(hand.finger_offset_x_m, tip.x(), 0.85 - tip.y());
  hit = CheckFreeSpaceMotions(a, hand, {on_f2}, kFarObject);
  ASSERT_TRUE(hit.hit);
  EXPECT_EQ(hit.part, "F2");
  // The palm housing, on the axis 4 cm behind the palm face (above it: +z in W).
  hit = CheckFreeSpaceMotions(a, hand, {Vector3d(0.0, 0.0, 0.74)}, kFarObject);
  ASSERT_TRUE(hit.hit);
  EXPECT_EQ(hit.part, "palm");
}

TEST(MotionCheckTest, PointsClearOfTheHandOrOnTheObjectAreNotHits) {
  const HandGeometry hand;
  const double q = 0.3;
  const Eigen::Vector2d tip = hand.TipAt(q);
  const HybridAutomaton a = Descend(q);
  // Beyond the fingertip by more than the finger's half width, below the end of the motion,
  // and between the fingers under the palm (where the object goes).
  const std::vector<Vector3d> clear = {
      Vector3d(0.0, -(tip.x() + hand.finger_half_width_m + 0.01), 0.85 - tip.y()),
      Vector3d(0.0, 0.0, 0.7 - tip.y() - hand.tip_radius_m - 0.03),
      Vector3d(0.0, 0.0, 0.65),
  };
  EXPECT_FALSE(CheckFreeSpaceMotions(a, hand, clear, kFarObject).hit);
  // A point on F3's path but inside the object box (with its margin) is the object.
  const Vector3d on_f3(0.0, -tip.x(), 0.85 - tip.y());
  const core::Obb object = core::Obb::AxisAligned(on_f3, Vector3d(0.02, 0.02, 0.02));
  EXPECT_FALSE(CheckFreeSpaceMotions(a, hand, {on_f3}, object).hit);
}

// A mode through two waypoints moves along both legs (as ExecutePlan runs it), not along the
// straight line between its entry and its end: down 30 cm, then 30 cm along +x. A point at
// the corner is hit; the point halfway along the shortcut is not. Relative waypoints are
// relative to the mode's entry pose.
TEST(MotionCheckTest, EveryLegOfAModeWithSeveralWaypointsIsChecked) {
  const HandGeometry hand;
  HybridAutomaton a = Descend(0.3);
  a.modes[1].palm.waypoints.push_back({PalmDown(Vector3d(0.3, 0.0, 0.7)), false});
  const std::vector<FreeSpaceMotion> legs = FreeSpaceMotions(a, 0.01);
  ASSERT_EQ(legs.size(), 3u);  // approach (holds), down, across
  EXPECT_EQ(legs[1].segment, 0);
  EXPECT_EQ(legs[2].segment, 1);
  EXPECT_TRUE(legs[2].X_from.translation().isApprox(Vector3d(0.0, 0.0, 0.7)));
  EXPECT_TRUE(legs[2].X_to.translation().isApprox(Vector3d(0.3, 0.0, 0.7)));
  const Vector3d corner(0.0, 0.0, 0.74);  // in the palm housing at the corner
  const Vector3d shortcut(0.15, 0.0, 0.89);
  EXPECT_EQ(CheckFreeSpaceMotions(a, hand, {corner}, kFarObject).part, "palm");
  EXPECT_FALSE(CheckFreeSpaceMotions(a, hand, {shortcut}, kFarObject).hit);

  // Two relative waypoints, each from the entry: the mode ends 10 cm below the entry, not 20.
  a.modes[1].palm.waypoints = {{Isometry3d(Eigen::Translation3d(0.0, 0.0, -0.05)), true},
                               {Isometry3d(Eigen::Translation3d(0.0, 0.0, -0.1)), true}};
  const std::vector<Isometry3d> ends = NominalEnds(a);
  EXPECT_NEAR(ends[1].translation().z(), 0.9, 1e-12);
}

TEST(MotionCheckTest, MotionsNoArmMakesAndBadStepsAreRejected) {
  const HandGeometry hand;
  HybridAutomaton a = Descend(0.3);
  EXPECT_THROW(CheckFreeSpaceMotions(a, hand, {}, kFarObject, 0.0), std::invalid_argument);
  EXPECT_THROW(CheckFreeSpaceMotions(a, hand, {}, kFarObject, 0.01, -1.0), std::invalid_argument);
  a.modes[1].palm.waypoints[0].X_WH.translation().x() = 1e5;  // a hand-edited start pose
  EXPECT_THROW(CheckFreeSpaceMotions(a, hand, {}, kFarObject), std::invalid_argument);
}

// Distance of p_H from the hand at pre-shape q (0 inside the palm box), from the geometry
// directly: the palm box and the fingers' two segments sampled finely.
double DistanceToHand(const HandGeometry& hand, double q, const Vector3d& p_H) {
  const Vector3d palm_center(0.0, 0.0, -0.04);
  double best =
      (((p_H - palm_center).cwiseAbs() - Vector3d(hand.palm_half_x_m, hand.palm_half_y_m, 0.04))
           .cwiseMax(0.0))
          .norm();
  const Eigen::Vector2d chain[3] = {Eigen::Vector2d(hand.knuckle_lateral_m, hand.knuckle_depth_m),
                                    hand.DistalJointAt(q), hand.TipAt(q)};
  for (int f = 0; f < 3; ++f) {
    const double fx = f == 0 ? -hand.finger_offset_x_m : f == 1 ? hand.finger_offset_x_m : 0.0;
    const double side = f == 2 ? 1.0 : -1.0;
    for (int s = 0; s < 2; ++s) {
      for (int i = 0; i <= 60; ++i) {
        const double t = i / 60.0;
        const Eigen::Vector2d c = (1 - t) * chain[s] + t * chain[s + 1];
        best = std::min(
            best, (p_H - Vector3d(fx, side * c.x(), c.y())).norm() - hand.finger_half_width_m);
      }
    }
  }
  return std::max(best, 0.0);
}

// Brute force over a grid of points around the motion: a point is hit exactly when the hand,
// moving straight down from z 1.0 to 0.7, comes within its volume (up to the check's 1 cm
// sampling along the motion and this test's sampling of the fingers).
TEST(MotionCheckTest, HitsAreThePointsTheHandSweeps) {
  const HandGeometry hand;
  const double q = 0.5;
  const HybridAutomaton a = Descend(q);
  int hits = 0;
  for (int ix = -5; ix <= 5; ++ix) {
    for (int iy = -6; iy <= 6; ++iy) {
      for (int iz = 0; iz <= 11; ++iz) {
        const Vector3d p(0.04 * ix, 0.04 * iy, 0.55 + 0.05 * iz);
        const MotionHit hit = CheckFreeSpaceMotions(a, hand, {p}, kFarObject);
        double nearest = 1.0;
        for (int k = 0; k <= 60; ++k) {
          const double h = 0.7 + 0.3 * k / 60.0;  // palm face height; H = (x, -y, h - z)
          nearest = std::min(nearest, DistanceToHand(hand, q, Vector3d(p.x(), -p.y(), h - p.z())));
        }
        if (nearest == 0.0) {
          EXPECT_TRUE(hit.hit) << p.transpose();
        }
        if (hit.hit) {
          EXPECT_LT(nearest, 0.006) << p.transpose();
        }
        hits += hit.hit ? 1 : 0;
      }
    }
  }
  EXPECT_GT(hits, 20);
}

}  // namespace
}  // namespace ecgrasp::control
