#include "ecgrasp/sim/world.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "ecgrasp/robot/robot_model.h"
#include "ecgrasp/scene/scene.h"
#include "ecgrasp/sim/arm_controller.h"
#include "ecgrasp/sim/hand_controller.h"

namespace ecgrasp::sim {
namespace {

const std::string kUrdf = std::string(ECGRASP_DATA_DIR) + "/urdf/wam7_bh262.urdf";

scene::Scene TableScene() {
  return scene::ReadSceneFile(std::string(ECGRASP_DATA_DIR) + "/scenes/table_open/scene.json");
}

TEST(WorldTest, BuildsTheSceneAndTheRobot) {
  const scene::Scene scene = TableScene();
  const auto world = World::Create(scene, kUrdf);
  EXPECT_EQ(world->num_static_objects(), static_cast<int>(scene.primitives.size()));
  EXPECT_NEAR(world->object_mass_kg(), scene.object.mass_kg, 1e-12);
  EXPECT_TRUE(world->ArmPositions().isZero());
  EXPECT_TRUE(world->LinkPose("wam_base").isApprox(scene.X_WRobotBase, 1e-12));
}

// Bullet's link frames (built from principal inertial frames) against the independent
// kinematics of robot::RobotModel, at random configurations.
TEST(WorldTest, LinkPosesMatchRobotModel) {
  const scene::Scene scene = TableScene();
  const auto world = World::Create(scene, kUrdf);
  const robot::RobotModel model = robot::RobotModel::FromUrdfFile(kUrdf);
  std::mt19937 rng(3);
  const Eigen::VectorXd lower = world->ArmLowerLimits();
  const Eigen::VectorXd upper = world->ArmUpperLimits();
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd q(7);
    for (int j = 0; j < 7; ++j) q[j] = std::uniform_real_distribution<>(lower[j], upper[j])(rng);
    world->ResetArm(q);
    const std::vector<Eigen::Isometry3d> X_BL = model.ForwardKinematics(q);
    for (std::size_t l = 0; l < X_BL.size(); ++l) {
      const Eigen::Isometry3d expected = scene.X_WRobotBase * X_BL[l];
      const Eigen::Isometry3d actual = world->LinkPose(model.link_names()[l]);
      EXPECT_LT((actual.translation() - expected.translation()).norm(), 1e-9)
          << model.link_names()[l];
      EXPECT_LT((actual.linear() - expected.linear()).norm(), 1e-9) << model.link_names()[l];
    }
    Eigen::Matrix<double, 6, 7> J_expected = model.PalmJacobian(q);
    const Eigen::Matrix3d R = scene.X_WRobotBase.linear();
    J_expected.topRows<3>() = R * J_expected.topRows<3>();
    J_expected.bottomRows<3>() = R * J_expected.bottomRows<3>();
    EXPECT_LT((world->PalmJacobian() - J_expected).norm(), 1e-9);
    Eigen::Vector3d g_B = R.transpose() * world->params().gravity_W;
    // RobotModel lumps the fingers at zero joint angles, as they are here.
    EXPECT_LT((world->ArmGravityTorques() - model.GravityTorques(q, g_B)).norm(), 1e-6);
  }
}

}  // namespace
}  // namespace ecgrasp::sim
