#include "ecgrasp/sim/execute_plan.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <optional>
#include <sstream>

#include "ecgrasp/control/jump_condition.h"
#include "ecgrasp/control/motion_check.h"
#include "ecgrasp/core/check.h"
#include "ecgrasp/robot/collision_check.h"
#include "ecgrasp/sim/arm_controller.h"

namespace ecgrasp::sim {
namespace {

using control::HybridAutomaton;
using Eigen::Isometry3d;
using Eigen::Vector3d;

// One mode's straight-line trajectory of H through its waypoints, resolved from the pose the
// mode began at, timed by the mode's speeds.
class Trajectory {
 public:
  Trajectory(const Isometry3d& X_WH_entry, const control::PalmControl& palm)
      : delay_s_(palm.start_delay_s) {
    poses_.push_back(X_WH_entry);
    times_.push_back(0.0);
    for (const control::Waypoint& w : palm.waypoints) {
      const Isometry3d next = control::ResolveWaypoint(w, X_WH_entry);
      const Isometry3d& last = poses_.back();
      const double distance = (next.translation() - last.translation()).norm();
      const double angle = Eigen::AngleAxisd(last.linear().transpose() * next.linear()).angle();
      const double seconds =
          std::max(distance / palm.speed_m_per_s, angle / palm.angular_speed_rad_per_s);
      poses_.push_back(next);
      times_.push_back(times_.back() + seconds);
    }
  }

  Isometry3d At(double mode_time_s) const {
    const double t = mode_time_s - delay_s_;
    if (t <= 0.0) return poses_.front();
    for (std::size_t k = 1; k < poses_.size(); ++k) {
      if (t < times_[k]) {
        const double s = (t - times_[k - 1]) / (times_[k] - times_[k - 1]);
        const Eigen::Quaterniond a(poses_[k - 1].linear()), b(poses_[k].linear());
        Isometry3d X = Isometry3d::Identity();
        X.linear() = a.slerp(s, b).toRotationMatrix();
        X.translation() = (1.0 - s) * poses_[k - 1].translation() + s * poses_[k].translation();
        return X;
      }
    }
    return poses_.back();
  }

 private:
  double delay_s_;
  std::vector<Isometry3d> poses_;
  std::vector<double> times_;
};

// The sensors as the jump conditions read them; `hand_velocity` is the filtered velocity of the
// hand joints (HandJoint order).
control::SensorReading Read(World& world, const Isometry3d& X_PalmH, const core::Wrench& wrench,
                            const Eigen::VectorXd& hand_velocity, double mode_time_s) {
  control::SensorReading r;
  r.mode_time_s = mode_time_s;
  r.X_WH = world.PalmPose() * X_PalmH;
  r.wrench_W = wrench;
  r.p_W_sensor = world.LinkPose("ft_sensor").translation();
  const Eigen::VectorXd q = world.HandPositions();
  const Eigen::VectorXd& v = hand_velocity;
  for (int f = 0; f < 3; ++f) {
    const int p = static_cast<int>(HandJoint::kF1Proximal) + f;
    const int d = static_cast<int>(HandJoint::kF1Distal) + f;
    r.proximal_rad[f] = q[p];
    r.distal_rad[f] = q[d];
    r.proximal_velocity[f] = v[p];
    r.distal_velocity[f] = v[d];
  }
  r.proximal_upper_rad = world.HandUpperLimits()[static_cast<int>(HandJoint::kF1Proximal)];
  return r;
}

core::Wrench ToCore(const Wrench& w) { return {w.force_N, w.torque_Nm}; }

std::string Describe(const control::JumpCondition& condition, const control::SensorReading& now,
                     const control::ModeEntry& entry) {
  std::ostringstream out;
  out.precision(3);
  const double value = control::Measure(condition, now, entry);
  if (const auto* pose = std::get_if<control::PoseReached>(&condition)) {
    out << "pose error " << value << " m <= " << pose->position_tolerance_m << " m";
  } else if (const auto* wrench = std::get_if<control::WrenchChange>(&condition)) {
    if (wrench->predicted_change_W.force_N.norm() > 0.0) {
      out << "force change " << value << " N >= " << wrench->force_threshold_N << " N";
    } else {
      out << "torque change " << value << " N m >= " << wrench->torque_threshold_Nm << " N m";
    }
  } else if (const auto* bump = std::get_if<control::WrenchMagnitude>(&condition)) {
    out << "force change " << value << " N >= " << bump->force_threshold_N << " N";
  } else if (const auto* stall = std::get_if<control::FingersStalled>(&condition)) {
    out << value << " fingers stalled (>= " << stall->min_fingers << ")";
  } else if (const auto* fingers = std::get_if<control::FingersAt>(&condition)) {
    out << "pre-shape error " << value << " rad <= " << fingers->tolerance_rad << " rad";
  } else {
    out << "clock " << value << " s >= " << std::get<control::Clock>(condition).duration_s << " s";
  }
  return out.str();
}

// The hybrid command of a mode (trajectory target filled in every step).
HybridCommand CommandFor(const control::ControlMode& mode, const Eigen::VectorXd& q_posture) {
  HybridCommand command;
  command.R_WT = mode.palm.R_WT;
  for (int i = 0; i < 3; ++i) {
    command.force_controlled[i] = mode.palm.torque_axes[i];
    command.force_controlled[3 + i] = mode.palm.force_axes[i];
  }
  command.wrench_T.head<3>() = mode.palm.wrench_T.torque_Nm;
  command.wrench_T.tail<3>() = mode.palm.wrench_T.force_N;
  command.q_posture = q_posture;
  return command;
}

void CommandHand(const control::HandCommand& command, HandController& hand) {
  hand.SetSpread(command.spread_rad);
  if (command.action == control::HandCommand::Action::kOpen) {
    hand.Open(command.proximal_rad);
  } else {
    hand.Close(command.torque_limit_Nm);
  }
}

// What a failed mode ran into, seen step by step while it ran, for its failure's reason: an
// arm joint at its limit (the palm controller cannot pass it; the inverse kinematics' branch
// differs) and, in free space (control::MovesInFreeSpace, where an unexpected contact fails
// the mode), what the robot touched: a link on something the camera did not see, or the hand
// on the object. A timeout or an unexpected contact says why with it.
class ModeWitness {
 public:
  explicit ModeWitness(const World& world)
      : lower_(world.ArmLowerLimits()), upper_(world.ArmUpperLimits()) {}

  void Reset(bool free_space) {
    free_space_ = free_space;
    touched_.clear();
    hand_on_object_ = false;
    joint_ = -1;
  }

  void Observe(const World& world) {
    if (joint_ < 0) {
      const Eigen::VectorXd q = world.ArmPositions();
      for (int j = 0; j < q.size() && joint_ < 0; ++j) {
        if (q[j] <= lower_[j] + kAtLimit_rad || q[j] >= upper_[j] - kAtLimit_rad) {
          joint_ = j;
          at_upper_ = q[j] >= upper_[j] - kAtLimit_rad;
          limit_rad_ = at_upper_ ? upper_[j] : lower_[j];
        }
      }
    }
    if (!free_space_) return;
    if (touched_.empty() && world.RobotEnvironmentContacts() > 0) {
      touched_ = world.RobotEnvironmentContactPair();
    }
    hand_on_object_ = hand_on_object_ || world.HandObjectContacts() > 0;
  }

  std::string Describe() const {
    std::vector<std::string> seen;
    if (!touched_.empty()) seen.push_back(touched_);
    if (hand_on_object_) seen.push_back("the hand touched the object");
    if (joint_ >= 0) {
      std::ostringstream out;
      out << "joint " << joint_ + 1 << " reached its " << (at_upper_ ? "upper" : "lower")
          << " limit " << std::setprecision(3) << limit_rad_ << " rad";
      seen.push_back(out.str());
    }
    std::string text;
    for (const std::string& s : seen) text += (text.empty() ? "" : ", ") + s;
    return text;
  }

 private:
  static constexpr double kAtLimit_rad = 0.01;
  const Eigen::VectorXd lower_, upper_;  // the arm's joint limits [rad]
  bool free_space_ = false;
  std::string touched_;
  bool hand_on_object_ = false;
  int joint_ = -1;
  bool at_upper_ = false;
  double limit_rad_ = 0.0;
};

// Teleports the arm to `q_start` with the hand open and gravity compensated, and steps once so
// that contacts are found; what the robot then touches in the scene (the run cannot start
// there), or nothing.
std::optional<std::string> PlaceAtStart(World& world, const Eigen::VectorXd& q_start) {
  world.ResetArm(q_start);
  world.ResetHand(Eigen::VectorXd::Zero(kNumHandJoints));
  world.SetArmTorques(world.ArmGravityTorques());
  world.Step();
  if (world.RobotEnvironmentContacts() > 0) return world.RobotEnvironmentContactPair();
  return std::nullopt;
}

// `result` with the wall-clock time since `wall_start` (every way out of ExecutePlan).
ExecutionResult WithWallTime(ExecutionResult& result,
                             std::chrono::steady_clock::time_point wall_start) {
  result.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

// One run of the automaton from the start pose: the state carried from control step to control
// step (the current mode, its trajectory and jump-condition monitor, the filtered sensors) and
// the result it fills. Constructed right after PlaceAtStart: the constructor reads the object's
// start pose and the sensors' first values.
class PlanRun {
 public:
  PlanRun(World& world, const HybridAutomaton& automaton, const ExecutionOptions& options,
          const robot::ArmBranch& arm_plan, const Isometry3d& X_PalmH, double start_time_s)
      : world_(world),
        automaton_(automaton),
        options_(options),
        arm_plan_(arm_plan),
        X_PalmH_(X_PalmH),
        X_HPalm_(X_PalmH.inverse()),
        dt_(world.params().time_step_s),
        start_time_s_(start_time_s),
        up_(-world.params().gravity_W.normalized()),
        p_WO_start_(world.ObjectPose().translation()),
        hand_(options.hand),
        filtered_(ToCore(world.SensorWrenchInWorld())),
        alpha_(dt_ / (options.wrench_filter_time_constant_s + dt_)),
        hand_velocity_(world.HandVelocities()),
        alpha_hand_(dt_ / (options.finger_velocity_filter_time_constant_s + dt_)),
        witness_(world) {}

  // Runs from the initial mode until a switch to success or failure, or the time limit.
  ExecutionResult Run() {
    Enter(automaton_.initial_mode);
    Frame(false);
    std::optional<int> end_target;
    while (!end_target) end_target = Step();
    Finish(*end_target);
    return result_;
  }

 private:
  // Switches to mode `m`: its trajectory from where the palm is now, its monitor with the
  // sensors now as the mode's entry values, the arm's and hand's commands and a new record.
  void Enter(int m) {
    mode_ = m;
    mode_start_s_ = world_.time_s();
    const control::ControlMode& cm = automaton_.modes[m];
    const control::SensorReading now = Read(world_, X_PalmH_, filtered_, hand_velocity_, 0.0);
    control::ModeEntry entry;
    entry.X_WH = now.X_WH;
    entry.wrench_W = filtered_;
    entry.p_W_sensor = now.p_W_sensor;
    entry.proximal_rad = now.proximal_rad;
    entry.distal_rad = now.distal_rad;
    trajectory_.emplace(now.X_WH, cm.palm);
    monitor_.emplace(automaton_, m, entry);
    witness_.Reset(control::MovesInFreeSpace(automaton_, m));
    HybridCommand command = CommandFor(cm, arm_plan_.q_targets[static_cast<std::size_t>(m)]);
    command.X_WPalm_desired = now.X_WH * X_HPalm_;
    arm_.SetHybrid(command);
    CommandHand(cm.hand, hand_);
    ModeRecord record;
    record.mode = m;
    record.name = cm.name;
    record.entry_time_s = mode_start_s_ - start_time_s_;
    record.X_WH_entry = now.X_WH;
    result_.modes.push_back(record);
    if (cm.kind == control::ModeKind::kHold) {
      X_PalmO_hold_start_ = world_.PalmPose().inverse() * world_.ObjectPose();
    }
  }

  // Hands the world to options.on_frame once every frame period, and at the end (`last`).
  void Frame(bool last) {
    const double t = world_.time_s() - start_time_s_;
    if (!options_.on_frame || (!last && t < next_frame_s_ - 1e-9)) return;
    options_.on_frame(world_, t, automaton_.modes[mode_].name);
    next_frame_s_ += options_.frame_period_s;
  }

  // One control step; the run's end (kSucceeded or kFailed) if a switch or the time limit
  // ended it, nothing if it goes on (possibly in a mode just entered).
  std::optional<int> Step() {
    const double mode_time = world_.time_s() - mode_start_s_;
    const control::ControlMode& cm = automaton_.modes[mode_];
    Advance(mode_time);
    const control::SensorReading now =
        Read(world_, X_PalmH_, filtered_, hand_velocity_, world_.time_s() - mode_start_s_);
    const int fired = monitor_->Update(now, dt_);
    const bool out_of_time = world_.time_s() - start_time_s_ > options_.max_simulated_s;
    if (fired < 0 && !out_of_time) return std::nullopt;
    RecordExit(now);
    if (fired < 0) {
      result_.reason =
          "the run took longer than " + std::to_string(options_.max_simulated_s) + " s";
      result_.failed_mode = cm.name;
      return control::kFailed;
    }
    return TakeSwitch(automaton_.switches[static_cast<std::size_t>(fired)], now, cm);
  }

  // Moves the controllers' targets along the trajectory, steps the world and the sensor
  // filters, and notes what the step ran into.
  void Advance(double mode_time_s) {
    arm_.UpdateHybridTarget(trajectory_->At(mode_time_s) * X_HPalm_,
                            arm_.hybrid_command().wrench_T);
    arm_.Update(world_);
    hand_.Update(world_);
    world_.Step();
    const core::Wrench raw = ToCore(world_.SensorWrenchInWorld());
    filtered_.force_N += alpha_ * (raw.force_N - filtered_.force_N);
    filtered_.torque_Nm += alpha_ * (raw.torque_Nm - filtered_.torque_Nm);
    hand_velocity_ += alpha_hand_ * (world_.HandVelocities() - hand_velocity_);
    Frame(false);
    witness_.Observe(world_);
    if (!result_.arm_touched_environment && world_.ArmEnvironmentContacts() > 0) {
      result_.arm_touched_environment = true;
      result_.arm_contact = world_.ArmEnvironmentContactPair();
      result_.arm_contact_time_s = world_.time_s() - start_time_s_;
    }
  }

  // The current mode's record at its exit: time, wrench, contacts, palm and object.
  void RecordExit(const control::SensorReading& now) {
    ModeRecord& record = result_.modes.back();
    record.exit_time_s = world_.time_s() - start_time_s_;
    record.wrench_at_switch_W = filtered_;
    record.hand_object_contacts = world_.HandObjectContacts();
    record.hand_environment_contacts = world_.HandEnvironmentContacts();
    record.X_WH_exit = now.X_WH;
    record.p_WO_exit = world_.ObjectPose().translation();
  }

  // Follows the switch `sw` that fired in mode `cm`: records what it measured, then ends the run
  // (with the failure's reason) or enters the next mode (nothing returned).
  std::optional<int> TakeSwitch(const control::ControlSwitch& sw, const control::SensorReading& now,
                                const control::ControlMode& cm) {
    ModeRecord& record = result_.modes.back();
    record.ended_by = sw.name;
    std::string what;
    for (const control::JumpCondition& c : sw.conditions) {
      what += (what.empty() ? "" : ", ") + Describe(c, now, monitor_->entry());
    }
    record.condition = what;
    if (sw.target == control::kFailed) {
      result_.reason = sw.failure_reason;
      if (const std::string closest = monitor_->Closest();
          !closest.empty() && std::holds_alternative<control::Clock>(sw.conditions.front())) {
        result_.reason += " (" + closest + ")";
      }
      if (const std::string seen = witness_.Describe(); !seen.empty()) {
        result_.reason += "; in the mode: " + seen;
      }
      result_.failed_mode = cm.name;
      return control::kFailed;
    }
    if (sw.target == control::kSucceeded) return control::kSucceeded;
    Enter(sw.target);
    return std::nullopt;
  }

  // The last frame and the measurements at the end of the run; a run that reached kSucceeded
  // is a success only if it meets every criterion of ExecutionOptions.
  void Finish(int end_target) {
    Frame(true);
    result_.simulated_s = world_.time_s() - start_time_s_;
    result_.object_rise_m = (world_.ObjectPose().translation() - p_WO_start_).dot(up_);
    result_.finger_contacts = world_.FingerObjectContacts();
    if (X_PalmO_hold_start_) {
      const Isometry3d X_PalmO = world_.PalmPose().inverse() * world_.ObjectPose();
      result_.slip_hold_m = (X_PalmO.translation() - X_PalmO_hold_start_->translation()).norm();
    }
    if (end_target == control::kSucceeded) {
      result_.reason = UnmetCriterion();
      if (!result_.reason.empty()) result_.failed_mode = automaton_.modes[mode_].name;
    }
    result_.success = end_target == control::kSucceeded && result_.reason.empty();
    result_.outcome = result_.success ? "success" : "failure";
  }

  // Why a run whose automaton succeeded still failed: the first success criterion of
  // ExecutionOptions that the end measurements do not meet, or "" if they meet every one.
  std::string UnmetCriterion() const {
    const int touching =
        static_cast<int>(std::count_if(result_.finger_contacts.begin(),
                                       result_.finger_contacts.end(), [](int n) { return n > 0; }));
    std::ostringstream why;
    why.precision(3);
    if (result_.object_rise_m < options_.min_lift_m) {
      why << "the object rose " << result_.object_rise_m << " m, less than " << options_.min_lift_m
          << " m";
    } else if (touching < options_.min_fingers_touching) {
      why << touching << " finger(s) touch the object at the end";
    } else if (result_.slip_hold_m > options_.max_slip_m) {
      why << "the object slipped " << result_.slip_hold_m << " m in the hand while holding";
    } else if (result_.arm_touched_environment) {
      why << "an arm link touched the environment (" << result_.arm_contact << " at "
          << result_.arm_contact_time_s << " s)";
    }
    return why.str();
  }

  World& world_;
  const HybridAutomaton& automaton_;
  const ExecutionOptions& options_;
  const robot::ArmBranch& arm_plan_;
  const Isometry3d X_PalmH_;
  const Isometry3d X_HPalm_;
  const double dt_;
  const double start_time_s_;
  const Vector3d up_;
  // Initialised in this order, the order of the reads of the world in the constructor.
  const Vector3d p_WO_start_;
  ArmController arm_;
  HandController hand_;
  core::Wrench filtered_;  // the F/T wrench through the low-pass filter (W)
  const double alpha_;
  Eigen::VectorXd hand_velocity_;  // the hand joints' velocities through theirs
  const double alpha_hand_;

  int mode_ = 0;
  double mode_start_s_ = 0.0;
  std::optional<Trajectory> trajectory_;
  std::optional<control::SwitchMonitor> monitor_;
  std::optional<Isometry3d> X_PalmO_hold_start_;
  ModeWitness witness_;
  double next_frame_s_ = 0.0;
  ExecutionResult result_;
};

}  // namespace

bool ExecutionOptions::IsValid(std::string* error) const {
  std::string message;
  if (!hand.IsValid(&message)) message = "hand." + message;
  auto check = [&message](double value, const char* name) {
    if (message.empty() && !(std::isfinite(value) && value > 0.0)) {
      message = std::string(name) + " must be a finite number > 0";
    }
  };
  check(wrench_filter_time_constant_s, "wrench_filter_time_constant_s");
  check(finger_velocity_filter_time_constant_s, "finger_velocity_filter_time_constant_s");
  check(min_lift_m, "min_lift_m");
  check(max_slip_m, "max_slip_m");
  check(max_simulated_s, "max_simulated_s");
  check(frame_period_s, "frame_period_s");
  if (message.empty() && (min_fingers_touching < 1 || min_fingers_touching > 3)) {
    message = "min_fingers_touching must be 1, 2 or 3";
  }
  if (message.empty() && arm_branch < 0) message = "arm_branch must be >= 0";
  if (error != nullptr) *error = message;
  return message.empty();
}

ExecutionResult ExecutePlan(World& world, const robot::RobotModel& model,
                            const control::HybridAutomaton& automaton,
                            const ExecutionOptions& options) {
  std::string error;
  ECGRASP_THROW_UNLESS(options.IsValid(&error), "sim::ExecutePlan: ExecutionOptions." << error);
  ECGRASP_THROW_UNLESS(automaton.IsValid(&error), "sim::ExecutePlan: automaton: " << error);
  ECGRASP_THROW_UNLESS(
      model.num_joints() == World::kNumArmJoints,
      "sim::ExecutePlan: the robot model has " << model.num_joints() << " joints, the world 7");
  const auto wall_start = std::chrono::steady_clock::now();
  ExecutionResult result;
  const Isometry3d X_PalmH(Eigen::Translation3d(0.0, 0.0, automaton.palm_face_offset_m));
  const std::vector<robot::ArmBranch> branches =
      robot::ArmBranchesOf(model, world.LinkPose("wam_base"), automaton, options.ik);
  if (options.arm_branch > 0 && options.arm_branch >= static_cast<int>(branches.size())) {
    result.outcome = "unreachable";
    result.failed_mode = automaton.modes[automaton.initial_mode].name;
    result.reason = "arm branch " + std::to_string(options.arm_branch) +
                    " asked for, the arm has " + std::to_string(branches.size()) +
                    " through the plan's poses";
    return WithWallTime(result, wall_start);
  }
  const robot::ArmBranch arm_plan = branches.empty()
                                        ? robot::ArmBranch()
                                        : branches[static_cast<std::size_t>(options.arm_branch)];
  if (!arm_plan.reached_all()) {
    const std::string unreachable =
        arm_plan.q_start.size() == 0
            ? std::string("the start pose")
            : automaton.modes[static_cast<std::size_t>(arm_plan.first_unreached)].name;
    result.outcome = "unreachable";
    result.failed_mode = unreachable;
    result.reason = "no inverse kinematics for the target of mode '" + unreachable + "'";
    return WithWallTime(result, wall_start);
  }

  const double start_time_s = world.time_s();
  if (const std::optional<std::string> contact = PlaceAtStart(world, arm_plan.q_start)) {
    result.outcome = "unreachable";
    result.failed_mode = automaton.modes[automaton.initial_mode].name;
    result.reason = "the robot collides with the scene at the start pose (" + *contact + ")";
    return WithWallTime(result, wall_start);
  }
  result = PlanRun(world, automaton, options, arm_plan, X_PalmH, start_time_s).Run();
  return WithWallTime(result, wall_start);
}

}  // namespace ecgrasp::sim
