#pragma once

#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ecgrasp/sim/world.h"

namespace ecgrasp::sim {

/// Gains of the joint-space PD controller, per joint [N m/rad], [N m s/rad].
struct JointPdGains {
  Eigen::VectorXd kp = (Eigen::VectorXd(7) << 600, 600, 300, 200, 30, 30, 8).finished();
  Eigen::VectorXd kd = (Eigen::VectorXd(7) << 40, 40, 20, 12, 1.5, 1.5, 0.3).finished();
};

/// A command of the hybrid position/force controller of the palm frame (bh_palm origin).
/// The six task directions are the rotations about and translations along the axes of a task
/// frame T (R_WT); each is either position-controlled (impedance: stiffness and damping) or
/// force-controlled (the palm exerts `wrench_T` on the world in that direction, with a PI loop
/// on the F/T sensor and damping). Vectors are [rx, ry, rz, x, y, z] in T.
struct HybridCommand {
  Eigen::Isometry3d X_WPalm_desired = Eigen::Isometry3d::Identity();
  Eigen::Matrix3d R_WT = Eigen::Matrix3d::Identity();
  std::array<bool, 6> force_controlled = {false, false, false, false, false, false};
  /// Wrench the palm exerts on the world in the force-controlled directions [N m, N], in T,
  /// torque about the palm origin.
  Eigen::Matrix<double, 6, 1> wrench_T = Eigen::Matrix<double, 6, 1>::Zero();
  /// Impedance of the position-controlled directions [N m/rad, N/m] and [N m s/rad, N s/m].
  Eigen::Matrix<double, 6, 1> stiffness =
      (Eigen::Matrix<double, 6, 1>() << 40, 40, 40, 1500, 1500, 1500).finished();
  Eigen::Matrix<double, 6, 1> damping =
      (Eigen::Matrix<double, 6, 1>() << 2.5, 2.5, 2.5, 80, 80, 80).finished();
  /// Integral gain of the force loop [1/s]: the commanded force grows by this fraction of the
  /// force error per second. Damping of the force-controlled directions [N s/m, N m s/rad].
  double force_integral_gain_per_s = 20.0;
  double force_damping = 40.0;
  double torque_damping = 1.0;
  /// Posture of the redundant direction (null space of the palm Jacobian) and its gains.
  Eigen::VectorXd q_posture = Eigen::VectorXd::Zero(7);
  double posture_stiffness = 10.0;  ///< [N m/rad]
  double posture_damping = 2.0;     ///< [N m s/rad]
};

/// Torque controller of the WAM: gravity compensation, joint-space PD, or hybrid
/// position/force control of the palm frame, computed from the World's state (Bullet's
/// gravity torques, the geometric Jacobian and the mass matrix; no inertia shaping). The
/// torques are explicit in time, so every gain is capped, per joint or task direction, at a
/// fraction of the stability bound of that direction's effective inertia (d <= 0.5 m / dt,
/// k <= 0.2 m / dt^2): the given gains are used where they are stable and reduced where the
/// arm is light (the wrist near q4 = 0 or q6 = 0). Call Update() once before every
/// World::Step().
class ArmController {
 public:
  enum class Mode { kGravityCompensation, kJointPd, kHybrid };

  /// Gravity compensation only: the arm floats where it is.
  void HoldGravityCompensated();
  /// Joint-space PD to q_desired with gravity compensation.
  /// @throws std::invalid_argument if q_desired or the gains are not 7 finite values (gains >= 0).
  void SetJointTarget(const Eigen::VectorXd& q_desired, const JointPdGains& gains = {});
  /// Hybrid position/force control. Resets the force integrator.
  /// @throws std::invalid_argument on non-finite or negative gains, a non-rotation R_WT, or a
  ///   posture of the wrong size.
  void SetHybrid(const HybridCommand& command);
  /// Changes the desired pose and wrench of the running hybrid command, keeping the force
  /// integrator (for trajectories). @throws std::logic_error if not in hybrid mode.
  void UpdateHybridTarget(const Eigen::Isometry3d& X_WPalm_desired,
                          const Eigen::Matrix<double, 6, 1>& wrench_T);

  Mode mode() const { return mode_; }
  const HybridCommand& hybrid_command() const { return hybrid_; }
  /// What the force loop's integral currently adds to wrench_T [N m, N], in T.
  const Eigen::Matrix<double, 6, 1>& force_integral_T() const { return force_integral_T_; }

  /// Computes the torques for the current state of `world` and sets them (SetArmTorques).
  void Update(World& world);

 private:
  Mode mode_ = Mode::kGravityCompensation;
  Eigen::VectorXd q_desired_ = Eigen::VectorXd::Zero(7);
  JointPdGains gains_;
  HybridCommand hybrid_;
  Eigen::Matrix<double, 6, 1> force_integral_T_ = Eigen::Matrix<double, 6, 1>::Zero();
};

/// The 6-D pose error [angle-axis of R_WD R_WA^T; p_WD - p_WA] of a desired pose D from an
/// actual pose A, in W (rows as in HybridCommand, before rotation into T).
Eigen::Matrix<double, 6, 1> PoseError(const Eigen::Isometry3d& X_WD, const Eigen::Isometry3d& X_WA);

}  // namespace ecgrasp::sim
