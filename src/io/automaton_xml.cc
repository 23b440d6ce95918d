#include "ecgrasp/io/automaton_xml.h"

#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <tinyxml2.h>

#include "ecgrasp/io/text_file.h"

namespace ecgrasp::io {
namespace {

using control::HybridAutomaton;
using Eigen::Vector3d;

std::string Number(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.17g", x);
  return buffer;
}

// "[rows,cols]a,b;c,d" of a row-major list of values.
std::string Matrix(int rows, int cols, const std::vector<double>& values) {
  std::string text = "[" + std::to_string(rows) + "," + std::to_string(cols) + "]";
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      if (c > 0) text += ",";
      text += Number(values[static_cast<std::size_t>(r * cols + c)]);
    }
    if (r + 1 < rows) text += ";";
  }
  return text;
}

std::string Column(const std::vector<double>& values) {
  return Matrix(static_cast<int>(values.size()), 1, values);
}

std::string Bool(bool b) { return b ? "1" : "0"; }

// Poses side by side: [4, 4k].
std::string Poses(const std::vector<Eigen::Isometry3d>& poses) {
  const int k = static_cast<int>(poses.size());
  std::vector<double> values(static_cast<std::size_t>(16 * k));
  for (int p = 0; p < k; ++p) {
    const Eigen::Matrix4d& M = poses[static_cast<std::size_t>(p)].matrix();
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) values[static_cast<std::size_t>(r * 4 * k + 4 * p + c)] = M(r, c);
    }
  }
  return Matrix(4, 4 * k, values);
}

std::string Target(const HybridAutomaton& a, int target) {
  if (target == control::kSucceeded) return "success";
  if (target == control::kFailed) return "failure";
  return a.modes[static_cast<std::size_t>(target)].name;
}

const char* PalmControllerName() { return "palm"; }

void AddPalmController(tinyxml2::XMLDocument& doc, tinyxml2::XMLElement* set,
                       const control::ControlMode& mode) {
  const control::PalmControl& palm = mode.palm;
  bool forced = false;
  for (int k = 0; k < 3; ++k) forced |= palm.force_axes[k] || palm.torque_axes[k];
  tinyxml2::XMLElement* c = doc.NewElement("Controller");
  c->SetAttribute("type",
                  forced ? "ForceHTransformController" : "InterpolatedHTransformController");
  c->SetAttribute("name", PalmControllerName());
  std::vector<Eigen::Isometry3d> goals;
  bool relative = false;
  for (const control::Waypoint& w : palm.waypoints) {
    goals.push_back(w.X_WH);
    relative |= w.relative_to_entry;
  }
  if (goals.empty()) goals.push_back(Eigen::Isometry3d::Identity());  // hold: zero offset
  c->SetAttribute("goal", Poses(goals).c_str());
  c->SetAttribute("goal_is_relative", Bool(palm.waypoints.empty() || relative).c_str());
  // ecgrasp's relative waypoints offset the translation only; their rotation is absolute.
  if (relative) c->SetAttribute("ecgrasp_relative", "translation");
  c->SetAttribute("v_max", Column({palm.speed_m_per_s, palm.angular_speed_rad_per_s}).c_str());
  c->SetAttribute("a_max", "[0,0]");
  c->SetAttribute("completion_times", "[0,0]");
  c->SetAttribute("interpolation_type", "linear");
  c->SetAttribute("reinterpolation", "0");
  c->SetAttribute("operational_frame", "EE");
  c->SetAttribute("priority", "0");
  if (forced) {
    c->SetAttribute("desired_force_dimension",
                    Column({double(palm.force_axes[0]), double(palm.force_axes[1]),
                            double(palm.force_axes[2]), double(palm.torque_axes[0]),
                            double(palm.torque_axes[1]), double(palm.torque_axes[2])})
                        .c_str());
    const Vector3d& f = palm.wrench_T.force_N;
    const Vector3d& t = palm.wrench_T.torque_Nm;
    c->SetAttribute("desired_wrench", Column({f.x(), f.y(), f.z(), t.x(), t.y(), t.z()}).c_str());
    const Eigen::Matrix3d& R = palm.R_WT;
    c->SetAttribute("task_frame", Matrix(3, 3,
                                         {R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2),
                                          R(2, 0), R(2, 1), R(2, 2)})
                                      .c_str());
  }
  if (palm.start_delay_s > 0.0) {
    c->SetAttribute("ecgrasp_start_delay_s", Number(palm.start_delay_s).c_str());
  }
  set->InsertEndChild(c);
}

void AddHandController(tinyxml2::XMLDocument& doc, tinyxml2::XMLElement* set,
                       const control::HandCommand& hand) {
  tinyxml2::XMLElement* c = doc.NewElement("Controller");
  c->SetAttribute("type", "BarrettHandController");
  c->SetAttribute("name", "fingers");
  const bool close = hand.action == control::HandCommand::Action::kClose;
  c->SetAttribute("action", close ? "close" : "open");
  // Proximal F1, F2, F3, spread.
  c->SetAttribute(
      "goal",
      Column({hand.proximal_rad, hand.proximal_rad, hand.proximal_rad, hand.spread_rad}).c_str());
  c->SetAttribute("goal_is_relative", "0");
  if (close) c->SetAttribute("max_torque", Number(hand.torque_limit_Nm).c_str());
  c->SetAttribute("priority", "0");
  set->InsertEndChild(c);
}

tinyxml2::XMLElement* Condition(tinyxml2::XMLDocument& doc, const char* sensor,
                                const char* criterion) {
  tinyxml2::XMLElement* j = doc.NewElement("JumpCondition");
  j->SetAttribute("jump_criterion", criterion);
  j->SetAttribute("negate", "0");
  tinyxml2::XMLElement* s = doc.NewElement("Sensor");
  s->SetAttribute("type", sensor);
  j->InsertEndChild(s);
  return j;
}

tinyxml2::XMLElement* ConditionXml(tinyxml2::XMLDocument& doc,
                                   const control::JumpCondition& condition) {
  if (const auto* c = std::get_if<control::PoseReached>(&condition)) {
    tinyxml2::XMLElement* j = Condition(doc, "FramePoseSensor", "NORM_TRANSFORM");
    j->FirstChildElement("Sensor")->SetAttribute("frame_id", "EE");
    j->SetAttribute("goal", Poses({c->goal.X_WH}).c_str());
    j->SetAttribute("goal_is_relative", Bool(c->goal.relative_to_entry).c_str());
    if (c->goal.relative_to_entry) j->SetAttribute("ecgrasp_relative", "translation");
    // NORM_TRANSFORM: weights of the rotation and translation errors, the epsilon on their
    // weighted sum; the angle tolerance scaled to the position tolerance.
    j->SetAttribute("norm_weights",
                    Column({c->position_tolerance_m / c->angle_tolerance_rad, 1.0}).c_str());
    j->SetAttribute("epsilon", Number(c->position_tolerance_m).c_str());
    j->SetAttribute("ecgrasp_position_tolerance_m", Number(c->position_tolerance_m).c_str());
    j->SetAttribute("ecgrasp_angle_tolerance_rad", Number(c->angle_tolerance_rad).c_str());
    if (c->unmeasured_axis_W.norm() > 0.0) {
      const Vector3d& u = c->unmeasured_axis_W;
      j->SetAttribute("ecgrasp_unmeasured_axis", Column({u.x(), u.y(), u.z()}).c_str());
    }
    return j;
  }
  if (const auto* c = std::get_if<control::WrenchChange>(&condition)) {
    tinyxml2::XMLElement* j = Condition(doc, "ForceTorqueSensor", "THRESH_UPPER_BOUND");
    j->FirstChildElement("Sensor")->SetAttribute("frame_id", "world");
    const Vector3d& f = c->predicted_change_W.force_N;
    const Vector3d& t = c->predicted_change_W.torque_Nm;
    const Vector3d fu = f.norm() > 0.0 ? Vector3d(f.normalized()) : Vector3d::Zero();
    const Vector3d tu = t.norm() > 0.0 ? Vector3d(t.normalized()) : Vector3d::Zero();
    // The change along the predicted direction reaches the threshold.
    j->SetAttribute("goal",
                    Column({c->force_threshold_N * fu.x(), c->force_threshold_N * fu.y(),
                            c->force_threshold_N * fu.z(), c->torque_threshold_Nm * tu.x(),
                            c->torque_threshold_Nm * tu.y(), c->torque_threshold_Nm * tu.z()})
                        .c_str());
    j->SetAttribute("goal_is_relative", "1");
    j->SetAttribute("norm_weights",
                    Column({fu.x(), fu.y(), fu.z(), tu.x(), tu.y(), tu.z()}).c_str());
    j->SetAttribute("epsilon", "0");
    j->SetAttribute("ecgrasp_force_threshold_N", Number(c->force_threshold_N).c_str());
    j->SetAttribute("ecgrasp_torque_threshold_Nm", Number(c->torque_threshold_Nm).c_str());
    if (c->torque_point_H) {
      const Vector3d& p = *c->torque_point_H;
      j->SetAttribute("ecgrasp_torque_point_in_hand", Column({p.x(), p.y(), p.z()}).c_str());
    }
    return j;
  }
  if (const auto* c = std::get_if<control::WrenchMagnitude>(&condition)) {
    tinyxml2::XMLElement* j = Condition(doc, "ForceTorqueSensor", "NORM_L2");
    j->FirstChildElement("Sensor")->SetAttribute("frame_id", "world");
    j->SetAttribute("negate", "1");  // active when the change is NOT within epsilon
    j->SetAttribute("goal", Column({0, 0, 0, 0, 0, 0}).c_str());
    j->SetAttribute("goal_is_relative", "1");
    j->SetAttribute("norm_weights", Column({1, 1, 1, 0, 0, 0}).c_str());
    j->SetAttribute("epsilon", Number(c->force_threshold_N).c_str());
    return j;
  }
  if (const auto* c = std::get_if<control::FingersStalled>(&condition)) {
    tinyxml2::XMLElement* j = Condition(doc, "JointVelocitySensor", "NORM_L_INF");
    j->SetAttribute("goal", Column({0, 0, 0, 0, 0, 0}).c_str());  // F1-F3 proximal, distal
    j->SetAttribute("goal_is_relative", "0");
    j->SetAttribute("norm_weights", Column({1, 1, 1, 1, 1, 1}).c_str());
    j->SetAttribute("epsilon", Number(c->stall_velocity_rad_per_s).c_str());
    j->SetAttribute("ecgrasp_min_fingers", c->min_fingers);
    j->SetAttribute("ecgrasp_min_motion_rad", Number(c->min_motion_rad).c_str());
    return j;
  }
  if (const auto* c = std::get_if<control::FingersAt>(&condition)) {
    tinyxml2::XMLElement* j = Condition(doc, "JointConfigurationSensor", "NORM_L_INF");
    j->SetAttribute("goal", Column({c->proximal_rad, c->proximal_rad, c->proximal_rad}).c_str());
    j->SetAttribute("goal_is_relative", "0");
    j->SetAttribute("norm_weights", Column({1, 1, 1}).c_str());
    j->SetAttribute("epsilon", Number(c->tolerance_rad).c_str());
    return j;
  }
  const auto& clock = std::get<control::Clock>(condition);
  tinyxml2::XMLElement* j = Condition(doc, "ClockSensor", "THRESH_UPPER_BOUND");
  j->SetAttribute("goal", Column({clock.duration_s}).c_str());
  j->SetAttribute("goal_is_relative", "1");
  j->SetAttribute("norm_weights", "[0,0]");
  j->SetAttribute("epsilon", "0");
  return j;
}

}  // namespace

std::string FormatAutomatonXml(const HybridAutomaton& a) {
  std::string error;
  if (!a.IsValid(&error)) throw std::invalid_argument("io::FormatAutomatonXml: " + error);
  tinyxml2::XMLDocument doc;
  tinyxml2::XMLElement* root = doc.NewElement("HybridAutomaton");
  root->SetAttribute("name", a.name.c_str());
  root->SetAttribute("current_control_mode",
                     a.modes[static_cast<std::size_t>(a.initial_mode)].name.c_str());
  doc.InsertEndChild(root);
  for (const control::ControlMode& mode : a.modes) {
    tinyxml2::XMLElement* m = doc.NewElement("ControlMode");
    m->SetAttribute("name", mode.name.c_str());
    m->SetAttribute("ecgrasp_kind", std::string(control::ToString(mode.kind)).c_str());
    if (mode.ece_id) m->SetAttribute("ecgrasp_ece_id", *mode.ece_id);
    tinyxml2::XMLElement* set = doc.NewElement("ControlSet");
    set->SetAttribute("type", "TPImpedanceControlSet");
    set->SetAttribute("name", "default");
    AddPalmController(doc, set, mode);
    AddHandController(doc, set, mode.hand);
    m->InsertEndChild(set);
    root->InsertEndChild(m);
  }
  for (const char* end : {"success", "failure"}) {
    tinyxml2::XMLElement* m = doc.NewElement("ControlMode");
    m->SetAttribute("name", end);
    tinyxml2::XMLElement* set = doc.NewElement("ControlSet");
    set->SetAttribute("type", "rxControlSet");
    set->SetAttribute("name", "default");
    m->InsertEndChild(set);
    root->InsertEndChild(m);
  }
  for (const control::ControlSwitch& sw : a.switches) {
    tinyxml2::XMLElement* s = doc.NewElement("ControlSwitch");
    s->SetAttribute("name", sw.name.c_str());
    s->SetAttribute("source", a.modes[static_cast<std::size_t>(sw.source)].name.c_str());
    s->SetAttribute("target", Target(a, sw.target).c_str());
    if (sw.hold_s > 0.0) s->SetAttribute("ecgrasp_hold_s", Number(sw.hold_s).c_str());
    if (!sw.failure_reason.empty()) {
      s->SetAttribute("ecgrasp_failure_reason", sw.failure_reason.c_str());
    }
    for (const control::JumpCondition& c : sw.conditions) {
      tinyxml2::XMLElement* j = ConditionXml(doc, c);
      if (std::holds_alternative<control::PoseReached>(c)) {
        j->SetAttribute("controller", PalmControllerName());
      }
      s->InsertEndChild(j);
    }
    root->InsertEndChild(s);
  }
  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  return printer.CStr();
}

void WriteAutomatonXmlFile(const HybridAutomaton& automaton, const std::string& path) {
  WriteTextFile(path, FormatAutomatonXml(automaton));
}

}  // namespace ecgrasp::io
