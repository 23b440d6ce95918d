#include "ecgrasp/robot/collision_check.h"

#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "ecgrasp/control/jump_condition.h"
#include "ecgrasp/control/motion_check.h"

namespace ecgrasp::robot {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

const std::string kUrdf = std::string(ECGRASP_DATA_DIR) + "/urdf/wam7_bh262.urdf";

Isometry3d RandomPose(std::mt19937_64& rng, double spread) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Isometry3d X = Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
  X.translation() = spread * Vector3d(u(rng), u(rng), u(rng));
  return X;
}

// Brute force, the reference of the octree check: a point inside the box is in an occupied
// leaf that the box touches, so FCL must report a collision; and a leaf the box touches holds
// a point at most a leaf's diagonal (sqrt(3) r) from the box, so with no point in the box grown
// by that, FCL must report none.
TEST(OccupancyMapTest, BoxCollisionsAgreeWithPointInBoxBruteForce) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  std::vector<Vector3d> points;
  for (int i = 0; i < 400; ++i) points.emplace_back(u(rng), u(rng), u(rng));
  const double r = 0.01;
  const OccupancyMap map = OccupancyMap::FromPoints(points, r);
  EXPECT_GT(map.num_occupied_leaves(), 350u);  // 400 points, hardly two in one 1 cm leaf
  int inside = 0, clear = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const Isometry3d X_WS = RandomPose(rng, 0.35);
    std::uniform_real_distribution<double> size(0.005, 0.06);
    const Vector3d h(size(rng), size(rng), size(rng));
    bool point_inside = false, point_near = false;
    for (const Vector3d& p : points) {
      const Vector3d a = (X_WS.inverse() * p).cwiseAbs();
      point_inside |= (a.array() <= h.array()).all();
      point_near |= (a.array() <= h.array() + std::sqrt(3.0) * r).all();
    }
    const std::optional<Vector3d> hit = map.CollideBox(X_WS, h);
    if (point_inside) {
      ++inside;
      EXPECT_TRUE(hit.has_value()) << "trial " << trial;
    }
    if (!point_near) {
      ++clear;
      EXPECT_FALSE(hit.has_value()) << "trial " << trial;
    }
    if (hit) {
      // FCL's contact lies in the grown box too.
      const Vector3d a = (X_WS.inverse() * *hit).cwiseAbs();
      EXPECT_TRUE((a.array() <= h.array() + std::sqrt(3.0) * r).all()) << "trial " << trial;
    }
  }
  EXPECT_GT(inside, 100);  // both cases are exercised
  EXPECT_GT(clear, 500);
}

TEST(OccupancyMapTest, CapsuleCylinderAndSphereCollisionsAgreeWithBruteForce) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  std::vector<Vector3d> points;
  for (int i = 0; i < 300; ++i) points.emplace_back(u(rng), u(rng), u(rng));
  const double r = 0.01, grow = std::sqrt(3.0) * r;
  const OccupancyMap map = OccupancyMap::FromPoints(points, r);
  int inside = 0, clear = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Isometry3d X = RandomPose(rng, 0.3);
    std::uniform_real_distribution<double> size(0.005, 0.05);
    const double radius = size(rng), length = 2.0 * size(rng);
    const int kind = trial % 3;  // capsule, cylinder, sphere along X's z
    auto distance = [&](const Vector3d& p_W) {
      const Vector3d p = X.inverse() * p_W;
      const double radial = std::hypot(p.x(), p.y());
      if (kind == 0) {
        const double z = std::clamp(p.z(), -0.5 * length, 0.5 * length);
        return std::max(0.0, (p - Vector3d(0, 0, z)).norm() - radius);
      }
      if (kind == 1) {
        const double dr = std::max(0.0, radial - radius);
        const double dz = std::max(0.0, std::abs(p.z()) - 0.5 * length);
        return std::hypot(dr, dz);
      }
      return std::max(0.0, p.norm() - radius);
    };
    double nearest = 1e9;
    for (const Vector3d& p : points) nearest = std::min(nearest, distance(p));
    const Vector3d a = X * Vector3d(0, 0, -0.5 * length), b = X * Vector3d(0, 0, 0.5 * length);
    const std::optional<Vector3d> hit = kind == 0   ? map.CollideCapsule(a, b, radius)
                                        : kind == 1 ? map.CollideCylinder(X, radius, length)
                                                    : map.CollideSphere(X.translation(), radius);
    if (nearest == 0.0) {
      ++inside;
      EXPECT_TRUE(hit.has_value()) << "trial " << trial << " kind " << kind;
    }
    if (nearest > grow) {
      ++clear;
      EXPECT_FALSE(hit.has_value()) << "trial " << trial << " kind " << kind;
    }
  }
  EXPECT_GT(inside, 30);
  EXPECT_GT(clear, 300);
}

TEST(OccupancyMapTest, ObjectPointsBadPointsAndBadParameters) {
  const core::Obb object = core::Obb::AxisAligned(Vector3d(0.5, 0, 0), Vector3d(0.05, 0.05, 0.05));
  const double nan = std::nan("");
  const OccupancyMap map =
      OccupancyMap::FromPoints({Vector3d(0.5, 0, 0), Vector3d(0.5, 0, 0.055), Vector3d(nan, 0, 0),
                                Vector3d(1e9, 0, 0), Vector3d(0.0, 0.0, 0.0)},
                               0.01, object, 0.01);
  EXPECT_EQ(map.num_occupied_leaves(), 1u);  // only the origin's point is an obstacle
  EXPECT_FALSE(map.CollideSphere(Vector3d(0.5, 0, 0), 0.04).has_value());
  EXPECT_TRUE(map.CollideSphere(Vector3d(0.0, 0, 0), 0.01).has_value());
  EXPECT_FALSE(OccupancyMap().CollideSphere(Vector3d::Zero(), 1.0).has_value());
  EXPECT_THROW(OccupancyMap::FromPoints({}, 0.0), std::invalid_argument);
  EXPECT_THROW(OccupancyMap::FromPoints({}, nan), std::invalid_argument);
  EXPECT_THROW(OccupancyMap::FromPoints({}, 0.01, std::nullopt, -1.0), std::invalid_argument);
}

// Palm down (H's z = -W's z), at p.
Isometry3d PalmDown(const Vector3d& p) {
  Isometry3d X = Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(M_PI, Vector3d::UnitX()).toRotationMatrix();
  X.translation() = p;
  return X;
}

// approach at the start, then a positioning move down from z0 to z1, fingers open at q.
control::HybridAutomaton Descend(const Vector3d& start, double z1, double q) {
  using control::ControlMode;
  control::HybridAutomaton a;
  a.X_WH_start = PalmDown(start);
  ControlMode approach;
  approach.name = "approach";
  approach.hand.proximal_rad = q;
  ControlMode down = approach;
  down.name = "positioning";
  down.kind = control::ModeKind::kPositioning;
  down.palm.waypoints = {control::Waypoint{PalmDown(Vector3d(start.x(), start.y(), z1)), false}};
  a.modes = {approach, down};
  a.switches = {
      control::ControlSwitch{"a", 0, 1, {control::Clock{0.0}}, 0.0, ""},
      control::ControlSwitch{"b", 1, control::kSucceeded, {control::Clock{0.0}}, 0.0, ""}};
  return a;
}

// The hand's sweep with single obstacle points on a grid, against the brute-force check
// (control::CheckFreeSpaceMotions, point in palm box or finger capsule): its hits are hits here,
// and a hit here is a point at most a leaf's diagonal (plus the 1 cm stepping) from the hand.
TEST(MotionCollisionCheckerTest, HandSweepAgreesWithBruteForce) {
  const control::HandGeometry hand;
  const control::HybridAutomaton a = Descend(Vector3d(0, 0, 1.0), 0.7, 0.5);
  const core::Obb far = core::Obb::AxisAligned(Vector3d(5, 5, 5), Vector3d::Ones() * 0.01);
  int hits = 0, both = 0;
  for (int ix = -4; ix <= 4; ++ix) {
    for (int iy = -5; iy <= 5; ++iy) {
      for (int iz = 0; iz <= 8; ++iz) {
        const Vector3d p(0.045 * ix + 0.003, 0.045 * iy + 0.002, 0.56 + 0.06 * iz + 0.001);
        const MotionCollisionChecker fcl(OccupancyMap::FromPoints({p}, 0.01), hand);
        const control::MotionHit brute = control::CheckFreeSpaceMotions(a, hand, {p}, far);
        const control::MotionHit hit = fcl.Check(a);
        if (brute.hit) {
          EXPECT_TRUE(hit.hit) << p.transpose();
          ++both;
        }
        if (hit.hit) {
          ++hits;
          EXPECT_LT((hit.p_W - p).norm(), 0.05) << p.transpose();
          // Grown by a leaf's diagonal and the step, the brute-force hand holds the point.
          control::HandGeometry grown = hand;
          grown.finger_half_width_m += std::sqrt(3.0) * 0.01 + 0.01;
          grown.palm_half_x_m += std::sqrt(3.0) * 0.01 + 0.01;
          grown.palm_half_y_m += std::sqrt(3.0) * 0.01 + 0.01;
          const control::HybridAutomaton wider = Descend(Vector3d(0, 0, 1.03), 0.67, 0.5);
          EXPECT_TRUE(control::CheckFreeSpaceMotions(wider, grown, {p}, far).hit)
              << p.transpose() << " (" << hit.part << ")";
        }
      }
    }
  }
  EXPECT_GT(both, 10);
  EXPECT_GE(hits, both);
}

// A 5 cm cube of points around `center`, 1 cm apart.
std::vector<Vector3d> Cube(const Vector3d& center) {
  std::vector<Vector3d> cube;
  for (int i = -2; i <= 2; ++i) {
    for (int j = -2; j <= 2; ++j) {
      for (int k = -2; k <= 2; ++k) cube.push_back(center + 0.01 * Vector3d(i, j, k));
    }
  }
  return cube;
}

// Where the WAM's elbow (wam_link4) is at a branch's start, by forward kinematics.
Vector3d ElbowAtStart(const RobotModel& model, const Isometry3d& X_WBase, const ArmBranch& b) {
  return X_WBase * model.ForwardKinematics(b.q_start)[model.LinkIndex("wam_link4")].translation();
}

// Obstacles where the WAM's elbow is (from the test's own IK and forward kinematics): the
// hand's path is free, the arm is not. With one branch's elbow blocked the check runs the arm
// on another; with every branch's blocked it names an arm link and the place.
TEST(MotionCollisionCheckerTest, ArmLinkInAnObstacleIsNamed) {
  const RobotModel model = RobotModel::FromUrdfFile(kUrdf);
  const control::HandGeometry hand;
  Isometry3d X_WBase = Isometry3d::Identity();
  X_WBase.translation() = Vector3d(0.2, 0.1, 0.0);
  const control::HybridAutomaton a = Descend(Vector3d(0.8, 0.1, 0.45), 0.25, 0.3);
  const Isometry3d X_HPalm(Eigen::Translation3d(0, 0, -a.palm_face_offset_m));
  std::vector<Isometry3d> targets;
  for (const Isometry3d& X : control::NominalEnds(a)) {
    targets.push_back(X_WBase.inverse() * X * X_HPalm);
  }
  const std::vector<ArmBranch> branches =
      SolveArmBranches(model, X_WBase.inverse() * a.X_WH_start * X_HPalm, targets);
  ASSERT_GE(branches.size(), 2u);
  // The best first is SolveArmBranch's; each configuration puts the palm where asked
  // (forward kinematics, independently); the branches start apart.
  const ArmBranch branch =
      SolveArmBranch(model, X_WBase.inverse() * a.X_WH_start * X_HPalm, targets);
  EXPECT_TRUE(branch.q_start.isApprox(branches.front().q_start));
  for (std::size_t k = 0; k < branches.size(); ++k) {
    ASSERT_TRUE(branches[k].reached_all()) << k;
    ASSERT_EQ(branches[k].q_targets.size(), a.modes.size());
    EXPECT_TRUE(model.EndPose(branches[k].q_targets.back()).isApprox(targets.back(), 1e-3)) << k;
    for (std::size_t j = 0; j < k; ++j) {
      EXPECT_GE((branches[k].q_start - branches[j].q_start).cwiseAbs().maxCoeff(), 1e-3);
    }
  }
  auto elbow_of = [&](const ArmBranch& b) { return ElbowAtStart(model, X_WBase, b); };
  const Vector3d elbow = elbow_of(branches.front());
  ASSERT_GT((elbow - a.X_WH_start.translation()).norm(), 0.3);
  const std::vector<Vector3d> cube = Cube(elbow);
  const OccupancyMap map = OccupancyMap::FromPoints(cube, 0.01);
  EXPECT_FALSE(MotionCollisionChecker(map, hand).Check(a).hit);
  const MotionCollisionChecker arm(map, hand, model, kUrdf, X_WBase);
  EXPECT_TRUE(arm.checks_arm());
  // The best branch's elbow is in the cube: another branch is free, its elbow clear of it.
  const control::MotionHit other = arm.Check(a);
  EXPECT_FALSE(other.hit) << control::DescribeHit(other);
  ASSERT_GT(other.arm_branch, 0);
  ASSERT_LT(other.arm_branch, static_cast<int>(branches.size()));
  EXPECT_GT((elbow_of(branches[static_cast<std::size_t>(other.arm_branch)]) - elbow).norm(), 0.02);
  // Every branch's elbow blocked: the best branch's hit, an arm link where its elbow is.
  std::vector<Vector3d> all;
  for (const ArmBranch& b : branches) {
    const std::vector<Vector3d> c = Cube(elbow_of(b));
    all.insert(all.end(), c.begin(), c.end());
  }
  const control::MotionHit hit =
      MotionCollisionChecker(OccupancyMap::FromPoints(all, 0.01), hand, model, kUrdf, X_WBase)
          .Check(a);
  ASSERT_TRUE(hit.hit);
  EXPECT_EQ(hit.arm_branch, 0);
  EXPECT_TRUE(hit.part == "wam_link3" || hit.part == "wam_link4") << hit.part;
  EXPECT_EQ(hit.mode, "approach");  // the first free-space motion already starts there
  EXPECT_LT((hit.p_W - elbow).cwiseAbs().maxCoeff(), 0.02 + std::sqrt(3.0) * 0.01);
  // Moved away, the same cube is no obstacle.
  std::vector<Vector3d> away = cube;
  for (Vector3d& p : away) p += Vector3d(0.0, 0.0, 1.5);
  const control::MotionHit free =
      MotionCollisionChecker(OccupancyMap::FromPoints(away, 0.01), hand, model, kUrdf, X_WBase)
          .Check(a);
  EXPECT_FALSE(free.hit);
  EXPECT_EQ(free.arm_branch, 0);
}

// CheckStart judges the approach only: an obstacle where the hand goes down later is no hit
// for it (Check's is), one at the start is, for the hand and, every branch's elbow blocked
// (the elbows placed by forward kinematics, independently), for the arm.
TEST(MotionCollisionCheckerTest, CheckStartJudgesTheApproachOnly) {
  const RobotModel model = RobotModel::FromUrdfFile(kUrdf);
  const control::HandGeometry hand;
  Isometry3d X_WBase = Isometry3d::Identity();
  X_WBase.translation() = Vector3d(0.2, 0.1, 0.0);
  const control::HybridAutomaton a = Descend(Vector3d(0.8, 0.1, 0.45), 0.25, 0.3);
  // 11 to 15 cm below the start, where the positioning takes the palm.
  const OccupancyMap below = OccupancyMap::FromPoints(Cube(Vector3d(0.8, 0.1, 0.32)), 0.01);
  const MotionCollisionChecker hand_only(below, hand);
  EXPECT_TRUE(hand_only.Check(a).hit);
  EXPECT_EQ(hand_only.Check(a).mode, "positioning");
  EXPECT_FALSE(hand_only.CheckStart(a).hit) << control::DescribeHit(hand_only.CheckStart(a));
  const MotionCollisionChecker with_arm(below, hand, model, kUrdf, X_WBase);
  EXPECT_TRUE(with_arm.Check(a).hit);
  const control::MotionHit start = with_arm.CheckStart(a);
  ASSERT_FALSE(start.hit) << control::DescribeHit(start);
  // At the start, in the palm.
  const OccupancyMap at_start = OccupancyMap::FromPoints({Vector3d(0.8, 0.1, 0.45 + 0.01)}, 0.01);
  const control::MotionHit palm = MotionCollisionChecker(at_start, hand).CheckStart(a);
  EXPECT_TRUE(palm.hit);
  EXPECT_EQ(palm.part, "palm");
  EXPECT_EQ(palm.mode, "approach");
  // Every start branch's elbow blocked: an arm link, where an elbow is.
  const Isometry3d X_HPalm(Eigen::Translation3d(0, 0, -a.palm_face_offset_m));
  const Isometry3d X_BW = X_WBase.inverse();
  const std::vector<ArmBranch> branches = SolveArmBranches(
      model, X_BW * a.X_WH_start * X_HPalm, {X_BW * control::NominalEnds(a).front() * X_HPalm});
  ASSERT_GE(branches.size(), 2u);
  ASSERT_GE(start.arm_branch, 0);
  ASSERT_LT(start.arm_branch, static_cast<int>(branches.size()));
  std::vector<Vector3d> elbows;
  for (const ArmBranch& b : branches) {
    const std::vector<Vector3d> c = Cube(ElbowAtStart(model, X_WBase, b));
    elbows.insert(elbows.end(), c.begin(), c.end());
  }
  const control::MotionHit arm =
      MotionCollisionChecker(OccupancyMap::FromPoints(elbows, 0.01), hand, model, kUrdf, X_WBase)
          .CheckStart(a);
  ASSERT_TRUE(arm.hit);
  EXPECT_TRUE(arm.part == "wam_link3" || arm.part == "wam_link4") << arm.part;
  EXPECT_EQ(arm.mode, "approach");
  // The best branch's elbow alone blocked: another branch is free, its elbow clear of it.
  const Vector3d elbow0 = ElbowAtStart(model, X_WBase, branches.front());
  const control::MotionHit other =
      MotionCollisionChecker(OccupancyMap::FromPoints(Cube(elbow0), 0.01), hand, model, kUrdf,
                             X_WBase)
          .CheckStart(a);
  EXPECT_FALSE(other.hit) << control::DescribeHit(other);
  ASSERT_GT(other.arm_branch, 0);
  const ArmBranch& free_branch = branches[static_cast<std::size_t>(other.arm_branch)];
  EXPECT_GT((ElbowAtStart(model, X_WBase, free_branch) - elbow0).norm(), 0.02);
  // Without an arm the same points are free for the hand.
  EXPECT_FALSE(
      MotionCollisionChecker(OccupancyMap::FromPoints(elbows, 0.01), hand).CheckStart(a).hit);
}

TEST(MotionCollisionCheckerTest, LinkShapesAndBadInput) {
  const RobotModel model = RobotModel::FromUrdfFile(kUrdf);
  const std::vector<LinkShape> shapes = ArmLinkShapes(model, kUrdf);
  // wam_link1..7 carry 8 primitives in the URDF (link 4 has two); base and palm are not arm.
  EXPECT_EQ(shapes.size(), 8u);
  for (const LinkShape& s : shapes) {
    EXPECT_NE(s.link, "wam_base");
    EXPECT_NE(s.link, "bh_palm");
    EXPECT_EQ(model.link_names()[static_cast<std::size_t>(s.link_index)], s.link);
  }
  EXPECT_THROW(ArmLinkShapes(model, "/nonexistent.urdf"), std::runtime_error);
  CollisionCheckOptions bad;
  bad.step_m = 0.0;
  EXPECT_THROW(MotionCollisionChecker(OccupancyMap(), control::HandGeometry(), bad),
               std::invalid_argument);
}

}  // namespace
}  // namespace ecgrasp::robot
