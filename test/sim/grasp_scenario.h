#pragma once

// The grasp-lift-hold experiment of the simulator, shared by test/sim/physics_test.cc (the
// acceptance numbers) and bench/sim_bench.cc (real-time factor and the step/iteration sweep).

#include <cmath>
#include <string>

#include "ecgrasp/robot/robot_model.h"
#include "ecgrasp/scene/scene.h"
#include "ecgrasp/sim/arm_controller.h"
#include "ecgrasp/sim/hand_controller.h"
#include "ecgrasp/sim/world.h"

namespace ecgrasp::sim::testing {

constexpr double kTableTopZ = 0.0;

/// The robot base at W's origin, a 1.0 x 1.4 m table whose top is at z = 0 in front of it, the
/// target box resting on it at (x, y), and `num_clutter` static boxes on the table around the
/// back, well away from the grasp.
inline scene::Scene TableScene(double object_x, double object_y,
                               const Eigen::Vector3d& object_extents, double object_mass_kg,
                               int num_clutter = 0) {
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
  for (int i = 0; i < num_clutter; ++i) {
    scene::Primitive box;
    box.name = "clutter_" + std::to_string(i);
    box.label = "clutter";
    box.type = i % 3 == 2 ? scene::PrimitiveType::kCylinder : scene::PrimitiveType::kBox;
    box.extents_m = Eigen::Vector3d(0.06, 0.06, 0.12);
    box.radius_m = 0.03;
    box.length_m = 0.12;
    // Two rows at the back of the table, 10 cm apart.
    box.X_WP.translation() =
        Eigen::Vector3d(1.05 + 0.12 * (i % 2), -0.65 + 0.1 * (i / 2), kTableTopZ + 0.06);
    scene.primitives.push_back(box);
  }
  scene.object.extents_m = object_extents;
  scene.object.mass_kg = object_mass_kg;
  scene.object.friction = 0.6;
  scene.object.X_WO.translation() =
      Eigen::Vector3d(object_x, object_y, kTableTopZ + 0.5 * object_extents.z());
  return scene;
}

/// Palm pointing down (palm z = -W z), palm x along W x.
inline Eigen::Isometry3d PalmDown(const Eigen::Vector3d& p_W) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  X.translation() = p_W;
  return X;
}

/// Arm and hand controllers stepped with the world.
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

struct GraspResult {
  bool ik_ok = false;
  int contacts_after_closing = 0;
  double lifted_m = 0.0;     ///< object rise from its resting height (the hand rises 0.10 m)
  double slip_lift_m = 0.0;  ///< object motion in the palm frame from closed to lifted
  double slip_hold_m = 0.0;  ///< ... during the 2 s hold
  Eigen::Vector3d mean_force_W_N = Eigen::Vector3d::Zero();  ///< F/T, last 0.5 s of the hold
  double weight_N = 0.0;
  /// The grasp held: lifted >= 9 cm, slip <= 1 cm in both phases.
  bool Held() const { return lifted_m >= 0.09 && slip_lift_m <= 0.01 && slip_hold_m <= 0.01; }
};

/// Palm-down over a 0.10 x 0.06 x 0.10 m, 0.3 kg box on the table; close (2 N m), lift 10 cm
/// in 1 s, hold 2 s.
inline GraspResult RunGraspLiftHold(const std::string& urdf, const PhysicsParams& params,
                                    int num_clutter = 0) {
  GraspResult result;
  const double mass_kg = 0.3;
  const Eigen::Vector3d extents(0.10, 0.06, 0.10);  // along W x, y, z
  const auto world =
      World::Create(TableScene(0.55, 0.0, extents, mass_kg, num_clutter), urdf, params);
  // Palm plate 1 cm above the box top; the open fingers' tips stay 1.5 cm above the table.
  // F1 and F2 (spread 0) close on one 0.10 m face, F3 on the other.
  const Eigen::Isometry3d above = PalmDown({0.55, 0.0, kTableTopZ + extents.z() + 0.0785 + 0.01});
  const robot::RobotModel model = robot::RobotModel::FromUrdfFile(urdf);
  const robot::IkResult ik =
      model.SolveIk(above, (Eigen::VectorXd(7) << 0, 0.7, 0, 1.9, 0, 0.5, 1.57).finished());
  result.ik_ok = ik.success;
  world->ResetArm(ik.q);
  Loop loop{*world, {}, {}};
  HybridCommand command;
  command.X_WPalm_desired = above;
  command.q_posture = ik.q;
  loop.arm.SetHybrid(command);
  loop.Run(0.3);
  loop.hand.Close(2.0);
  loop.Run(1.5);
  result.contacts_after_closing = world->HandObjectContacts();
  const Eigen::Isometry3d X_PO_closed = world->PalmPose().inverse() * world->ObjectPose();
  const double dt = world->params().time_step_s;
  const int lift_steps = static_cast<int>(std::lround(1.0 / dt));
  for (int i = 1; i <= lift_steps; ++i) {
    loop.arm.UpdateHybridTarget(
        Eigen::Translation3d(0.0, 0.0, 0.10 * i / static_cast<double>(lift_steps)) * above,
        command.wrench_T);
    loop.Run(dt);
  }
  loop.Run(0.5);
  const Eigen::Isometry3d X_PO_lifted = world->PalmPose().inverse() * world->ObjectPose();
  const int hold_steps = static_cast<int>(std::lround(2.0 / dt));
  int samples = 0;
  for (int i = 0; i < hold_steps; ++i) {
    loop.Run(dt);
    if (i >= hold_steps * 3 / 4) {
      result.mean_force_W_N += world->SensorWrenchInWorld().force_N;
      ++samples;
    }
  }
  result.mean_force_W_N /= std::max(samples, 1);
  const Eigen::Isometry3d X_PO_held = world->PalmPose().inverse() * world->ObjectPose();
  result.lifted_m = world->ObjectPose().translation().z() - (kTableTopZ + 0.5 * extents.z());
  result.slip_lift_m = (X_PO_lifted.translation() - X_PO_closed.translation()).norm();
  result.slip_hold_m = (X_PO_held.translation() - X_PO_lifted.translation()).norm();
  result.weight_N = mass_kg * -params.gravity_W.z();
  return result;
}

}  // namespace ecgrasp::sim::testing
