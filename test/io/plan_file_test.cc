#include "ecgrasp/io/plan_file.h"

#include <cstdio>
#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "../planning/ece_fixtures.h"

namespace ecgrasp::io {
namespace {

void ExpectSameEce(const ece::Ece& a, const ece::Ece& b) {
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.kind, b.kind);
  EXPECT_EQ(a.obb.center(), b.obb.center());
  EXPECT_LT((a.obb.rotation() - b.obb.rotation()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(a.obb.half_extents(), b.obb.half_extents());
  EXPECT_EQ(a.orientations, b.orientations);
  EXPECT_EQ(a.wrench.force_N, b.wrench.force_N);
  EXPECT_EQ(a.wrench.torque_Nm, b.wrench.torque_Nm);
  EXPECT_EQ(a.modes, b.modes);
}

TEST(PlanFileTest, RoundTripKeepsEverything) {
  std::mt19937_64 rng(12);
  PlanFile file;
  for (int i = 0; i < 40; ++i) file.eces.push_back(test::RandomEce(rng, 3 * i));
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
  X_WH.translation() = Eigen::Vector3d(0.1, -0.2, 0.3);
  X_WH.linear() = test::RandomQuaternion(rng).toRotationMatrix();
  file.hand_pose = X_WH;
  file.pose_world_camera = X_WH.inverse();
  file.gravity_source = "support plane under the object";
  const planning::EceGraph graph(file.eces);
  SetGraph(graph, 0, &file);
  SetPlans(planning::FindPlans(graph, 0), &file);
  file.timings_s["graph"] = 0.00125;
  ASSERT_GT(file.edges.size(), 0u);

  const std::string text = FormatPlanFile(file);
  const PlanFile back = ParsePlanFile(text, "mem.json");
  ASSERT_EQ(back.eces.size(), file.eces.size());
  for (size_t i = 0; i < file.eces.size(); ++i) ExpectSameEce(back.eces[i], file.eces[i]);
  EXPECT_EQ(back.edges, file.edges);
  EXPECT_EQ(back.start_id, 0);
  EXPECT_EQ(back.goal_ids, file.goal_ids);
  ASSERT_EQ(back.plans.size(), file.plans.size());
  for (size_t k = 0; k < file.plans.size(); ++k) {
    EXPECT_EQ(back.plans[k].ece_ids, file.plans[k].ece_ids);
    EXPECT_EQ(back.plans[k].grasp_kind, file.plans[k].grasp_kind);
  }
  ASSERT_TRUE(back.hand_pose.has_value());
  EXPECT_LT((back.hand_pose->matrix() - X_WH.matrix()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(back.timings_s.at("graph"), 0.00125);
  ASSERT_TRUE(back.pose_world_camera.has_value());
  EXPECT_LT((back.pose_world_camera->matrix() - X_WH.inverse().matrix()).cwiseAbs().maxCoeff(),
            1e-15);
  EXPECT_EQ(back.gravity_source, "support plane under the object");
  EXPECT_EQ(back.so3_level, core::So3Grid::kDefaultLevel);

  const std::string path = ::testing::TempDir() + "/plan_file_test.json";
  WritePlanFile(file, path);
  EXPECT_EQ(ReadTextFile(path), text);
  const PlanFile from_disk = ReadPlanFile(path);
  ASSERT_EQ(from_disk.eces.size(), file.eces.size());
  for (size_t i = 0; i < file.eces.size(); ++i) ExpectSameEce(from_disk.eces[i], file.eces[i]);
  std::remove(path.c_str());
}

TEST(PlanFileTest, OrientationSpecsBuildTheirSets) {
  const std::string text = R"({
    "so3_cells": 576,
    "eces": [
      {"id": 1, "kind": "sliding",
       "obb": {"center": [0, 0, 0], "rotation_quat_wxyz": [1, 0, 0, 0], "half_extents_m": [1, 1, 0]},
       "orientations": {"approach_within": {"direction": [0, 0, -2], "tolerance_rad": 0.5}},
       "wrench": {"force_N": [0, 0, 5], "torque_Nm": [0, 0, 0]}, "modes": ["away"]},
      {"id": 2, "kind": "caging",
       "obb": {"center": [0, 0, 0], "rotation_quat_wxyz": [1, 0, 0, 0], "half_extents_m": [1, 1, 1]},
       "orientations": {"about_axis": {"rotation_quat_wxyz": [0, 1, 0, 0], "axis": [0, 0, 1],
                                       "tolerance_rad": 0.5}},
       "wrench": {"force_N": [0, 0, 0], "torque_Nm": [0, 0, 0]}, "modes": ["away", "caged"]},
      {"id": 3, "kind": "edge_grasp",
       "obb": {"center": [0, 0, 0], "rotation_quat_wxyz": [1, 0, 0, 0], "half_extents_m": [1, 1, 1]},
       "orientations": {"rotations": {"quats_wxyz": [[1, 0, 0, 0]], "tolerance_rad": 0.3}},
       "wrench": {"force_N": [0, 0, 0], "torque_Nm": [0, 1, 0]}, "modes": ["caged", "grasped"]},
      {"id": 4, "kind": "positioning",
       "obb": {"center": [0, 0, 0], "rotation_quat_wxyz": [1, 0, 0, 0], "half_extents_m": [1, 1, 1]},
       "orientations": {"all": true},
       "wrench": {"force_N": [0, 0, 0], "torque_Nm": [0, 0, 0]}, "modes": ["away"]},
      {"id": 5, "kind": "positioning",
       "obb": {"center": [0, 0, 0], "rotation_quat_wxyz": [1, 0, 0, 0], "half_extents_m": [1, 1, 1]},
       "orientations": {"cell_count": 576, "ranges": [[0, 3], [10, 10], [2, 4], [3, 3]]},
       "wrench": {"force_N": [0, 0, 0], "torque_Nm": [0, 0, 0]}, "modes": ["away"]}
    ]})";
  const PlanFile file = ParsePlanFile(text, "specs.json");
  ASSERT_EQ(file.eces.size(), 5u);
  EXPECT_EQ(file.so3_level, 1);
  EXPECT_EQ(file.eces[0].orientations, core::OrientationSet::ApproachWithin({0, 0, -1}, 0.5, 1));
  const Eigen::Matrix3d R0 = Eigen::Quaterniond(0, 1, 0, 0).toRotationMatrix();
  EXPECT_EQ(file.eces[1].orientations, core::OrientationSet::AboutAxis(R0, {0, 0, 1}, 0.5, 1));
  EXPECT_EQ(file.eces[2].orientations,
            core::OrientationSet::FromRotations({Eigen::Quaterniond::Identity()}, 0.3, 1));
  EXPECT_EQ(file.eces[3].orientations, core::OrientationSet::All(1));
  // Overlapping ranges are their union.
  EXPECT_EQ(file.eces[4].orientations.Cells(), (std::vector<int>{0, 1, 2, 3, 4, 10}));
  EXPECT_FALSE(file.has_graph);
  EXPECT_FALSE(file.has_plans);
}

// Large orientation sets cost what their size costs: 200 000 overlapping ranges are inserted
// once (they took 32 s one by one); more rotations than the bound are refused, naming the field
// (200 000 rotations at 36 864 cells took 12 s).
TEST(PlanFileTest, LargeOrientationSetsAreBounded) {
  auto ece_with = [](const std::string& orientations) {
    return R"({"so3_cells": 576, "eces": [{"id": 1, "kind": "positioning",
       "obb": {"center": [0, 0, 0], "rotation_quat_wxyz": [1, 0, 0, 0], "half_extents_m": [1, 1, 1]},
       "orientations": )" +
           orientations + R"(, "wrench": {"force_N": [0, 0, 0], "torque_Nm": [0, 0, 0]},
       "modes": ["away"]}]})";
  };
  std::string ranges = "{\"ranges\": [";
  for (int i = 0; i < 200000; ++i) ranges += (i ? ", [" : "[") + std::to_string(i % 100) + ", 575]";
  ranges += "]}";
  const PlanFile file = ParsePlanFile(ece_with(ranges), "ranges.json");
  EXPECT_EQ(file.eces[0].orientations.Count(), 576);
  std::string rotations = "{\"rotations\": {\"tolerance_rad\": 0.1, \"quats_wxyz\": [";
  for (int i = 0; i < 4609; ++i) rotations += std::string(i ? ", " : "") + "[1, 0, 0, 0]";
  rotations += "]}}";
  try {
    ParsePlanFile(ece_with(rotations), "rotations.json");
    ADD_FAILURE() << "4609 rotations accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "rotations.json: eces[0].orientations.rotations.quats_wxyz: at most 4608"),
              std::string::npos)
        << e.what();
  }
}

// Each malformed file names the file and the field.
TEST(PlanFileTest, CollisionChecksRoundTripAndMustCoverEveryPlan) {
  std::mt19937_64 rng(5);
  PlanFile file;
  for (int i = 0; i < 20; ++i) file.eces.push_back(test::RandomEce(rng, i));
  file.has_plans = true;
  for (int k = 0; k < 3; ++k) {
    planning::Plan plan;
    plan.ece_ids = {file.eces[0].id, file.eces[static_cast<std::size_t>(k + 1)].id};
    plan.grasp_kind = ece::EceKind::kSurfaceGrasp;
    file.plans.push_back(plan);
  }
  for (std::size_t k = 0; k < file.plans.size(); ++k) {
    PlanCollisionCheck c;
    c.free = k % 2 == 0;
    c.grasp_orientation = static_cast<int>(k % 3);
    if (!c.free) c.hit = "F3 would touch a measured point at (0.1, 0.2, 0.3) m";
    file.collision_checks.push_back(c);
  }
  const std::string text = FormatPlanFile(file);
  const PlanFile back = ParsePlanFile(text, "mem.json");
  ASSERT_EQ(back.collision_checks.size(), file.plans.size());
  for (std::size_t k = 0; k < file.plans.size(); ++k) {
    EXPECT_EQ(back.collision_checks[k].free, file.collision_checks[k].free);
    EXPECT_EQ(back.collision_checks[k].grasp_orientation,
              file.collision_checks[k].grasp_orientation);
    EXPECT_EQ(back.collision_checks[k].hit, file.collision_checks[k].hit);
  }
  // Unchecked files stay unchecked.
  PlanFile unchecked = file;
  unchecked.collision_checks.clear();
  EXPECT_EQ(FormatPlanFile(unchecked).find("collision_check"), std::string::npos);
  EXPECT_TRUE(ParsePlanFile(FormatPlanFile(unchecked), "mem.json").collision_checks.empty());
  // One plan without a check among checked ones, or a negative orientation, is an error.
  std::string partial = text;
  const std::size_t last = partial.rfind("\"collision_check\"");
  ASSERT_NE(last, std::string::npos);
  partial.replace(last, 17, "\"something_else\"");
  try {
    ParsePlanFile(partial, "bad.json");
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("every plan has one or none does"), std::string::npos)
        << e.what();
  }
  std::string negative = text;
  const std::size_t at = negative.find("\"grasp_orientation\": 0");
  ASSERT_NE(at, std::string::npos);
  negative.replace(at, 22, "\"grasp_orientation\": -1");
  EXPECT_THROW(ParsePlanFile(negative, "bad.json"), std::runtime_error);
}

TEST(PlanFileTest, BadFilesNameTheField) {
  const std::string good_ece =
      R"({"id": 1, "kind": "sliding",
          "obb": {"center": [0, 0, 0], "rotation_quat_wxyz": [1, 0, 0, 0], "half_extents_m": [1, 1, 1]},
          "orientations": {"all": true},
          "wrench": {"force_N": [0, 0, 0], "torque_Nm": [0, 0, 0]}, "modes": ["away"]})";
  auto with = [&](const std::string& from, const std::string& to) {
    std::string ece = good_ece;
    const size_t at = ece.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    ece.replace(at, from.size(), to);
    return R"({"eces": [)" + good_ece + ", " + ece + "]}";
  };
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"{", "bad.json: not valid JSON"},
      {"[]", "bad.json: top level: expected an object"},
      {R"({"format": "other"})", "bad.json: format: expected \"ecgrasp.plans\""},
      {R"({"version": 2, "eces": []})", "bad.json: version"},
      {R"({"frame": "robot", "eces": []})", "bad.json: frame: expected \"world\" or \"camera\""},
      {R"({"so3_cells": 100, "eces": []})", "bad.json: so3_cells: SO(3) grid cell count"},
      {R"({})", "bad.json: eces: missing"},
      {R"({"eces": {}})", "bad.json: eces: expected an array"},
      {with("\"id\": 1", "\"id\": 1.5"), "bad.json: eces[1].id: expected an integer"},
      {with("\"id\": 1", "\"id\": 1"), "bad.json: eces[1].id: duplicate ECE id 1"},
      {with("\"sliding\"", "\"pushing\""), "bad.json: eces[1].kind: unknown ECE kind \"pushing\""},
      {with("\"half_extents_m\": [1, 1, 1]", "\"half_extents_m\": [1, -0.1, 1]"),
       "bad.json: eces[1].obb.half_extents_m[1]: expected a number >= 0"},
      {with("\"center\": [0, 0, 0]", "\"center\": [0, 0]"),
       "bad.json: eces[1].obb.center: expected an array of 3 numbers"},
      {with("\"center\": [0, 0, 0]", "\"center\": [0, \"a\", 0]"),
       "bad.json: eces[1].obb.center[1]: expected a number"},
      {with("[1, 0, 0, 0]", "[2, 0, 0, 0]"),
       "bad.json: eces[1].obb.rotation_quat_wxyz: expected a unit quaternion"},
      {with("\"orientations\": {\"all\": true}", "\"orientations\": {}"),
       "bad.json: eces[1].orientations: expected one of"},
      {with("\"orientations\": {\"all\": true}",
            "\"orientations\": {\"all\": true, \"cells\": [1]}"),
       "bad.json: eces[1].orientations: give only one of"},
      {with("\"orientations\": {\"all\": true}", "\"orientations\": {\"cells\": [4608]}"),
       "bad.json: eces[1].orientations.cells[0]: cell 4608 out of range"},
      {with("\"orientations\": {\"all\": true}",
            "\"orientations\": {\"approach_within\": {\"direction\": [0, 0, 0], "
            "\"tolerance_rad\": 0.1}}"),
       "bad.json: eces[1].orientations.approach_within.direction: expected a non-zero"},
      {with("\"orientations\": {\"all\": true}",
            "\"orientations\": {\"approach_within\": {\"direction\": [0, 0, 1], "
            "\"tolerance_rad\": -1}}"),
       "bad.json: eces[1].orientations.approach_within.tolerance_rad: expected an angle"},
      {with("\"orientations\": {\"all\": true}",
            "\"orientations\": {\"cell_count\": 72, \"all\": true}"),
       "bad.json: eces[1].orientations.cell_count: set is on a 72-cell grid"},
      {with("\"torque_Nm\": [0, 0, 0]", "\"torque\": [0, 0, 0]"),
       "bad.json: eces[1].wrench.torque_Nm: missing"},
      {with("[\"away\"]", "[\"held\"]"), "bad.json: eces[1].modes[0]: unknown contact mode"},
      {with("[\"away\"]", "[]"), "bad.json: eces[1].modes: expected at least one"},
      {R"({"eces": [], "graph": {"edges": [[0, 1]], "start": null, "goals": []}})",
       "bad.json: graph.edges[0][0]: no ECE has id 0"},
      {R"({"eces": [], "plans": [{"ece_ids": [], "grasp_kind": "edge_grasp"}]})",
       "bad.json: plans[0].ece_ids: a plan needs at least one ECE"},
      {R"({"eces": [], "hand_pose": {"translation": [0, 0, 0]}})",
       "bad.json: hand_pose.rotation_quat_wxyz: missing"},
  };
  for (const auto& [text, message] : cases) {
    try {
      ParsePlanFile(text, "bad.json");
      ADD_FAILURE() << "no error for: " << text;
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()).rfind(message, 0), 0u)
          << "got: " << e.what() << "\nexpected to start with: " << message;
    }
  }
}

TEST(PlanFileTest, MissingFilesAndPoses) {
  EXPECT_THROW(ReadPlanFile("/nonexistent/plans.json"), std::runtime_error);
  try {
    ReadPoseFile("/nonexistent/pose.json");
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/pose.json"), std::string::npos);
  }
  const Eigen::Isometry3d X = ParsePose(
      R"({"translation": [1, 2, 3], "rotation_quat_wxyz": [0.7071068, 0.7071068, 0, 0]})", "p");
  EXPECT_NEAR(X.translation().y(), 2.0, 1e-12);
  EXPECT_NEAR((X.linear() * Eigen::Vector3d::UnitY()).z(), 1.0, 1e-6);
  EXPECT_THROW(ParsePose(R"({"translation": [1, 2, 3]})", "p"), std::runtime_error);
}

}  // namespace
}  // namespace ecgrasp::io
