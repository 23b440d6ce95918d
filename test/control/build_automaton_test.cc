#include "ecgrasp/control/build_automaton.h"

#include <limits>
#include <set>

#include <gtest/gtest.h>

#include "ecgrasp/control/motion_check.h"
#include "ecgrasp/pipeline/plan_from_depth.h"
#include "ecgrasp/robot/robot_model.h"
#include "ecgrasp/scene/scene.h"
#include "ecgrasp/scene/scene_generator.h"
#include "pipeline/rendered_inputs.h"

namespace ecgrasp::control {
namespace {

using Eigen::Vector3d;

// The banana scene (the paper's Fig. 7) rendered and planned once for all tests.
struct Banana {
  scene::Scene scene;
  pipeline::PlanResult plans;
  core::Obb object_W;
  Vector3d gravity_W{0.0, 0.0, -9.81};
};

const Banana& GetBanana() {
  static const Banana* banana = [] {
    auto* b = new Banana;
    b->scene = scene::ReadSceneFile(std::string(ECGRASP_DATA_DIR) + "/scenes/banana/scene.json");
    const pipeline::PlanInputs inputs = test::InputsOf(b->scene);
    b->object_W = inputs.object;
    b->plans = pipeline::PlanFromDepth(inputs);
    return b;
  }();
  return *banana;
}

const ece::Ece& EceById(const std::vector<ece::Ece>& eces, int id) {
  for (const ece::Ece& e : eces) {
    if (e.id == id) return e;
  }
  throw std::out_of_range("no ECE " + std::to_string(id));
}

template <typename Condition>
bool Has(const ControlSwitch& sw) {
  for (const JumpCondition& c : sw.conditions) {
    if (std::holds_alternative<Condition>(c)) return true;
  }
  return false;
}

// The switch that moves the run on (not to failure) from mode m.
const ControlSwitch& Forward(const HybridAutomaton& a, int m) {
  for (const int s : a.SwitchesFrom(m)) {
    if (a.switches[static_cast<std::size_t>(s)].target != kFailed) {
      return a.switches[static_cast<std::size_t>(s)];
    }
  }
  throw std::logic_error("mode " + std::to_string(m) + " has no forward switch");
}

TEST(BuildAutomatonTest, BananaPlansBecomeChainsOfModesOnePerEceInOrder) {
  const Banana& b = GetBanana();
  const auto& plans = b.plans.planner.search.plans;
  ASSERT_GE(plans.size(), 3u);
  std::set<ece::EceKind> kinds;
  for (const planning::Plan& plan : plans) {
    SCOPED_TRACE("plan " + std::to_string(&plan - plans.data()));
    kinds.insert(plan.grasp_kind);
    const HybridAutomaton a =
        BuildAutomaton(plan, b.plans.eces, b.object_W, b.gravity_W, b.plans.X_WH);
    std::string error;
    ASSERT_TRUE(a.IsValid(&error)) << error;
    EXPECT_EQ(a.plan_ece_ids, plan.ece_ids);
    EXPECT_EQ(a.grasp_kind, plan.grasp_kind);
    ASSERT_GE(a.modes.size(), plan.ece_ids.size() + 3);
    EXPECT_EQ(a.modes.front().kind, ModeKind::kApproach);
    EXPECT_EQ(a.modes[a.modes.size() - 2].kind, ModeKind::kLift);
    EXPECT_EQ(a.modes.back().kind, ModeKind::kHold);
    // The modes' ECEs, consecutive repeats merged, are the plan's ECEs in order, and each mode
    // is of its ECE's kind.
    std::vector<int> ids;
    for (const ControlMode& m : a.modes) {
      if (!m.ece_id) continue;
      EXPECT_EQ(m.kind, ModeKindOf(EceById(b.plans.eces, *m.ece_id).kind)) << m.name;
      if (ids.empty() || ids.back() != *m.ece_id) ids.push_back(*m.ece_id);
    }
    EXPECT_EQ(ids, plan.ece_ids);
    // A chain: mode m moves on to m + 1 (the hold to success), and every mode has exactly one
    // timeout to failure that says why.
    for (int m = 0; m < static_cast<int>(a.modes.size()); ++m) {
      const ControlSwitch& forward = Forward(a, m);
      const bool last = m + 1 == static_cast<int>(a.modes.size());
      EXPECT_EQ(forward.target, last ? kSucceeded : m + 1) << a.modes[m].name;
      int timeouts = 0;
      for (const int s : a.SwitchesFrom(m)) {
        const ControlSwitch& sw = a.switches[static_cast<std::size_t>(s)];
        if (sw.target != kFailed) continue;
        EXPECT_FALSE(sw.failure_reason.empty()) << sw.name;
        timeouts += Has<Clock>(sw) ? 1 : 0;
      }
      EXPECT_EQ(timeouts, 1) << a.modes[m].name;
      // Only the hold moves on with time alone.
      if (!last) {
        EXPECT_FALSE(Has<Clock>(forward)) << forward.name;
      }
    }
  }
  // The paper's Fig. 9: all three grasp kinds.
  EXPECT_EQ(kinds, (std::set<ece::EceKind>{ece::EceKind::kSurfaceGrasp, ece::EceKind::kWallGrasp,
                                           ece::EceKind::kEdgeGrasp}));
}

// Switch kinds per mode: the approach waits for the pre-shape, positioning and caging for the
// palm pose, a contact reached from free space for the support pushing back up (the wrench
// change predicted against gravity), the close for the fingers stalling, the lift for the
// pose, the hold for the clock; free-space modes abort on an unexpected wrench.
TEST(BuildAutomatonTest, SwitchesAreContactsPosesAndStallsAsThePaperHasThem) {
  const Banana& b = GetBanana();
  const Vector3d up = -b.gravity_W.normalized();
  for (const planning::Plan& plan : b.plans.planner.search.plans) {
    const HybridAutomaton a =
        BuildAutomaton(plan, b.plans.eces, b.object_W, b.gravity_W, b.plans.X_WH);
    int contacts = 0;
    int sliding_with_force = 0;
    for (int m = 0; m < static_cast<int>(a.modes.size()); ++m) {
      const ControlMode& mode = a.modes[m];
      const ControlSwitch& forward = Forward(a, m);
      SCOPED_TRACE(mode.name);
      const std::string phase = mode.name.find(": ") == std::string::npos
                                    ? ""
                                    : mode.name.substr(mode.name.find(": ") + 2);
      switch (mode.kind) {
        case ModeKind::kApproach:
          EXPECT_TRUE(Has<FingersAt>(forward));
          break;
        case ModeKind::kPositioning:
          EXPECT_TRUE(Has<PoseReached>(forward));
          break;
        case ModeKind::kLift:
          EXPECT_TRUE(Has<PoseReached>(forward));
          break;
        case ModeKind::kHold:
          EXPECT_TRUE(Has<Clock>(forward));
          break;
        default:
          break;
      }
      if (phase == "contact") {
        ASSERT_TRUE(Has<WrenchChange>(forward));
        const auto& w = std::get<WrenchChange>(forward.conditions.front());
        EXPECT_GT(w.predicted_change_W.force_N.normalized().dot(up), 0.9);
        ++contacts;
      }
      if (phase == "close") {
        EXPECT_TRUE(Has<FingersStalled>(forward));
        EXPECT_EQ(mode.hand.action, HandCommand::Action::kClose);
      }
      if (mode.kind == ModeKind::kSliding && phase != "contact") {
        // Force-controlled along the support normal, pressing down on it.
        const PalmControl& p = mode.palm;
        for (int k = 0; k < 3; ++k) {
          if (!p.force_axes[static_cast<std::size_t>(k)]) continue;
          const Vector3d axis_W = p.R_WT.col(k);
          if (std::abs(axis_W.dot(up)) > 0.9 && (p.R_WT * p.wrench_T.force_N).dot(up) < -0.5) {
            ++sliding_with_force;
            break;
          }
        }
      }
      const bool starts_in_contact =
          m > 0 && (a.modes[m - 1].palm.force_axes[0] || a.modes[m - 1].palm.force_axes[1] ||
                    a.modes[m - 1].palm.force_axes[2]);
      if ((mode.kind == ModeKind::kPositioning || mode.kind == ModeKind::kCaging) &&
          !mode.palm.force_axes[2] && !starts_in_contact) {
        bool guarded = false;
        for (const int s : a.SwitchesFrom(m)) {
          const ControlSwitch& sw = a.switches[static_cast<std::size_t>(s)];
          guarded |= sw.target == kFailed && Has<WrenchMagnitude>(sw);
        }
        EXPECT_TRUE(guarded);
      }
    }
    EXPECT_GE(contacts, 1);
    EXPECT_GE(sliding_with_force, 1);
  }
}

// Pushes toward an edge wait for the fingers to pass it (a wrench change) when the fingers drag
// on the support; with the object as tall as the caging fingers reach (12 cm here, they reach
// about 10.6 cm beyond the palm) the palm rests on its top, the fingers hang above the support
// and feel nothing: the palm's arrival where the object's front is at the edge is the switch.
// Fingers that drag may pass the edge unloaded (desk_018 of the generated set: the torque changed
// by 0.03 N m of 0.1): the palm at the push's target goes on too.
TEST(BuildAutomatonTest, PushesTowardAnEdgeSwitchOnTheFingersOrOnThePose) {
  const Banana& b = GetBanana();
  const core::Obb tall(
      b.object_W.center() + Vector3d(0, 0, 0.04), b.object_W.rotation(),
      Vector3d(b.object_W.half_extents().x(), b.object_W.half_extents().y(), 0.06));
  int pushes = 0;
  for (const planning::Plan& plan : b.plans.planner.search.plans) {
    if (plan.grasp_kind != ece::EceKind::kEdgeGrasp) continue;
    for (const bool is_tall : {false, true}) {
      const HybridAutomaton a = BuildAutomaton(plan, b.plans.eces, is_tall ? tall : b.object_W,
                                               b.gravity_W, b.plans.X_WH);
      for (int m = 0; m < static_cast<int>(a.modes.size()); ++m) {
        const std::string& name = a.modes[static_cast<std::size_t>(m)].name;
        const bool push =
            name.find("sliding") != std::string::npos && name.find(": push") != std::string::npos;
        if (!push && name.find(": to the edge") == std::string::npos) continue;
        SCOPED_TRACE(name + (is_tall ? " (tall)" : ""));
        const ControlSwitch& forward = Forward(a, m);
        EXPECT_EQ(Has<WrenchChange>(forward), !is_tall);
        EXPECT_EQ(Has<PoseReached>(forward), is_tall);
        // Fingers that feel the edge may pass it unloaded: the palm where they pass it as
        // perceived (the push's target less its overshoot) is a second way on, to the same mode.
        int past_the_edge = 0;
        for (const ControlSwitch& sw : a.switches) {
          if (sw.source != m || sw.name.find("past the edge") == std::string::npos) continue;
          ++past_the_edge;
          EXPECT_EQ(sw.target, forward.target);
          ASSERT_EQ(sw.conditions.size(), 1u);
          const auto* pose = std::get_if<PoseReached>(&sw.conditions[0]);
          ASSERT_NE(pose, nullptr);
          const Waypoint& goal = a.modes[static_cast<std::size_t>(m)].palm.waypoints.back();
          const Vector3d short_of_target = goal.X_WH.translation() - pose->goal.X_WH.translation();
          EXPECT_NEAR(short_of_target.norm(), AutomatonOptions().push_overshoot_m, 1e-9);
          EXPECT_NEAR(short_of_target.dot(Vector3d::UnitZ()), 0.0, 1e-9);  // along the support
          EXPECT_TRUE(pose->goal.X_WH.linear().isApprox(goal.X_WH.linear()));
        }
        EXPECT_EQ(past_the_edge, is_tall ? 0 : 1);
        ++pushes;
      }
    }
  }
  EXPECT_GE(pushes, 4);  // banana's edge plans push, by caged sliding and straight after caging
}

// A side grasp (seed 1's shelf_013, the board over the object too low for the hand from
// above): the hand pitched 0.2 rad down in every mode after the approach; at the positioning
// target its lowest point (control::HandShape: palm housing and finger capsules, independent
// of the builder's estimate) is clearance_m over the support; the contact with the face also
// ends a finger gap (plus the pose tolerance) past where the face was. Banana's palm-down plans
// never turn sideways.
TEST(BuildAutomatonTest, SideGraspsComeDownOnTheFingertipAndMeetTheFace) {
  const scene::Scene s = scene::GenerateClutterSceneAt(13, 1);
  pipeline::PlanInputs inputs = test::InputsOf(s);
  inputs.robot = pipeline::RobotPlacement{robot::DefaultUrdfPath(), s.X_WRobotBase};
  const pipeline::PlanResult r = pipeline::PlanFromDepth(inputs);
  const Vector3d up = Vector3d::UnitZ();
  const double support = s.object.X_WO.translation().z() - 0.5 * s.object.extents_m.z();
  const AutomatonOptions o;
  int side_plans = 0;
  for (const planning::Plan& plan : r.planner.search.plans) {
    const HybridAutomaton a = BuildAutomaton(plan, r.eces, inputs.object, {0, 0, -9.81}, r.X_WH);
    const ControlMode& positioning = a.modes[1];
    ASSERT_EQ(positioning.kind, ModeKind::kPositioning);
    const Eigen::Isometry3d X = positioning.palm.waypoints.back().X_WH;
    if (std::abs(X.linear().col(2).dot(up)) > 0.5) continue;  // palm down
    ++side_plans;
    EXPECT_NEAR(std::asin(-X.linear().col(2).dot(up)), 0.2, 1e-9);  // pitched down
    const HandShape shape(o.hand, a.modes[1].hand.proximal_rad);
    double lowest = std::numeric_limits<double>::infinity();
    const core::Obb palm(X * shape.palm_center_H, X.linear(), shape.palm_half_extents_m);
    for (const Vector3d& corner : palm.Corners()) lowest = std::min(lowest, corner.z());
    for (const auto& finger : shape.fingers) {
      for (const Vector3d& point : finger) {
        lowest = std::min(lowest, (X * point).z() - shape.finger_radius_m);
      }
    }
    // The builder's estimate of the lowest point (the fingertip centre's depth plus its
    // radius, the capsule's width) is a few mm off the capsules'.
    EXPECT_NEAR(lowest - support, o.clearance_m, 0.008);
    int pushing = 0;
    for (std::size_t m = 0; m < a.modes.size(); ++m) {
      if (m > 0) {
        EXPECT_NEAR(a.modes[m].palm.waypoints.empty()
                        ? 0.2
                        : std::asin(-a.modes[m].palm.waypoints.back().X_WH.linear().col(2).dot(up)),
                    0.2, 1e-9)
            << a.modes[m].name;
      }
      for (const ControlSwitch& sw : a.switches) {
        if (sw.source != static_cast<int>(m) || sw.name.find(" pushing") == std::string::npos) {
          continue;
        }
        ++pushing;
        EXPECT_EQ(a.modes[m].kind, ModeKind::kSurfaceGrasp);
        const auto* pose = std::get_if<PoseReached>(&sw.conditions.at(0));
        ASSERT_NE(pose, nullptr);
        const Vector3d past =
            pose->goal.X_WH.translation() - a.modes[m].palm.waypoints.back().X_WH.translation();
        // The guarded move's end lies guarded_overshoot_m past the face; the switch a finger
        // gap and the tolerance past it.
        EXPECT_NEAR(past.norm(), o.guarded_overshoot_m - o.finger_gap_m - o.position_tolerance_m,
                    1e-9);
      }
    }
    EXPECT_EQ(pushing, 1);
  }
  EXPECT_GE(side_plans, 1);
  const Banana& b = GetBanana();
  for (const planning::Plan& plan : b.plans.planner.search.plans) {
    const HybridAutomaton a =
        BuildAutomaton(plan, b.plans.eces, b.object_W, b.gravity_W, b.plans.X_WH);
    for (const ControlMode& mode : a.modes) {
      for (const Waypoint& w : mode.palm.waypoints) {
        if (!w.relative_to_entry) {
          EXPECT_LT(w.X_WH.linear().col(2).dot(up), -0.8) << mode.name;
        }
      }
    }
  }
}

// Where the builder says a target lies in the intersection of consecutive ECEs, the ECEs'
// own membership test (box and orientation set) agrees.
TEST(BuildAutomatonTest, TargetsInTheIntersectionAreInBothEces) {
  const Banana& b = GetBanana();
  int checked = 0;
  for (const planning::Plan& plan : b.plans.planner.search.plans) {
    const HybridAutomaton a =
        BuildAutomaton(plan, b.plans.eces, b.object_W, b.gravity_W, b.plans.X_WH);
    for (const ControlMode& mode : a.modes) {
      if (!mode.target_in_intersection || !*mode.target_in_intersection) continue;
      const auto it = std::find(plan.ece_ids.begin(), plan.ece_ids.end(), *mode.ece_id);
      ASSERT_NE(it, plan.ece_ids.end());
      if (it + 1 == plan.ece_ids.end()) continue;
      Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
      for (const Waypoint& w : mode.palm.waypoints) {
        if (!w.relative_to_entry) target = w.X_WH;
      }
      EXPECT_TRUE(EceById(b.plans.eces, *it).ContainsPose(target)) << mode.name;
      EXPECT_TRUE(EceById(b.plans.eces, *(it + 1)).ContainsPose(target)) << mode.name;
      ++checked;
    }
  }
  EXPECT_GE(checked, 3);
}

TEST(BuildAutomatonTest, BadInputIsRejected) {
  const Banana& b = GetBanana();
  const planning::Plan& plan = b.plans.planner.search.plans.front();
  planning::Plan unknown = plan;
  unknown.ece_ids.back() = 99999;
  EXPECT_THROW(BuildAutomaton(unknown, b.plans.eces, b.object_W, b.gravity_W, b.plans.X_WH),
               std::invalid_argument);
  EXPECT_THROW(
      BuildAutomaton(planning::Plan{}, b.plans.eces, b.object_W, b.gravity_W, b.plans.X_WH),
      std::invalid_argument);
  EXPECT_THROW(
      BuildAutomaton(plan, b.plans.eces, b.object_W, Vector3d(0.0, 0.0, NAN), b.plans.X_WH),
      std::invalid_argument);
  AutomatonOptions options;
  options.contact_speed_m_per_s = -1.0;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("contact_speed_m_per_s"), std::string::npos) << error;
  EXPECT_THROW(BuildAutomaton(plan, b.plans.eces, b.object_W, b.gravity_W, b.plans.X_WH, options),
               std::invalid_argument);
}

}  // namespace
}  // namespace ecgrasp::control
