#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ecgrasp/core/wrench.h"
#include "ecgrasp/ece/ece.h"

/// Hybrid automata of hybrid position/force controllers (the paper's Sec. III, last paragraph):
/// a plan X_1 ↦ … ↦ X_n becomes one control mode per ECE plus approach, lift and hold, and the
/// switches between them fire on what a real robot senses: the hand pose entering a region, the
/// wrist F/T wrench changing the way the next ECE's wrench predicts, the fingers stalling, a
/// clock. Robot-agnostic: nothing here knows Bullet; sim::ExecutePlan runs it.
///
/// Frames: W is the world frame (z up). H is the hand frame of the ECEs: the palm frame's axes
/// (z the approach direction out of the palm, y the direction the fingers close along: F3 on +y,
/// F1 and F2 on -y), its origin at the centre of the palm plate's face (see HandGeometry).
namespace ecgrasp::control {

/// What a control mode does: the ECE kind it exploits, or the phases around the plan.
enum class ModeKind {
  kApproach,      ///< the hand opens to its first pre-shape at the start pose
  kPositioning,   ///< free-space motion into the next ECE's region, guarded when it is a contact
  kSliding,       ///< along a surface, the normal force held
  kCaging,        ///< the palm over the object at the box pre-grasp
  kSurfaceGrasp,  ///< close with the wrist compliant along the support normal
  kWallGrasp,     ///< object held against the wall while the fingers close
  kEdgeGrasp,     ///< object pushed over the convex edge, then the fingers wrap it
  kLift,          ///< raise the grasped object
  kHold,          ///< hold it still
};

/// JSON name: approach, positioning, sliding, caging, surface_grasp, wall_grasp, edge_grasp,
/// lift, hold.
std::string_view ToString(ModeKind kind);
/// @throws std::invalid_argument for any other name.
ModeKind ModeKindFromString(std::string_view name);
/// The mode kind that exploits an ECE of `kind`.
ModeKind ModeKindOf(ece::EceKind kind);

/// The hand's command in a mode (a BarrettHand: three fingers, one spread joint).
struct HandCommand {
  enum class Action { kOpen, kClose };
  Action action = Action::kOpen;
  /// kOpen: the pre-shape, every finger's proximal joint at this angle [rad] (0: fully open).
  double proximal_rad = 0.0;
  /// Spread of F1 and F2 [rad] (0: both opposite F3).
  double spread_rad = 0.0;
  /// kClose: motor torque limit of every finger [N m] (> 0).
  double torque_limit_Nm = 0.0;
};

/// A target of the hand frame H on a mode's straight-line trajectory.
struct Waypoint {
  /// X_WH. When relative_to_entry, its translation is an offset in W from the hand's position
  /// at the start of the mode (its rotation is still R_WH: lift the hand 10 cm, keeping it
  /// level).
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
  bool relative_to_entry = false;
};

/// The hybrid position/force set-point of the hand in one mode. The hand moves from where it
/// is when the mode starts through `waypoints` in straight lines (positions linear, rotations
/// by slerp) at the given speeds; in the force-controlled directions of the task frame T the
/// trajectory is ignored and the hand exerts `wrench_T` on the environment instead.
struct PalmControl {
  std::vector<Waypoint> waypoints;  ///< empty: hold the entry pose
  double speed_m_per_s = 0.1;
  double angular_speed_rad_per_s = 0.5;
  /// The trajectory starts this long after the mode does (the fingers reach their pre-shape).
  double start_delay_s = 0.0;
  /// R_WT: the task frame's axes in W (its origin is the hand's).
  Eigen::Matrix3d R_WT = Eigen::Matrix3d::Identity();
  /// Force-controlled translations along T's x, y, z and rotations about them.
  std::array<bool, 3> force_axes{false, false, false};
  std::array<bool, 3> torque_axes{false, false, false};
  /// What the hand exerts on the environment in the force-controlled directions, in T
  /// (force [N], torque [N m] about the hand origin); other components are ignored.
  core::Wrench wrench_T;
};

/// The hand frame H within a tolerance of a goal pose: position within position_tolerance_m
/// (the component along `unmeasured_axis_W` — a force-controlled direction — not counted; zero:
/// all three), orientation within angle_tolerance_rad. HAL: FramePoseSensor, NORM_TRANSFORM.
struct PoseReached {
  Waypoint goal;
  double position_tolerance_m = 0.01;
  double angle_tolerance_rad = 0.1;
  Eigen::Vector3d unmeasured_axis_W = Eigen::Vector3d::Zero();
};

/// The wrist F/T wrench (the environment on the hand, in W) changed since the mode began in the
/// direction of `predicted_change_W` (w_next - w_this of the ECEs): (F - F_entry)·f̂ >=
/// force_threshold_N when the prediction has a force, and (τ - τ_entry)·τ̂ >=
/// torque_threshold_Nm when it has a torque (both when it has both). The torque is taken about
/// `torque_point_H` (a point in H; the sensor reads it about its own origin and the reading
/// is moved there), or about the sensor origin when unset. About a point in the plane where
/// fingertips slide, their friction has no moment, while the normal force shifting from the
/// front fingers to the back ones (the front ones passed an edge) does. HAL: ForceTorqueSensor,
/// THRESH_UPPER_BOUND on the projection.
struct WrenchChange {
  core::Wrench predicted_change_W;
  double force_threshold_N = 2.0;
  double torque_threshold_Nm = 0.1;
  std::optional<Eigen::Vector3d> torque_point_H;
};

/// The grasp closed: every finger has moved by at least `min_motion_rad` (proximal plus
/// distal) since the mode began and now moves slower than `stall_velocity_rad_per_s` (proximal
/// and distal; the readings' velocities are filtered), and at least `min_fingers` of them
/// stopped short of their closed limit (on something). HAL: JointVelocitySensor.
struct FingersStalled {
  int min_fingers = 1;
  double min_motion_rad = 0.1;
  double stall_velocity_rad_per_s = 0.1;
};

/// The F/T force changed since the mode began by at least force_threshold_N in any direction:
/// an unexpected contact in free space. HAL: ForceTorqueSensor, NORM_L2 with negate.
struct WrenchMagnitude {
  double force_threshold_N = 10.0;
};

/// Every finger's proximal joint within tolerance_rad of proximal_rad (a pre-shape reached).
/// HAL: JointConfigurationSensor.
struct FingersAt {
  double proximal_rad = 0.0;
  double tolerance_rad = 0.05;
};

/// The mode has run for duration_s. HAL: ClockSensor.
struct Clock {
  double duration_s = 0.0;
};

/// One predicate a switch evaluates on the robot's sensors.
using JumpCondition =
    std::variant<PoseReached, WrenchChange, WrenchMagnitude, FingersStalled, FingersAt, Clock>;

/// JSON / log name of a condition's type: pose, wrench, wrench_magnitude, stall, fingers_at,
/// clock.
std::string_view ConditionTypeName(const JumpCondition& condition);

/// Targets of a switch besides the modes.
inline constexpr int kSucceeded = -1;
inline constexpr int kFailed = -2;

/// A switch from `source` to `target` (a mode index, kSucceeded or kFailed), taken when every
/// condition has held continuously for `hold_s`.
struct ControlSwitch {
  std::string name;
  int source = 0;
  int target = 0;
  std::vector<JumpCondition> conditions;
  double hold_s = 0.0;
  /// Why the run failed, for a switch to kFailed ("" otherwise).
  std::string failure_reason;
};

/// One control mode: a hybrid position/force set-point of the hand and a hand command.
struct ControlMode {
  std::string name;  ///< unique in the automaton, e.g. "2 sliding (ECE 14)"
  ModeKind kind = ModeKind::kApproach;
  std::optional<int> ece_id;  ///< the ECE it exploits, if any
  PalmControl palm;
  HandCommand hand;
  /// Whether the mode's last absolute waypoint lies in the intersection of its ECE's region and
  /// the next one's (obb_i ∩ obb_j, R_i ∩ R_j); the finger geometry may move a target out of a
  /// coarse ECE box (a pre-grasp height, say). Empty when the mode has no such target.
  std::optional<bool> target_in_intersection;
};

/// A plan as a hybrid automaton. Modes run from `initial_mode`; each mode's outgoing switches
/// are evaluated every control step in the order of `switches`, the first to fire wins.
struct HybridAutomaton {
  std::string name;
  std::vector<int> plan_ece_ids;
  ece::EceKind grasp_kind = ece::EceKind::kSurfaceGrasp;
  /// X_WH of the hand when the run starts (the plan's start pose).
  Eigen::Isometry3d X_WH_start = Eigen::Isometry3d::Identity();
  /// H relative to the robot's palm link: X_PalmH = translation(0, 0, palm_face_offset_m).
  double palm_face_offset_m = 0.0;
  std::vector<ControlMode> modes;
  std::vector<ControlSwitch> switches;
  int initial_mode = 0;

  /// Index of the mode named `name`, or -1.
  int ModeIndex(const std::string& name) const;
  /// Indices into `switches` of the switches leaving mode `mode`, in order.
  std::vector<int> SwitchesFrom(int mode) const;
  /// Modes, switch ends, waypoints and conditions well formed; otherwise *error says which.
  bool IsValid(std::string* error = nullptr) const;
};

}  // namespace ecgrasp::control
