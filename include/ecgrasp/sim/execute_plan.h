#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ecgrasp/control/hybrid_automaton.h"
#include "ecgrasp/core/wrench.h"
#include "ecgrasp/robot/robot_model.h"
#include "ecgrasp/sim/hand_controller.h"
#include "ecgrasp/sim/world.h"

namespace ecgrasp::sim {

/// How ExecutePlan runs an automaton and judges the outcome.
struct ExecutionOptions {
  HandParams hand;
  /// The jump conditions read the F/T wrench through a first-order low-pass filter of this
  /// time constant [s] (contact impulses of single steps are spiky; a real sensor is filtered).
  double wrench_filter_time_constant_s = 0.01;
  /// ... and the finger joint velocities through one of this time constant [s] (a joint
  /// pressed against its limit or an object jitters from step to step).
  double finger_velocity_filter_time_constant_s = 0.05;
  /// Success: the object's centre rose at least min_lift_m, at least min_fingers_touching
  /// fingers touch it at the end, it moved at most max_slip_m in the palm frame during the
  /// hold, and no arm link touched the environment at any time.
  double min_lift_m = 0.10;
  int min_fingers_touching = 2;
  double max_slip_m = 0.01;
  /// A run still going after this much simulated time fails [s].
  double max_simulated_s = 120.0;
  /// Inverse kinematics of every target (the first target is tried from several seeds).
  robot::IkOptions ik;
  /// Which of the arm's branches through the automaton's poses to run, an index into
  /// robot::SolveArmBranches (0: the best; the collision check's choice is
  /// control::CheckedAutomaton::arm_branch). A plan with fewer branches is unreachable.
  int arm_branch = 0;
  /// Called with the world, the simulated time since the start [s] and the current mode's name
  /// at the start, every frame_period_s [s] and at the end (a FrameRecorder writes pictures);
  /// empty: not called.
  std::function<void(const World&, double, const std::string&)> on_frame;
  double frame_period_s = 0.1;

  /// Every field in range; otherwise *error names the field.
  bool IsValid(std::string* error = nullptr) const;
};

/// What happened in one mode of a run.
struct ModeRecord {
  int mode = 0;
  std::string name;
  double entry_time_s = 0.0;
  double exit_time_s = 0.0;
  /// The switch that ended the mode ("" if the run stopped inside it) and what it measured
  /// ("wrench change 2.4 N >= 2 N", "pose error 0.004 m", ...).
  std::string ended_by;
  std::string condition;
  /// The filtered F/T wrench (environment on the hand, W, about the sensor origin) at the
  /// switch, contact points of the hand with the object and with the environment then.
  core::Wrench wrench_at_switch_W;
  int hand_object_contacts = 0;
  int hand_environment_contacts = 0;
  Eigen::Isometry3d X_WH_entry = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_WH_exit = Eigen::Isometry3d::Identity();
  Eigen::Vector3d p_WO_exit = Eigen::Vector3d::Zero();  ///< the object's centre at the switch
};

/// The outcome of ExecutePlan.
struct ExecutionResult {
  /// "success", "failure" (a timeout, a lost object, an arm collision) or "unreachable" (no
  /// inverse kinematics for a mode's target, or the robot collides at the start).
  std::string outcome = "failure";
  bool success = false;
  std::string reason;       ///< why not a success ("" on success)
  std::string failed_mode;  ///< the mode it failed in ("" on success)
  std::vector<ModeRecord> modes;
  /// Measured at the end of the run.
  double object_rise_m = 0.0;            ///< the object's centre against gravity, from its start
  double slip_hold_m = 0.0;              ///< its motion in the palm frame during the hold
  std::array<int, 3> finger_contacts{};  ///< contact points per finger with the object
  bool arm_touched_environment = false;
  std::string arm_contact;  ///< the first arm-environment contact ("<link> touches '<name>'")
  double arm_contact_time_s = 0.0;
  double simulated_s = 0.0;
  double wall_s = 0.0;
};

/// Executes `automaton` in `world` (the scene's true geometry) with the WAM + BarrettHand:
/// inverse kinematics (`model`, base link at world.LinkPose("wam_base")) for every target of
/// every mode, the arm teleported to the start pose, then every control step the modes' hybrid
/// position/force commands (ArmController, HandController) and their jump conditions on the
/// simulated sensors (palm pose, filtered F/T wrench, finger joints). Not succeeding is a
/// result, not an error.
/// @throws std::invalid_argument if the automaton or the options are not valid, or `model`
///   does not have the world's 7 arm joints.
ExecutionResult ExecutePlan(World& world, const robot::RobotModel& model,
                            const control::HybridAutomaton& automaton,
                            const ExecutionOptions& options = {});

}  // namespace ecgrasp::sim
