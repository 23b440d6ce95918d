#pragma once

// The grasp-lift-hold experiment of the simulator, shared by test/sim/physics_test.cc (the
// acceptance numbers) and bench/sim_bench.cc (real-time factor and the step/iteration sweep).

#include <cmath>
#include <string>

#include "ecgrasp/robot/robot_model.h"
#include "ecgrasp/scene/scene.h"
#include "ecgrasp/sim/arm_controller.h"
#include "ecgrasp/sim/control_loop.h"
#include "ecgrasp/sim/hand_controller.h"
#include "ecgrasp/sim/top_grasp.h"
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

/// A World with its own controllers and a ControlLoop over them.
struct Loop {
  explicit Loop(World& world) : loop(world, arm, hand) {}
  ArmController arm;
  HandController hand;
  ControlLoop loop;
  void Run(double seconds) { loop.Run(seconds); }
};

/// The grasp experiment of the acceptance test: a 0.10 x 0.06 x 0.10 m, 0.3 kg box on the
/// table at (0.55, 0), RunTopGrasp with its defaults (close at 2 N m, lift 10 cm in 1 s, hold
/// 2 s).
inline TopGraspResult RunGraspLiftHold(const std::string& urdf, const PhysicsParams& params,
                                       int num_clutter = 0) {
  const auto world = World::Create(
      TableScene(0.55, 0.0, Eigen::Vector3d(0.10, 0.06, 0.10), 0.3, num_clutter), urdf, params);
  return RunTopGrasp(*world, robot::RobotModel::FromUrdfFile(urdf));
}

}  // namespace ecgrasp::sim::testing
