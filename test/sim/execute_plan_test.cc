// One plan end to end: the table_edge scene rendered, planned, its surface-grasp plan built
// into a hybrid automaton and executed on the simulated WAM + BH-262.
#include "ecgrasp/sim/execute_plan.h"

#include <algorithm>
#include <iostream>
#include <map>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "ecgrasp/control/build_automaton.h"
#include "ecgrasp/pipeline/plan_from_depth.h"
#include "ecgrasp/sim/run_plans.h"
#include "pipeline/rendered_inputs.h"

namespace ecgrasp::sim {
namespace {

const std::string kUrdf = std::string(ECGRASP_DATA_DIR) + "/urdf/wam7_bh262.urdf";

struct Planned {
  scene::Scene scene;
  pipeline::PlanResult result;
  core::Obb object_W;
};

const Planned& PlannedScene(const std::string& name) {
  static std::map<std::string, Planned> cache;
  const auto it = cache.find(name);
  if (it != cache.end()) return it->second;
  Planned p;
  p.scene = scene::ReadSceneFile(std::string(ECGRASP_DATA_DIR) + "/scenes/" + name + "/scene.json");
  const pipeline::PlanInputs inputs = test::InputsOf(p.scene);
  p.object_W = inputs.object;
  p.result = pipeline::PlanFromDepth(inputs);
  return cache.emplace(name, std::move(p)).first->second;
}

const Planned& TableEdge() { return PlannedScene("table_edge"); }

control::HybridAutomaton SurfaceGraspAutomaton(const std::string& scene = "table_edge") {
  const Planned& p = PlannedScene(scene);
  for (const planning::Plan& plan : p.result.planner.search.plans) {
    if (plan.grasp_kind == ece::EceKind::kSurfaceGrasp) {
      return control::BuildAutomaton(plan, p.result.eces, p.object_W, PhysicsParams().gravity_W,
                                     p.result.X_WH);
    }
  }
  throw std::runtime_error("table_edge has no surface-grasp plan");
}

TEST(ExecutePlanTest, SurfaceGraspPlanLiftsTheObjectSwitchingOnContactsAndPoses) {
  const Planned& p = TableEdge();
  const control::HybridAutomaton automaton = SurfaceGraspAutomaton();
  const auto world = World::Create(p.scene, kUrdf, PhysicsParams());
  const Eigen::Vector3d p_WO_start = world->ObjectPose().translation();
  const ExecutionResult r = ExecutePlan(*world, robot::RobotModel::FromUrdfFile(kUrdf), automaton);
  ASSERT_TRUE(r.success) << r.outcome << " in '" << r.failed_mode << "': " << r.reason;
  EXPECT_EQ(r.outcome, "success");
  // Judged from the world itself: the box's centre rose >= 10 cm, two fingers or more on it.
  const double rise = world->ObjectPose().translation().z() - p_WO_start.z();
  EXPECT_GE(rise, 0.10);
  EXPECT_NEAR(r.object_rise_m, rise, 1e-3);  // measured at the last switch, a step earlier
  const std::array<int, 3> fingers = world->FingerObjectContacts();
  int touching = 0;
  for (const int n : fingers) touching += n > 0 ? 1 : 0;
  EXPECT_GE(touching, 2);
  EXPECT_LT(r.slip_hold_m, 0.01);
  EXPECT_FALSE(r.arm_touched_environment) << r.arm_contact;
  // Every mode was entered once, in order, and left by its forward switch, not a timeout; the
  // contact modes by a wrench change, the close by the fingers stalling.
  ASSERT_EQ(r.modes.size(), automaton.modes.size());
  for (std::size_t m = 0; m < r.modes.size(); ++m) {
    SCOPED_TRACE(r.modes[m].name);
    EXPECT_EQ(r.modes[m].name, automaton.modes[m].name);
    EXPECT_EQ(r.modes[m].ended_by.find("timeout"), std::string::npos) << r.modes[m].ended_by;
    EXPECT_LE(r.modes[m].entry_time_s, r.modes[m].exit_time_s);
    const std::string& name = r.modes[m].name;
    if (name.size() > 9 && name.substr(name.size() - 9) == ": contact") {
      EXPECT_NE(r.modes[m].condition.find("force change"), std::string::npos)
          << r.modes[m].condition;
      EXPECT_GT(r.modes[m].hand_environment_contacts, 0);
    }
    if (automaton.modes[m].kind == control::ModeKind::kSurfaceGrasp &&
        automaton.modes[m].hand.action == control::HandCommand::Action::kClose) {
      EXPECT_GT(r.modes[m].hand_object_contacts, 0);
    }
  }
  EXPECT_GT(r.simulated_s, 5.0);
  EXPECT_NEAR(r.simulated_s, r.modes.back().exit_time_s, 0.01);

  // The report holds the run; its numbers are the result's.
  PlanExecution run;
  run.grasp_kind = "surface_grasp";
  run.result = r;
  const nlohmann::json report = nlohmann::json::parse(FormatExecutionReport("table_edge", {run}));
  EXPECT_EQ(report["format"], "ecgrasp.execution");
  EXPECT_EQ(report["plans"][0]["outcome"], "success");
  EXPECT_EQ(report["plans"][0]["modes"].size(), r.modes.size());
  EXPECT_EQ(report["summary"]["surface_grasp"]["success"], 1);
  EXPECT_EQ(DescribeExecution(run).find("plan 1 [surface_grasp] success: object rose"), 0u);
}

// The first plan of `kind` in scene `name` whose collision-checked automaton (as ecgrasp-sim
// runs it) succeeds in the scene; plan -1 when none does. `tried` lists every run.
struct FirstSuccess {
  int plan = -1;
  control::CheckedAutomaton checked;
  PlanExecution run;
  std::string tried;
};

FirstSuccess FirstSuccessfulPlan(const std::string& name, ece::EceKind kind) {
  const Planned& p = PlannedScene(name);
  const io::PlanFile file = test::PlanFileOf(p.result);
  const robot::RobotModel model = robot::RobotModel::FromUrdfFile(kUrdf);
  const PhysicsParams physics;
  const robot::MotionCollisionChecker checker = SceneCollisionChecker(p.scene, model, kUrdf);
  FirstSuccess first;
  for (std::size_t k = 0; k < file.plans.size(); ++k) {
    if (file.plans[k].grasp_kind != kind) continue;
    first.checked = AutomatonForPlan(p.scene, file, static_cast<int>(k), physics, {}, &checker);
    if (!first.checked.collision_free) continue;
    first.run = SimulatePlan(p.scene, kUrdf, physics, model, file, static_cast<int>(k),
                             first.checked.automaton);
    first.tried += DescribeExecution(first.run) + "\n";
    if (first.run.result.success) {
      first.plan = static_cast<int>(k);
      return first;
    }
  }
  return first;
}

// banana, the paper's Fig. 9: an edge-grasp plan (with the collision check, as ecgrasp-sim runs
// it) pushes the banana over the table's front edge, wraps the protruding part and lifts it;
// every mode is left by its contact or pose switch (the hold by its 2 s clock), none by a
// timeout.
TEST(ExecutePlanTest, BananaEdgeGraspWrapsTheProtrudingPartAndLiftsIt) {
  const FirstSuccess edge = FirstSuccessfulPlan("banana", ece::EceKind::kEdgeGrasp);
  ASSERT_GE(edge.plan, 0) << "no banana edge grasp succeeds:\n" << edge.tried;
  const ExecutionResult& r = edge.run.result;
  EXPECT_GE(r.object_rise_m, 0.10);
  EXPECT_LT(r.slip_hold_m, 0.01);
  ASSERT_EQ(r.modes.size(), edge.checked.automaton.modes.size());
  bool wrapped = false;
  for (const ModeRecord& m : r.modes) {
    EXPECT_EQ(m.ended_by.find("timeout"), std::string::npos) << m.name << ": " << m.ended_by;
    EXPECT_EQ(m.condition.find("clock"),
              m.name.find("hold") != std::string::npos ? 0u : std::string::npos)
        << m.name << ": " << m.condition;
    wrapped |= m.name.find("onto the protrusion") != std::string::npos;
  }
  EXPECT_TRUE(wrapped) << "the plan wrapped the protruding part";
}

// wall_120's wall grasp, forced onto a 170° crease: the same plan (planned on wall_120's depth
// image) run where the wall is a ramp rising 10° from the table at the same line. On the wall it
// lifts the box; on the ramp the box is never stopped (the jump to the close needs the wall to
// push back), and the run fails with the mode and the reason, not as a success or a crash.
TEST(ExecutePlanTest, WallGraspForcedOntoA170DegreeCreaseFailsWithAReason) {
  const FirstSuccess on_wall = FirstSuccessfulPlan("wall_120", ece::EceKind::kWallGrasp);
  ASSERT_GE(on_wall.plan, 0) << "no wall grasp of wall_120 succeeds:\n" << on_wall.tried;
  const Planned& p = PlannedScene("wall_120");

  // The wall (a 6 cm slab, its face through the crease line with the table at 120°) turned
  // about that line until its face is 10° above the table: a 170° crease.
  scene::Scene ramp = p.scene;
  scene::Primitive* slab = nullptr;
  for (scene::Primitive& q : ramp.primitives) {
    if (q.name == "wall") slab = &q;
  }
  ASSERT_NE(slab, nullptr);
  const double table_top = 0.72;
  const Eigen::Vector3d x_wall = slab->X_WP.linear().col(0);  // the slab's thin axis
  const Eigen::Vector3d z_wall = slab->X_WP.linear().col(2);  // along its face, upward
  const Eigen::Vector3d face = slab->X_WP.translation() - 0.5 * slab->extents_m.x() * x_wall;
  const double t = (table_top - face.z()) / z_wall.z();
  const Eigen::Vector3d crease = face + t * z_wall;  // on the table's top
  const double angle = 80.0 * M_PI / 180.0;          // the slab's thin axis 10° off -z
  const Eigen::Matrix3d R = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()).toRotationMatrix();
  slab->X_WP.linear() = R;
  slab->X_WP.translation() =
      crease + 0.5 * slab->extents_m.x() * R.col(0) + 0.5 * slab->extents_m.z() * R.col(2);
  const Eigen::Vector3d n_face = -R.col(0);
  EXPECT_NEAR(std::acos(n_face.dot(Eigen::Vector3d::UnitZ())) * 180.0 / M_PI, 10.0, 1e-9);

  const control::HybridAutomaton& a = on_wall.checked.automaton;
  const PlanExecution run =
      SimulatePlan(ramp, kUrdf, PhysicsParams(), robot::RobotModel::FromUrdfFile(kUrdf),
                   test::PlanFileOf(p.result), on_wall.plan, a);
  std::cout << "on the wall: " << on_wall.tried
            << "on the 170 deg crease: " << DescribeExecution(run) << "\n";
  EXPECT_FALSE(run.result.success) << FormatExecutionReport("ramp", {run});
  EXPECT_EQ(run.result.outcome, "failure");
  EXPECT_FALSE(run.result.reason.empty());
  EXPECT_FALSE(run.result.failed_mode.empty());
  // It fails where the wall should have pushed back or the fingers closed on the stopped box,
  // i.e. in the wall grasp or the push toward the wall, not before.
  bool in_wall_part = false;
  for (const control::ControlMode& mode : a.modes) {
    if (mode.name != run.result.failed_mode) continue;
    in_wall_part = mode.kind == control::ModeKind::kWallGrasp ||
                   mode.kind == control::ModeKind::kSliding ||
                   mode.kind == control::ModeKind::kLift || mode.kind == control::ModeKind::kHold;
  }
  EXPECT_TRUE(in_wall_part) << run.result.failed_mode << ": " << run.result.reason;
  EXPECT_NE(DescribeExecution(run).find("failure in '" + run.result.failed_mode + "': "),
            std::string::npos);
}

// banana: fingers closing across the banana's 4 cm side reach 16 cm out, into the amplifier
// 3.5 cm beside it. The collision check finds that on the measured points (the hit is on the
// amplifier's true box) and picks an orientation whose motions are free, and that plan lifts
// the banana.
TEST(ExecutePlanTest, CollisionCheckAvoidsTheAmplifierInBanana) {
  const Planned& banana = PlannedScene("banana");
  const scene::Scene& s = banana.scene;
  const io::PlanFile file = test::PlanFileOf(banana.result);
  int surface = -1;
  for (std::size_t k = 0; k < file.plans.size() && surface < 0; ++k) {
    if (file.plans[k].grasp_kind == ece::EceKind::kSurfaceGrasp) surface = static_cast<int>(k);
  }
  ASSERT_GE(surface, 0);
  const std::vector<Eigen::Vector3d> points = MeasuredPoints(s);
  EXPECT_GT(points.size(), 50000u);
  const PhysicsParams physics;
  const control::CheckedAutomaton unchecked = AutomatonForPlan(s, file, surface, physics);
  const control::MotionHit hit = control::CheckFreeSpaceMotions(
      unchecked.automaton, control::HandGeometry{}, points, banana.object_W);
  ASSERT_TRUE(hit.hit);
  const scene::Primitive* amplifier = nullptr;
  for (const scene::Primitive& p : s.primitives) {
    if (p.name == "amplifier") amplifier = &p;
  }
  ASSERT_NE(amplifier, nullptr);
  const core::Obb amplifier_box(amplifier->X_WP.translation(), amplifier->X_WP.linear(),
                                0.5 * amplifier->extents_m);
  EXPECT_TRUE(amplifier_box.Contains(hit.p_W, 0.01)) << hit.p_W.transpose();
  // The FCL/OctoMap check (hand and arm) finds the same obstacle, within a leaf's diagonal.
  const robot::RobotModel model = robot::RobotModel::FromUrdfFile(kUrdf);
  const robot::MotionCollisionChecker checker = SceneCollisionChecker(s, model, kUrdf);
  const control::MotionHit fcl_hit = checker.Check(unchecked.automaton);
  ASSERT_TRUE(fcl_hit.hit);
  EXPECT_EQ(fcl_hit.part, hit.part);
  EXPECT_TRUE(amplifier_box.Contains(fcl_hit.p_W, 0.01 + std::sqrt(3.0) * 0.005))
      << fcl_hit.p_W.transpose();

  const control::CheckedAutomaton checked =
      AutomatonForPlan(s, file, surface, physics, {}, &checker);
  ASSERT_TRUE(checked.collision_free);
  EXPECT_GT(checked.orientation, 0);
  const PlanExecution run =
      SimulatePlan(s, kUrdf, physics, model, file, surface, checked.automaton);
  EXPECT_TRUE(run.result.success) << run.result.failed_mode << ": " << run.result.reason << "\n"
                                  << FormatExecutionReport("banana", {run});
}

// table_open (the robot base 0.82 m from the object): its one plan, a surface grasp.
TEST(ExecutePlanTest, TableOpenSurfaceGraspLiftsTheObject) {
  const Planned& p = PlannedScene("table_open");
  const auto world = World::Create(p.scene, kUrdf, PhysicsParams());
  const ExecutionResult r = ExecutePlan(*world, robot::RobotModel::FromUrdfFile(kUrdf),
                                        SurfaceGraspAutomaton("table_open"));
  EXPECT_TRUE(r.success) << r.outcome << " in '" << r.failed_mode << "': " << r.reason;
  EXPECT_GE(r.object_rise_m, 0.10);
}

TEST(ExecutePlanTest, TargetOutOfReachIsUnreachableNamingTheMode) {
  const Planned& p = TableEdge();
  control::HybridAutomaton automaton = SurfaceGraspAutomaton();
  // Everything 2 m further from the robot: no IK for the first mode that goes there.
  const Eigen::Vector3d far(2.0, 0.0, 0.0);
  automaton.X_WH_start.translation() += far;
  for (control::ControlMode& mode : automaton.modes) {
    for (control::Waypoint& w : mode.palm.waypoints) {
      if (!w.relative_to_entry) w.X_WH.translation() += far;
    }
  }
  const auto world = World::Create(p.scene, kUrdf, PhysicsParams());
  const ExecutionResult r = ExecutePlan(*world, robot::RobotModel::FromUrdfFile(kUrdf), automaton);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.outcome, "unreachable");
  EXPECT_FALSE(r.failed_mode.empty());
  EXPECT_NE(r.reason.find("no inverse kinematics"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find(r.failed_mode), std::string::npos) << r.reason;
}

// A free-space move driven down into the object fails on the unexpected contact, and its reason
// says what was touched (read from the world's contacts while the mode ran), not only that the
// F/T changed.
TEST(ExecutePlanTest, AFailedFreeSpaceMoveSaysWhatItRanInto) {
  const Planned& p = TableEdge();
  control::HybridAutomaton automaton = SurfaceGraspAutomaton();
  const auto positioning =
      std::find_if(automaton.modes.begin(), automaton.modes.end(),
                   [](const auto& m) { return m.kind == control::ModeKind::kPositioning; });
  ASSERT_NE(positioning, automaton.modes.end());
  ASSERT_EQ(positioning->palm.waypoints.size(), 1u);
  positioning->palm.waypoints[0].X_WH.translation() = p.object_W.center();
  const robot::RobotModel model = robot::RobotModel::FromUrdfFile(kUrdf);
  {
    const auto world = World::Create(p.scene, kUrdf, PhysicsParams());
    const ExecutionResult r = ExecutePlan(*world, model, automaton);
    EXPECT_EQ(r.outcome, "failure");
    EXPECT_EQ(r.failed_mode, positioning->name);
    EXPECT_NE(r.reason.find("unexpected contact"), std::string::npos) << r.reason;
    EXPECT_NE(r.reason.find("in the mode: "), std::string::npos) << r.reason;
    // The fingers reach below the palm: they meet the table beside the object first.
    EXPECT_TRUE(r.reason.find("the hand touched the object") != std::string::npos ||
                r.reason.find(" touches 'table'") != std::string::npos)
        << r.reason;
  }
}

TEST(ExecutePlanTest, BadInputThrows) {
  const Planned& p = TableEdge();
  const auto world = World::Create(p.scene, kUrdf, PhysicsParams());
  const robot::RobotModel model = robot::RobotModel::FromUrdfFile(kUrdf);
  EXPECT_THROW(ExecutePlan(*world, model, control::HybridAutomaton{}), std::invalid_argument);
  ExecutionOptions options;
  options.min_lift_m = -1.0;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("min_lift_m"), std::string::npos) << error;
  EXPECT_THROW(ExecutePlan(*world, model, SurfaceGraspAutomaton(), options), std::invalid_argument);
  options = ExecutionOptions();
  options.arm_branch = -1;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("arm_branch"), std::string::npos) << error;
  // More branches than the arm has through the plan's poses (27 seeds at most).
  options.arm_branch = 27;
  const ExecutionResult r = ExecutePlan(*world, model, SurfaceGraspAutomaton(), options);
  EXPECT_EQ(r.outcome, "unreachable");
  EXPECT_NE(r.reason.find("arm branch 27 asked for, the arm has "), std::string::npos) << r.reason;
}

}  // namespace
}  // namespace ecgrasp::sim
