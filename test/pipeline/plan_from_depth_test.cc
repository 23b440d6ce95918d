#include "ecgrasp/pipeline/plan_from_depth.h"

#include <cmath>
#include <cstring>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "ecgrasp/control/motion_check.h"
#include "ecgrasp/ece/extractors.h"
#include "ecgrasp/io/plan_file.h"
#include "ecgrasp/robot/collision_check.h"
#include "ecgrasp/robot/robot_model.h"
#include "ecgrasp/scene/render_outputs.h"
#include "ecgrasp/scene/scene.h"
#include "ecgrasp/scene/scene_generator.h"
#include "ecgrasp/sim/run_plans.h"
#include "ecgrasp/sim/world.h"
#include "pipeline/rendered_inputs.h"
#include "scratch_dir.h"

namespace ecgrasp::pipeline {
namespace {

using ece::EceKind;

const std::string kScenes = std::string(ECGRASP_DATA_DIR) + "/scenes/";

using test::InputsOf;

std::set<EceKind> PlanKinds(const PlanResult& r) {
  std::set<EceKind> kinds;
  for (const planning::Plan& p : r.planner.search.plans) kinds.insert(p.grasp_kind);
  return kinds;
}

int Count(const PlanResult& r, EceKind kind) {
  int n = 0;
  for (const ece::Ece& e : r.eces) n += e.kind == kind;
  return n;
}

// Every plan starts at the start ECE, follows graph edges and ends in a grasp, and the start
// contains the hand pose.
void ExpectWellFormed(const PlanResult& r) {
  const planning::EceGraph& g = r.planner.graph;
  ASSERT_TRUE(r.planner.start_vertex.has_value());
  EXPECT_TRUE(g.ece(*r.planner.start_vertex).ContainsPose(r.X_WH));
  for (const planning::Plan& p : r.planner.search.plans) {
    EXPECT_EQ(*g.VertexOfId(p.ece_ids.front()), *r.planner.start_vertex);
    for (size_t k = 0; k + 1 < p.ece_ids.size(); ++k) {
      EXPECT_TRUE(g.HasEdge(*g.VertexOfId(p.ece_ids[k]), *g.VertexOfId(p.ece_ids[k + 1])));
    }
    EXPECT_TRUE(g.ece(*g.VertexOfId(p.ece_ids.back())).is_goal());
  }
}

// The depth image of a rendered frame in memory (DepthImage::FromUnits, as ecgrasp-eval and the
// library's callers make it) is the one ecgrasp-plan reads from the depth.png ecgrasp-render
// writes, to the bit: a float rounding apart changed 7 of 90 simulated outcomes.
TEST(PlanFromDepthTest, InMemoryDepthIsTheDepthPngsToTheBit) {
  const scene::Scene s =
      scene::ReadSceneFile(std::string(ECGRASP_DATA_DIR) + "/scenes/banana/scene.json");
  const std::string dir = test::ScratchDir() + "/depth_bits";
  scene::RenderToDirectory(s, dir);
  const PlanInputs from_files = LoadPlanInputs(dir + "/depth.png", dir + "/camera.json",
                                               dir + "/object.json", std::nullopt, std::nullopt);
  const scene::RenderedFrame frame = scene::Render(s);
  const perception::DepthImage in_memory =
      perception::DepthImage::FromUnits(frame.intrinsics, frame.depth);
  ASSERT_EQ(in_memory.depth_m.size(), from_files.depth.depth_m.size());
  int valid = 0;
  for (std::size_t i = 0; i < in_memory.depth_m.size(); ++i) {
    const float a = in_memory.depth_m[i];
    const float b = from_files.depth.depth_m[i];
    ASSERT_EQ(std::isnan(a), std::isnan(b)) << i;
    if (std::isnan(a)) continue;
    ASSERT_EQ(std::memcmp(&a, &b, sizeof(float)), 0) << i << ": " << a << " vs " << b;
    ++valid;
  }
  EXPECT_GT(valid, 60000);
}

// banana (the paper's Fig. 7): plans end in all three grasp kinds, from a start in free space;
// an edge-grasp plan's obb straddles the table's true front edge (from the scene file) and a
// wall-grasp plan's lies along the amplifier's side.
TEST(PlanFromDepthTest, BananaGivesSurfaceEdgeAndWallGrasps) {
  const scene::Scene s = scene::ReadSceneFile(kScenes + "banana/scene.json");
  const PlanResult r = PlanFromDepth(InputsOf(s));
  ExpectWellFormed(r);
  EXPECT_EQ(r.planner.graph.ece(*r.planner.start_vertex).kind, EceKind::kPositioning);
  EXPECT_EQ(PlanKinds(r),
            (std::set<EceKind>{EceKind::kSurfaceGrasp, EceKind::kEdgeGrasp, EceKind::kWallGrasp}));
  double front_x = 0, top_z = 0;
  core::Obb amplifier;
  for (const scene::Primitive& p : s.primitives) {
    if (p.name == "table") {
      front_x = p.X_WP.translation().x() - 0.5 * p.extents_m.x();
      top_z = p.X_WP.translation().z() + 0.5 * p.extents_m.z();
    }
    if (p.name == "amplifier") {
      amplifier = core::Obb(p.X_WP.translation(), p.X_WP.linear(), 0.5 * p.extents_m);
    }
  }
  const auto& g = r.planner.graph;
  bool on_front_edge = false, at_amplifier = false;
  for (const planning::Plan& plan : r.planner.search.plans) {
    const core::Obb& obb = g.ece(*g.VertexOfId(plan.ece_ids.back())).obb;
    if (plan.grasp_kind == EceKind::kEdgeGrasp) {
      on_front_edge =
          on_front_edge || obb.Contains(Eigen::Vector3d(front_x, obb.center().y(), top_z), 0.02);
    }
    if (plan.grasp_kind == EceKind::kWallGrasp) {
      at_amplifier = at_amplifier || obb.Overlaps(amplifier);
    }
  }
  EXPECT_TRUE(on_front_edge);
  EXPECT_TRUE(at_amplifier);
}

TEST(PlanFromDepthTest, TableOpenGivesASurfaceGraspAndNoWallOrEdgeGrasp) {
  const PlanResult r =
      PlanFromDepth(InputsOf(scene::ReadSceneFile(kScenes + "table_open/scene.json")));
  ExpectWellFormed(r);
  EXPECT_EQ(PlanKinds(r), std::set<EceKind>{EceKind::kSurfaceGrasp});
  EXPECT_EQ(Count(r, EceKind::kWallGrasp), 0);
  EXPECT_EQ(Count(r, EceKind::kEdgeGrasp), 0);
  // The paper's chain: free space → palm on the table → cage the object → grasp.
  ASSERT_FALSE(r.planner.search.plans.empty());
  const planning::Plan& plan = r.planner.search.plans.front();
  const auto& g = r.planner.graph;
  std::vector<EceKind> kinds;
  for (int id : plan.ece_ids) kinds.push_back(g.ece(*g.VertexOfId(id)).kind);
  EXPECT_EQ(kinds, (std::vector<EceKind>{EceKind::kPositioning, EceKind::kSliding, EceKind::kCaging,
                                         EceKind::kSurfaceGrasp}));
}

// An object taller than the slab of the open hand sliding on the table (a 15 cm carton on
// table_open): every plan comes down from free space onto the carton's top (a sliding ECE
// holding the point 1 cm above the top's centre, palm alone) and then goes through the caging
// ECE, whose palm positions lie above the carton's top but for the 1 cm by which caging reaches
// into the box to meet the surface grasp (from the scene file: table top 0.72 m, carton top
// 0.87 m).
TEST(PlanFromDepthTest, ATallObjectIsCagedFromAboveAndGraspedOnTheTable) {
  scene::Scene s = scene::ReadSceneFile(kScenes + "table_open/scene.json");
  s.object.extents_m = Eigen::Vector3d(0.07, 0.09, 0.15);
  s.object.X_WO.translation().z() = 0.72 + 0.075;
  const Eigen::Vector3d above_top = s.object.X_WO.translation() + Eigen::Vector3d(0, 0, 0.085);
  const PlanResult r = PlanFromDepth(InputsOf(s));
  ExpectWellFormed(r);
  EXPECT_EQ(PlanKinds(r), std::set<EceKind>{EceKind::kSurfaceGrasp});
  const auto& g = r.planner.graph;
  for (const planning::Plan& plan : r.planner.search.plans) {
    bool on_top = false, caged = false;
    for (int id : plan.ece_ids) {
      const ece::Ece& e = g.ece(*g.VertexOfId(id));
      if (e.kind == EceKind::kSliding && e.obb.Contains(above_top) &&
          e.modes == core::ContactModes({core::ContactMode::kAway})) {
        on_top = true;
        EXPECT_FALSE(caged) << "the palm touches the top before caging";
      }
      if (e.kind != EceKind::kCaging) continue;
      caged = true;
      for (const Eigen::Vector3d& corner : e.obb.Corners()) {
        EXPECT_GT(corner.z(), 0.87 - 0.011) << "palm below the carton's top";
      }
    }
    EXPECT_TRUE(on_top);
    EXPECT_TRUE(caged);
  }
  EXPECT_FALSE(r.planner.search.plans.empty());
}

// A board 15 cm over the object, seen from a camera low in front (a shelf's compartment): the
// default hand pose starts under the board, in the free space that reaches the object, not
// on the board's far side 30 cm up (free too, but cut off from the object by the board).
TEST(PlanFromDepthTest, TheDefaultHandPoseStartsUnderABoardOverTheObject) {
  scene::Scene s = scene::ReadSceneFile(kScenes + "table_open/scene.json");
  const Eigen::Vector3d object = s.object.X_WO.translation();
  const double top = object.z() + 0.5 * s.object.extents_m.z();
  auto add_box = [&s](const char* name, const char* label, const Eigen::Vector3d& extents_m,
                      const Eigen::Vector3d& center) {
    scene::Primitive box;
    box.name = name;
    box.label = label;
    box.extents_m = extents_m;
    box.X_WP.translation() = center;
    s.primitives.push_back(box);
  };
  add_box("board", "shelf", Eigen::Vector3d(0.6, 0.6, 0.02),
          Eigen::Vector3d(object.x() + 0.1, object.y(), top + 0.16));
  const double board_bottom = top + 0.15;
  // A wall behind, for the camera's rays under the board and over it to end on.
  add_box("back_wall", "wall", Eigen::Vector3d(0.05, 2.0, 1.0),
          Eigen::Vector3d(object.x() + 0.5, object.y(), top + 0.5));
  // The camera 1 m in front of the object, 10 cm above its top, looking at it: it sees under
  // the board and over it.
  const Eigen::Vector3d eye(object.x() - 1.0, object.y(), top + 0.10);
  const Eigen::Vector3d z = (object - eye).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  s.camera.X_WC.translation() = eye;
  s.camera.X_WC.linear() << x, z.cross(x), z;
  const PlanResult r = PlanFromDepth(InputsOf(s));
  ExpectWellFormed(r);
  const Eigen::Vector3d hand = r.X_WH.translation();
  EXPECT_GT(hand.z(), top + 0.05) << hand.transpose();
  EXPECT_LT(hand.z(), board_bottom) << hand.transpose();
  EXPECT_FALSE(r.planner.search.plans.empty());
}

// table_wall: a wall-grasp plan; its obb lies along the true concave edge (x = the wall's
// front face, z = the table top, from the scene file).
TEST(PlanFromDepthTest, TableWallGivesAWallGraspAlongTheTrueEdge) {
  const scene::Scene s = scene::ReadSceneFile(kScenes + "table_wall/scene.json");
  const PlanResult r = PlanFromDepth(InputsOf(s));
  ExpectWellFormed(r);
  EXPECT_TRUE(PlanKinds(r).count(EceKind::kWallGrasp));
  double wall_x = 0, top_z = 0;
  for (const scene::Primitive& p : s.primitives) {
    if (p.name == "wall") wall_x = p.X_WP.translation().x() - 0.5 * p.extents_m.x();
    if (p.name == "table") top_z = p.X_WP.translation().z() + 0.5 * p.extents_m.z();
  }
  const auto& g = r.planner.graph;
  bool along = false;
  for (const planning::Plan& plan : r.planner.search.plans) {
    if (plan.grasp_kind != EceKind::kWallGrasp) continue;
    const core::Obb& obb = g.ece(*g.VertexOfId(plan.ece_ids.back())).obb;
    // The obb's long axis is parallel to the edge (within 5°) and a point of the true edge
    // at the obb's centre height lies within 2 cm of the obb's wall side.
    const Eigen::Vector3d axis = obb.rotation().col(0);
    const bool parallel = std::abs(axis.y()) > std::cos(5.0 * M_PI / 180.0);
    const Eigen::Vector3d edge_point(wall_x, obb.center().y(), top_z);
    const Eigen::Vector3d local = obb.rotation().transpose() * (edge_point - obb.center());
    const bool near = std::abs(std::abs(local.y()) - obb.half_extents().y()) < 0.02 + 0.02;
    along = along || (parallel && near);
  }
  EXPECT_TRUE(along);
}

// The extents along y of the wall-grasp ECEs on the edge between the table and a wall whose
// face is at x = wall_x (W's y runs along it) and the table top at z = top_z: boxes along y
// (within 5°) whose wall side and bottom are within 3 cm of them.
std::vector<std::pair<double, double>> WallGraspSpansAlongY(const PlanResult& r, double wall_x,
                                                            double top_z) {
  std::vector<std::pair<double, double>> spans;
  for (const ece::Ece& e : r.eces) {
    if (e.kind != EceKind::kWallGrasp) continue;
    const Eigen::Vector3d axis = e.obb.rotation().col(0);
    if (std::abs(axis.y()) < std::cos(5.0 * M_PI / 180.0)) continue;
    const double wall_side =
        e.obb.center().x() + std::abs(e.obb.rotation().col(1).x()) * e.obb.half_extents().y();
    const double bottom = e.obb.center().z() - e.obb.HalfExtentAlong(Eigen::Vector3d::UnitZ());
    if (std::abs(wall_side - wall_x) > 0.03 || std::abs(bottom - top_z) > 0.03) continue;
    const double half = e.obb.half_extents().x() * std::abs(axis.y());
    spans.emplace_back(e.obb.center().y() - half, e.obb.center().y() + half);
  }
  return spans;
}

// The object hides the table-wall edge behind it from the camera; perception finds the edge on
// either side of it. The two runs are one edge, so one wall-grasp ECE spans the object (where
// the hand pushes it). A clutter box standing against the wall interrupts the edge in the
// scene itself: the runs on either side of it stay apart (ground truth from the scene file).
TEST(PlanFromDepthTest, AnEdgeHiddenByTheObjectIsOneWallGraspAcrossItOneCutByClutterIsNot) {
  scene::Scene s = scene::ReadSceneFile(kScenes + "table_wall/scene.json");
  const double object_lo = s.object.X_WO.translation().y() - 0.5 * s.object.extents_m.y();
  const double object_hi = s.object.X_WO.translation().y() + 0.5 * s.object.extents_m.y();
  double wall_x = 0, top_z = 0;
  for (const scene::Primitive& p : s.primitives) {
    if (p.name == "wall") wall_x = p.X_WP.translation().x() - 0.5 * p.extents_m.x();
    if (p.name == "table") top_z = p.X_WP.translation().z() + 0.5 * p.extents_m.z();
  }
  auto spans_object = [&](const PlanResult& r) {
    int n = 0;
    for (const auto& [lo, hi] : WallGraspSpansAlongY(r, wall_x, top_z)) {
      n += lo <= object_lo && hi >= object_hi;
    }
    return n;
  };
  EXPECT_EQ(spans_object(PlanFromDepth(InputsOf(s))), 1);

  scene::Primitive clutter;
  clutter.name = "clutter_at_wall";
  clutter.label = "clutter";
  clutter.extents_m = Eigen::Vector3d(0.1, 0.1, 0.15);
  clutter.X_WP.translation() = Eigen::Vector3d(wall_x - 0.05, 0.35, top_z + 0.075);
  s.primitives.push_back(clutter);
  const PlanResult r = PlanFromDepth(InputsOf(s));
  EXPECT_EQ(spans_object(r), 1);
  const double clutter_lo = 0.30, clutter_hi = 0.40;
  const std::vector<std::pair<double, double>> spans = WallGraspSpansAlongY(r, wall_x, top_z);
  EXPECT_GE(spans.size(), 2u);  // the table-wall edge on either side of the clutter box
  for (const auto& [lo, hi] : spans) {
    EXPECT_FALSE(lo < clutter_lo && hi > clutter_hi)
        << "a wall grasp across the clutter box, y " << lo << " .. " << hi;
  }
}

TEST(PlanFromDepthTest, Wall120GivesAWallGrasp) {
  const PlanResult r =
      PlanFromDepth(InputsOf(scene::ReadSceneFile(kScenes + "wall_120/scene.json")));
  ExpectWellFormed(r);
  EXPECT_TRUE(PlanKinds(r).count(EceKind::kWallGrasp));
}

// The wall of wall_120 laid back to a 170° crease: no wall grasp.
TEST(PlanFromDepthTest, A170DegreeCreaseGivesNoWallGrasp) {
  scene::Scene s = scene::ReadSceneFile(kScenes + "table_wall/scene.json");
  double top_z = 0, back_x = 0;
  for (const scene::Primitive& p : s.primitives) {
    if (p.name == "table") {
      top_z = p.X_WP.translation().z() + 0.5 * p.extents_m.z();
      back_x = p.X_WP.translation().x() + 0.5 * p.extents_m.x();
    }
  }
  for (scene::Primitive& p : s.primitives) {
    if (p.name != "wall") continue;
    // A slab rising 10° from the table's back edge: face normal (−sin 10°, 0, cos 10°).
    const double tilt = 10.0 * M_PI / 180.0;
    p.extents_m = Eigen::Vector3d(0.8, 1.6, 0.04);
    p.X_WP.linear() = Eigen::AngleAxisd(-tilt, Eigen::Vector3d::UnitY()).toRotationMatrix();
    const Eigen::Vector3d n(-std::sin(tilt), 0, std::cos(tilt));
    const Eigen::Vector3d face_center(back_x + 0.4 * std::cos(tilt), 0,
                                      top_z + 0.4 * std::sin(tilt));
    p.X_WP.translation() = face_center - 0.02 * n;
  }
  const PlanResult r = PlanFromDepth(InputsOf(s));
  EXPECT_EQ(Count(r, EceKind::kWallGrasp), 0);
  EXPECT_FALSE(PlanKinds(r).count(EceKind::kWallGrasp));
}

TEST(PlanFromDepthTest, TableEdgeGivesAnEdgeGraspOnTheConvexEdge) {
  const scene::Scene s = scene::ReadSceneFile(kScenes + "table_edge/scene.json");
  const PlanResult r = PlanFromDepth(InputsOf(s));
  ExpectWellFormed(r);
  EXPECT_TRUE(PlanKinds(r).count(EceKind::kEdgeGrasp));
  double front_x = 0, top_z = 0;
  for (const scene::Primitive& p : s.primitives) {
    if (p.name == "table") {
      front_x = p.X_WP.translation().x() - 0.5 * p.extents_m.x();
      top_z = p.X_WP.translation().z() + 0.5 * p.extents_m.z();
    }
  }
  const auto& g = r.planner.graph;
  bool on_edge = false;
  for (const planning::Plan& plan : r.planner.search.plans) {
    if (plan.grasp_kind != EceKind::kEdgeGrasp) continue;
    const core::Obb& obb = g.ece(*g.VertexOfId(plan.ece_ids.back())).obb;
    // The true edge passes through the obb (it straddles the edge).
    on_edge = on_edge || obb.Contains(Eigen::Vector3d(front_x, obb.center().y(), top_z), 0.02);
  }
  EXPECT_TRUE(on_edge);
}

// Where the robot is known, the default start pose is one the robot stands at. On a desk of
// seed 2 (its 10th generated scene) the first default pose puts finger F3 against the measured
// surface of what stands beside the object, in every pre-grasp orientation; with the robot's
// placement the pipeline starts elsewhere. Judged by the simulator's check (its own octree of
// the rendered frame's points, not the planner's) and by Bullet on the scene's true geometry:
// the arm at the start of the branch the check found free touches nothing.
TEST(PlanFromDepthTest, WithTheRobotKnownTheStartPoseIsOneTheRobotStandsAt) {
  const scene::Scene s = scene::GenerateClutterSceneAt(9, 2);
  ASSERT_EQ(s.name, "desk_009");
  PlanInputs inputs = test::InputsOf(s);
  const PlanResult without = PlanFromDepth(inputs);
  const std::string urdf = robot::DefaultUrdfPath();
  inputs.robot = RobotPlacement{urdf, s.X_WRobotBase};
  const PlanResult with = PlanFromDepth(inputs);
  ASSERT_FALSE(without.planner.search.plans.empty());
  ASSERT_FALSE(with.planner.search.plans.empty());
  EXPECT_FALSE(with.X_WH.translation().isApprox(without.X_WH.translation(), 1e-6));
  EXPECT_GT(with.timings_s.count("start_pose_check"), 0u);
  EXPECT_EQ(without.timings_s.count("start_pose_check"), 0u);

  const robot::RobotModel model = robot::RobotModel::FromUrdfFile(urdf);
  const robot::MotionCollisionChecker checker = sim::SceneCollisionChecker(s, model, urdf);
  const Eigen::Vector3d gravity_W(0.0, 0.0, -9.81);
  auto checked = [&](const PlanResult& r, const planning::Plan& plan) {
    return control::BuildCollisionFreeAutomaton(plan, r.eces, r.environment.object_W, gravity_W,
                                                r.X_WH, checker.AsCheck(), {});
  };
  for (const planning::Plan& plan : without.planner.search.plans) {
    const control::CheckedAutomaton c = checked(without, plan);
    EXPECT_FALSE(c.collision_free);
    EXPECT_EQ(c.first_hit.mode, "0 approach");
  }
  std::optional<control::CheckedAutomaton> free;
  for (const planning::Plan& plan : with.planner.search.plans) {
    control::CheckedAutomaton c = checked(with, plan);
    if (c.collision_free && !free) free = std::move(c);
  }
  ASSERT_TRUE(free.has_value());
  const std::vector<robot::ArmBranch> branches =
      robot::ArmBranchesOf(model, s.X_WRobotBase, free->automaton, robot::IkOptions{});
  ASSERT_LT(static_cast<std::size_t>(free->arm_branch), branches.size());
  const robot::ArmBranch& branch = branches[static_cast<std::size_t>(free->arm_branch)];
  EXPECT_TRUE(branch.reached_all());
  const std::unique_ptr<sim::World> world = sim::World::Create(s, urdf);
  world->ResetArm(branch.q_start);
  world->ResetHand(Eigen::VectorXd::Zero(world->HandPositions().size()));
  world->SetArmTorques(world->ArmGravityTorques());
  world->Step();
  EXPECT_EQ(world->RobotEnvironmentContacts(), 0) << world->RobotEnvironmentContactPair();

  // ecgrasp-render writes where the robot stands, as ecgrasp-plan reads it.
  const std::string dir = test::ScratchDir() + "/desk_009";
  scene::RenderToDirectory(s, dir);
  EXPECT_TRUE(io::ReadPoseFile(dir + "/robot_base.json").isApprox(s.X_WRobotBase, 1e-12));
}

// A shelf compartment too low for the hand from above: in seed 1's shelf_013 (its 14th
// generated scene) the board over the object leaves 17 cm, and palm down the elbow meets the
// board from every start (the scene's only plan before side grasps). With side grasps the
// planner starts the hand facing the object's front, and the plan it finds free runs in Bullet
// on the scene's true geometry: the object lifted 10 cm, held, no arm link touching the shelf.
TEST(PlanFromDepthTest, AnObjectUnderAShelfBoardIsGraspedFromTheSide) {
  const scene::Scene s = scene::GenerateClutterSceneAt(13, 1);
  ASSERT_EQ(s.name, "shelf_013");
  PlanInputs inputs = test::InputsOf(s);
  const std::string urdf = robot::DefaultUrdfPath();
  inputs.robot = RobotPlacement{urdf, s.X_WRobotBase};
  const PlanResult result = PlanFromDepth(inputs);
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  // The start: hand horizontal (approach within 1° of level), facing the object.
  EXPECT_LT(std::abs(result.X_WH.linear().col(2).dot(up)), 0.02);
  const std::vector<ece::SideFace> faces =
      ece::SideGraspFaces(result.environment, ece::EceParams{});
  ASSERT_FALSE(faces.empty());
  bool facing = false;
  for (const ece::SideFace& face : faces) {
    facing = facing || result.X_WH.linear().col(2).dot(-face.normal_W) > 0.99;
  }
  EXPECT_TRUE(facing);
  const io::PlanFile file = io::ReadBack(ToPlanFile(result, ece::EceParams{}.so3_level));
  const robot::RobotModel model = robot::RobotModel::FromUrdfFile(urdf);
  const robot::MotionCollisionChecker checker = sim::SceneCollisionChecker(s, model, urdf);
  const sim::PhysicsParams physics;
  bool side_success = false;
  for (std::size_t k = 0; k < file.plans.size(); ++k) {
    control::CheckedAutomaton automaton;
    const sim::PlanExecution run = sim::RunPlanOfFile(
        s, urdf, physics, model, file, static_cast<int>(k), {}, &checker, {}, &automaton);
    // A side grasp: the hand about horizontal at its caging pre-grasp, its palm facing a face.
    bool side = false;
    for (const control::ControlMode& mode : automaton.automaton.modes) {
      if (mode.kind != control::ModeKind::kCaging || mode.palm.waypoints.empty()) continue;
      const Eigen::Matrix3d& R = mode.palm.waypoints.back().X_WH.linear();
      for (const ece::SideFace& face : faces) {
        side = side || R.col(2).dot(-face.normal_W) > std::cos(0.25);  // pitched 0.2 rad
      }
    }
    EXPECT_TRUE(!side || run.grasp_kind == "surface_grasp");
    if (side && run.result.success) side_success = true;
  }
  EXPECT_TRUE(side_success);
}

// CheckPlanCollisions checks the arm where the robot is known: in seed 2's kitchen_002, from
// the start chosen without the robot, every plan's hand motions are free, but the elbow meets
// the measured upper cabinet in the approach.
TEST(PlanFromDepthTest, CheckPlanCollisionsChecksTheArmWhereTheRobotIsKnown) {
  const scene::Scene s = scene::GenerateClutterSceneAt(2, 2);
  ASSERT_EQ(s.name, "kitchen_002");
  PlanInputs inputs = test::InputsOf(s);
  PlanResult result = PlanFromDepth(inputs);
  ASSERT_FALSE(result.planner.search.plans.empty());
  for (const io::PlanCollisionCheck& c : CheckPlanCollisions(result)) {
    EXPECT_TRUE(c.free) << c.hit;
  }
  result.robot = RobotPlacement{robot::DefaultUrdfPath(), s.X_WRobotBase};
  for (const io::PlanCollisionCheck& c : CheckPlanCollisions(result)) {
    EXPECT_FALSE(c.free);
    EXPECT_EQ(c.hit.rfind("wam_link", 0), 0u) << c.hit;
    EXPECT_NE(c.hit.find("in mode '0 approach'"), std::string::npos) << c.hit;
  }
  // The robot's base is in the world frame: without the camera's pose it has no place.
  inputs.robot = result.robot;
  inputs.X_WC.reset();
  EXPECT_THROW(PlanFromDepth(inputs), std::invalid_argument);
}

TEST(PlanFromDepthTest, WithoutCameraPoseGravityComesFromTheSupport) {
  const scene::Scene s = scene::ReadSceneFile(kScenes + "table_wall/scene.json");
  PlanInputs inputs = InputsOf(s);
  // The object in the camera frame, no camera pose.
  const Eigen::Isometry3d X_CW = s.camera.X_WC.inverse();
  inputs.object = core::Obb(X_CW * s.object.X_WO.translation(),
                            X_CW.linear() * s.object.X_WO.linear(), 0.5 * s.object.extents_m);
  inputs.object_in_camera_frame = true;
  inputs.X_WC.reset();
  const PlanResult r = PlanFromDepth(inputs);
  EXPECT_EQ(r.environment.gravity_source, "support plane under the object");
  // The estimated up is the true up, seen from the camera, within 2°.
  const Eigen::Vector3d up_C_estimated =
      r.environment.X_WC.linear().transpose() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d up_C_true = X_CW.linear() * Eigen::Vector3d::UnitZ();
  EXPECT_GT(up_C_estimated.dot(up_C_true), std::cos(2.0 * M_PI / 180.0));
  EXPECT_TRUE(PlanKinds(r).count(EceKind::kWallGrasp));
}

// Every field --print-params prints is read back from a params file: each number changed (an
// integer by one, a real number by half of itself, a boolean flipped) prints changed again.
TEST(PlanFromDepthTest, EveryPrintedParameterIsReadBack) {
  nlohmann::ordered_json changed = nlohmann::ordered_json::parse(FormatPipelineParams({}));
  int fields = 0;
  for (auto& [section, values] : changed.items()) {
    for (auto& [key, value] : values.items()) {
      if (value.is_number_integer()) {
        value = value.get<int>() + 1;
      } else if (value.is_number()) {
        value = value.get<double>() * 1.5;
      } else if (value.is_boolean()) {
        value = !value.get<bool>();
      } else {
        continue;  // the backend name
      }
      if (section == "eces" && key == "so3_level") continue;  // level 4 is out of range
      ++fields;
      // One at a time: some combinations are out of range together.
      nlohmann::ordered_json one = nlohmann::ordered_json::parse(FormatPipelineParams({}));
      one[section][key] = value;
      if (value.is_number_float()) {
        // A bounded value 1.5 times the default may be out of its range (an angle near pi):
        // then 0.9 times it.
        try {
          ParsePipelineParams(one.dump(2), "p.json");
        } catch (const std::runtime_error&) {
          one[section][key] = value.get<double>() / 1.5 * 0.9;
        }
      }
      const std::string text = one.dump(2) + "\n";
      EXPECT_EQ(FormatPipelineParams(ParsePipelineParams(text, "p.json")), text)
          << section << "." << key;
    }
  }
  EXPECT_GT(fields, 40);
}

TEST(PlanFromDepthTest, ParamsRoundTripAndRejectUnknownFields) {
  PipelineParams p;
  p.perception.smoothness_deg = 7.5;
  p.eces.contact_force_N = 3.0;
  p.search.max_plans = 7;
  const PipelineParams back = ParsePipelineParams(FormatPipelineParams(p), "p.json");
  EXPECT_EQ(back.perception.smoothness_deg, 7.5);
  EXPECT_EQ(back.eces.contact_force_N, 3.0);
  EXPECT_EQ(back.search.max_plans, 7);
  EXPECT_EQ(FormatPipelineParams(back), FormatPipelineParams(p));
  try {
    ParsePipelineParams(R"({"eces": {"contact_force": 3}})", "p.json");
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "p.json: eces.contact_force: unknown parameter");
  }
  const std::pair<const char*, const char*> wrong_types[] = {
      {R"({"eces": {"contact_force_N": null}})",
       "p.json: eces.contact_force_N: expected a number, got null"},
      {R"({"perception": {"crease_max_jumps_per_vote": "x"}})",
       "p.json: perception.crease_max_jumps_per_vote: expected a number, got string \"x\""},
      {R"({"perception": {"crease_max_jumps_per_vote": -1}})",
       "p.json: perception.crease_max_jumps_per_vote: must be >= 0"}};
  for (const auto& [text, message] : wrong_types) {
    try {
      ParsePipelineParams(text, "p.json");
      ADD_FAILURE() << text;
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()), message);
    }
  }
  EXPECT_THROW(ParsePipelineParams(R"({"eces": {"so3_level": 9}})", "p.json"), std::runtime_error);
  EXPECT_THROW(ParsePipelineParams(R"({"perception": {"backend": "gpu"}})", "p.json"),
               std::runtime_error);
  EXPECT_THROW(ParsePipelineParams(R"({"planner": {}})", "p.json"), std::runtime_error);
  try {
    ParsePipelineParams(R"({"perception": {"crease_plane_distance_m": 0.02}})", "p.json");
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("crease_depth_tolerance_at_1m_m"), std::string::npos);
  }
  try {
    ParsePipelineParams(R"({"perception": {"fine_normal_smoothing_px_vga": 30}})", "p.json");
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("fine_normal_smoothing_px_vga"), std::string::npos)
        << e.what();
  }
  try {
    ParsePipelineParams(R"({"eces": {"default_hand_height_m": 0.01}})", "p.json");
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("default_hand_height_m"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ecgrasp::pipeline
