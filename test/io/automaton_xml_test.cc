// The XML export parsed back with tinyxml2 and checked against the automaton: modes, their
// controllers, switches and every jump condition's sensor, criterion and numbers.
#include "ecgrasp/io/automaton_xml.h"

#include <sstream>

#include <gtest/gtest.h>
#include <tinyxml2.h>

#include "ecgrasp/control/build_automaton.h"
#include "ecgrasp/io/plan_file.h"
#include "ecgrasp/planning/planner.h"
#include "ecgrasp/scene/scene.h"

namespace ecgrasp::io {
namespace {

using control::HybridAutomaton;

// "[rows,cols]a,b;c,d" → rows, cols and the values row by row (an independent little parser).
struct Parsed {
  int rows = 0;
  int cols = 0;
  std::vector<double> values;
};

Parsed ParseMatrix(const std::string& text) {
  Parsed m;
  const std::size_t close = text.find(']');
  EXPECT_EQ(text.front(), '[');
  EXPECT_NE(close, std::string::npos);
  EXPECT_EQ(std::sscanf(text.c_str(), "[%d,%d]", &m.rows, &m.cols), 2) << text;
  std::string body = text.substr(close + 1);
  for (char& c : body) {
    if (c == ',' || c == ';') c = ' ';
  }
  std::istringstream in(body);
  double x = 0.0;
  while (in >> x) m.values.push_back(x);
  EXPECT_EQ(m.values.size(), static_cast<std::size_t>(m.rows * m.cols)) << text;
  return m;
}

std::string Attribute(const tinyxml2::XMLElement* e, const char* name) {
  const char* value = e->Attribute(name);
  EXPECT_NE(value, nullptr) << e->Name() << " has no " << name;
  return value == nullptr ? "" : value;
}

std::vector<HybridAutomaton> BananaAutomata() {
  const PlanFile file = ReadPlanFile(std::string(ECGRASP_DATA_DIR) + "/eces/banana.json");
  const planning::PlannerResult planned = planning::PlanGrasps(file.eces, file.hand_pose);
  const scene::Scene banana =
      scene::ReadSceneFile(std::string(ECGRASP_DATA_DIR) + "/scenes/banana/scene.json");
  const core::Obb object_W(banana.object.X_WO.translation(), banana.object.X_WO.linear(),
                           0.5 * banana.object.extents_m);
  std::vector<HybridAutomaton> automata;
  for (const planning::Plan& plan : planned.search.plans) {
    automata.push_back(control::BuildAutomaton(plan, file.eces, object_W,
                                               Eigen::Vector3d(0.0, 0.0, -9.81), *file.hand_pose));
  }
  return automata;
}

void ExpectSensor(const tinyxml2::XMLElement* j, const char* sensor, const char* criterion) {
  const tinyxml2::XMLElement* s = j->FirstChildElement("Sensor");
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(Attribute(s, "type"), sensor);
  EXPECT_EQ(Attribute(j, "jump_criterion"), criterion);
}

void ExpectCondition(const tinyxml2::XMLElement* j, const control::JumpCondition& condition) {
  if (const auto* c = std::get_if<control::PoseReached>(&condition)) {
    ExpectSensor(j, "FramePoseSensor", "NORM_TRANSFORM");
    const Parsed goal = ParseMatrix(Attribute(j, "goal"));
    ASSERT_EQ(goal.rows, 4);
    ASSERT_EQ(goal.cols, 4);
    for (int r = 0; r < 4; ++r) {
      for (int k = 0; k < 4; ++k) {
        EXPECT_DOUBLE_EQ(goal.values[static_cast<std::size_t>(4 * r + k)],
                         c->goal.X_WH.matrix()(r, k));
      }
    }
    EXPECT_EQ(Attribute(j, "goal_is_relative"), c->goal.relative_to_entry ? "1" : "0");
    EXPECT_DOUBLE_EQ(std::stod(Attribute(j, "epsilon")), c->position_tolerance_m);
    EXPECT_EQ(Attribute(j, "controller"), "palm");
    return;
  }
  if (const auto* c = std::get_if<control::WrenchChange>(&condition)) {
    ExpectSensor(j, "ForceTorqueSensor", "THRESH_UPPER_BOUND");
    EXPECT_EQ(Attribute(j, "goal_is_relative"), "1");
    const Parsed weights = ParseMatrix(Attribute(j, "norm_weights"));
    ASSERT_EQ(weights.values.size(), 6u);
    const Eigen::Vector3d f = c->predicted_change_W.force_N;
    if (f.norm() > 0.0) {
      const Eigen::Vector3d u = f.normalized();
      for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(weights.values[static_cast<std::size_t>(k)], u[k], 1e-15);
      const Parsed goal = ParseMatrix(Attribute(j, "goal"));
      EXPECT_NEAR(Eigen::Vector3d(goal.values[0], goal.values[1], goal.values[2]).norm(),
                  c->force_threshold_N, 1e-12);
    }
    return;
  }
  if (const auto* c = std::get_if<control::WrenchMagnitude>(&condition)) {
    ExpectSensor(j, "ForceTorqueSensor", "NORM_L2");
    EXPECT_EQ(Attribute(j, "negate"), "1");
    EXPECT_DOUBLE_EQ(std::stod(Attribute(j, "epsilon")), c->force_threshold_N);
    return;
  }
  if (const auto* c = std::get_if<control::FingersStalled>(&condition)) {
    ExpectSensor(j, "JointVelocitySensor", "NORM_L_INF");
    EXPECT_DOUBLE_EQ(std::stod(Attribute(j, "epsilon")), c->stall_velocity_rad_per_s);
    return;
  }
  if (const auto* c = std::get_if<control::FingersAt>(&condition)) {
    ExpectSensor(j, "JointConfigurationSensor", "NORM_L_INF");
    const Parsed goal = ParseMatrix(Attribute(j, "goal"));
    ASSERT_EQ(goal.values.size(), 3u);
    EXPECT_DOUBLE_EQ(goal.values[0], c->proximal_rad);
    EXPECT_DOUBLE_EQ(std::stod(Attribute(j, "epsilon")), c->tolerance_rad);
    return;
  }
  {
    ExpectSensor(j, "ClockSensor", "THRESH_UPPER_BOUND");
    const Parsed goal = ParseMatrix(Attribute(j, "goal"));
    ASSERT_EQ(goal.values.size(), 1u);
    EXPECT_DOUBLE_EQ(goal.values[0], std::get<control::Clock>(condition).duration_s);
  }
}

TEST(AutomatonXmlTest, ParsedBackTheFileHoldsEveryModeSwitchAndCondition) {
  const std::vector<HybridAutomaton> automata = BananaAutomata();
  ASSERT_GE(automata.size(), 3u);
  for (const HybridAutomaton& a : automata) {
    SCOPED_TRACE(a.name);
    tinyxml2::XMLDocument doc;
    ASSERT_EQ(doc.Parse(FormatAutomatonXml(a).c_str()), tinyxml2::XML_SUCCESS);
    const tinyxml2::XMLElement* root = doc.RootElement();
    ASSERT_NE(root, nullptr);
    EXPECT_STREQ(root->Name(), "HybridAutomaton");
    EXPECT_EQ(Attribute(root, "name"), a.name);
    EXPECT_EQ(Attribute(root, "current_control_mode"),
              a.modes[static_cast<std::size_t>(a.initial_mode)].name);
    // Modes, then the two ends.
    std::vector<const tinyxml2::XMLElement*> modes, switches;
    for (const auto* e = root->FirstChildElement(); e != nullptr; e = e->NextSiblingElement()) {
      if (std::string(e->Name()) == "ControlMode") modes.push_back(e);
      if (std::string(e->Name()) == "ControlSwitch") switches.push_back(e);
    }
    ASSERT_EQ(modes.size(), a.modes.size() + 2);
    EXPECT_EQ(Attribute(modes[a.modes.size()], "name"), "success");
    EXPECT_EQ(Attribute(modes[a.modes.size() + 1], "name"), "failure");
    for (std::size_t m = 0; m < a.modes.size(); ++m) {
      const control::ControlMode& mode = a.modes[m];
      SCOPED_TRACE(mode.name);
      EXPECT_EQ(Attribute(modes[m], "name"), mode.name);
      const tinyxml2::XMLElement* set = modes[m]->FirstChildElement("ControlSet");
      ASSERT_NE(set, nullptr);
      const tinyxml2::XMLElement* palm = set->FirstChildElement("Controller");
      ASSERT_NE(palm, nullptr);
      const bool forced = mode.palm.force_axes[0] || mode.palm.force_axes[1] ||
                          mode.palm.force_axes[2] || mode.palm.torque_axes[0] ||
                          mode.palm.torque_axes[1] || mode.palm.torque_axes[2];
      EXPECT_EQ(Attribute(palm, "type"),
                forced ? "ForceHTransformController" : "InterpolatedHTransformController");
      const Parsed goal = ParseMatrix(Attribute(palm, "goal"));
      ASSERT_EQ(goal.rows, 4);
      ASSERT_EQ(goal.cols,
                4 * static_cast<int>(std::max<std::size_t>(1, mode.palm.waypoints.size())));
      for (std::size_t w = 0; w < mode.palm.waypoints.size(); ++w) {
        const Eigen::Vector3d p = mode.palm.waypoints[w].X_WH.translation();
        for (int r = 0; r < 3; ++r) {
          EXPECT_DOUBLE_EQ(
              goal.values[static_cast<std::size_t>(r * goal.cols + 4 * static_cast<int>(w) + 3)],
              p[r]);
        }
      }
      const Parsed v_max = ParseMatrix(Attribute(palm, "v_max"));
      EXPECT_DOUBLE_EQ(v_max.values[0], mode.palm.speed_m_per_s);
      if (forced) {
        const Parsed dims = ParseMatrix(Attribute(palm, "desired_force_dimension"));
        ASSERT_EQ(dims.values.size(), 6u);
        for (int k = 0; k < 3; ++k) {
          EXPECT_EQ(dims.values[static_cast<std::size_t>(k)], mode.palm.force_axes[k] ? 1.0 : 0.0);
        }
        const Parsed wrench = ParseMatrix(Attribute(palm, "desired_wrench"));
        EXPECT_DOUBLE_EQ(wrench.values[2], mode.palm.wrench_T.force_N.z());
      }
      const tinyxml2::XMLElement* hand = palm->NextSiblingElement("Controller");
      ASSERT_NE(hand, nullptr);
      const bool close = mode.hand.action == control::HandCommand::Action::kClose;
      EXPECT_EQ(Attribute(hand, "action"), close ? "close" : "open");
      if (close) {
        EXPECT_DOUBLE_EQ(std::stod(Attribute(hand, "max_torque")), mode.hand.torque_limit_Nm);
      }
    }
    ASSERT_EQ(switches.size(), a.switches.size());
    for (std::size_t s = 0; s < a.switches.size(); ++s) {
      const control::ControlSwitch& sw = a.switches[s];
      SCOPED_TRACE(sw.name);
      EXPECT_EQ(Attribute(switches[s], "name"), sw.name);
      EXPECT_EQ(Attribute(switches[s], "source"),
                a.modes[static_cast<std::size_t>(sw.source)].name);
      const std::string target = sw.target == control::kSucceeded ? "success"
                                 : sw.target == control::kFailed
                                     ? "failure"
                                     : a.modes[static_cast<std::size_t>(sw.target)].name;
      EXPECT_EQ(Attribute(switches[s], "target"), target);
      std::vector<const tinyxml2::XMLElement*> conditions;
      for (const auto* j = switches[s]->FirstChildElement("JumpCondition"); j != nullptr;
           j = j->NextSiblingElement("JumpCondition")) {
        conditions.push_back(j);
      }
      ASSERT_EQ(conditions.size(), sw.conditions.size());
      for (std::size_t c = 0; c < conditions.size(); ++c)
        ExpectCondition(conditions[c], sw.conditions[c]);
    }
  }
}

TEST(AutomatonXmlTest, InvalidAutomatonOrUnwritablePathThrows) {
  EXPECT_THROW(FormatAutomatonXml(HybridAutomaton{}), std::invalid_argument);
  EXPECT_THROW(WriteAutomatonXmlFile(BananaAutomata().front(), "/nonexistent/dir/a.xml"),
               std::runtime_error);
}

}  // namespace
}  // namespace ecgrasp::io
