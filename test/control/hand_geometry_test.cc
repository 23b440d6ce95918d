#include "ecgrasp/control/hand_geometry.h"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "ecgrasp/robot/robot_model.h"

namespace ecgrasp::control {
namespace {

const std::string kUrdfDir = std::string(ECGRASP_DATA_DIR) + "/urdf/";

// The URDF's fingertip collision cylinder radius (bh_f*_distal, third collision) [m].
constexpr double kUrdfTipRadius_m = 0.0065;
// The proximal angles the comparisons sample [rad].
const std::vector<double> kProximalAngles_rad = {0.0, 0.1, 0.3, 0.5, 0.7330383, 1.0,
                                                 1.2, 1.5, 1.8, 2.0, 2.2,       2.4};
// Model vs URDF forward kinematics [m].
constexpr double kFkTolerance_m = 1e-3;

// One finger of the URDF, bh_palm -> bh_f<n>_tip, as the independent reference: the positions
// of its links in H (= bh_palm translated by palm_face_offset_m along its z), at spread 0.
class UrdfFinger {
 public:
  UrdfFinger(const std::string& urdf, int finger, double palm_face_offset_m)
      : model_(robot::RobotModel::FromUrdfFile(kUrdfDir + urdf, "bh_palm",
                                               "bh_f" + std::to_string(finger) + "_tip")),
        prefix_("bh_f" + std::to_string(finger) + "_"),
        p_PalmHo_(0.0, 0.0, palm_face_offset_m) {}

  const robot::RobotModel& model() const { return model_; }

  // p_H of link `suffix` (e.g. "tip", "distal") at proximal angle q, the distal joint following
  // the URDF's mimic.
  Eigen::Vector3d LinkInH(const std::string& suffix, double proximal_rad) const {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(model_.num_joints());
    q[model_.num_joints() - 1] = proximal_rad;  // the spread (F1, F2) comes first, at 0
    const std::vector<Eigen::Isometry3d> X_PalmL = model_.ForwardKinematics(q);
    const int index = model_.LinkIndex(prefix_ + suffix);
    return X_PalmL[static_cast<std::size_t>(index)].translation() - p_PalmHo_;
  }

 private:
  robot::RobotModel model_;
  std::string prefix_;
  Eigen::Vector3d p_PalmHo_;
};

// (lateral, depth) of a point of F3 (+y side) or of F1/F2 (-y side), in H.
Eigen::Vector2d PlanarF3(const Eigen::Vector3d& p_H) { return {p_H.y(), p_H.z()}; }
Eigen::Vector2d PlanarF1F2(const Eigen::Vector3d& p_H) { return {-p_H.y(), p_H.z()}; }

// Inner side of the fingertip (closest to H's z axis) along the closing axis [m].
double InnerSide(const UrdfFinger& f3, double proximal_rad) {
  return PlanarF3(f3.LinkInH("tip", proximal_rad)).x() - kUrdfTipRadius_m;
}
double Reach(const UrdfFinger& f3, double proximal_rad) {
  return PlanarF3(f3.LinkInH("tip", proximal_rad)).y() + kUrdfTipRadius_m;
}

class HandGeometryUrdfTest : public ::testing::TestWithParam<std::string> {};

TEST_P(HandGeometryUrdfTest, ChainsCoupleTheDistalJointByMimic) {
  const HandGeometry hand;
  const UrdfFinger f3(GetParam(), 3, hand.palm_face_offset_m);
  const UrdfFinger f1(GetParam(), 1, hand.palm_face_offset_m);
  // bh_f*_dist mimics bh_f*_prox inside the chain: one actuated flexion joint per finger.
  EXPECT_EQ(f3.model().joint_names(), std::vector<std::string>({"bh_f3_prox"}));
  EXPECT_EQ(f1.model().joint_names(), std::vector<std::string>({"bh_spread_1", "bh_f1_prox"}));
  // The model's proximal range is the URDF's.
  EXPECT_NEAR(hand.max_proximal_rad, f3.model().joint_limits()[0].upper, 1e-3);
  EXPECT_NEAR(hand.max_proximal_rad, f1.model().joint_limits()[1].upper, 1e-3);
  EXPECT_LE(hand.max_proximal_rad, f3.model().joint_limits()[0].upper);
}

TEST_P(HandGeometryUrdfTest, KnuckleIsTheProximalJointOrigin) {
  const HandGeometry hand;
  const UrdfFinger f3(GetParam(), 3, hand.palm_face_offset_m);
  const UrdfFinger f1(GetParam(), 1, hand.palm_face_offset_m);
  for (double q : {0.0, 1.0, 2.4}) {
    const Eigen::Vector3d p3_H = f3.LinkInH("proximal", q);
    EXPECT_NEAR(p3_H.x(), 0.0, 1e-12);
    EXPECT_NEAR(PlanarF3(p3_H).x(), hand.knuckle_lateral_m, 1e-9) << "q " << q;
    EXPECT_NEAR(PlanarF3(p3_H).y(), hand.knuckle_depth_m, 1e-9) << "q " << q;
    const Eigen::Vector3d p1_H = f1.LinkInH("proximal", q);
    EXPECT_NEAR(p1_H.x(), -hand.finger_offset_x_m, 1e-9);
    EXPECT_NEAR(PlanarF1F2(p1_H).x(), hand.knuckle_lateral_m, 1e-9) << "q " << q;
    EXPECT_NEAR(PlanarF1F2(p1_H).y(), hand.knuckle_depth_m, 1e-9) << "q " << q;
  }
}

TEST_P(HandGeometryUrdfTest, TipAndDistalJointMatchForwardKinematicsOfF3) {
  const HandGeometry hand;
  const UrdfFinger f3(GetParam(), 3, hand.palm_face_offset_m);
  for (double q : kProximalAngles_rad) {
    const Eigen::Vector3d tip_H = f3.LinkInH("tip", q);
    const Eigen::Vector3d distal_H = f3.LinkInH("distal", q);
    // F3 flexes in H's y-z plane.
    EXPECT_NEAR(tip_H.x(), 0.0, 1e-12) << "q " << q;
    EXPECT_NEAR(distal_H.x(), 0.0, 1e-12) << "q " << q;
    const Eigen::Vector2d tip = hand.TipAt(q);
    const Eigen::Vector2d distal = hand.DistalJointAt(q);
    EXPECT_NEAR(tip.x(), PlanarF3(tip_H).x(), kFkTolerance_m) << "q " << q;
    EXPECT_NEAR(tip.y(), PlanarF3(tip_H).y(), kFkTolerance_m) << "q " << q;
    EXPECT_NEAR(distal.x(), PlanarF3(distal_H).x(), kFkTolerance_m) << "q " << q;
    EXPECT_NEAR(distal.y(), PlanarF3(distal_H).y(), kFkTolerance_m) << "q " << q;
    EXPECT_NEAR(hand.ReachBeyondPalm(q), PlanarF3(tip_H).y() + kUrdfTipRadius_m, kFkTolerance_m)
        << "q " << q;
  }
}

TEST_P(HandGeometryUrdfTest, TipAndDistalJointMatchForwardKinematicsOfF1AndF2) {
  const HandGeometry hand;
  for (int finger : {1, 2}) {
    const UrdfFinger f(GetParam(), finger, hand.palm_face_offset_m);
    const double x_H = finger == 1 ? -hand.finger_offset_x_m : hand.finger_offset_x_m;
    for (double q : kProximalAngles_rad) {
      const Eigen::Vector3d tip_H = f.LinkInH("tip", q);
      const Eigen::Vector3d distal_H = f.LinkInH("distal", q);
      // At spread 0, F1 and F2 flex in planes parallel to H's y-z plane, mirrored to -y.
      EXPECT_NEAR(tip_H.x(), x_H, 1e-9) << "F" << finger << " q " << q;
      EXPECT_NEAR(distal_H.x(), x_H, 1e-9) << "F" << finger << " q " << q;
      const Eigen::Vector2d tip = hand.TipAt(q);
      const Eigen::Vector2d distal = hand.DistalJointAt(q);
      EXPECT_NEAR(tip.x(), PlanarF1F2(tip_H).x(), kFkTolerance_m) << "F" << finger << " q " << q;
      EXPECT_NEAR(tip.y(), PlanarF1F2(tip_H).y(), kFkTolerance_m) << "F" << finger << " q " << q;
      EXPECT_NEAR(distal.x(), PlanarF1F2(distal_H).x(), kFkTolerance_m)
          << "F" << finger << " q " << q;
      EXPECT_NEAR(distal.y(), PlanarF1F2(distal_H).y(), kFkTolerance_m)
          << "F" << finger << " q " << q;
    }
  }
}

TEST_P(HandGeometryUrdfTest, LinkLengthsAreTheUrdfs) {
  const HandGeometry hand;
  const UrdfFinger f3(GetParam(), 3, hand.palm_face_offset_m);
  for (double q : {0.0, 1.3}) {
    const Eigen::Vector3d knuckle_H = f3.LinkInH("proximal", q);
    const Eigen::Vector3d distal_H = f3.LinkInH("distal", q);
    const Eigen::Vector3d tip_H = f3.LinkInH("tip", q);
    EXPECT_NEAR((distal_H - knuckle_H).norm(), hand.proximal_length_m, 1e-9);
    EXPECT_NEAR((tip_H - distal_H).norm(), hand.distal_length_m, 1e-9);
  }
}

INSTANTIATE_TEST_SUITE_P(Urdfs, HandGeometryUrdfTest,
                         ::testing::Values("bh262.urdf", "wam7_bh262.urdf"));

TEST(HandGeometryTest, PalmFaceIsBehindTheKnuckleAxisByTheModelsDepth) {
  // H's origin sits palm_face_offset_m in front of bh_palm; the F3 flexion axis (URDF
  // bh_f3_prox origin z 0.0754) is knuckle_depth_m from it.
  const HandGeometry hand;
  EXPECT_NEAR(hand.palm_face_offset_m + hand.knuckle_depth_m, 0.0754, 1e-12);
  // The palm plate (collision box centre z 0.07243, 0.012 thick): its face at 0.07843.
  EXPECT_NEAR(hand.palm_face_offset_m, 0.07243 + 0.5 * 0.012, 1e-4);
}

TEST(HandGeometryTest, CoupledDistalJointStaysWithinItsUrdfRange) {
  const HandGeometry hand;
  const robot::RobotModel full =
      robot::RobotModel::FromUrdfFile(kUrdfDir + "bh262.urdf", "bh_f3_proximal", "bh_f3_distal");
  // With the proximal link as the base, the distal joint is an ordinary joint with its limits.
  ASSERT_EQ(full.joint_names(), std::vector<std::string>({"bh_f3_dist"}));
  EXPECT_LE(hand.distal_coupling * hand.max_proximal_rad, full.joint_limits()[0].upper);
  EXPECT_NEAR(hand.distal_coupling, 0.3333, 1e-4);
}

TEST(HandGeometryTest, CagingPreshapeIsTheLastAngleThatStillClearsTheObject) {
  const HandGeometry hand;
  const UrdfFinger f3("bh262.urdf", 3, hand.palm_face_offset_m);
  constexpr double kStep_rad = 0.01;
  // Slack for the URDF's mimic multiplier 0.3333 vs the model's 1/3 (a few micrometres).
  constexpr double kSlack_m = 2e-5;
  for (double half_width : {0.0, 0.01, 0.02, 0.035, 0.05, 0.07, 0.09}) {
    for (double gap : {0.0, 0.005, 0.015}) {
      const double q = CagingPreshape(hand, half_width, gap);
      const double needed = half_width + gap;
      SCOPED_TRACE("half width " + std::to_string(half_width) + ", gap " + std::to_string(gap) +
                   ", preshape " + std::to_string(q));
      ASSERT_GE(q, 0.0);
      ASSERT_LE(q, hand.max_proximal_rad);
      // A multiple of the step.
      EXPECT_NEAR(q / kStep_rad, std::round(q / kStep_rad), 1e-6);
      // Brute force over the grid: every angle up to q clears the object, the next does not.
      if (InnerSide(f3, 0.0) < needed - kSlack_m) {
        EXPECT_EQ(q, 0.0);
        continue;
      }
      for (double p = 0.0; p <= q + 1e-9; p += kStep_rad) {
        EXPECT_GE(InnerSide(f3, p), needed - kSlack_m) << "p " << p;
      }
      if (q + kStep_rad <= hand.max_proximal_rad) {
        EXPECT_LT(InnerSide(f3, q + kStep_rad), needed + kSlack_m);
      }
    }
  }
}

TEST(HandGeometryTest, CagingPreshapeIsFullyOpenForAWideObject) {
  const HandGeometry hand;
  // The open fingertips' inner sides are 0.05 + 0.07 + 0.05 cos(0.733) - 0.0065 ≈ 0.15 out.
  EXPECT_EQ(CagingPreshape(hand, 0.2, 0.0), 0.0);
  EXPECT_EQ(CagingPreshape(hand, 0.14, 0.015), 0.0);
}

TEST(HandGeometryTest, SlidingPreshapeReachesTheDepthAndClearsTheWidth) {
  const HandGeometry hand;
  const UrdfFinger f3("bh262.urdf", 3, hand.palm_face_offset_m);
  constexpr double kStep_rad = 0.01;
  constexpr double kSlack_m = 2e-5;
  int found = 0;
  for (double half_width : {0.0, 0.02, 0.04, 0.06}) {
    for (double depth : {0.0, 0.02, 0.04, 0.06, 0.08, 0.1}) {
      const double gap = 0.01;
      const double q = SlidingPreshape(hand, half_width, gap, depth);
      SCOPED_TRACE("half width " + std::to_string(half_width) + ", depth " + std::to_string(depth) +
                   ", preshape " + std::to_string(q));
      // Brute force: the smallest grid angle whose tip reaches the depth, all angles up to it
      // clearing the object.
      double expected = -1.0;
      for (double p = 0.0; p <= hand.max_proximal_rad; p += kStep_rad) {
        if (InnerSide(f3, p) < half_width + gap) break;
        if (Reach(f3, p) >= depth) {
          expected = p;
          break;
        }
      }
      if (expected < 0.0) {
        EXPECT_EQ(q, -1.0);
        continue;
      }
      ++found;
      ASSERT_GE(q, 0.0);
      EXPECT_NEAR(q, expected, kStep_rad + 1e-9);
      EXPECT_GE(Reach(f3, q), depth - kSlack_m);
      EXPECT_GE(InnerSide(f3, q), half_width + gap - kSlack_m);
      if (q > 0.0) {
        EXPECT_LT(Reach(f3, q - kStep_rad), depth + kSlack_m);
      }
    }
  }
  EXPECT_GT(found, 10);
}

TEST(HandGeometryTest, SlidingPreshapeIsImpossibleForAWideObjectOrAnUnreachableDepth) {
  const HandGeometry hand;
  // Wider than the open hand.
  EXPECT_EQ(SlidingPreshape(hand, 0.2, 0.01, 0.02), -1.0);
  // Deeper than the finger reaches (proximal + distal < 0.12 m).
  EXPECT_EQ(SlidingPreshape(hand, 0.0, 0.0, 0.5), -1.0);
  // Reachable alone (fingers at ~90 deg reach ~0.1 m), but the tips would close inside the
  // object's half width by then.
  EXPECT_EQ(SlidingPreshape(hand, 0.08, 0.01, 0.1), -1.0);
}

TEST(HandGeometryTest, DefaultsAreValid) {
  const HandGeometry hand;
  std::string error = "stale";
  EXPECT_TRUE(hand.IsValid(&error));
  EXPECT_EQ(error, "");
  EXPECT_TRUE(hand.IsValid());
}

TEST(HandGeometryTest, IsValidNamesTheBadField) {
  const double kNan = std::numeric_limits<double>::quiet_NaN();
  const double kInf = std::numeric_limits<double>::infinity();
  struct Case {
    const char* field;
    double HandGeometry::*member;
    double value;
  };
  const std::vector<Case> cases = {
      {"proximal_length_m", &HandGeometry::proximal_length_m, -0.07},
      {"proximal_length_m", &HandGeometry::proximal_length_m, 0.0},
      {"distal_length_m", &HandGeometry::distal_length_m, -0.05},
      {"tip_radius_m", &HandGeometry::tip_radius_m, 0.0},
      {"palm_half_x_m", &HandGeometry::palm_half_x_m, -1.0},
      {"palm_half_y_m", &HandGeometry::palm_half_y_m, kNan},
      {"knuckle_lateral_m", &HandGeometry::knuckle_lateral_m, -0.05},
      {"knuckle_depth_m", &HandGeometry::knuckle_depth_m, kNan},
      {"palm_face_offset_m", &HandGeometry::palm_face_offset_m, kInf},
      {"finger_offset_x_m", &HandGeometry::finger_offset_x_m, kNan},
      {"distal_prebend_rad", &HandGeometry::distal_prebend_rad, kInf},
      {"distal_coupling", &HandGeometry::distal_coupling, kNan},
      {"finger_half_width_m", &HandGeometry::finger_half_width_m, 0.0},
      {"max_proximal_rad", &HandGeometry::max_proximal_rad, -1.0},
  };
  for (const Case& c : cases) {
    HandGeometry hand;
    hand.*c.member = c.value;
    std::string error;
    EXPECT_FALSE(hand.IsValid(&error)) << c.field << " = " << c.value;
    EXPECT_NE(error.find(c.field), std::string::npos) << error;
    EXPECT_FALSE(hand.IsValid());
  }
}

}  // namespace
}  // namespace ecgrasp::control
