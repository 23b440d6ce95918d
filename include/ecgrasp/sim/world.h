#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ecgrasp/robot/collision_primitive.h"
#include "ecgrasp/scene/scene.h"
#include "ecgrasp/sim/physics_params.h"

namespace ecgrasp::sim {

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

/// One collision primitive of the robot where it is now (for pictures and checks).
struct RobotShape : robot::CollisionPrimitive {
  std::string link;   ///< its URDF link
  bool hand = false;  ///< below the F/T sensor (palm, fingers)
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
};

/// A contact point of the last step: where, and between what.
struct ContactPoint {
  enum class Pair { kHandObject, kHandEnvironment, kArmEnvironment, kObjectEnvironment };
  Pair pair = Pair::kHandObject;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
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
  /// Number of contact points between any robot link and any static primitive in the last
  /// step.
  int RobotEnvironmentContacts() const;
  /// The first of them as "<URDF link> touches '<primitive name>'", or "" when there is none.
  const std::string& RobotEnvironmentContactPair() const;
  /// Contact points between an arm link (any robot link above the ft_sensor frame) and any
  /// static primitive in the last step, and the first of them named as above.
  int ArmEnvironmentContacts() const;
  const std::string& ArmEnvironmentContactPair() const;
  /// Contact points between each finger (URDF links bh_f1_*, bh_f2_*, bh_f3_*) and the target
  /// object in the last step, in the order F1, F2, F3.
  std::array<int, 3> FingerObjectContacts() const;
  /// Every touching contact point (distance <= 0.1 mm) of the last step between the robot, the
  /// object and the static primitives (robot–pedestal contacts are not made).
  std::vector<ContactPoint> ContactPoints() const;
  /// Every robot collision primitive at its current pose (the base's included).
  std::vector<RobotShape> RobotShapes() const;

  // --- Target object ---
  Eigen::Isometry3d ObjectPose() const;             ///< X_WO
  Eigen::Vector3d ObjectVelocity() const;           ///< [m/s] of O's origin in W
  void ResetObject(const Eigen::Isometry3d& X_WO);  ///< teleport, velocities zero
  double object_mass_kg() const;
  Eigen::Vector3d object_extents_m() const;  ///< full sizes along O's axes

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
