#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ecgrasp::robot {

/// Limits of one actuated joint, as given in the URDF. Revolute joints in [rad], [rad/s],
/// [N m]; prismatic joints in [m], [m/s], [N]. A continuous joint has infinite position limits.
struct JointLimits {
  double lower = 0.0;
  double upper = 0.0;
  double velocity = 0.0;
  double effort = 0.0;
};

/// Mass of one chain link L, with everything rigidly attached to it or hanging off the chain
/// from it (see RobotModel), and its centre of mass in L.
struct LinkMass {
  double mass_kg = 0.0;
  Eigen::Vector3d p_LCm = Eigen::Vector3d::Zero();  ///< centre of mass in L [m]
};

/// Options of RobotModel::SolveIk.
struct IkOptions {
  /// Success iff the final pose is within both tolerances of the target.
  double position_tolerance_m = 1e-4;
  double angle_tolerance_rad = 1e-3;
  /// Damped least-squares iterations per attempt.
  int max_iterations_per_attempt = 150;
  /// Attempts after the one from q_seed, each from a uniformly random configuration within
  /// the limits (an infinite limit is replaced by +-pi).
  int num_restarts = 20;
  /// Initial damping lambda of (J J^T + lambda^2 I); adapted per step (Levenberg-Marquardt).
  double initial_damping = 0.05;
  /// Largest joint step per iteration (inf-norm) [rad or m].
  double max_step = 0.3;
  /// Seed of the restart configurations; same inputs and seed give the same result.
  std::uint64_t seed = 0;
};

/// Result of RobotModel::SolveIk. Not finding a solution is not an error: success is false
/// and q is the best configuration found.
struct IkResult {
  Eigen::VectorXd q;  ///< within the joint limits [rad or m]
  bool success = false;
  double position_error_m = 0.0;  ///< |p_WTarget - p_WE(q)|
  double angle_error_rad = 0.0;   ///< angle of R_WTarget^T R_WE(q)
  int iterations = 0;             ///< summed over all attempts
};

/// The bundled Barrett WAM 7-DOF + BH-262 URDF (data/urdf/wam7_bh262.urdf): installed, the
/// share/ecgrasp folder beside libecgrasp's library folder (<prefix>/lib or
/// <prefix>/lib/<arch>, and the Python wheel's copy of that layout); in the build tree, the
/// source tree's data folder.
std::string DefaultUrdfPath();

/// An immutable kinematic and mass model of one serial chain of a URDF robot, from a base link
/// B to an end link E (by default wam_base -> bh_palm). W is the frame of the base link B: all
/// poses are X_WL, all vectors are expressed in W. Joints of the chain are fixed, revolute,
/// continuous or prismatic; q holds the non-fixed ones in chain order from B to E, except
/// mimic joints whose master joint is also in the chain: those follow it
/// (value = multiplier * q_master + offset, their own limits are not enforced). A mimic joint
/// whose master is not in the chain (bh_spread_2 in bh_palm -> bh_f2_tip) is an ordinary joint.
///
/// Masses: each chain link carries its own inertial plus that of every link hanging off the
/// chain from it (e.g. the fingers on bh_palm), lumped rigidly at those joints' zero positions.
/// The base link's mass does not enter GravityTorques.
///
/// The URDF is parsed with urdfdom. Loading briefly redirects console_bridge's global log
/// output to collect urdfdom's messages for the exception (the library does not print); loads
/// from several threads take turns, but do not load concurrently with other console_bridge
/// users. After loading, all methods are
/// const and thread-safe.
class RobotModel {
 public:
  /// Loads the chain base_link -> end_link from a URDF file.
  /// @throws std::runtime_error if the file cannot be read or is not a valid URDF (the message
  ///   names the file and urdfdom's reason).
  /// @throws std::invalid_argument if a link is not in the URDF, end_link is not a descendant
  ///   of base_link, or the chain contains a floating or planar joint or a mimic joint of a
  ///   mimic joint (names the link or joint and the file).
  static RobotModel FromUrdfFile(const std::string& urdf_path,
                                 const std::string& base_link = "wam_base",
                                 const std::string& end_link = "bh_palm");

  /// As FromUrdfFile, from URDF text; `source_name` names it in error messages.
  static RobotModel FromUrdfString(const std::string& urdf_xml, const std::string& base_link,
                                   const std::string& end_link,
                                   const std::string& source_name = "<string>");

  /// Number of actuated joints n (the size of q).
  int num_joints() const { return static_cast<int>(joint_names_.size()); }
  /// Names of the actuated joints, in the order of q.
  const std::vector<std::string>& joint_names() const { return joint_names_; }
  const std::vector<JointLimits>& joint_limits() const { return joint_limits_; }
  Eigen::VectorXd lower_limits() const;
  Eigen::VectorXd upper_limits() const;
  /// Names of the chain links from B (index 0) to E (last), including links behind fixed joints.
  const std::vector<std::string>& link_names() const { return link_names_; }
  /// Masses of the chain links, in the order of link_names().
  const std::vector<LinkMass>& link_masses() const { return link_masses_; }
  /// Index of `link` in link_names(). @throws std::invalid_argument if it is not in the chain.
  int LinkIndex(const std::string& link) const;

  /// True iff q has n finite entries within the limits (to `tolerance`).
  bool IsWithinLimits(const Eigen::VectorXd& q, double tolerance = 0.0) const;
  /// q clamped to the limits. @throws std::invalid_argument if q.size() != n.
  Eigen::VectorXd Clamp(const Eigen::VectorXd& q) const;

  /// X_WL of every chain link L, in the order of link_names(); the first is the identity.
  /// @throws std::invalid_argument if q.size() != n or q is not finite.
  std::vector<Eigen::Isometry3d> ForwardKinematics(const Eigen::VectorXd& q) const;

  /// X_WE, the pose of the end link.
  Eigen::Isometry3d EndPose(const Eigen::VectorXd& q) const;

  /// Geometric Jacobian J (6 x n) of the end link's origin Eo in W: [w_WE; v_WEo] = J qdot,
  /// rows 0..2 the angular velocity, rows 3..5 the translational velocity of Eo (Drake's
  /// spatial-velocity order). @throws std::invalid_argument as ForwardKinematics.
  Eigen::Matrix<double, 6, Eigen::Dynamic> PalmJacobian(const Eigen::VectorXd& q) const;

  /// Inverse kinematics of the end link pose: damped least squares (Levenberg-Marquardt
  /// damping, step accepted only if the error decreases) on the 6-D error [angle-axis of
  /// R_WTarget R_WE^T; p_WTarget - p_WEo], each step clamped to the joint limits. The first
  /// attempt starts at Clamp(q_seed), then up to options.num_restarts from seeded random
  /// configurations; stops at the first success and otherwise returns the attempt with the
  /// smallest error. Deterministic.
  /// @throws std::invalid_argument if q_seed.size() != n, or options are not positive.
  IkResult SolveIk(const Eigen::Isometry3d& X_WTarget, const Eigen::VectorXd& q_seed,
                   const IkOptions& options = {}) const;

  /// Joint torques [N m] (forces [N] on prismatic joints) that hold q static against gravity
  /// g_W [m/s^2, in W], i.e. dV/dq for V(q) = -sum_i m_i g_W . p_WCm_i(q). Computed as
  /// -sum_i J_v,i(q)^T m_i g_W, with J_v,i the translational Jacobian of link i's centre of
  /// mass (no recursive Newton-Euler: with qdot = 0 both are the same).
  /// @throws std::invalid_argument as ForwardKinematics.
  Eigen::VectorXd GravityTorques(const Eigen::VectorXd& q, const Eigen::Vector3d& g_W) const;

 private:
  enum class JointType { kFixed, kRevolute, kPrismatic };

  // The joint from chain link k-1 to chain link k (k >= 1).
  struct Segment {
    JointType type = JointType::kFixed;
    Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();  // parent link to joint frame
    Eigen::Vector3d axis_J = Eigen::Vector3d::UnitZ();       // unit axis in the joint frame
    int q_index = -1;         // entry of q that drives this joint; -1 for fixed joints
    double multiplier = 1.0;  // joint value = multiplier * q[q_index] + offset
    double offset = 0.0;
  };

  RobotModel() = default;

  void CheckConfiguration(const Eigen::VectorXd& q, const char* caller) const;
  // X_WL of every chain link; optionally, for every segment (column k - 1 for the joint into
  // link k), the unit joint axis and the joint origin in W.
  void ComputeKinematics(const Eigen::VectorXd& q, std::vector<Eigen::Isometry3d>* X_WL,
                         Eigen::Matrix3Xd* axes_W, Eigen::Matrix3Xd* origins_W) const;

  std::vector<std::string> link_names_;
  std::vector<std::string> joint_names_;
  std::vector<JointLimits> joint_limits_;
  std::vector<LinkMass> link_masses_;
  std::vector<Segment> segments_;  // segments_[k - 1] leads to link k
};

}  // namespace ecgrasp::robot
