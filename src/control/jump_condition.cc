#include "ecgrasp/control/jump_condition.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace ecgrasp::control {
namespace {

// A finger within this of its closed limit closed on nothing.
constexpr double kClosedLimitMargin_rad = 0.05;

double PositionError(const PoseReached& c, const SensorReading& now, const ModeEntry& entry) {
  const Eigen::Isometry3d goal = ResolveWaypoint(c.goal, entry.X_WH);
  Eigen::Vector3d error = goal.translation() - now.X_WH.translation();
  if (c.unmeasured_axis_W.norm() > 0.0) {
    const Eigen::Vector3d axis = c.unmeasured_axis_W.normalized();
    error -= error.dot(axis) * axis;
  }
  return error.norm();
}

double AngleError(const PoseReached& c, const SensorReading& now, const ModeEntry& entry) {
  const Eigen::Isometry3d goal = ResolveWaypoint(c.goal, entry.X_WH);
  return Eigen::AngleAxisd(goal.linear().transpose() * now.X_WH.linear()).angle();
}

// The torque of a reading about the H point `point_H` (about the sensor origin when unset).
Eigen::Vector3d TorqueAbout(const std::optional<Eigen::Vector3d>& point_H,
                            const core::Wrench& wrench_W, const Eigen::Vector3d& p_W_sensor,
                            const Eigen::Isometry3d& X_WH) {
  if (!point_H) return wrench_W.torque_Nm;
  const Eigen::Vector3d p_W = X_WH * *point_H;
  return wrench_W.torque_Nm + (p_W_sensor - p_W).cross(wrench_W.force_N);
}

// The force and torque changes along the predicted directions (0 where nothing is predicted).
std::pair<double, double> ProjectedChange(const WrenchChange& c, const SensorReading& now,
                                          const ModeEntry& entry) {
  const Eigen::Vector3d& f = c.predicted_change_W.force_N;
  const Eigen::Vector3d& t = c.predicted_change_W.torque_Nm;
  const double df =
      f.norm() > 0.0 ? (now.wrench_W.force_N - entry.wrench_W.force_N).dot(f.normalized()) : 0.0;
  double dt = 0.0;
  if (t.norm() > 0.0) {
    const Eigen::Vector3d now_torque =
        TorqueAbout(c.torque_point_H, now.wrench_W, now.p_W_sensor, now.X_WH);
    const Eigen::Vector3d entry_torque =
        TorqueAbout(c.torque_point_H, entry.wrench_W, entry.p_W_sensor, entry.X_WH);
    dt = (now_torque - entry_torque).dot(t.normalized());
  }
  return {df, dt};
}

// The number of fingers stopped short of their closed limit, or -1 while a finger still moves
// (or has not moved yet).
int StalledFingers(const FingersStalled& c, const SensorReading& now, const ModeEntry& entry) {
  int on_something = 0;
  for (int f = 0; f < 3; ++f) {
    const double moved = std::abs(now.proximal_rad[f] - entry.proximal_rad[f]) +
                         std::abs(now.distal_rad[f] - entry.distal_rad[f]);
    const bool slow = std::abs(now.proximal_velocity[f]) < c.stall_velocity_rad_per_s &&
                      std::abs(now.distal_velocity[f]) < c.stall_velocity_rad_per_s;
    if (moved < c.min_motion_rad || !slow) return -1;
    if (now.proximal_rad[f] < now.proximal_upper_rad - kClosedLimitMargin_rad) ++on_something;
  }
  return on_something;
}

double ProximalError(const FingersAt& c, const SensorReading& now) {
  double worst = 0.0;
  for (int f = 0; f < 3; ++f)
    worst = std::max(worst, std::abs(now.proximal_rad[f] - c.proximal_rad));
  return worst;
}

}  // namespace

Eigen::Isometry3d ResolveWaypoint(const Waypoint& waypoint, const Eigen::Isometry3d& X_WH_entry) {
  if (!waypoint.relative_to_entry) return waypoint.X_WH;
  Eigen::Isometry3d X = waypoint.X_WH;
  X.translation() += X_WH_entry.translation();
  return X;
}

std::vector<Eigen::Isometry3d> NominalEnds(const HybridAutomaton& a) {
  std::vector<Eigen::Isometry3d> ends;
  Eigen::Isometry3d X = a.X_WH_start;
  for (const ControlMode& mode : a.modes) {
    // Relative waypoints are relative to the mode's entry pose (as ExecutePlan runs them).
    const Eigen::Isometry3d entry = X;
    for (const Waypoint& w : mode.palm.waypoints) X = ResolveWaypoint(w, entry);
    ends.push_back(X);
  }
  return ends;
}

bool IsMet(const JumpCondition& condition, const SensorReading& now, const ModeEntry& entry) {
  if (const auto* c = std::get_if<PoseReached>(&condition)) {
    return PositionError(*c, now, entry) <= c->position_tolerance_m &&
           AngleError(*c, now, entry) <= c->angle_tolerance_rad;
  }
  if (const auto* c = std::get_if<WrenchChange>(&condition)) {
    const auto [df, dt] = ProjectedChange(*c, now, entry);
    const bool force_ok = c->predicted_change_W.force_N.norm() == 0.0 || df >= c->force_threshold_N;
    const bool torque_ok =
        c->predicted_change_W.torque_Nm.norm() == 0.0 || dt >= c->torque_threshold_Nm;
    return force_ok && torque_ok;
  }
  if (const auto* c = std::get_if<WrenchMagnitude>(&condition)) {
    return (now.wrench_W.force_N - entry.wrench_W.force_N).norm() >= c->force_threshold_N;
  }
  if (const auto* c = std::get_if<FingersStalled>(&condition)) {
    return StalledFingers(*c, now, entry) >= c->min_fingers;
  }
  if (const auto* c = std::get_if<FingersAt>(&condition)) {
    return ProximalError(*c, now) <= c->tolerance_rad;
  }
  const Clock& clock = std::get<Clock>(condition);
  return now.mode_time_s >= clock.duration_s;
}

double Measure(const JumpCondition& condition, const SensorReading& now, const ModeEntry& entry) {
  if (const auto* c = std::get_if<PoseReached>(&condition)) return PositionError(*c, now, entry);
  if (const auto* c = std::get_if<WrenchChange>(&condition)) {
    const auto [df, dt] = ProjectedChange(*c, now, entry);
    return c->predicted_change_W.force_N.norm() > 0.0 ? df : dt;
  }
  if (std::holds_alternative<WrenchMagnitude>(condition)) {
    return (now.wrench_W.force_N - entry.wrench_W.force_N).norm();
  }
  if (const auto* c = std::get_if<FingersStalled>(&condition)) {
    return StalledFingers(*c, now, entry);
  }
  if (const auto* c = std::get_if<FingersAt>(&condition)) return ProximalError(*c, now);
  return now.mode_time_s;
}

SwitchMonitor::SwitchMonitor(const HybridAutomaton& automaton, int mode, const ModeEntry& entry)
    : automaton_(automaton), switches_(automaton.SwitchesFrom(mode)), entry_(entry) {
  held_s_.assign(switches_.size(), -1.0);
  best_.resize(switches_.size());
  for (std::size_t k = 0; k < switches_.size(); ++k) {
    const ControlSwitch& sw = automaton_.switches[static_cast<std::size_t>(switches_[k])];
    best_[k].assign(sw.conditions.size(), std::numeric_limits<double>::quiet_NaN());
  }
}

std::string SwitchMonitor::Closest() const {
  std::ostringstream out;
  out.precision(3);
  for (std::size_t k = 0; k < switches_.size(); ++k) {
    const ControlSwitch& sw = automaton_.switches[static_cast<std::size_t>(switches_[k])];
    if (sw.target == kFailed) continue;
    for (std::size_t i = 0; i < sw.conditions.size(); ++i) {
      const double best = best_[k][i];
      if (std::isnan(best)) continue;
      if (out.tellp() > 0) out << ", ";
      if (const auto* pose = std::get_if<PoseReached>(&sw.conditions[i])) {
        out << "pose error came to " << best << " m of " << pose->position_tolerance_m << " m";
      } else if (std::holds_alternative<FingersStalled>(sw.conditions[i])) {
        out << (best < 0.0 ? "the fingers never all stopped"
                : best < 1.0
                    ? "the fingers closed on nothing"
                    : std::to_string(static_cast<int>(best)) + " finger(s) stopped on something");
      } else {
        const auto& w = std::get<WrenchChange>(sw.conditions[i]);
        // Measure reads the force where both are predicted (IsMet needs both).
        if (w.predicted_change_W.force_N.norm() > 0.0) {
          out << "force change peaked at " << best << " N of " << w.force_threshold_N << " N";
          if (w.predicted_change_W.torque_Nm.norm() > 0.0) out << " (and a torque change)";
        } else {
          out << "torque change peaked at " << best << " N m of " << w.torque_threshold_Nm
              << " N m";
        }
      }
    }
  }
  return out.str();
}

int SwitchMonitor::Update(const SensorReading& now, double dt_s) {
  for (std::size_t k = 0; k < switches_.size(); ++k) {
    const ControlSwitch& sw = automaton_.switches[static_cast<std::size_t>(switches_[k])];
    // How near the switches that go on came (for Closest); the failure switches' clocks aside.
    for (std::size_t i = 0; sw.target != kFailed && i < sw.conditions.size(); ++i) {
      const JumpCondition& c = sw.conditions[i];
      const bool is_pose = std::holds_alternative<PoseReached>(c);
      if (!is_pose && !std::holds_alternative<WrenchChange>(c) &&
          !std::holds_alternative<FingersStalled>(c)) {
        continue;
      }
      const double value = Measure(c, now, entry_);
      double& best = best_[k][i];
      if (std::isnan(best) || (is_pose ? value < best : value > best)) best = value;
    }
    const bool met = std::all_of(sw.conditions.begin(), sw.conditions.end(),
                                 [&](const JumpCondition& c) { return IsMet(c, now, entry_); });
    // held_s_ < 0: not met at the last reading; the first reading that meets it counts 0 s.
    held_s_[k] = met ? (held_s_[k] < 0.0 ? 0.0 : held_s_[k] + dt_s) : -1.0;
  }
  for (std::size_t k = 0; k < switches_.size(); ++k) {
    const ControlSwitch& sw = automaton_.switches[static_cast<std::size_t>(switches_[k])];
    if (held_s_[k] >= 0.0 && held_s_[k] + 1e-12 >= sw.hold_s) return switches_[k];
  }
  return -1;
}

}  // namespace ecgrasp::control
