// Physics acceptance of the simulated WAM + BarrettHand (issue 5): each test runs the closed
// loop of controllers and Bullet and checks the outcome against the commanded quantity.
#include <cmath>
#include <cstdio>
#include <iostream>

#include <gtest/gtest.h>

#include "ecgrasp/robot/robot_model.h"
#include "ecgrasp/scene/scene.h"
#include "ecgrasp/sim/arm_controller.h"
#include "ecgrasp/sim/hand_controller.h"
#include "ecgrasp/sim/world.h"

namespace ecgrasp::sim {
namespace {

const std::string kUrdf = std::string(ECGRASP_DATA_DIR) + "/urdf/wam7_bh262.urdf";
constexpr double kTableTopZ = 0.0;

// The robot base at W's origin, a table whose top is at z = 0 in front of it, and the target
// box on the table at (x, y).
scene::Scene TestScene(double object_x, double object_y, const Eigen::Vector3d& object_extents,
                       double object_mass_kg) {
  scene::Scene scene;
  scene.name = "physics_test";
  scene::Primitive table;
  table.name = "table";
  table.label = "table";
  table.type = scene::PrimitiveType::kBox;
  table.extents_m = Eigen::Vector3d(1.0, 1.4, 0.05);
  table.X_WP.translation() = Eigen::Vector3d(0.8, 0.0, kTableTopZ - 0.025);
  table.friction = 0.5;
  scene.primitives.push_back(table);
  scene.object.extents_m = object_extents;
  scene.object.mass_kg = object_mass_kg;
  scene.object.friction = 0.6;
  scene.object.X_WO.translation() =
      Eigen::Vector3d(object_x, object_y, kTableTopZ + 0.5 * object_extents.z());
  return scene;
}

// Palm pointing down (palm z = -W z), palm x along W x.
Eigen::Isometry3d PalmDown(const Eigen::Vector3d& p_W) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  X.translation() = p_W;
  return X;
}

Eigen::VectorXd Elbow() {
  return (Eigen::VectorXd(7) << 0.0, 0.6, 0.0, 1.8, 0.0, 0.7, 0.0).finished();
}

// An IK solution at least 0.2 rad inside every joint limit (the seed picks the wrist branch),
// so that the controllers are not tested against a joint limit.
Eigen::VectorXd SolveIk(const Eigen::Isometry3d& X_WPalm) {
  static const robot::RobotModel model = robot::RobotModel::FromUrdfFile(kUrdf);
  const Eigen::VectorXd seed = (Eigen::VectorXd(7) << 0, 0.7, 0, 1.9, 0, 0.5, 1.57).finished();
  const robot::IkResult ik = model.SolveIk(X_WPalm, seed);
  EXPECT_TRUE(ik.success);
  const double margin =
      (ik.q - model.lower_limits()).cwiseMin(model.upper_limits() - ik.q).minCoeff();
  EXPECT_GT(margin, 0.2) << ik.q.transpose();
  return ik.q;
}

struct Loop {
  World& world;
  ArmController arm;
  HandController hand;
  void Run(double seconds) {
    const int steps = static_cast<int>(std::lround(seconds / world.params().time_step_s));
    for (int i = 0; i < steps; ++i) {
      arm.Update(world);
      hand.Update(world);
      world.Step();
    }
  }
};

TEST(PhysicsTest, GravityCompensatedArmHoldsStill) {
  const auto world = World::Create(TestScene(0.9, 0.4, {0.05, 0.05, 0.05}, 0.1), kUrdf);
  for (const Eigen::VectorXd& q :
       {Elbow(), (Eigen::VectorXd(7) << 0.5, -0.4, 0.8, 1.2, -0.7, 0.4, 1.0).finished()}) {
    world->ResetArm(q);
    Loop loop{*world, {}, {}};
    loop.arm.HoldGravityCompensated();
    const Eigen::Isometry3d X_start = world->PalmPose();
    loop.Run(2.0);
    const double drift = (world->PalmPose().translation() - X_start.translation()).norm();
    std::printf("gravity compensation drift over 2 s: %.3g m\n", drift);
    EXPECT_LT(drift, 1e-3);
    // Without compensation the same arm falls: the test can fail.
    world->ResetArm(q);
    world->SetArmTorques(Eigen::VectorXd::Zero(7));
    for (int i = 0; i < 500; ++i) world->Step();
    EXPECT_GT((world->PalmPose().translation() - X_start.translation()).norm(), 0.02);
  }
}

TEST(PhysicsTest, CommandedPalmPoseIsReached) {
  const auto world = World::Create(TestScene(0.9, 0.4, {0.05, 0.05, 0.05}, 0.1), kUrdf);
  Loop loop{*world, {}, {}};
  const Eigen::Isometry3d start = PalmDown({0.55, 0.0, 0.30});
  world->ResetArm(SolveIk(start));
  // Each target from the previous one: a translation, a turn about the approach axis, a tilt.
  const Eigen::Isometry3d targets[] = {Eigen::Translation3d(-0.05, 0.15, 0.10) * start,
                                       Eigen::Translation3d(0.45, 0.15, 0.40) *
                                           Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitZ()) *
                                           Eigen::Translation3d(-0.45, -0.15, -0.40) *
                                           Eigen::Translation3d(-0.05, 0.15, 0.10) * start,
                                       Eigen::Translation3d(0.10, -0.20, -0.08) * start *
                                           Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX())};
  for (const Eigen::Isometry3d& target : targets) {
    HybridCommand command;
    command.X_WPalm_desired = target;
    command.q_posture = SolveIk(target);
    loop.arm.SetHybrid(command);
    loop.Run(3.0);
    EXPECT_EQ(world->HandEnvironmentContacts(), 0);  // free motion
    const Eigen::Isometry3d X = world->PalmPose();
    const double position_error = (X.translation() - target.translation()).norm();
    const double angle_error = Eigen::AngleAxisd(X.linear().transpose() * target.linear()).angle();
    std::printf("palm pose error: %.3g m, %.3g rad\n", position_error, angle_error);
    EXPECT_LT(position_error, 5e-3);
    EXPECT_LT(angle_error, 0.05);
  }
}

// The hand pressed on the table under force control along W z: the F/T sensor reads the
// commanded 10 N (the world pushes up on the hand) while the hand slides 10 cm along x.
// With the hand open, the fingertip pads (distal links pre-bent 42 deg towards the grasp side)
// reach 0.116 m in front of bh_palm, 37 mm beyond the palm plate, so they are what touches
// the table; no finger posture of this hand lets the palm plate itself touch a flat table.
TEST(PhysicsTest, ForceControlledHandSlidesOnTableAtTenNewtons) {
  const auto world = World::Create(TestScene(0.9, 0.4, {0.05, 0.05, 0.05}, 0.1), kUrdf);
  // Sliding towards -x keeps q6 (the wrist, singular at 0) between -0.34 and -0.6 rad.
  const Eigen::Isometry3d start = PalmDown({0.50, 0.0, kTableTopZ + 0.14});
  world->ResetArm(SolveIk(start));
  Loop loop{*world, {}, {}};
  loop.hand.Open();
  HybridCommand command;
  command.X_WPalm_desired = start;
  command.q_posture = world->ArmPositions();
  command.force_controlled[5] = true;  // W z
  command.wrench_T[5] = -10.0;         // the palm pushes down on the table with 10 N
  loop.arm.SetHybrid(command);
  loop.Run(1.5);
  const double slide_s = 2.0;
  const double dt = world->params().time_step_s;
  const int steps = static_cast<int>(std::lround(slide_s / dt));
  double min_fz = 1e9, max_fz = -1e9, sum_fz = 0.0;
  int env_contacts_min = 1000;
  for (int i = 0; i <= steps; ++i) {
    Eigen::Isometry3d target = start;
    target.translation().x() -= 0.10 * std::min(1.0, i / static_cast<double>(steps));
    loop.arm.UpdateHybridTarget(target, command.wrench_T);
    loop.Run(dt);
    // Average over 10 ms windows, as a 1 kHz F/T sensor's driver would filter.
    const double fz = world->SensorWrenchInWorld().force_N.z();
    sum_fz += fz;
    if (i % 10 == 9) {
      const double mean = sum_fz / 10.0;
      min_fz = std::min(min_fz, mean);
      max_fz = std::max(max_fz, mean);
      sum_fz = 0.0;
    }
    env_contacts_min = std::min(env_contacts_min, world->HandEnvironmentContacts());
  }
  loop.Run(0.5);
  const double slid = start.translation().x() - world->PalmPose().translation().x();
  std::printf("sliding: F_z in [%.3f, %.3f] N, slid %.4f m, min contacts %d, palm z %.4f\n", min_fz,
              max_fz, slid, env_contacts_min, world->PalmPose().translation().z());
  EXPECT_GT(min_fz, 9.0);
  EXPECT_LT(max_fz, 11.0);
  EXPECT_NEAR(slid, 0.10, 0.01);
  EXPECT_GT(env_contacts_min, 0);
}

// The hand closes on a box on the table (torque-limited, with breakaway), lifts it 10 cm and
// holds it for 2 s; the box must not slip in the hand by more than 1 cm, and the F/T sensor
// must read its weight.
TEST(PhysicsTest, GraspLiftAndHoldABox) {
  const double mass_kg = 0.3;
  const Eigen::Vector3d extents(0.10, 0.06, 0.10);  // along W x, y, z
  const auto world = World::Create(TestScene(0.55, 0.0, extents, mass_kg), kUrdf);
  const double box_top_z = kTableTopZ + extents.z();
  // Palm plate 1 cm above the box top; the open fingers' tips stay 1.5 cm above the table.
  // F1 and F2 (spread 0) close on one 0.10 m face, F3 on the other.
  const Eigen::Isometry3d above = PalmDown({0.55, 0.0, box_top_z + 0.0785 + 0.01});
  world->ResetArm(SolveIk(above));
  Loop loop{*world, {}, {}};
  HybridCommand command;
  command.X_WPalm_desired = above;
  command.q_posture = world->ArmPositions();
  loop.arm.SetHybrid(command);
  loop.Run(0.3);
  ASSERT_EQ(world->HandObjectContacts(), 0);
  loop.hand.Close(2.0);
  loop.Run(1.5);
  std::printf("hand-object contacts after closing: %d\n", world->HandObjectContacts());
  EXPECT_GE(world->HandObjectContacts(), 3);
  const Eigen::Isometry3d X_PalmObject_closed = world->PalmPose().inverse() * world->ObjectPose();
  const double object_z0 = kTableTopZ + 0.5 * extents.z();  // resting on the table
  // Lift 10 cm in 1 s.
  const double dt = world->params().time_step_s;
  for (int i = 1; i <= 1000; ++i) {
    loop.arm.UpdateHybridTarget(Eigen::Translation3d(0.0, 0.0, 0.10 * i / 1000.0) * above,
                                command.wrench_T);
    loop.Run(dt);
  }
  loop.Run(0.5);
  const Eigen::Isometry3d X_PalmObject_lifted = world->PalmPose().inverse() * world->ObjectPose();
  // Hold 2 s; the F/T force is averaged over the last 0.5 s.
  Eigen::Vector3d force_sum = Eigen::Vector3d::Zero();
  int samples = 0;
  for (int i = 0; i < 2000; ++i) {
    loop.Run(dt);
    if (i >= 1500) {
      force_sum += world->SensorWrenchInWorld().force_N;
      ++samples;
    }
  }
  const Eigen::Isometry3d X_PalmObject_held = world->PalmPose().inverse() * world->ObjectPose();
  const double lifted = world->ObjectPose().translation().z() - object_z0;
  const double slip_lift =
      (X_PalmObject_lifted.translation() - X_PalmObject_closed.translation()).norm();
  const double slip_hold =
      (X_PalmObject_held.translation() - X_PalmObject_lifted.translation()).norm();
  const Eigen::Vector3d force = force_sum / samples;
  const double weight_N = mass_kg * -world->params().gravity_W.z();
  std::printf(
      "lifted %.4f m, slip during lift %.4f m, during hold %.4f m, F/T force (%.3f %.3f "
      "%.3f) N, weight %.3f N\n",
      lifted, slip_lift, slip_hold, force.x(), force.y(), force.z(), weight_N);
  EXPECT_GT(lifted, 0.09);  // of the 10 cm the hand rose
  EXPECT_LT(slip_hold, 0.01);
  EXPECT_LT(slip_lift, 0.01);
  // The held box pulls the hand down with its weight.
  EXPECT_NEAR(force.z(), -weight_N, 0.05 * weight_N);
  EXPECT_LT(force.head<2>().norm(), 0.05 * weight_N);
}

}  // namespace
}  // namespace ecgrasp::sim
