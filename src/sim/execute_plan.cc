#include "ecgrasp/sim/execute_plan.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <optional>
#include <sstream>

#include "ecgrasp/control/jump_condition.h"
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
// differs) and, in free space, what the robot touched (a link on something the camera did not
// see, or the hand on the object). A timeout or an unexpected contact says why with it.
class ModeWitness {
 public:
  void Reset(bool free_space) {
    free_space_ = free_space;
    touched_.clear();
    hand_on_object_ = false;
    joint_ = -1;
  }

  void Observe(const World& world) {
    if (joint_ < 0) {
      const Eigen::VectorXd q = world.ArmPositions();
      const Eigen::VectorXd lower = world.ArmLowerLimits();
      const Eigen::VectorXd upper = world.ArmUpperLimits();
      for (int j = 0; j < q.size() && joint_ < 0; ++j) {
        if (q[j] <= lower[j] + kAtLimit_rad || q[j] >= upper[j] - kAtLimit_rad) {
          joint_ = j;
          at_upper_ = q[j] >= upper[j] - kAtLimit_rad;
          limit_rad_ = at_upper_ ? upper[j] : lower[j];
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
  bool free_space_ = false;
  std::string touched_;
  bool hand_on_object_ = false;
  int joint_ = -1;
  bool at_upper_ = false;
  double limit_rad_ = 0.0;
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
  auto finish = [&](ExecutionResult& r) -> ExecutionResult {
    r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    return r;
  };
  const Isometry3d X_PalmH(Eigen::Translation3d(0.0, 0.0, automaton.palm_face_offset_m));
  const Isometry3d X_HPalm = X_PalmH.inverse();
  const std::vector<Isometry3d> ends_WH = control::NominalEnds(automaton);
  std::vector<Isometry3d> ends_WPalm;
  for (const Isometry3d& X : ends_WH) ends_WPalm.push_back(X * X_HPalm);
  const Isometry3d X_BW = world.LinkPose("wam_base").inverse();
  std::vector<Isometry3d> targets_B;
  for (const Isometry3d& X : ends_WPalm) targets_B.push_back(X_BW * X);
  const robot::ArmBranch arm_plan =
      robot::SolveArmBranch(model, X_BW * automaton.X_WH_start * X_HPalm, targets_B, options.ik);
  if (!arm_plan.reached_all()) {
    const std::string unreachable =
        arm_plan.q_start.size() == 0
            ? std::string("the start pose")
            : automaton.modes[static_cast<std::size_t>(arm_plan.first_unreached)].name;
    result.outcome = "unreachable";
    result.failed_mode = unreachable;
    result.reason = "no inverse kinematics for the target of mode '" + unreachable + "'";
    return finish(result);
  }

  const double dt = world.params().time_step_s;
  const double start_time = world.time_s();
  const Vector3d up = -world.params().gravity_W.normalized();
  world.ResetArm(arm_plan.q_start);
  world.ResetHand(Eigen::VectorXd::Zero(kNumHandJoints));
  world.SetArmTorques(world.ArmGravityTorques());
  world.Step();
  if (world.RobotEnvironmentContacts() > 0) {
    result.outcome = "unreachable";
    result.failed_mode = automaton.modes[automaton.initial_mode].name;
    result.reason = "the robot collides with the scene at the start pose (" +
                    world.RobotEnvironmentContactPair() + ")";
    return finish(result);
  }
  const Vector3d p_WO_start = world.ObjectPose().translation();

  ArmController arm;
  HandController hand(options.hand);
  core::Wrench filtered = ToCore(world.SensorWrenchInWorld());
  const double alpha = dt / (options.wrench_filter_time_constant_s + dt);
  Eigen::VectorXd hand_velocity = world.HandVelocities();
  const double alpha_hand = dt / (options.finger_velocity_filter_time_constant_s + dt);

  int mode = automaton.initial_mode;
  double mode_start = world.time_s();
  std::optional<Trajectory> trajectory;
  std::optional<control::SwitchMonitor> monitor;
  std::optional<Isometry3d> X_PalmO_hold_start;
  ModeWitness witness;
  auto enter = [&](int m) {
    mode = m;
    mode_start = world.time_s();
    const control::ControlMode& cm = automaton.modes[m];
    const control::SensorReading now = Read(world, X_PalmH, filtered, hand_velocity, 0.0);
    control::ModeEntry entry;
    entry.X_WH = now.X_WH;
    entry.wrench_W = filtered;
    entry.p_W_sensor = now.p_W_sensor;
    entry.proximal_rad = now.proximal_rad;
    entry.distal_rad = now.distal_rad;
    trajectory.emplace(now.X_WH, cm.palm);
    monitor.emplace(automaton, m, entry);
    witness.Reset(cm.kind == control::ModeKind::kApproach ||
                  cm.kind == control::ModeKind::kPositioning ||
                  (cm.kind == control::ModeKind::kCaging && !cm.palm.force_axes[2]));
    HybridCommand command = CommandFor(cm, arm_plan.q_targets[static_cast<std::size_t>(m)]);
    command.X_WPalm_desired = now.X_WH * X_HPalm;
    arm.SetHybrid(command);
    CommandHand(cm.hand, hand);
    ModeRecord record;
    record.mode = m;
    record.name = cm.name;
    record.entry_time_s = mode_start - start_time;
    record.X_WH_entry = now.X_WH;
    result.modes.push_back(record);
    if (cm.kind == control::ModeKind::kHold) {
      X_PalmO_hold_start = world.PalmPose().inverse() * world.ObjectPose();
    }
  };
  enter(mode);
  double next_frame_s = 0.0;
  auto frame = [&](bool last) {
    const double t = world.time_s() - start_time;
    if (!options.on_frame || (!last && t < next_frame_s - 1e-9)) return;
    options.on_frame(world, t, automaton.modes[mode].name);
    next_frame_s += options.frame_period_s;
  };
  frame(false);

  int end_target = control::kFailed;
  while (true) {
    const double mode_time = world.time_s() - mode_start;
    const control::ControlMode& cm = automaton.modes[mode];
    arm.UpdateHybridTarget(trajectory->At(mode_time) * X_HPalm, arm.hybrid_command().wrench_T);
    arm.Update(world);
    hand.Update(world);
    world.Step();
    const core::Wrench raw = ToCore(world.SensorWrenchInWorld());
    filtered.force_N += alpha * (raw.force_N - filtered.force_N);
    filtered.torque_Nm += alpha * (raw.torque_Nm - filtered.torque_Nm);
    hand_velocity += alpha_hand * (world.HandVelocities() - hand_velocity);
    frame(false);
    witness.Observe(world);
    if (!result.arm_touched_environment && world.ArmEnvironmentContacts() > 0) {
      result.arm_touched_environment = true;
      result.arm_contact = world.ArmEnvironmentContactPair();
      result.arm_contact_time_s = world.time_s() - start_time;
    }
    const control::SensorReading now =
        Read(world, X_PalmH, filtered, hand_velocity, world.time_s() - mode_start);
    const int fired = monitor->Update(now, dt);
    const bool out_of_time = world.time_s() - start_time > options.max_simulated_s;
    if (fired < 0 && !out_of_time) continue;
    ModeRecord& record = result.modes.back();
    record.exit_time_s = world.time_s() - start_time;
    record.wrench_at_switch_W = filtered;
    record.hand_object_contacts = world.HandObjectContacts();
    record.hand_environment_contacts = world.HandEnvironmentContacts();
    record.X_WH_exit = now.X_WH;
    record.p_WO_exit = world.ObjectPose().translation();
    if (fired < 0) {
      result.reason = "the run took longer than " + std::to_string(options.max_simulated_s) + " s";
      result.failed_mode = cm.name;
      break;
    }
    const control::ControlSwitch& sw = automaton.switches[static_cast<std::size_t>(fired)];
    record.ended_by = sw.name;
    std::string what;
    for (const control::JumpCondition& c : sw.conditions) {
      what += (what.empty() ? "" : ", ") + Describe(c, now, monitor->entry());
    }
    record.condition = what;
    if (sw.target == control::kFailed) {
      result.reason = sw.failure_reason;
      if (const std::string closest = monitor->Closest();
          !closest.empty() && std::holds_alternative<control::Clock>(sw.conditions.front())) {
        result.reason += " (" + closest + ")";
      }
      if (const std::string seen = witness.Describe(); !seen.empty()) {
        result.reason += "; in the mode: " + seen;
      }
      result.failed_mode = cm.name;
      end_target = control::kFailed;
      break;
    }
    if (sw.target == control::kSucceeded) {
      end_target = control::kSucceeded;
      break;
    }
    enter(sw.target);
  }

  frame(true);
  result.simulated_s = world.time_s() - start_time;
  result.object_rise_m = (world.ObjectPose().translation() - p_WO_start).dot(up);
  result.finger_contacts = world.FingerObjectContacts();
  if (X_PalmO_hold_start) {
    const Isometry3d X_PalmO = world.PalmPose().inverse() * world.ObjectPose();
    result.slip_hold_m = (X_PalmO.translation() - X_PalmO_hold_start->translation()).norm();
  }
  if (end_target == control::kSucceeded) {
    const int touching = static_cast<int>(std::count_if(
        result.finger_contacts.begin(), result.finger_contacts.end(), [](int n) { return n > 0; }));
    const std::string last = automaton.modes[mode].name;
    std::ostringstream why;
    why.precision(3);
    if (result.object_rise_m < options.min_lift_m) {
      why << "the object rose " << result.object_rise_m << " m, less than " << options.min_lift_m
          << " m";
    } else if (touching < options.min_fingers_touching) {
      why << touching << " finger(s) touch the object at the end";
    } else if (result.slip_hold_m > options.max_slip_m) {
      why << "the object slipped " << result.slip_hold_m << " m in the hand while holding";
    } else if (result.arm_touched_environment) {
      why << "an arm link touched the environment (" << result.arm_contact << " at "
          << result.arm_contact_time_s << " s)";
    }
    result.reason = why.str();
    if (!result.reason.empty()) result.failed_mode = last;
  }
  result.success = end_target == control::kSucceeded && result.reason.empty();
  result.outcome = result.success ? "success" : "failure";
  return finish(result);
}

}  // namespace ecgrasp::sim
