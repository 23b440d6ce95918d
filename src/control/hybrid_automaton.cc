#include "ecgrasp/control/hybrid_automaton.h"

#include <array>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

namespace ecgrasp::control {
namespace {

constexpr std::array<std::pair<ModeKind, std::string_view>, 9> kModeNames = {{
    {ModeKind::kApproach, "approach"},
    {ModeKind::kPositioning, "positioning"},
    {ModeKind::kSliding, "sliding"},
    {ModeKind::kCaging, "caging"},
    {ModeKind::kSurfaceGrasp, "surface_grasp"},
    {ModeKind::kWallGrasp, "wall_grasp"},
    {ModeKind::kEdgeGrasp, "edge_grasp"},
    {ModeKind::kLift, "lift"},
    {ModeKind::kHold, "hold"},
}};

bool FinitePose(const Eigen::Isometry3d& X) { return X.matrix().allFinite(); }

bool Positive(double x) { return std::isfinite(x) && x > 0.0; }
bool NonNegative(double x) { return std::isfinite(x) && x >= 0.0; }

// The first field of a condition out of range (JSON names), or "" when all are in range.
struct ConditionCheck {
  std::string operator()(const PoseReached& c) const {
    if (!FinitePose(c.goal.X_WH)) return "goal is not finite";
    if (!c.unmeasured_axis_W.allFinite()) return "unmeasured_axis is not finite";
    if (!Positive(c.position_tolerance_m)) return "position_tolerance_m must be > 0";
    if (!Positive(c.angle_tolerance_rad)) return "angle_tolerance_rad must be > 0";
    return "";
  }
  std::string operator()(const WrenchChange& c) const {
    if (!c.predicted_change_W.IsFinite()) return "predicted_change is not finite";
    if (c.predicted_change_W.force_N.norm() == 0.0 &&
        c.predicted_change_W.torque_Nm.norm() == 0.0) {
      return "predicted_change is zero (predicts no change)";
    }
    if (!Positive(c.force_threshold_N)) return "force_threshold_N must be > 0";
    if (!Positive(c.torque_threshold_Nm)) return "torque_threshold_Nm must be > 0";
    if (c.torque_point_H && !c.torque_point_H->allFinite()) {
      return "torque_point_in_hand is not finite";
    }
    return "";
  }
  std::string operator()(const WrenchMagnitude& c) const {
    return Positive(c.force_threshold_N) ? "" : "force_threshold_N must be > 0";
  }
  std::string operator()(const FingersStalled& c) const {
    if (c.min_fingers < 1 || c.min_fingers > 3) return "min_fingers must be 1, 2 or 3";
    if (!NonNegative(c.min_motion_rad)) return "min_motion_rad must be >= 0";
    if (!Positive(c.stall_velocity_rad_per_s)) return "stall_velocity_rad_per_s must be > 0";
    return "";
  }
  std::string operator()(const FingersAt& c) const {
    if (!std::isfinite(c.proximal_rad)) return "proximal_rad is not finite";
    return Positive(c.tolerance_rad) ? "" : "tolerance_rad must be > 0";
  }
  std::string operator()(const Clock& c) const {
    return NonNegative(c.duration_s) ? "" : "duration_s must be >= 0";
  }
};

struct ConditionName {
  std::string_view operator()(const PoseReached&) const { return "pose"; }
  std::string_view operator()(const WrenchChange&) const { return "wrench"; }
  std::string_view operator()(const WrenchMagnitude&) const { return "wrench_magnitude"; }
  std::string_view operator()(const FingersStalled&) const { return "stall"; }
  std::string_view operator()(const FingersAt&) const { return "fingers_at"; }
  std::string_view operator()(const Clock&) const { return "clock"; }
};

}  // namespace

std::string_view ToString(ModeKind kind) {
  for (const auto& [k, name] : kModeNames) {
    if (k == kind) return name;
  }
  throw std::invalid_argument("control::ToString: unknown ModeKind");
}

ModeKind ModeKindFromString(std::string_view name) {
  for (const auto& [k, n] : kModeNames) {
    if (n == name) return k;
  }
  throw std::invalid_argument("unknown mode kind '" + std::string(name) +
                              "' (expected approach, positioning, sliding, caging, surface_grasp, "
                              "wall_grasp, edge_grasp, lift or hold)");
}

ModeKind ModeKindOf(ece::EceKind kind) {
  switch (kind) {
    case ece::EceKind::kPositioning:
      return ModeKind::kPositioning;
    case ece::EceKind::kCaging:
      return ModeKind::kCaging;
    case ece::EceKind::kSliding:
      return ModeKind::kSliding;
    case ece::EceKind::kSurfaceGrasp:
      return ModeKind::kSurfaceGrasp;
    case ece::EceKind::kWallGrasp:
      return ModeKind::kWallGrasp;
    case ece::EceKind::kEdgeGrasp:
      return ModeKind::kEdgeGrasp;
  }
  throw std::invalid_argument("control::ModeKindOf: unknown EceKind");
}

std::string_view ConditionTypeName(const JumpCondition& condition) {
  return std::visit(ConditionName{}, condition);
}

int HybridAutomaton::ModeIndex(const std::string& mode_name) const {
  for (std::size_t i = 0; i < modes.size(); ++i) {
    if (modes[i].name == mode_name) return static_cast<int>(i);
  }
  return -1;
}

std::vector<int> HybridAutomaton::SwitchesFrom(int mode) const {
  std::vector<int> result;
  for (std::size_t s = 0; s < switches.size(); ++s) {
    if (switches[s].source == mode) result.push_back(static_cast<int>(s));
  }
  return result;
}

bool HybridAutomaton::IsValid(std::string* error) const {
  std::string message;
  auto fail = [&message](const std::string& text) {
    if (message.empty()) message = text;
  };
  const int n = static_cast<int>(modes.size());
  if (n == 0) fail("the automaton has no mode");
  if (initial_mode < 0 || initial_mode >= n) fail("initial_mode is not a mode");
  if (!FinitePose(X_WH_start)) fail("X_WH_start is not finite");
  if (!std::isfinite(palm_face_offset_m)) fail("palm_face_offset_m is not finite");
  std::set<std::string> names;
  for (int m = 0; m < n; ++m) {
    const ControlMode& mode = modes[m];
    const std::string where = "modes[" + std::to_string(m) + "]";
    if (mode.name.empty() || !names.insert(mode.name).second) {
      fail(where + ": name empty or not unique");
    }
    if (mode.name == "success" || mode.name == "failure") {
      fail(where + ": '" + mode.name + "' names a switch target, not a mode");
    }
    const PalmControl& palm = mode.palm;
    for (const Waypoint& w : palm.waypoints) {
      if (!FinitePose(w.X_WH)) fail(where + ": a waypoint is not finite");
    }
    if (!Positive(palm.speed_m_per_s)) fail(where + ": palm.speed_m_per_s must be > 0");
    if (!Positive(palm.angular_speed_rad_per_s)) {
      fail(where + ": palm.angular_speed_rad_per_s must be > 0");
    }
    if (!NonNegative(palm.start_delay_s)) fail(where + ": palm.start_delay_s must be >= 0");
    if (!palm.R_WT.allFinite() ||
        (palm.R_WT.transpose() * palm.R_WT - Eigen::Matrix3d::Identity()).norm() > 1e-6 ||
        palm.R_WT.determinant() < 0.0) {
      fail(where + ": R_WT is not a rotation");
    }
    if (!palm.wrench_T.IsFinite()) fail(where + ": wrench_T is not finite");
    const HandCommand& hand = mode.hand;
    if (!std::isfinite(hand.proximal_rad) || !std::isfinite(hand.spread_rad)) {
      fail(where + ": hand angles must be finite");
    }
    if (hand.action == HandCommand::Action::kClose &&
        !(std::isfinite(hand.torque_limit_Nm) && hand.torque_limit_Nm > 0.0)) {
      fail(where + ": a closing hand needs a torque limit > 0");
    }
    if (SwitchesFrom(m).empty()) fail(where + " ('" + mode.name + "'): no switch leaves it");
  }
  for (std::size_t s = 0; s < switches.size(); ++s) {
    const ControlSwitch& sw = switches[s];
    const std::string where = "switches[" + std::to_string(s) + "]";
    if (sw.source < 0 || sw.source >= n) fail(where + ": source is not a mode");
    if (!(sw.target == kSucceeded || sw.target == kFailed || (sw.target >= 0 && sw.target < n))) {
      fail(where + ": target is not a mode, success or failure");
    }
    if (sw.conditions.empty()) fail(where + ": no condition");
    if (!(std::isfinite(sw.hold_s) && sw.hold_s >= 0.0)) fail(where + ": hold_s must be >= 0");
    for (std::size_t k = 0; k < sw.conditions.size(); ++k) {
      const std::string problem = std::visit(ConditionCheck{}, sw.conditions[k]);
      if (!problem.empty()) {
        fail(where + ".conditions[" + std::to_string(k) + "] (" +
             std::string(ConditionTypeName(sw.conditions[k])) + "): " + problem);
      }
    }
  }
  if (error != nullptr) *error = message;
  return message.empty();
}

}  // namespace ecgrasp::control
