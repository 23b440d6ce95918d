#pragma once

#include <string>

#include <Eigen/Core>

namespace ecgrasp::sim {

/// Time step, solver and contact parameters of the Bullet world. The defaults are where the
/// grasp-lift-hold experiment holds in the step x iterations sweep of bench/sim_bench.cc
/// (README, "Simulator"): grasp stability is not monotonic in either.
struct PhysicsParams {
  /// Fixed integration step [s]. At 1 ms the grasp held at 20, 30 and 50 iterations with every
  /// friction variant tried; at 2 ms it held or not depending on the iteration count, and at
  /// 4 ms never. The finger links (0.04-0.14 kg, ~1e-5 kg m^2) set this limit.
  double time_step_s = 1e-3;
  /// Sequential-impulse iterations per step (Bullet's default of 10 lets the held box slip
  /// 1-2 cm when it is lifted; 30 keeps slip under 1 mm).
  int solver_iterations = 30;
  /// The solver stops iterating early once Bullet's least-squares residual of all rows falls
  /// below this; 0 always runs every iteration. 1e-5 changes no outcome of the sweep and saves
  /// ~15 % of the steps' cost.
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
  /// multiplies them too): a little of both keeps a pinched box from pivoting about the
  /// contact normal, which point contacts alone cannot resist.
  double object_rolling_friction_m = 1e-4;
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
