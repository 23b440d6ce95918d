#pragma once

#include <string>

#include <Eigen/Core>

namespace ecgrasp::sim {

/// Time step, solver and contact parameters of the Bullet world. The defaults are where the
/// grasp experiments of bench/sim_bench.cc hold (README, "Simulator"): grasp stability is not
/// monotonic in the step nor in the iteration count, so keep the sweep when changing them.
struct PhysicsParams {
  /// Fixed integration step [s]. With articulated warm starting and 30 iterations, 2.5 ms
  /// holds 5 of the 6 test grasps (as 2 ms and 1 ms x 20 do; 1 ms x 30 holds 6) at 22x real
  /// time; at 3-4 ms fewer than 30 iterations lose the grasp.
  double time_step_s = 0.0025;
  /// Sequential-impulse iterations per step (Bullet's default is 10, which loses the grasp at
  /// 2.5 ms; at 2 ms, 10 held 2 of the 6 test grasps, 20 held 4, 30 held 5).
  int solver_iterations = 30;
  /// Warm-start the multibody contact rows from the last step's impulses (Bullet's
  /// SOLVER_USE_ARTICULATED_WARMSTARTING, off in Bullet by default). Without it 2 ms steps
  /// lose the grasp at some iteration counts.
  bool articulated_warm_starting = true;
  /// The solver stops iterating early once Bullet's least-squares residual of all rows falls
  /// below this; 0 always runs every iteration.
  double solver_residual_threshold = 1e-5;
  /// Split-impulse position correction for the target object (Bullet; removes the momentum
  /// the penetration correction adds).
  bool split_impulse = true;
  /// Error reduction of contacts and joint limits (Bullet's erp2; fraction of the penetration
  /// removed per step).
  double contact_erp = 0.2;
  /// Coulomb coefficients. Bullet multiplies the two bodies' coefficients: hand 1.0 times
  /// object 0.6 (scene.json) grips at 0.6; palm on a 0.5 table slides at 0.5.
  double hand_friction = 1.0;
  double arm_friction = 0.5;
  /// Rolling and spinning friction of the target object [m] (torque per normal force, Bullet
  /// combines them with the other body's friction). Spinning friction keeps a pinched box
  /// from pivoting about the contact normal, which point contacts alone cannot resist.
  /// Rolling friction adds three rows per contact to the solver and held no more grasps in
  /// the sweep, so it is off.
  double object_rolling_friction_m = 0.0;
  double object_spinning_friction_m = 5e-3;
  /// Two orthogonal friction directions per contact point with Bullet's implicit cone
  /// (true), or one along the sliding direction (false: cheaper, but no grasp held in the
  /// sweep: the box slides out along the unresisted direction).
  bool two_friction_directions = true;
  /// Contact points farther apart than this [m] are not given to the solver (Bullet keeps
  /// manifold points up to 2 cm apart and by default solves them all). 3 mm still catches a
  /// contact a step early at grasping speeds (< 1 m/s at 1 ms). In the grasp benchmark every
  /// manifold point was closer than this, so it guards against worst cases only.
  double contact_processing_threshold_m = 0.003;
  /// Collision margin of every shape [m]. Bullet keeps boxes and cylinders at their true size
  /// and shrinks the core by this much; the default 4 cm would swallow the 12 mm palm plate.
  double collision_margin_m = 1e-3;
  Eigen::Vector3d gravity_W = Eigen::Vector3d(0.0, 0.0, -9.81);  ///< [m/s^2]

  /// Every field in range; otherwise *error names the field.
  bool IsValid(std::string* error = nullptr) const;
};

/// PhysicsParams as JSON ({"time_step_s": 0.001, ...}, every field, gravity_W as [x, y, z]).
std::string FormatPhysicsParams(const PhysicsParams& params);

/// Parses JSON whose keys are a subset of PhysicsParams' fields (the others keep their
/// defaults). @throws std::runtime_error "<source>: <field>: <problem>" on bad syntax, an
/// unknown field, a wrong type, or a value out of range (IsValid).
PhysicsParams ParsePhysicsParams(const std::string& json_text, const std::string& source);

/// ParsePhysicsParams of a file. @throws std::runtime_error naming the file if unreadable.
PhysicsParams ReadPhysicsParamsFile(const std::string& path);

}  // namespace ecgrasp::sim
