#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ecgrasp/control/hybrid_automaton.h"
#include "ecgrasp/core/wrench.h"

namespace ecgrasp::control {

/// What a robot senses at one control step, as the jump conditions read it.
struct SensorReading {
  double mode_time_s = 0.0;  ///< since the current mode began
  /// X_WH of the hand frame (forward kinematics of the joint encoders).
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
  /// The wrist F/T sensor: the wrench the environment exerts on the hand, in W, torque about
  /// the sensor origin p_W_sensor (filtered as a real sensor would be).
  core::Wrench wrench_W;
  Eigen::Vector3d p_W_sensor = Eigen::Vector3d::Zero();
  /// Per finger (F1, F2, F3): proximal and distal joint angles [rad] and velocities [rad/s]
  /// (low-pass filtered: at a joint limit or squeezing, single-step velocities are spiky).
  std::array<double, 3> proximal_rad{};
  std::array<double, 3> distal_rad{};
  std::array<double, 3> proximal_velocity{};
  std::array<double, 3> distal_velocity{};
  /// The proximal joints' upper limit [rad] (a finger there has closed on nothing).
  double proximal_upper_rad = 2.443;
};

/// What the conditions of a mode compare against: the reading when the mode began.
struct ModeEntry {
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
  core::Wrench wrench_W;
  Eigen::Vector3d p_W_sensor = Eigen::Vector3d::Zero();
  std::array<double, 3> proximal_rad{};
  std::array<double, 3> distal_rad{};
};

/// The goal of a waypoint or PoseReached resolved against the entry pose.
Eigen::Isometry3d ResolveWaypoint(const Waypoint& waypoint, const Eigen::Isometry3d& X_WH_entry);

/// The nominal X_WH at the end of every mode, in order: its waypoints resolved one after the
/// other from the start pose (relative ones from the previous mode's end).
std::vector<Eigen::Isometry3d> NominalEnds(const HybridAutomaton& automaton);

/// Whether `condition` holds at this instant (a switch's hold time is applied by
/// SwitchMonitor).
bool IsMet(const JumpCondition& condition, const SensorReading& now, const ModeEntry& entry);

/// The quantity a condition compares with its threshold, for logs: the position error [m]
/// (PoseReached), the projected wrench change [N, or N m for a torque-only prediction], the
/// force change [N] (WrenchMagnitude), the number of fingers stopped on something (-1 while one
/// moves), the largest proximal error [rad], the mode time [s].
double Measure(const JumpCondition& condition, const SensorReading& now, const ModeEntry& entry);

/// Evaluates the switches leaving one mode over a stream of readings: a switch fires once all
/// its conditions have held continuously for its hold_s.
class SwitchMonitor {
 public:
  /// Watches the switches of `automaton` leaving `mode`, from the reading `entry`.
  SwitchMonitor(const HybridAutomaton& automaton, int mode, const ModeEntry& entry);

  /// Feeds one reading `dt_s` after the previous one; returns the index (into
  /// automaton.switches) of the first switch that fires, or -1.
  int Update(const SensorReading& now, double dt_s);

  const ModeEntry& entry() const { return entry_; }

  /// How near the switches that do not fail the run came to firing, for a timeout's reason:
  /// the best reading so far of each of their wrench-change conditions (the largest projected
  /// change), pose conditions (the smallest position error) and stalled-finger conditions (the
  /// most fingers stopped short of their limit: "the fingers closed on nothing", "the fingers
  /// never all stopped"), e.g. "torque change peaked at 0.0412 N m of 0.1 N m, pose error came
  /// to 0.0031 m of 0.01 m"; "" before any reading or when they have none.
  std::string Closest() const;

 private:
  const HybridAutomaton& automaton_;
  std::vector<int> switches_;
  std::vector<double> held_s_;
  /// Per switch and condition: the best Measure so far (NaN: not tracked or not read yet).
  std::vector<std::vector<double>> best_;
  ModeEntry entry_;
};

}  // namespace ecgrasp::control
