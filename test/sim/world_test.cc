#include "ecgrasp/sim/world.h"

#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Eigenvalues>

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

// The composite-rigid-body mass matrix against Bullet's own dynamics: without gravity and at
// rest, one step under torques tau changes the joint velocities by dt M^-1 tau (hand joints
// held by their motors, as M assumes).
TEST(WorldTest, ArmMassMatrixMatchesBulletsResponse) {
  PhysicsParams params;
  params.gravity_W.setZero();
  const auto world = World::Create(TableScene(), kUrdf, params);
  const Eigen::VectorXd q = (Eigen::VectorXd(7) << 0.3, 0.8, -0.4, 1.7, 0.5, -0.6, 1.0).finished();
  const Eigen::Matrix<double, 7, 7> M = [&] {
    world->ResetArm(q);
    return world->ArmMassMatrix();
  }();
  EXPECT_LT((M - M.transpose()).norm(), 1e-12);
  using Solver = Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 7, 7>>;
  EXPECT_GT(Solver(M).eigenvalues().minCoeff(), 0.0);
  for (int j = 0; j < 7; ++j) {
    world->ResetArm(q);
    world->ResetHand(Eigen::VectorXd::Zero(kNumHandJoints));
    for (int h = 0; h < kNumHandJoints; ++h) {
      world->SetHandMotor(static_cast<HandJoint>(h), 0.0, 1e6);
    }
    Eigen::VectorXd tau = Eigen::VectorXd::Zero(7);
    tau[j] = 1.0;
    world->SetArmTorques(tau);
    world->Step();
    const Eigen::VectorXd qddot = world->ArmVelocities() / params.time_step_s;
    const Eigen::VectorXd expected = M.ldlt().solve(tau);
    EXPECT_LT((qddot - expected).norm(), 0.02 * expected.norm()) << "joint " << j;
  }
}

TEST(WorldTest, RejectsBadInput) {
  const scene::Scene scene = TableScene();
  PhysicsParams params;
  params.time_step_s = 0.0;
  EXPECT_THROW(
      {
        try {
          World::Create(scene, kUrdf, params);
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("time_step_s"), std::string::npos) << e.what();
          throw;
        }
      },
      std::invalid_argument);
  params = PhysicsParams();
  params.solver_iterations = 0;
  EXPECT_THROW(World::Create(scene, kUrdf, params), std::invalid_argument);
  params = PhysicsParams();
  params.hand_friction = std::nan("");
  EXPECT_THROW(World::Create(scene, kUrdf, params), std::invalid_argument);
  EXPECT_THROW(World::Create(scene, "/nonexistent/robot.urdf"), std::runtime_error);
  // The arm alone has no hand joints.
  try {
    World::Create(scene, std::string(ECGRASP_DATA_DIR) + "/urdf/wam7.urdf");
    ADD_FAILURE() << "expected an exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("bh_spread_1"), std::string::npos) << e.what();
  }

  const auto world = World::Create(scene, kUrdf);
  EXPECT_THROW(world->ResetArm(Eigen::VectorXd::Zero(6)), std::invalid_argument);
  EXPECT_THROW(world->ResetArm(Eigen::VectorXd::Constant(7, std::nan(""))), std::invalid_argument);
  EXPECT_THROW(world->SetArmTorques(Eigen::VectorXd::Zero(8)), std::invalid_argument);
  EXPECT_THROW(world->ResetHand(Eigen::VectorXd::Zero(3)), std::invalid_argument);
  EXPECT_THROW(world->SetHandMotor(HandJoint::kF1Proximal, 1.0, -1.0), std::invalid_argument);
  EXPECT_THROW(world->LinkPose("no_such_link"), std::invalid_argument);
  Eigen::Isometry3d bad = Eigen::Isometry3d::Identity();
  bad.translation().x() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(world->ResetObject(bad), std::invalid_argument);
}

TEST(WorldTest, TorquesAreClampedToTheEffortLimits) {
  PhysicsParams params;
  params.gravity_W.setZero();
  // 100 x the J7 limit accelerates J7 no faster than its limit does (fresh worlds: warm
  // starting carries impulses from step to step).
  auto j7_velocity_after_one_step = [&params](double torque) {
    const auto world = World::Create(TableScene(), kUrdf, params);
    Eigen::VectorXd tau = Eigen::VectorXd::Zero(7);
    tau[6] = torque;
    world->SetArmTorques(tau);
    world->Step();
    return world->ArmVelocities()[6];
  };
  const double limit = World::Create(TableScene(), kUrdf, params)->ArmEffortLimits()[6];
  const double v_at_limit = j7_velocity_after_one_step(limit);
  EXPECT_GT(v_at_limit, 0.0);
  EXPECT_NEAR(j7_velocity_after_one_step(100.0 * limit), v_at_limit, 1e-9);
  EXPECT_LT(j7_velocity_after_one_step(0.5 * limit), 0.75 * v_at_limit);
}

// The F/T sensor of a hand resting on nothing reads nothing; the sensor frame is the URDF's.
TEST(WorldTest, SensorIsZeroInFreeSpace) {
  const auto world = World::Create(TableScene(), kUrdf);
  const Eigen::VectorXd q = (Eigen::VectorXd(7) << 0.0, 0.3, 0.0, 1.2, 0.0, 0.4, 0.0).finished();
  world->ResetArm(q);
  world->SetArmTorques(world->ArmGravityTorques());
  world->Step();
  EXPECT_EQ(world->SensorWrench().force_N.norm(), 0.0);
  EXPECT_EQ(world->HandEnvironmentContacts(), 0);
  const robot::RobotModel model = robot::RobotModel::FromUrdfFile(kUrdf, "wam_base", "ft_sensor");
  const Eigen::Isometry3d expected =
      TableScene().X_WRobotBase * model.EndPose(world->ArmPositions());
  EXPECT_LT((world->LinkPose("ft_sensor").matrix() - expected.matrix()).norm(), 1e-9);
}

TEST(PhysicsParamsTest, JsonRoundTripAndErrorsNameTheField) {
  PhysicsParams params;
  params.time_step_s = 0.0005;
  params.solver_iterations = 80;
  params.two_friction_directions = false;
  params.gravity_W = Eigen::Vector3d(0.1, 0.0, -9.7);
  const PhysicsParams parsed = ParsePhysicsParams(FormatPhysicsParams(params), "p.json");
  EXPECT_EQ(parsed.time_step_s, 0.0005);
  EXPECT_EQ(parsed.solver_iterations, 80);
  EXPECT_FALSE(parsed.two_friction_directions);
  EXPECT_EQ(parsed.gravity_W, params.gravity_W);
  EXPECT_EQ(FormatPhysicsParams(parsed), FormatPhysicsParams(params));
  // A subset keeps the other defaults.
  EXPECT_EQ(ParsePhysicsParams("{\"solver_iterations\": 7}", "p.json").time_step_s,
            PhysicsParams().time_step_s);
  const std::pair<const char*, const char*> bad[] = {
      {"{\"solver_iterations\": 2.5}", "p.json: solver_iterations: expected an integer"},
      {"{\"solver_iterations\": 0}", "p.json: solver_iterations: must be in [1, 10000]"},
      {"{\"hand_friction\": \"high\"}", "p.json: hand_friction: expected a number"},
      {"{\"split_impulse\": 1}", "p.json: split_impulse: expected true or false"},
      {"{\"gravity_W\": [0, 0, \"z\"]}", "p.json: gravity_W[2]: expected a number"},
      {"{\"contact_erp\": 2}", "p.json: contact_erp: must be in (0, 1]"},
      {"{\"time_step\": 0.001}", "p.json: time_step: unknown parameter"},
      {"[1, 2]", "p.json: top level: expected an object"},
  };
  for (const auto& [text, message] : bad) {
    try {
      ParsePhysicsParams(text, "p.json");
      ADD_FAILURE() << "accepted " << text;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(ReadPhysicsParamsFile("/nonexistent/physics.json"), std::runtime_error);
}

}  // namespace
}  // namespace ecgrasp::sim
