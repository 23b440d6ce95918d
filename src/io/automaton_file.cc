#include "ecgrasp/io/automaton_file.h"

#include <stdexcept>

#include "ecgrasp/io/text_file.h"
#include "json_reader.h"

namespace ecgrasp::io {
namespace {

using control::HybridAutomaton;
using internal::json;
using internal::ordered_json;
using internal::PoseFromJson;
using internal::PoseJson;
using internal::QuaternionJson;
using internal::Reader;
using internal::Vector3Json;
using internal::WrenchFromJson;
using internal::WrenchJson;

constexpr const char* kFormat = "ecgrasp.automaton";
constexpr int kVersion = 1;

ordered_json WaypointJson(const control::Waypoint& w) {
  ordered_json j = PoseJson(w.X_WH);
  j["relative_to_entry"] = w.relative_to_entry;
  return j;
}

control::Waypoint WaypointFromJson(const Reader& r, const json& j, const std::string& path) {
  control::Waypoint w;
  w.X_WH = PoseFromJson(r, j, path);
  w.relative_to_entry =
      r.Boolean(r.Get(j, path, "relative_to_entry"), Reader::Join(path, "relative_to_entry"));
  return w;
}

ordered_json BoolsJson(const std::array<bool, 3>& b) {
  return ordered_json::array({b[0], b[1], b[2]});
}

std::array<bool, 3> BoolsFromJson(const Reader& r, const json& j, const std::string& path) {
  if (!j.is_array() || j.size() != 3) r.Fail(path, "expected an array of 3 booleans");
  return {r.Boolean(j[0], Reader::Index(path, 0)), r.Boolean(j[1], Reader::Index(path, 1)),
          r.Boolean(j[2], Reader::Index(path, 2))};
}

// A condition: {"type": ..., its fields}.
struct ConditionToJson {
  ordered_json operator()(const control::PoseReached& c) const {
    ordered_json j;
    j["type"] = "pose";
    j["goal"] = WaypointJson(c.goal);
    j["position_tolerance_m"] = c.position_tolerance_m;
    j["angle_tolerance_rad"] = c.angle_tolerance_rad;
    j["unmeasured_axis"] = Vector3Json(c.unmeasured_axis_W);
    return j;
  }
  ordered_json operator()(const control::WrenchChange& c) const {
    ordered_json j;
    j["type"] = "wrench";
    j["predicted_change"] = WrenchJson(c.predicted_change_W);
    j["force_threshold_N"] = c.force_threshold_N;
    j["torque_threshold_Nm"] = c.torque_threshold_Nm;
    if (c.torque_point_H) j["torque_point_in_hand"] = Vector3Json(*c.torque_point_H);
    return j;
  }
  ordered_json operator()(const control::WrenchMagnitude& c) const {
    ordered_json j;
    j["type"] = "wrench_magnitude";
    j["force_threshold_N"] = c.force_threshold_N;
    return j;
  }
  ordered_json operator()(const control::FingersStalled& c) const {
    ordered_json j;
    j["type"] = "stall";
    j["min_fingers"] = c.min_fingers;
    j["min_motion_rad"] = c.min_motion_rad;
    j["stall_velocity_rad_per_s"] = c.stall_velocity_rad_per_s;
    return j;
  }
  ordered_json operator()(const control::FingersAt& c) const {
    ordered_json j;
    j["type"] = "fingers_at";
    j["proximal_rad"] = c.proximal_rad;
    j["tolerance_rad"] = c.tolerance_rad;
    return j;
  }
  ordered_json operator()(const control::Clock& c) const {
    ordered_json j;
    j["type"] = "clock";
    j["duration_s"] = c.duration_s;
    return j;
  }
};

control::JumpCondition ConditionFromJson(const Reader& r, const json& j, const std::string& path) {
  const std::string type = r.String(r.Get(j, path, "type"), Reader::Join(path, "type"));
  auto number = [&](const char* key) {
    return r.Number(r.Get(j, path, key), Reader::Join(path, key));
  };
  if (type == "pose") {
    control::PoseReached c;
    c.goal = WaypointFromJson(r, r.Get(j, path, "goal"), Reader::Join(path, "goal"));
    c.position_tolerance_m = number("position_tolerance_m");
    c.angle_tolerance_rad = number("angle_tolerance_rad");
    c.unmeasured_axis_W =
        r.Vector<3>(r.Get(j, path, "unmeasured_axis"), Reader::Join(path, "unmeasured_axis"));
    return c;
  }
  if (type == "wrench") {
    control::WrenchChange c;
    c.predicted_change_W = WrenchFromJson(r, r.Get(j, path, "predicted_change"),
                                          Reader::Join(path, "predicted_change"));
    c.force_threshold_N = number("force_threshold_N");
    c.torque_threshold_Nm = number("torque_threshold_Nm");
    if (const json* p = r.Find(j, path, "torque_point_in_hand")) {
      c.torque_point_H = r.Vector<3>(*p, Reader::Join(path, "torque_point_in_hand"));
    }
    return c;
  }
  if (type == "wrench_magnitude") return control::WrenchMagnitude{number("force_threshold_N")};
  if (type == "stall") {
    control::FingersStalled c;
    c.min_fingers = r.Integer(r.Get(j, path, "min_fingers"), Reader::Join(path, "min_fingers"));
    c.min_motion_rad = number("min_motion_rad");
    c.stall_velocity_rad_per_s = number("stall_velocity_rad_per_s");
    return c;
  }
  if (type == "fingers_at") {
    control::FingersAt c;
    c.proximal_rad = number("proximal_rad");
    c.tolerance_rad = number("tolerance_rad");
    return c;
  }
  if (type == "clock") return control::Clock{number("duration_s")};
  r.Fail(Reader::Join(path, "type"), "unknown condition type '" + type +
                                         "' (expected pose, wrench, wrench_magnitude, stall, "
                                         "fingers_at or clock)");
}

ordered_json ModeJson(const control::ControlMode& m) {
  ordered_json j;
  j["name"] = m.name;
  j["kind"] = std::string(control::ToString(m.kind));
  if (m.ece_id) j["ece_id"] = *m.ece_id;
  ordered_json hand;
  hand["action"] = m.hand.action == control::HandCommand::Action::kOpen ? "open" : "close";
  hand["proximal_rad"] = m.hand.proximal_rad;
  hand["spread_rad"] = m.hand.spread_rad;
  hand["torque_limit_Nm"] = m.hand.torque_limit_Nm;
  j["hand"] = hand;
  ordered_json palm;
  ordered_json waypoints = ordered_json::array();
  for (const control::Waypoint& w : m.palm.waypoints) waypoints.push_back(WaypointJson(w));
  palm["waypoints"] = waypoints;
  palm["speed_m_per_s"] = m.palm.speed_m_per_s;
  palm["angular_speed_rad_per_s"] = m.palm.angular_speed_rad_per_s;
  palm["start_delay_s"] = m.palm.start_delay_s;
  palm["task_frame_rotation_quat_wxyz"] = QuaternionJson(m.palm.R_WT);
  palm["force_axes"] = BoolsJson(m.palm.force_axes);
  palm["torque_axes"] = BoolsJson(m.palm.torque_axes);
  palm["wrench_in_task_frame"] = WrenchJson(m.palm.wrench_T);
  j["palm"] = palm;
  if (m.target_in_intersection) j["target_in_intersection"] = *m.target_in_intersection;
  return j;
}

control::ControlMode ModeFromJson(const Reader& r, const json& j, const std::string& path) {
  control::ControlMode m;
  m.name = r.String(r.Get(j, path, "name"), Reader::Join(path, "name"));
  const std::string kind = r.String(r.Get(j, path, "kind"), Reader::Join(path, "kind"));
  try {
    m.kind = control::ModeKindFromString(kind);
  } catch (const std::invalid_argument& e) {
    r.Fail(Reader::Join(path, "kind"), e.what());
  }
  if (const json* id = r.Find(j, path, "ece_id")) {
    m.ece_id = r.Integer(*id, Reader::Join(path, "ece_id"));
  }
  const std::string hp = Reader::Join(path, "hand");
  const json& hand = r.Get(j, path, "hand");
  const std::string action = r.String(r.Get(hand, hp, "action"), Reader::Join(hp, "action"));
  if (action != "open" && action != "close") {
    r.Fail(Reader::Join(hp, "action"), "expected \"open\" or \"close\", got '" + action + "'");
  }
  m.hand.action =
      action == "open" ? control::HandCommand::Action::kOpen : control::HandCommand::Action::kClose;
  m.hand.proximal_rad = r.Number(r.Get(hand, hp, "proximal_rad"), Reader::Join(hp, "proximal_rad"));
  m.hand.spread_rad = r.Number(r.Get(hand, hp, "spread_rad"), Reader::Join(hp, "spread_rad"));
  m.hand.torque_limit_Nm =
      r.Number(r.Get(hand, hp, "torque_limit_Nm"), Reader::Join(hp, "torque_limit_Nm"));
  const std::string pp = Reader::Join(path, "palm");
  const json& palm = r.Get(j, path, "palm");
  const std::string wp = Reader::Join(pp, "waypoints");
  const json& waypoints = r.Array(r.Get(palm, pp, "waypoints"), wp);
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    m.palm.waypoints.push_back(WaypointFromJson(r, waypoints[i], Reader::Index(wp, i)));
  }
  auto number = [&](const char* key) {
    return r.Number(r.Get(palm, pp, key), Reader::Join(pp, key));
  };
  m.palm.speed_m_per_s = number("speed_m_per_s");
  m.palm.angular_speed_rad_per_s = number("angular_speed_rad_per_s");
  m.palm.start_delay_s = number("start_delay_s");
  m.palm.R_WT = r.Quaternion(r.Get(palm, pp, "task_frame_rotation_quat_wxyz"),
                             Reader::Join(pp, "task_frame_rotation_quat_wxyz"))
                    .toRotationMatrix();
  m.palm.force_axes =
      BoolsFromJson(r, r.Get(palm, pp, "force_axes"), Reader::Join(pp, "force_axes"));
  m.palm.torque_axes =
      BoolsFromJson(r, r.Get(palm, pp, "torque_axes"), Reader::Join(pp, "torque_axes"));
  m.palm.wrench_T = WrenchFromJson(r, r.Get(palm, pp, "wrench_in_task_frame"),
                                   Reader::Join(pp, "wrench_in_task_frame"));
  if (const json* t = r.Find(j, path, "target_in_intersection")) {
    m.target_in_intersection = r.Boolean(*t, Reader::Join(path, "target_in_intersection"));
  }
  return m;
}

std::string TargetName(const HybridAutomaton& a, int target) {
  if (target == control::kSucceeded) return "success";
  if (target == control::kFailed) return "failure";
  return a.modes.at(static_cast<std::size_t>(target)).name;
}

int TargetIndex(const Reader& r, const HybridAutomaton& a, const std::string& name,
                const std::string& path) {
  if (name == "success") return control::kSucceeded;
  if (name == "failure") return control::kFailed;
  const int index = a.ModeIndex(name);
  if (index < 0) r.Fail(path, "no mode named '" + name + "'");
  return index;
}

}  // namespace

std::string FormatAutomaton(const HybridAutomaton& a) {
  std::string error;
  if (!a.IsValid(&error)) throw std::invalid_argument("io::FormatAutomaton: " + error);
  ordered_json root;
  root["format"] = kFormat;
  root["version"] = kVersion;
  root["name"] = a.name;
  ordered_json plan;
  plan["ece_ids"] = a.plan_ece_ids;
  plan["grasp_kind"] = std::string(ece::ToString(a.grasp_kind));
  root["plan"] = plan;
  root["hand_pose_start"] = PoseJson(a.X_WH_start);
  root["palm_face_offset_m"] = a.palm_face_offset_m;
  root["initial_mode"] = a.modes.empty() ? std::string() : TargetName(a, a.initial_mode);
  ordered_json modes = ordered_json::array();
  for (const control::ControlMode& m : a.modes) modes.push_back(ModeJson(m));
  root["modes"] = modes;
  ordered_json switches = ordered_json::array();
  for (const control::ControlSwitch& s : a.switches) {
    ordered_json j;
    j["name"] = s.name;
    j["source"] = TargetName(a, s.source);
    j["target"] = TargetName(a, s.target);
    j["hold_s"] = s.hold_s;
    ordered_json conditions = ordered_json::array();
    for (const control::JumpCondition& c : s.conditions) {
      conditions.push_back(std::visit(ConditionToJson{}, c));
    }
    j["conditions"] = conditions;
    if (!s.failure_reason.empty()) j["failure_reason"] = s.failure_reason;
    switches.push_back(j);
  }
  root["switches"] = switches;
  return root.dump(2) + "\n";
}

HybridAutomaton ParseAutomaton(const std::string& json_text, const std::string& source_name) {
  const Reader r(source_name);
  const json root = internal::ParseObject(r, json_text, source_name);
  const std::string format = r.String(r.Get(root, "", "format"), "format");
  if (format != kFormat) {
    r.Fail("format", "expected \"" + std::string(kFormat) + "\", got '" + format + "'");
  }
  const int version = r.Integer(r.Get(root, "", "version"), "version");
  if (version != kVersion) r.Fail("version", "unsupported version " + std::to_string(version));
  HybridAutomaton a;
  a.name = r.String(r.Get(root, "", "name"), "name");
  const json& plan = r.Get(root, "", "plan");
  const json& ids = r.Array(r.Get(plan, "plan", "ece_ids"), "plan.ece_ids");
  for (std::size_t i = 0; i < ids.size(); ++i) {
    a.plan_ece_ids.push_back(r.Integer(ids[i], Reader::Index("plan.ece_ids", i)));
  }
  const std::string grasp = r.String(r.Get(plan, "plan", "grasp_kind"), "plan.grasp_kind");
  try {
    a.grasp_kind = ece::EceKindFromString(grasp);
  } catch (const std::invalid_argument& e) {
    r.Fail("plan.grasp_kind", e.what());
  }
  a.X_WH_start = PoseFromJson(r, r.Get(root, "", "hand_pose_start"), "hand_pose_start");
  a.palm_face_offset_m = r.Number(r.Get(root, "", "palm_face_offset_m"), "palm_face_offset_m");
  const json& modes = r.Array(r.Get(root, "", "modes"), "modes");
  for (std::size_t i = 0; i < modes.size(); ++i) {
    a.modes.push_back(ModeFromJson(r, modes[i], Reader::Index("modes", i)));
  }
  const std::string initial = r.String(r.Get(root, "", "initial_mode"), "initial_mode");
  a.initial_mode = TargetIndex(r, a, initial, "initial_mode");
  const json& switches = r.Array(r.Get(root, "", "switches"), "switches");
  for (std::size_t i = 0; i < switches.size(); ++i) {
    const std::string path = Reader::Index("switches", i);
    const json& j = switches[i];
    control::ControlSwitch s;
    s.name = r.String(r.Get(j, path, "name"), Reader::Join(path, "name"));
    const std::string source = Reader::Join(path, "source");
    s.source = TargetIndex(r, a, r.String(r.Get(j, path, "source"), source), source);
    if (s.source < 0) r.Fail(source, "a switch must leave a mode");
    const std::string target = Reader::Join(path, "target");
    s.target = TargetIndex(r, a, r.String(r.Get(j, path, "target"), target), target);
    s.hold_s = r.Number(r.Get(j, path, "hold_s"), Reader::Join(path, "hold_s"));
    const std::string cp = Reader::Join(path, "conditions");
    const json& conditions = r.Array(r.Get(j, path, "conditions"), cp);
    for (std::size_t k = 0; k < conditions.size(); ++k) {
      s.conditions.push_back(ConditionFromJson(r, conditions[k], Reader::Index(cp, k)));
    }
    if (const json* reason = r.Find(j, path, "failure_reason")) {
      s.failure_reason = r.String(*reason, Reader::Join(path, "failure_reason"));
    }
    a.switches.push_back(std::move(s));
  }
  std::string error;
  if (!a.IsValid(&error)) throw std::runtime_error(source_name + ": " + error);
  return a;
}

HybridAutomaton ReadAutomatonFile(const std::string& path) {
  return ParseAutomaton(ReadTextFile(path), path);
}

void WriteAutomatonFile(const HybridAutomaton& automaton, const std::string& path) {
  WriteTextFile(path, FormatAutomaton(automaton));
}

}  // namespace ecgrasp::io
