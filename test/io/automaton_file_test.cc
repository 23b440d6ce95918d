#include "ecgrasp/io/automaton_file.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "../test_util.h"
#include "ecgrasp/control/build_automaton.h"
#include "ecgrasp/core/obb.h"
#include "ecgrasp/io/plan_file.h"
#include "ecgrasp/planning/planner.h"
#include "ecgrasp/scene/scene.h"

namespace ecgrasp::io {
namespace {

using control::ControlMode;
using control::ControlSwitch;
using control::HandCommand;
using control::HybridAutomaton;
using control::JumpCondition;
using control::ModeKind;
using control::Waypoint;

// Rotations are written as quaternions: a matrix comes back within a few ulps, not bit-exact.
constexpr double kRotationTolerance = 1e-15;

Eigen::Isometry3d Pose(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = p;
  X.linear() = q.normalized().toRotationMatrix();
  return X;
}

void ExpectSameRotation(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  EXPECT_LE((a - b).cwiseAbs().maxCoeff(), kRotationTolerance) << a << "\nvs\n" << b;
}

void ExpectSamePose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  EXPECT_EQ(a.translation(), b.translation());
  ExpectSameRotation(a.linear(), b.linear());
  EXPECT_EQ(a.matrix().row(3), b.matrix().row(3));
}

void ExpectSameWaypoint(const Waypoint& a, const Waypoint& b) {
  ExpectSamePose(a.X_WH, b.X_WH);
  EXPECT_EQ(a.relative_to_entry, b.relative_to_entry);
}

void ExpectSameWrench(const core::Wrench& a, const core::Wrench& b) {
  EXPECT_EQ(a.force_N, b.force_N);
  EXPECT_EQ(a.torque_Nm, b.torque_Nm);
}

// Every field of two conditions of the same type, exactly (poses: see ExpectSamePose).
struct SameCondition {
  const JumpCondition& other;

  void operator()(const control::PoseReached& a) const {
    const auto& b = std::get<control::PoseReached>(other);
    ExpectSameWaypoint(a.goal, b.goal);
    EXPECT_EQ(a.position_tolerance_m, b.position_tolerance_m);
    EXPECT_EQ(a.angle_tolerance_rad, b.angle_tolerance_rad);
    EXPECT_EQ(a.unmeasured_axis_W, b.unmeasured_axis_W);
  }
  void operator()(const control::WrenchChange& a) const {
    const auto& b = std::get<control::WrenchChange>(other);
    ExpectSameWrench(a.predicted_change_W, b.predicted_change_W);
    EXPECT_EQ(a.force_threshold_N, b.force_threshold_N);
    EXPECT_EQ(a.torque_threshold_Nm, b.torque_threshold_Nm);
    ASSERT_EQ(a.torque_point_H.has_value(), b.torque_point_H.has_value());
    if (a.torque_point_H) {
      EXPECT_EQ(*a.torque_point_H, *b.torque_point_H);
    }
  }
  void operator()(const control::WrenchMagnitude& a) const {
    EXPECT_EQ(a.force_threshold_N, std::get<control::WrenchMagnitude>(other).force_threshold_N);
  }
  void operator()(const control::FingersStalled& a) const {
    const auto& b = std::get<control::FingersStalled>(other);
    EXPECT_EQ(a.min_fingers, b.min_fingers);
    EXPECT_EQ(a.min_motion_rad, b.min_motion_rad);
    EXPECT_EQ(a.stall_velocity_rad_per_s, b.stall_velocity_rad_per_s);
  }
  void operator()(const control::FingersAt& a) const {
    const auto& b = std::get<control::FingersAt>(other);
    EXPECT_EQ(a.proximal_rad, b.proximal_rad);
    EXPECT_EQ(a.tolerance_rad, b.tolerance_rad);
  }
  void operator()(const control::Clock& a) const {
    EXPECT_EQ(a.duration_s, std::get<control::Clock>(other).duration_s);
  }
};

void ExpectSameMode(const ControlMode& a, const ControlMode& b) {
  SCOPED_TRACE("mode '" + a.name + "'");
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.kind, b.kind);
  EXPECT_EQ(a.ece_id, b.ece_id);
  EXPECT_EQ(a.target_in_intersection, b.target_in_intersection);
  EXPECT_EQ(a.hand.action, b.hand.action);
  EXPECT_EQ(a.hand.proximal_rad, b.hand.proximal_rad);
  EXPECT_EQ(a.hand.spread_rad, b.hand.spread_rad);
  EXPECT_EQ(a.hand.torque_limit_Nm, b.hand.torque_limit_Nm);
  ASSERT_EQ(a.palm.waypoints.size(), b.palm.waypoints.size());
  for (std::size_t i = 0; i < a.palm.waypoints.size(); ++i) {
    ExpectSameWaypoint(a.palm.waypoints[i], b.palm.waypoints[i]);
  }
  EXPECT_EQ(a.palm.speed_m_per_s, b.palm.speed_m_per_s);
  EXPECT_EQ(a.palm.angular_speed_rad_per_s, b.palm.angular_speed_rad_per_s);
  EXPECT_EQ(a.palm.start_delay_s, b.palm.start_delay_s);
  ExpectSameRotation(a.palm.R_WT, b.palm.R_WT);
  EXPECT_EQ(a.palm.force_axes, b.palm.force_axes);
  EXPECT_EQ(a.palm.torque_axes, b.palm.torque_axes);
  ExpectSameWrench(a.palm.wrench_T, b.palm.wrench_T);
}

void ExpectSameSwitch(const ControlSwitch& a, const ControlSwitch& b) {
  SCOPED_TRACE("switch '" + a.name + "'");
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.source, b.source);
  EXPECT_EQ(a.target, b.target);
  EXPECT_EQ(a.hold_s, b.hold_s);
  EXPECT_EQ(a.failure_reason, b.failure_reason);
  ASSERT_EQ(a.conditions.size(), b.conditions.size());
  for (std::size_t k = 0; k < a.conditions.size(); ++k) {
    ASSERT_EQ(a.conditions[k].index(), b.conditions[k].index())
        << control::ConditionTypeName(a.conditions[k]) << " vs "
        << control::ConditionTypeName(b.conditions[k]);
    std::visit(SameCondition{b.conditions[k]}, a.conditions[k]);
  }
}

void ExpectSameAutomaton(const HybridAutomaton& a, const HybridAutomaton& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.plan_ece_ids, b.plan_ece_ids);
  EXPECT_EQ(a.grasp_kind, b.grasp_kind);
  ExpectSamePose(a.X_WH_start, b.X_WH_start);
  EXPECT_EQ(a.palm_face_offset_m, b.palm_face_offset_m);
  EXPECT_EQ(a.initial_mode, b.initial_mode);
  ASSERT_EQ(a.modes.size(), b.modes.size());
  for (std::size_t m = 0; m < a.modes.size(); ++m) ExpectSameMode(a.modes[m], b.modes[m]);
  ASSERT_EQ(a.switches.size(), b.switches.size());
  for (std::size_t s = 0; s < a.switches.size(); ++s) {
    ExpectSameSwitch(a.switches[s], b.switches[s]);
  }
}

// FormatAutomaton(ParseAutomaton(text)) against text: every line the same, except the entries
// of a rotation quaternion, which may move by a few ulps (matrix -> quaternion -> matrix ->
// quaternion is not bit-exact) or flip the sign of a zero. Returns how many lines differ.
int ExpectSameTextUpToQuaternionUlps(const std::string& expected, const std::string& actual) {
  auto lines = [](const std::string& text) {
    std::vector<std::string> result;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) result.push_back(line);
    return result;
  };
  const std::vector<std::string> a = lines(expected);
  const std::vector<std::string> b = lines(actual);
  EXPECT_EQ(a.size(), b.size());
  int differing = 0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    if (a[i] == b[i]) continue;
    ++differing;
    bool in_quaternion = false;
    for (std::size_t k = 1; k <= 4 && k <= i; ++k) {
      in_quaternion |= a[i - k].find("quat_wxyz\": [") != std::string::npos;
    }
    EXPECT_TRUE(in_quaternion) << "line " << i + 1 << ": '" << a[i] << "' vs '" << b[i] << "'";
    const double x = std::strtod(a[i].c_str(), nullptr);
    const double y = std::strtod(b[i].c_str(), nullptr);
    EXPECT_LE(std::abs(x - y), kRotationTolerance)
        << "line " << i + 1 << ": '" << a[i] << "' vs '" << b[i] << "'";
  }
  return differing;
}

ControlSwitch Switch(const std::string& name, int source, int target,
                     std::vector<JumpCondition> conditions, double hold_s = 0.0,
                     const std::string& failure_reason = "") {
  ControlSwitch s;
  s.name = name;
  s.source = source;
  s.target = target;
  s.conditions = std::move(conditions);
  s.hold_s = hold_s;
  s.failure_reason = failure_reason;
  return s;
}

// Switch indices of HandBuilt(), for the error messages.
constexpr int kSlideClockSwitch = 4;
constexpr int kCollisionSwitch = 3;

// Four modes of every kind of field: approach (open, no ECE), sliding (force-controlled, ECE
// 14, target in the intersection), surface grasp (closing, ECE 0, target outside), lift; every
// condition type; switches to modes, to success and to failure.
HybridAutomaton HandBuilt() {
  std::mt19937_64 rng(7);
  HybridAutomaton a;
  a.name = "plan 3: 0 positioning -> 14 sliding -> 0 surface_grasp";
  a.plan_ece_ids = {7, 14, 0};
  a.grasp_kind = ece::EceKind::kSurfaceGrasp;
  a.X_WH_start = Pose(Eigen::Vector3d(0.5, -0.1, 1.1), test::RandomQuaternion(rng));
  a.palm_face_offset_m = 0.0785;
  a.initial_mode = 0;

  ControlMode approach;
  approach.name = "0 approach";
  approach.kind = ModeKind::kApproach;
  approach.hand.action = HandCommand::Action::kOpen;
  approach.hand.proximal_rad = 1.0 / 3.0;
  approach.hand.spread_rad = 0.1 + 0.2;  // not 0.3 in binary
  approach.palm.start_delay_s = 0.0;
  a.modes.push_back(approach);

  ControlMode slide;
  slide.name = "1 sliding (ECE 14)";
  slide.kind = ModeKind::kSliding;
  slide.ece_id = 14;
  slide.target_in_intersection = true;
  slide.hand.proximal_rad = 0.7330383;
  slide.hand.spread_rad = 0.0;
  slide.palm.waypoints.push_back(
      {Pose(Eigen::Vector3d(0.61, -0.123456789012345, 0.7800000000000001),
            test::RandomQuaternion(rng)),
       false});
  slide.palm.waypoints.push_back(
      {Pose(Eigen::Vector3d(0.0, 0.05, -1e-3), Eigen::Quaterniond(0.0, 1.0, 0.0, 0.0)), true});
  slide.palm.speed_m_per_s = 0.03;
  slide.palm.angular_speed_rad_per_s = 0.6;
  slide.palm.start_delay_s = 0.25;
  slide.palm.R_WT = test::RandomQuaternion(rng).toRotationMatrix();
  slide.palm.force_axes = {false, false, true};
  slide.palm.torque_axes = {true, false, true};
  slide.palm.wrench_T.force_N = Eigen::Vector3d(0.0, 0.0, -5.5);
  slide.palm.wrench_T.torque_Nm = Eigen::Vector3d(0.125, -1e-7, 0.0);
  a.modes.push_back(slide);

  ControlMode grasp;
  grasp.name = "2 surface_grasp (ECE 0)";
  grasp.kind = ModeKind::kSurfaceGrasp;
  grasp.ece_id = 0;
  grasp.target_in_intersection = false;
  grasp.hand.action = HandCommand::Action::kClose;
  grasp.hand.proximal_rad = 2.443;
  grasp.hand.spread_rad = M_PI / 7.0;
  grasp.hand.torque_limit_Nm = 2.0;
  grasp.palm.R_WT = Eigen::Matrix3d::Identity();
  grasp.palm.force_axes = {true, true, true};
  grasp.palm.wrench_T.force_N = Eigen::Vector3d(0.0, 0.0, -3.0);
  a.modes.push_back(grasp);

  ControlMode lift;
  lift.name = "3 lift";
  lift.kind = ModeKind::kLift;
  lift.hand.action = HandCommand::Action::kClose;
  lift.hand.torque_limit_Nm = 1.75;
  lift.palm.waypoints.push_back(
      {Pose(Eigen::Vector3d(0.0, 0.0, 0.15), Eigen::Quaterniond::Identity()), true});
  lift.palm.speed_m_per_s = 0.05;
  a.modes.push_back(lift);

  control::PoseReached slid;
  slid.goal = slide.palm.waypoints[1];  // relative to entry
  slid.position_tolerance_m = 0.005;
  slid.angle_tolerance_rad = 0.1;
  slid.unmeasured_axis_W = Eigen::Vector3d(0.0, 0.0, 1.0);

  control::WrenchChange contact;
  contact.predicted_change_W.force_N = Eigen::Vector3d(0.3, -4.0, 1.0 / 7.0);
  contact.predicted_change_W.torque_Nm = Eigen::Vector3d(0.0, 0.02, -0.5);
  contact.force_threshold_N = 2.5;
  contact.torque_threshold_Nm = 0.05;
  contact.torque_point_H = Eigen::Vector3d(0.0, 0.0, 0.1234);

  control::WrenchChange tilt;  // torque only, about the sensor origin
  tilt.predicted_change_W.torque_Nm = Eigen::Vector3d(0.0, -0.3, 0.0);
  tilt.force_threshold_N = 2.0;
  tilt.torque_threshold_Nm = 0.1;

  a.switches = {
      Switch("opened", 0, 1, {control::FingersAt{1.0 / 3.0, 0.05}}, 0.0),
      Switch("contact", 1, 2, {contact}, 0.01),
      Switch("slid", 1, 2, {slid, control::Clock{0.5}}, 0.0),
      Switch("collision", 1, control::kFailed, {control::WrenchMagnitude{10.0}}, 0.0,
             "the hand hit something in '1 sliding (ECE 14)'"),
      Switch("timeout", 1, control::kFailed, {control::Clock{12.75}}, 0.0,
             "timeout in '1 sliding (ECE 14)': no contact"),
      Switch("closed", 2, 3, {control::FingersStalled{2, 0.1, 0.05}}, 0.1),
      Switch("tipped", 2, control::kFailed, {tilt}, 0.0, "the object tipped"),
      Switch("lifted", 3, control::kSucceeded,
             {control::PoseReached{lift.palm.waypoints[0], 0.03, 0.2, Eigen::Vector3d::Zero()}},
             0.0),
  };
  return a;
}

TEST(AutomatonFileTest, HandBuiltCoversEverythingAndIsValid) {
  const HybridAutomaton a = HandBuilt();
  std::string error;
  ASSERT_TRUE(a.IsValid(&error)) << error;
  std::vector<bool> kinds_seen(6, false);
  for (const ControlSwitch& s : a.switches) {
    for (const JumpCondition& c : s.conditions) kinds_seen[c.index()] = true;
  }
  EXPECT_EQ(kinds_seen, std::vector<bool>(6, true));
  // The indices the error tests rely on.
  EXPECT_EQ(a.switches[kCollisionSwitch].name, "collision");
  EXPECT_EQ(a.switches[kSlideClockSwitch].name, "timeout");
}

TEST(AutomatonFileTest, RoundTripKeepsEveryField) {
  const HybridAutomaton a = HandBuilt();
  const std::string text = FormatAutomaton(a);
  const HybridAutomaton back = ParseAutomaton(text, "mem.json");
  ExpectSameAutomaton(a, back);
  // Fields whose default would hide a lost value.
  ASSERT_EQ(back.modes.size(), 4u);
  EXPECT_FALSE(back.modes[0].ece_id.has_value());
  EXPECT_FALSE(back.modes[0].target_in_intersection.has_value());
  EXPECT_EQ(back.modes[2].ece_id, 0);
  EXPECT_EQ(back.modes[2].target_in_intersection, false);
  EXPECT_EQ(back.modes[1].palm.waypoints[1].relative_to_entry, true);
  EXPECT_EQ(back.switches[3].target, control::kFailed);
  EXPECT_EQ(back.switches[7].target, control::kSucceeded);
  EXPECT_EQ(back.switches[0].failure_reason, "");
  EXPECT_TRUE(std::get<control::WrenchChange>(back.switches[1].conditions[0]).torque_point_H);
  EXPECT_FALSE(std::get<control::WrenchChange>(back.switches[6].conditions[0]).torque_point_H);
  EXPECT_TRUE(back.IsValid());
}

// HandBuilt() with every rotation one whose quaternion has only 0 and 1 entries (identity, half
// turns about the axes): those convert matrix <-> quaternion exactly.
HybridAutomaton WithExactRotations(HybridAutomaton a) {
  const Eigen::Matrix3d half_turn_x = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  const Eigen::Matrix3d half_turn_z = Eigen::Vector3d(-1.0, -1.0, 1.0).asDiagonal();
  a.X_WH_start.linear() = half_turn_x;
  for (ControlMode& m : a.modes) {
    for (Waypoint& w : m.palm.waypoints) w.X_WH.linear() = half_turn_x;
  }
  a.modes[1].palm.R_WT = half_turn_z;
  for (ControlSwitch& s : a.switches) {
    for (JumpCondition& c : s.conditions) {
      if (auto* pose = std::get_if<control::PoseReached>(&c)) {
        pose->goal.X_WH.linear() = half_turn_x;
      }
    }
  }
  return a;
}

TEST(AutomatonFileTest, FormatIsAFixedPointOfParseWithExactRotations) {
  const HybridAutomaton a = WithExactRotations(HandBuilt());
  ASSERT_TRUE(a.IsValid());
  const std::string text = FormatAutomaton(a);
  const HybridAutomaton back = ParseAutomaton(text, "mem.json");
  EXPECT_EQ(FormatAutomaton(back), text);
  // Here the matrices come back bit-exact too.
  EXPECT_EQ(back.X_WH_start.matrix(), a.X_WH_start.matrix());
  EXPECT_EQ(back.modes[1].palm.R_WT, a.modes[1].palm.R_WT);
  EXPECT_EQ(back.modes[1].palm.waypoints[0].X_WH.matrix(),
            a.modes[1].palm.waypoints[0].X_WH.matrix());
}

TEST(AutomatonFileTest, FormatOfParseChangesAtMostQuaternionUlps) {
  const HybridAutomaton a = HandBuilt();
  const std::string text = FormatAutomaton(a);
  ExpectSameTextUpToQuaternionUlps(text, FormatAutomaton(ParseAutomaton(text, "mem.json")));
  // Deterministic.
  EXPECT_EQ(FormatAutomaton(HandBuilt()), text);
}

TEST(AutomatonFileTest, InitialModeOtherThanTheFirst) {
  HybridAutomaton a = HandBuilt();
  a.initial_mode = 2;
  ASSERT_TRUE(a.IsValid());
  EXPECT_EQ(ParseAutomaton(FormatAutomaton(a), "mem.json").initial_mode, 2);
}

TEST(AutomatonFileTest, FileRoundTrip) {
  const HybridAutomaton a = HandBuilt();
  const std::string path = ::testing::TempDir() + "automaton_file_test_round_trip.json";
  WriteAutomatonFile(a, path);
  const HybridAutomaton back = ReadAutomatonFile(path);
  ExpectSameAutomaton(a, back);
  ExpectSameTextUpToQuaternionUlps(FormatAutomaton(a), FormatAutomaton(back));
  std::remove(path.c_str());
}

TEST(AutomatonFileTest, ReadAndWriteNameThePathOnFailure) {
  const std::string missing = ::testing::TempDir() + "automaton_file_test_no_such_file.json";
  try {
    ReadAutomatonFile(missing);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
  const std::string unwritable = ::testing::TempDir() + "no_such_dir/automaton.json";
  try {
    WriteAutomatonFile(HandBuilt(), unwritable);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(unwritable), std::string::npos) << e.what();
  }
}

TEST(AutomatonFileTest, ReadReportsBadContentsWithThePath) {
  const std::string path = ::testing::TempDir() + "automaton_file_test_bad.json";
  std::string text = FormatAutomaton(HandBuilt());
  text.replace(text.find("\"version\": 1"), 12, "\"version\": 9");
  {
    std::FILE* f = std::fopen(path.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs(text.c_str(), f);
    std::fclose(f);
  }
  try {
    ReadAutomatonFile(path);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(path + ": version", 0), 0u) << message;
  }
  std::remove(path.c_str());
}

// Bad input. Each case edits the formatted text of HandBuilt() (the first occurrence of
// `from` becomes `to`) and names substrings the error must contain after "bad.json: ".
struct BadCase {
  std::string name;
  std::string from;
  std::string to;
  std::vector<std::string> expected;
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

std::string Edit(const std::string& text, const BadCase& c) {
  const std::size_t at = text.find(c.from);
  if (at == std::string::npos) {
    ADD_FAILURE() << c.name << ": '" << c.from << "' not in\n" << text;
    return text;
  }
  std::string edited = text;
  edited.replace(at, c.from.size(), c.to);
  return edited;
}

class AutomatonFileBadInputTest : public ::testing::TestWithParam<BadCase> {};

TEST_P(AutomatonFileBadInputTest, ThrowsNamingSourceAndField) {
  const BadCase& c = GetParam();
  const std::string text = Edit(FormatAutomaton(HandBuilt()), c);
  try {
    ParseAutomaton(text, "bad.json");
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("bad.json: ", 0), 0u) << message;
    for (const std::string& part : c.expected) {
      EXPECT_NE(message.find(part), std::string::npos) << "'" << part << "' not in: " << message;
    }
  }
}

std::string SwitchPath(int index) { return "switches[" + std::to_string(index) + "]"; }

INSTANTIATE_TEST_SUITE_P(
    Cases, AutomatonFileBadInputTest,
    ::testing::Values(
        BadCase{"NotJson", "{", "{,", {"not valid JSON"}},
        BadCase{"WrongFormat",
                "\"format\": \"ecgrasp.automaton\"",
                "\"format\": \"ecgrasp.plans\"",
                {"format", "ecgrasp.plans"}},
        BadCase{"WrongVersion", "\"version\": 1", "\"version\": 2", {"version", "2"}},
        BadCase{"VersionNotAnInteger", "\"version\": 1", "\"version\": \"1\"", {"version"}},
        BadCase{"MissingName", "\"name\": \"plan 3", "\"label\": \"plan 3", {"name", "missing"}},
        BadCase{"MissingSpeed",
                "\"speed_m_per_s\": 0.1,",
                "",
                {"modes[0].palm.speed_m_per_s", "missing"}},
        BadCase{"MissingHand", "\"hand\":", "\"hands\":", {"modes[0].hand", "missing"}},
        BadCase{"MistypedRelativeToEntry",
                "\"relative_to_entry\": false",
                "\"relative_to_entry\": \"no\"",
                {"modes[1].palm.waypoints[0].relative_to_entry", "true or false"}},
        BadCase{"MistypedEceId", "\"ece_id\": 14", "\"ece_id\": 14.5", {"modes[1].ece_id"}},
        BadCase{"UnknownModeKind",
                "\"kind\": \"sliding\"",
                "\"kind\": \"rolling\"",
                {"modes[1].kind", "rolling"}},
        BadCase{"UnknownHandAction",
                "\"action\": \"close\"",
                "\"action\": \"squeeze\"",
                {"modes[2].hand.action", "squeeze"}},
        BadCase{"UnknownGraspKind",
                "\"grasp_kind\": \"surface_grasp\"",
                "\"grasp_kind\": \"pinch\"",
                {"plan.grasp_kind"}},
        BadCase{"NotAUnitQuaternion",
                "\"task_frame_rotation_quat_wxyz\": [\n          1.0,",
                "\"task_frame_rotation_quat_wxyz\": [\n          2.0,",
                {"modes[0].palm.task_frame_rotation_quat_wxyz", "unit quaternion"}},
        BadCase{"ForceAxesTooShort",
                "\"force_axes\": [\n          false,",
                "\"force_axes\": [\n",
                {"modes[0].palm.force_axes", "3 booleans"}},
        BadCase{"UnknownConditionType",
                "\"type\": \"clock\"",
                "\"type\": \"timer\"",
                {SwitchPath(2) + ".conditions[1].type", "timer"}},
        BadCase{"ConditionFieldMissing",
                "\"min_fingers\": 2",
                "\"fingers\": 2",
                {SwitchPath(5) + ".conditions[0].min_fingers", "missing"}},
        BadCase{"TorquePointNotAVector",
                "\"torque_point_in_hand\": [",
                "\"torque_point_in_hand\": [1, ",
                {SwitchPath(1) + ".conditions[0].torque_point_in_hand", "3 numbers"}},
        BadCase{"SwitchTargetNamesNoMode",
                "\"target\": \"2 surface_grasp (ECE 0)\"",
                "\"target\": \"9 nowhere\"",
                {SwitchPath(1) + ".target", "no mode named '9 nowhere'"}},
        BadCase{"SwitchSourceIsNotAMode",
                "\"source\": \"0 approach\"",
                "\"source\": \"success\"",
                {SwitchPath(0) + ".source", "must leave a mode"}},
        BadCase{"InitialModeNamesNoMode",
                "\"initial_mode\": \"0 approach\"",
                "\"initial_mode\": \"approach\"",
                {"initial_mode", "no mode named 'approach'"}},
        BadCase{
            "NegativeThreshold",
            "\"force_threshold_N\": 10.0",
            "\"force_threshold_N\": -10.0",
            {SwitchPath(kCollisionSwitch), "(wrench_magnitude): force_threshold_N must be > 0"}},
        BadCase{"NegativeClock",
                "\"duration_s\": 12.75",
                "\"duration_s\": -12.75",
                {SwitchPath(kSlideClockSwitch), "(clock): duration_s must be >= 0"}},
        BadCase{"NegativeSpeed",
                "\"speed_m_per_s\": 0.03",
                "\"speed_m_per_s\": -0.03",
                {"modes[1]", "palm.speed_m_per_s must be > 0"}},
        BadCase{"NegativeHold", "\"hold_s\": 0.01", "\"hold_s\": -0.01", {SwitchPath(1), "hold_s"}},
        BadCase{"ClosingWithoutTorque",
                "\"torque_limit_Nm\": 2.0",
                "\"torque_limit_Nm\": 0.0",
                {"modes[2]", "torque limit"}}),
    [](const ::testing::TestParamInfo<BadCase>& param_info) { return param_info.param.name; });

TEST(AutomatonFileTest, NumberOutOfRangeNamesTheSource) {
  try {
    ParseAutomaton("{\"format\": \"ecgrasp.automaton\", \"version\": 1e400}", "big.json");
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("big.json: not valid JSON", 0), 0u) << e.what();
  }
}

TEST(AutomatonFileTest, TopLevelNotAnObjectIsRejected) {
  try {
    ParseAutomaton("[1, 2]", "bad.json");
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("bad.json: top level: expected an object", 0), 0u) << message;
  }
}

TEST(AutomatonFileTest, DuplicateModeNameIsRejected) {
  // Switch ends are written by name, so an automaton with one name twice is not written, and a
  // file that has it (edited by hand) is rejected by the parsed automaton's IsValid.
  HybridAutomaton a = HandBuilt();
  const std::string text = FormatAutomaton(a);
  a.modes[3].name = a.modes[0].name;
  EXPECT_THROW(FormatAutomaton(a), std::invalid_argument);
  // Every quoted use of mode 3's name (its name, switch sources and targets) becomes mode 0's.
  const std::string name3 = "\"" + HandBuilt().modes[3].name + "\"";
  const std::string name0 = "\"" + HandBuilt().modes[0].name + "\"";
  std::string edited = text;
  int replaced = 0;
  for (std::size_t at = edited.find(name3); at != std::string::npos;
       at = edited.find(name3, at + name0.size())) {
    edited.replace(at, name3.size(), name0);
    ++replaced;
  }
  ASSERT_GE(replaced, 2);
  try {
    ParseAutomaton(edited, "dup.json");
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("dup.json: ", 0), 0u) << message;
    EXPECT_NE(message.find("modes[3]: name empty or not unique"), std::string::npos) << message;
  }
}

// The automata of the builder on the bundled banana ECE set (plans as ecgrasp-graph finds them)
// survive the round trip too.
TEST(AutomatonFileTest, BuiltAutomataRoundTrip) {
  const PlanFile file = ReadPlanFile(std::string(ECGRASP_DATA_DIR) + "/eces/banana.json");
  ASSERT_TRUE(file.hand_pose.has_value());
  const planning::PlannerResult planned = planning::PlanGrasps(file.eces, file.hand_pose);
  ASSERT_FALSE(planned.search.plans.empty()) << planned.start_reason;
  const scene::Scene banana =
      scene::ReadSceneFile(std::string(ECGRASP_DATA_DIR) + "/scenes/banana/scene.json");
  const core::Obb object_W(banana.object.X_WO.translation(), banana.object.X_WO.linear(),
                           0.5 * banana.object.extents_m);
  for (std::size_t p = 0; p < planned.search.plans.size(); ++p) {
    SCOPED_TRACE("plan " + std::to_string(p));
    const HybridAutomaton a =
        control::BuildAutomaton(planned.search.plans[p], file.eces, object_W,
                                Eigen::Vector3d(0.0, 0.0, -9.81), *file.hand_pose);
    std::string error;
    ASSERT_TRUE(a.IsValid(&error)) << error;
    const std::string text = FormatAutomaton(a);
    const HybridAutomaton back = ParseAutomaton(text, "built.json");
    ExpectSameAutomaton(a, back);
    ExpectSameTextUpToQuaternionUlps(text, FormatAutomaton(back));
  }
}

}  // namespace
}  // namespace ecgrasp::io
