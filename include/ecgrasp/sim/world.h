#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ecgrasp/scene/scene.h"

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

/// The joints of the BarrettHand, in the order of World's hand vectors.
enum class HandJoint {
  kSpread1 = 0,  ///< bh_spread_1 (F1)
  kSpread2,      ///< bh_spread_2 (F2, mirrored; coupled to F1 by the hand controller)
  kF1Proximal,
  kF2Proximal,
  kF3Proximal,
  kF1Distal,
  kF2Distal,
  kF3Distal,
};
constexpr int kNumHandJoints = 8;

/// A wrench: force [N] and torque [N m], both expressed in a stated frame, torque about a
/// stated point.
struct Wrench {
  Eigen::Vector3d force_N = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque_Nm = Eigen::Vector3d::Zero();
};

/// One Bullet multibody world: the WAM + BarrettHand from URDF on a fixed base at the scene's
/// robot pose, every scene primitive as a static collision object, and the target box as a
/// dynamic rigid body. W is the scene's world frame (z up).
///
/// The arm (wam_j1..7) is torque-controlled: SetArmTorques() holds until changed and is
/// applied at every step; gravity is not compensated unless the torques do it. The hand's
/// eight joints are driven by Bullet joint motors (velocity targets with a torque limit,
/// solved implicitly with the contacts), see SetHandMotor(); the hand controller couples them.
/// Joint limits of all joints are Bullet limit constraints. Robot links do not collide with
/// each other nor with scene primitives labelled "robot_base" (the pedestal it stands on).
///
/// The wrist F/T sensor reads the wrench the world's contacts apply to the links below the
/// sensor frame (`ft_sensor`: the palm and fingers), computed from the contact impulses of the
/// last step / time step (Bullet 3.24's joint feedback is wrong on moving links, PITFALLS.md).
/// It does not include the hand's own weight (an ideally tared sensor).
class World {
 public:
  /// Builds the world of `scene` with the robot of `urdf_path` (root link `wam_base` at
  /// scene.X_WRobotBase; the arm at q = 0, the hand open).
  /// @throws std::invalid_argument if params are not valid, or the URDF lacks a link or joint
  ///   the world needs (names it and the file); std::runtime_error if the URDF is unreadable.
  static std::unique_ptr<World> Create(const scene::Scene& scene, const std::string& urdf_path,
                                       const PhysicsParams& params = {});
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  const PhysicsParams& params() const;
  double time_s() const;
  /// Advances by one time step.
  void Step();

  // --- Arm (7 joints wam_j1..wam_j7, in that order) ---
  static constexpr int kNumArmJoints = 7;
  Eigen::VectorXd ArmPositions() const;   ///< [rad]
  Eigen::VectorXd ArmVelocities() const;  ///< [rad/s]
  Eigen::VectorXd ArmLowerLimits() const;
  Eigen::VectorXd ArmUpperLimits() const;
  Eigen::VectorXd ArmEffortLimits() const;  ///< [N m]
  /// Teleports the arm to q (velocities zero); contacts are not resolved.
  /// @throws std::invalid_argument if q.size() != 7 or is not finite.
  void ResetArm(const Eigen::VectorXd& q);
  /// Joint torques applied from the next step on, clamped to the effort limits.
  /// @throws std::invalid_argument if tau.size() != 7 or is not finite.
  void SetArmTorques(const Eigen::VectorXd& tau);
  /// Torques that hold the current configuration against gravity: -sum J_i^T m_i g over every
  /// link moved by the arm joints (fingers in their current positions), from Bullet's state.
  Eigen::VectorXd ArmGravityTorques() const;
  /// Joint-space mass matrix M (7 x 7) [kg m^2] of the arm with the hand joints locked where
  /// they are (composite rigid bodies: sum of J_v^T m J_v + J_w^T I_W J_w over every moved
  /// link, at its centre of mass), from Bullet's state.
  Eigen::Matrix<double, 7, 7> ArmMassMatrix() const;

  // --- Poses and Jacobians (from Bullet's state) ---
  /// X_WL of any URDF link, including links merged by fixed joints (ft_sensor, bh_grasp_frame).
  /// @throws std::invalid_argument naming the link if it is not in the URDF.
  Eigen::Isometry3d LinkPose(const std::string& urdf_link) const;
  /// X_WPalm of bh_palm.
  Eigen::Isometry3d PalmPose() const;
  /// Geometric Jacobian (6 x 7) of the bh_palm origin w.r.t. the arm joints, rows
  /// [angular; linear] in W.
  Eigen::Matrix<double, 6, 7> PalmJacobian() const;
  /// [w_WPalm; v_WPalmo] in W.
  Eigen::Matrix<double, 6, 1> PalmVelocity() const;

  // --- Hand ---
  Eigen::VectorXd HandPositions() const;   ///< [rad], HandJoint order
  Eigen::VectorXd HandVelocities() const;  ///< [rad/s]
  Eigen::VectorXd HandLowerLimits() const;
  Eigen::VectorXd HandUpperLimits() const;
  /// The joint motor of one hand joint: drive it at target_velocity [rad/s] with at most
  /// max_torque [N m] (0 leaves the joint free). Holds until changed.
  void SetHandMotor(HandJoint joint, double target_velocity, double max_torque);
  /// Teleports the hand joints (velocities zero). @throws std::invalid_argument on size.
  void ResetHand(const Eigen::VectorXd& q);
  /// Torque the motor of `joint` applied in the last step [N m] (signed, along the joint axis).
  double HandMotorTorque(HandJoint joint) const;

  // --- Sensing ---
  /// Wrench the world applies to the hand (links below ft_sensor) in the last step, in the
  /// ft_sensor frame, torque about its origin.
  Wrench SensorWrench() const;
  /// The same wrench in W, torque about the ft_sensor origin.
  Wrench SensorWrenchInWorld() const;
  /// Number of contact points between the hand and the target object in the last step.
  int HandObjectContacts() const;
  /// Number of contact points between the hand and any static primitive in the last step.
  int HandEnvironmentContacts() const;

  // --- Target object ---
  Eigen::Isometry3d ObjectPose() const;             ///< X_WO
  Eigen::Vector3d ObjectVelocity() const;           ///< [m/s] of O's origin in W
  void ResetObject(const Eigen::Isometry3d& X_WO);  ///< teleport, velocities zero
  double object_mass_kg() const;

  /// Contact points of all manifolds after the last step, and how many of them were within
  /// the contact processing threshold (given to the solver).
  int num_contact_points() const;
  int num_solved_contact_points() const;

  /// Number of static collision objects made from scene primitives.
  int num_static_objects() const;

 private:
  struct Impl;
  explicit World(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace ecgrasp::sim
