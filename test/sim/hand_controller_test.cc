#include "ecgrasp/sim/hand_controller.h"

#include <cmath>

#include <gtest/gtest.h>

#include "ecgrasp/scene/scene.h"
#include "ecgrasp/sim/arm_controller.h"
#include "ecgrasp/sim/control_loop.h"
#include "ecgrasp/sim/world.h"

namespace ecgrasp::sim {
namespace {

const std::string kUrdf = std::string(ECGRASP_DATA_DIR) + "/urdf/wam7_bh262.urdf";
const Eigen::VectorXd kArmUp = (Eigen::VectorXd(7) << 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0).finished();

scene::Scene EmptyScene() {
  scene::Scene scene;
  scene.object.extents_m = Eigen::Vector3d(0.05, 0.05, 0.05);
  scene.object.X_WO.translation() = Eigen::Vector3d(2.0, 2.0, 0.025);
  scene::Primitive floor;
  floor.name = "floor";
  floor.type = scene::PrimitiveType::kPlane;
  scene.primitives.push_back(floor);
  return scene;
}

void Simulate(World& world, ArmController& arm, HandController& hand, double seconds) {
  ControlLoop(world, arm, hand).Run(seconds);
}

// In free air every finger closes coupled (distal = proximal / 3) to the proximal limit.
TEST(HandControllerTest, ClosesCoupledInFreeAirAndSpreads) {
  const auto world = World::Create(EmptyScene(), kUrdf);
  world->ResetArm(kArmUp);
  ArmController arm;
  arm.SetJointTarget(kArmUp);
  HandController hand;
  hand.SetSpread(0.6);
  hand.Close(1.0);
  double worst_coupling = 0.0;
  for (int i = 0; i < 60; ++i) {  // 3 s at 1 rad/s: past the 2.44 rad limit
    Simulate(*world, arm, hand, 0.05);
    const Eigen::VectorXd q = world->HandPositions();
    for (int f = 0; f < 3; ++f) {
      worst_coupling = std::max(worst_coupling, std::abs(q[5 + f] - q[2 + f] / 3.0));
    }
  }
  const Eigen::VectorXd q = world->HandPositions();
  const Eigen::VectorXd upper = world->HandUpperLimits();
  EXPECT_LT(worst_coupling, 0.02);
  for (int f = 0; f < 3; ++f) {
    EXPECT_NEAR(q[2 + f], upper[2 + f], 0.01) << "finger " << f;
    EXPECT_EQ(hand.phase(f), HandController::FingerPhase::kCoupled);
  }
  EXPECT_NEAR(q[0], 0.6, 0.01);
  EXPECT_NEAR(q[1], 0.6, 0.01);
  hand.Open();
  Simulate(*world, arm, hand, 2.0);
  EXPECT_LT(world->HandPositions().tail<6>().cwiseAbs().maxCoeff(), 0.01);
  for (int f = 0; f < 3; ++f) EXPECT_EQ(hand.phase(f), HandController::FingerPhase::kOpen);
}

// A fixed obstacle in the path of F3's proximal link: the link stops on it, breaks away, and
// the distal link keeps closing beyond the 1/3 coupling; F1 and F2 close normally.
TEST(HandControllerTest, ProximalStopsOnContactAndDistalKeepsClosing) {
  scene::Scene scene = EmptyScene();
  // The palm pose with the arm straight up, from a world without the obstacle.
  const Eigen::Isometry3d X_WPalm = [&] {
    const auto probe = World::Create(scene, kUrdf);
    probe->ResetArm(kArmUp);
    return probe->PalmPose();
  }();
  scene::Primitive obstacle;
  obstacle.name = "obstacle";
  obstacle.type = scene::PrimitiveType::kBox;
  obstacle.extents_m = Eigen::Vector3d(0.03, 0.02, 0.02);
  // In bh_palm: beside F3's knuckle (y = 0.05, z = 0.075), 4 cm out and 3 cm in front.
  obstacle.X_WP = X_WPalm * Eigen::Translation3d(0.0, 0.09, 0.115);
  scene.primitives.push_back(obstacle);
  const auto world = World::Create(scene, kUrdf);
  world->ResetArm(kArmUp);
  ArmController arm;
  arm.SetJointTarget(kArmUp);
  HandController hand;
  hand.Close(1.0);
  Simulate(*world, arm, hand, 2.5);
  const Eigen::VectorXd q = world->HandPositions();
  const Eigen::VectorXd upper = world->HandUpperLimits();
  EXPECT_EQ(hand.phase(2), HandController::FingerPhase::kBrokenAway);
  EXPECT_LT(q[4], 1.2);               // F3 proximal stopped early
  EXPECT_GT(q[7] - q[4] / 3.0, 0.1);  // F3 distal went on alone
  EXPECT_GT(world->HandEnvironmentContacts(), 0);
  for (int f = 0; f < 2; ++f) {
    EXPECT_NEAR(q[2 + f], upper[2 + f], 0.01) << "finger " << f;
    EXPECT_EQ(hand.phase(f), HandController::FingerPhase::kCoupled);
  }
  std::printf("F3 proximal %.3f rad, distal %.3f rad (coupled would be %.3f)\n", q[4], q[7],
              q[4] / 3.0);
}

TEST(HandControllerTest, RejectsBadInput) {
  HandParams params;
  params.stall_time_s = 0.0;
  EXPECT_THROW(HandController{params}, std::invalid_argument);
  for (double HandParams::*field :
       {&HandParams::worm_hold_torque_Nm, &HandParams::backdrive_slack_rad}) {
    HandParams bad;
    bad.*field = -1.0;
    std::string error;
    EXPECT_FALSE(bad.IsValid(&error));
    EXPECT_THROW(HandController{bad}, std::invalid_argument);
  }
  HandController hand;
  EXPECT_THROW(hand.Close(0.0), std::invalid_argument);
  EXPECT_THROW(hand.Close(std::nan("")), std::invalid_argument);
  EXPECT_THROW(hand.SetSpread(std::nan("")), std::invalid_argument);
  ArmController arm;
  EXPECT_THROW(arm.SetJointTarget(Eigen::VectorXd::Zero(6)), std::invalid_argument);
  HybridCommand command;
  command.R_WT = 2.0 * Eigen::Matrix3d::Identity();
  EXPECT_THROW(arm.SetHybrid(command), std::invalid_argument);
  command = HybridCommand();
  command.stiffness[0] = -1.0;
  EXPECT_THROW(arm.SetHybrid(command), std::invalid_argument);
  EXPECT_THROW(
      arm.UpdateHybridTarget(Eigen::Isometry3d::Identity(), Eigen::Matrix<double, 6, 1>::Zero()),
      std::logic_error);
}

}  // namespace
}  // namespace ecgrasp::sim
