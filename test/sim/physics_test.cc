// Physics acceptance of the simulated WAM + BarrettHand (issue 5): each test runs the closed
// loop of controllers and Bullet and checks the outcome against the commanded quantity.
#include <cmath>
#include <cstdio>
#include <iostream>

#include <gtest/gtest.h>

#include "ecgrasp/robot/robot_model.h"
#include "ecgrasp/scene/scene.h"
#include "ecgrasp/scene/scene_generator.h"
#include "ecgrasp/sim/arm_controller.h"
#include "ecgrasp/sim/hand_controller.h"
#include "ecgrasp/sim/world.h"
#include "sim/grasp_scenario.h"

namespace ecgrasp::sim {
namespace {

const std::string kUrdf = std::string(ECGRASP_DATA_DIR) + "/urdf/wam7_bh262.urdf";
using testing::kTableTopZ;
using testing::Loop;
using testing::PalmDown;

scene::Scene TestScene(double x, double y, const Eigen::Vector3d& extents, double mass_kg) {
  return testing::TableScene(x, y, extents, mass_kg);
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

TEST(PhysicsTest, GravityCompensatedArmHoldsStill) {
  for (const Eigen::VectorXd& q :
       {Elbow(), (Eigen::VectorXd(7) << 0.5, -0.4, 0.8, 1.2, -0.7, 0.4, 1.0).finished()}) {
    const auto world = World::Create(TestScene(0.9, 0.4, {0.05, 0.05, 0.05}, 0.1), kUrdf);
    world->ResetArm(q);
    Loop loop(*world);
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
  Loop loop(*world);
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
  Loop loop(*world);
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
  const TopGraspResult r = testing::RunGraspLiftHold(kUrdf, PhysicsParams());
  std::printf(
      "palm lifted %.4f m, object %.4f m, slip during lift %.4f m, during hold %.4f m, F/T "
      "force (%.3f %.3f %.3f) N, weight %.3f N, %d contacts\n",
      r.palm_lifted_m, r.lifted_m, r.slip_lift_m, r.slip_hold_m, r.mean_force_W_N.x(),
      r.mean_force_W_N.y(), r.mean_force_W_N.z(), r.weight_N, r.contacts_after_closing);
  EXPECT_TRUE(r.reachable);
  EXPECT_TRUE(r.held) << r.reason;
  EXPECT_GE(r.contacts_after_closing, 3);
  EXPECT_GT(r.palm_lifted_m, 0.085);  // of the 10 cm commanded (impedance, see TopGraspOptions)
  EXPECT_GT(r.lifted_m, r.palm_lifted_m - 0.01);
  EXPECT_LT(r.slip_lift_m, 0.01);
  EXPECT_LT(r.slip_hold_m, 0.01);
  // The held box pulls the hand down with its weight.
  EXPECT_NEAR(r.mean_force_W_N.z(), -r.weight_N, 0.05 * r.weight_N);
  EXPECT_LT(r.mean_force_W_N.head<2>().norm(), 0.05 * r.weight_N);
}

// The scene module's analytic static-stability check against physics: every generated clutter
// scene (object statically stable by construction) rests in Bullet, the robot held folded up
// out of the way.
TEST(PhysicsTest, GeneratedScenesRestInBullet) {
  const std::vector<scene::Scene> scenes = scene::GenerateClutterScenes(30, 1);
  double worst_m = 0.0;
  std::string worst;
  for (const scene::Scene& s : scenes) {
    const auto world = World::Create(s, kUrdf);
    const Eigen::VectorXd folded =
        (Eigen::VectorXd(7) << 0.0, -1.5, 0.0, 2.9, 0.0, 0.0, 0.0).finished();
    world->ResetArm(folded);
    Loop loop(*world);
    loop.arm.SetJointTarget(folded);
    const Eigen::Vector3d p_start = world->ObjectPose().translation();
    loop.Run(1.0);
    const double moved = (world->ObjectPose().translation() - p_start).norm();
    EXPECT_EQ(world->RobotEnvironmentContacts(), 0)
        << s.name << ": " << world->RobotEnvironmentContactPair();
    if (moved > worst_m) {
      worst_m = moved;
      worst = s.name;
    }
  }
  std::printf("30 generated scenes: the object moved at most %.3g m (%s) in 1 s\n", worst_m,
              worst.c_str());
  EXPECT_LT(worst_m, 1e-3);
}

TEST(TopGraspTest, UnreachableIsAResultAndBadOptionsThrow) {
  // A box 2.5 m away: no IK solution, reported, not thrown.
  const auto world = World::Create(TestScene(2.5, 0.0, {0.10, 0.06, 0.10}, 0.3), kUrdf);
  const robot::RobotModel model = robot::RobotModel::FromUrdfFile(kUrdf);
  const TopGraspResult far = RunTopGrasp(*world, model);
  EXPECT_FALSE(far.reachable);
  EXPECT_FALSE(far.held);
  EXPECT_NE(far.reason.find("reach"), std::string::npos) << far.reason;
  TopGraspOptions options;
  options.hold_time_s = 0.0;
  EXPECT_THROW(RunTopGrasp(*world, model, options), std::invalid_argument);
  options = TopGraspOptions();
  options.torque_limit_Nm = std::nan("");
  EXPECT_THROW(RunTopGrasp(*world, model, options), std::invalid_argument);
}

}  // namespace
}  // namespace ecgrasp::sim
