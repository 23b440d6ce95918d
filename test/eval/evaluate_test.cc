#include "ecgrasp/eval/evaluate.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "ecgrasp/scene/scene_generator.h"
#include "scene/table_edge_clutter.h"

namespace ecgrasp::eval {
namespace {

const std::string kScenes = std::string(ECGRASP_DATA_DIR) + "/scenes/";

// table_edge with a 12 cm box and a 3 cm keyboard beside the object. Without the object-reach
// rule (support_max_step_m = 1 m, the planner before it) plans end at edge grasps along the
// box's top, which the judge calls not real; with it every final grasp is real, and the
// table's rim and the wall grasp against the box's side remain.
TEST(EvaluateTest, TheReachRuleRemovesExactlyTheGraspsJudgedNotReal) {
  scene::Scene s = test::TableEdgeWithClutter(/*keyboard=*/true);
  s.name = "table_edge_box";
  pipeline::PipelineParams no_rule;
  no_rule.eces.support_max_step_m = 1.0;
  const SceneResult before = EvaluateScene(s, no_rule);
  const SceneResult after = EvaluateScene(s);
  EXPECT_EQ(before.kind, "table");
  int on_box = 0;
  for (const PlanVerdict& v : before.plans) {
    if (!v.real) {
      EXPECT_EQ(v.grasp_kind, ece::EceKind::kEdgeGrasp) << v.reason;
      EXPECT_NE(v.reason.find("box / box, whose faces the object cannot be pushed onto"),
                std::string::npos)
          << v.reason;
      ++on_box;
    }
  }
  EXPECT_GT(on_box, 0);
  ASSERT_FALSE(after.plans.empty());
  bool rim = false, wall = false;
  for (const PlanVerdict& v : after.plans) {
    EXPECT_TRUE(v.real) << v.plan << ": " << v.reason;
    rim |= v.reason == "on the convex edge of table / table";
    wall |= v.reason == "on the concave edge of table / box";
  }
  EXPECT_TRUE(rim);
  EXPECT_TRUE(wall);
  EXPECT_EQ(Summarize({after}).real, static_cast<int>(after.plans.size()));
  EXPECT_EQ(static_cast<int>(before.plans.size()) - on_box, static_cast<int>(after.plans.size()));
}

// Issue 16's acceptance on generated clutter: on 30 scenes (seed 1) no plan ends at a feature
// the object cannot reach, nor on the object's own edges or a crease bent too little or
// too much (judged with the ground truth). Grasps on no true feature at all (perception's
// false edges) are counted, not failed: at most 2 of the plans.
TEST(EvaluateTest, NoGeneratedPlanEndsWhereTheObjectCannotGo) {
  std::vector<SceneResult> results;
  for (int i = 0; i < 30; ++i)
    results.push_back(EvaluateScene(scene::GenerateClutterSceneAt(i, 1)));
  int plans = 0, on_nothing = 0;
  for (const SceneResult& r : results) {
    for (const PlanVerdict& v : r.plans) {
      ++plans;
      if (v.real) continue;
      EXPECT_EQ(v.reason.rfind("on no true ", 0), 0u)
          << r.name << " plan " << v.plan << ": " << v.reason;
      ++on_nothing;
    }
  }
  EXPECT_GE(plans, 60);
  EXPECT_LE(on_nothing, 2);
  EXPECT_GE(Summarize(results).scenes_with_plan, 26);
}

// table_open's one plan executed: the simulation's outcome lands in the verdict.
TEST(EvaluateTest, SimulatedPlansCarryTheirOutcome) {
  SimOptions sim;
  sim.urdf_path = std::string(ECGRASP_DATA_DIR) + "/urdf/wam7_bh262.urdf";
  const SceneResult r =
      EvaluateScene(scene::ReadSceneFile(kScenes + "table_open/scene.json"), {}, {}, &sim);
  ASSERT_EQ(r.plans.size(), 1u);
  EXPECT_TRUE(r.simulated);
  EXPECT_EQ(r.plans[0].outcome, "success")
      << r.plans[0].failed_mode << ": " << r.plans[0].sim_reason;
  EXPECT_GT(r.plans[0].simulated_s, 5.0);
  EXPECT_GT(r.sim_time_s, 0.0);
  EXPECT_EQ(Summarize({r}).success_by_kind.at(ece::EceKind::kSurfaceGrasp), 1);
}

// Perturbed runs: at zero amplitude the world is the nominal one, and a deterministic simulation
// gives the nominal outcome every time.
TEST(EvaluateTest, PerturbedRunsOfTheNominalPoseRepeatItsOutcome) {
  SimOptions sim;
  sim.urdf_path = std::string(ECGRASP_DATA_DIR) + "/urdf/wam7_bh262.urdf";
  sim.perturbed_runs = 2;
  sim.perturb_position_m = 0.0;
  sim.perturb_yaw_rad = 0.0;
  const SceneResult r =
      EvaluateScene(scene::ReadSceneFile(kScenes + "table_open/scene.json"), {}, {}, &sim);
  ASSERT_EQ(r.plans.size(), 1u);
  ASSERT_EQ(r.plans[0].outcome, "success") << r.plans[0].sim_reason;
  EXPECT_EQ(r.plans[0].perturbed_runs, 2);
  EXPECT_EQ(r.plans[0].perturbed_successes, 2);
  const Totals t = Summarize({r});
  EXPECT_EQ(t.perturbed_runs, 2);
  EXPECT_EQ(t.perturbed_successes_by_kind.at(ece::EceKind::kSurfaceGrasp), 2);
  EXPECT_EQ(t.robust_plans, 1);
  // The counts go through the scene file and back.
  EXPECT_EQ(FormatResultsCsv({r}).substr(FormatResultsCsv({r}).size() - 5), ",2,2\n")
      << FormatResultsCsv({r});
  const SceneResult back = ParseSceneResultJson(FormatSceneResultJson(r, 0), "scene.json");
  EXPECT_EQ(back.plans[0].perturbed_runs, 2);
  EXPECT_EQ(back.plans[0].perturbed_successes, 2);
  std::string text = FormatSceneResultJson(r, 0);
  const std::string field = "\"perturbed_successes\": 2";
  ASSERT_NE(text.find(field), std::string::npos) << text;
  text.replace(text.find(field), field.size(), "\"perturbed_successes\": 3");
  try {
    ParseSceneResultJson(text, "scene.json");
    ADD_FAILURE() << "more successes than runs was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("plans[0].perturbed_successes"), std::string::npos)
        << e.what();
  }
  // A plan that failed in its nominal run is not robust, whatever its perturbed runs did.
  SceneResult failed = r;
  failed.plans[0].outcome = "failure";
  EXPECT_EQ(Summarize({failed}).robust_plans, 0);
  EXPECT_EQ(Summarize({failed}).perturbed_plans, 1);
}

// The object moves within the amplitudes, in the plane normal to gravity and about it, the same
// way for the same scene, plan and run, and differently for another run.
TEST(EvaluateTest, PerturbedScenesMoveTheObjectWithinTheAmplitudes) {
  const scene::Scene nominal = scene::ReadSceneFile(kScenes + "banana/scene.json");
  SimOptions sim;
  sim.perturb_position_m = 0.005;
  sim.perturb_yaw_rad = 0.05;
  const Eigen::Vector3d up = -sim.physics.gravity_W.normalized();
  const Eigen::Isometry3d& X0 = nominal.object.X_WO;
  double largest_shift = 0.0;
  double largest_yaw = 0.0;
  for (int plan = 1; plan <= 5; ++plan) {
    for (int run = 0; run < 20; ++run) {
      const scene::Scene moved = PerturbedScene(nominal, sim, plan, run);
      const Eigen::Isometry3d& X = moved.object.X_WO;
      const Eigen::Vector3d shift = X.translation() - X0.translation();
      EXPECT_NEAR(shift.dot(up), 0.0, 1e-12);
      const Eigen::Vector3d across = shift - shift.dot(up) * up;
      EXPECT_LE(across.norm(), std::sqrt(2.0) * sim.perturb_position_m + 1e-12);
      const Eigen::AngleAxisd turn(X.linear() * X0.linear().transpose());
      if (turn.angle() > 1e-9) {
        EXPECT_NEAR(std::abs(turn.axis().dot(up)), 1.0, 1e-9);
      }
      EXPECT_LE(turn.angle(), sim.perturb_yaw_rad + 1e-12);
      largest_shift = std::max(largest_shift, across.norm());
      largest_yaw = std::max(largest_yaw, turn.angle());
      EXPECT_TRUE(PerturbedScene(nominal, sim, plan, run).object.X_WO.isApprox(X, 0.0));
      EXPECT_EQ(moved.object.extents_m, nominal.object.extents_m);
      EXPECT_EQ(moved.primitives.size(), nominal.primitives.size());
    }
  }
  // 100 draws use most of the range.
  EXPECT_GT(largest_shift, 0.8 * sim.perturb_position_m);
  EXPECT_GT(largest_yaw, 0.8 * sim.perturb_yaw_rad);
  EXPECT_FALSE(PerturbedScene(nominal, sim, 1, 0)
                   .object.X_WO.isApprox(PerturbedScene(nominal, sim, 1, 1).object.X_WO));

  std::string error;
  EXPECT_TRUE(sim.IsValid(&error)) << error;
  SimOptions bad = sim;
  bad.perturbed_runs = 101;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("perturbed_runs"), std::string::npos) << error;
  bad = sim;
  bad.perturb_position_m = -0.001;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("perturb_position_m"), std::string::npos) << error;
  bad = sim;
  bad.perturb_yaw_rad = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("perturb_yaw_rad"), std::string::npos) << error;
  bad.urdf_path = std::string(ECGRASP_DATA_DIR) + "/urdf/wam7_bh262.urdf";
  EXPECT_THROW(EvaluateScene(nominal, {}, {}, &bad), std::invalid_argument);
}

SceneResult Made(const std::string& name, std::vector<std::pair<ece::EceKind, bool>> plans) {
  SceneResult r;
  r.name = name;
  r.kind = name.substr(0, name.find('_'));
  int k = 0;
  for (const auto& [kind, real] : plans) {
    PlanVerdict v;
    v.plan = ++k;
    v.grasp_kind = kind;
    v.grasp_ece = 10 + k;
    v.real = real;
    v.reason = real ? "on it" : "on \"nothing\", here";
    r.plans.push_back(v);
  }
  if (plans.empty()) r.no_plan_reason = "no goal";
  return r;
}

TEST(EvaluateTest, TotalsAndFilesCountWhatTheScenesHold) {
  using ece::EceKind;
  const std::vector<SceneResult> results = {
      Made("desk_000", {{EceKind::kEdgeGrasp, true}, {EceKind::kEdgeGrasp, false}}),
      Made("shelf_001", {}),
      Made("desk_002", {{EceKind::kSurfaceGrasp, true},
                        {EceKind::kWallGrasp, true},
                        {EceKind::kWallGrasp, false}})};
  const Totals all = Summarize(results);
  EXPECT_EQ(all.scenes, 3);
  EXPECT_EQ(all.scenes_with_plan, 2);
  EXPECT_EQ(all.plans, 5);
  EXPECT_EQ(all.min_plans, 0);
  EXPECT_EQ(all.real, 3);
  EXPECT_EQ(all.plans_by_kind.at(EceKind::kWallGrasp), 2);
  EXPECT_EQ(all.real_by_kind.at(EceKind::kWallGrasp), 1);
  const Totals desk = Summarize(results, "desk");
  EXPECT_EQ(desk.scenes, 2);
  EXPECT_EQ(desk.min_plans, 2);

  const nlohmann::json j = nlohmann::json::parse(FormatResultsJson(results));
  EXPECT_EQ(j["format"], "ecgrasp.eval");
  EXPECT_EQ(j["totals"]["plans"], 5);
  EXPECT_EQ(j["totals"]["by_grasp_kind"]["edge_grasp"]["real"], 1);
  EXPECT_EQ(j["totals_by_scene_kind"]["shelf"]["scenes_with_plan"], 0);
  EXPECT_EQ(j["scenes"].size(), 3u);
  EXPECT_EQ(j["scenes"][1]["no_plan_reason"], "no goal");

  const std::string csv = FormatResultsCsv(results);
  EXPECT_EQ(csv.rfind("scene,kind,plan,grasp_kind,grasp_ece,real,reason,outcome,failed_mode,"
                      "sim_reason,simulated_s,perturbed_runs,perturbed_successes\n",
                      0),
            0u);
  EXPECT_NE(csv.find("desk_000,desk,2,edge_grasp,12,0,\"on \"\"nothing\"\", here\",,,,,,\n"),
            std::string::npos)
      << csv;
  EXPECT_NE(csv.find("shelf_001,shelf,0,,,,no goal,,,,,,\n"), std::string::npos) << csv;
  EXPECT_EQ(all.simulated, 0);
  EXPECT_EQ(j["totals"].count("simulation"), 0u);

  // Simulated: successes per kind, outcomes, and failure reasons with numbers as '#'.
  std::vector<SceneResult> simulated = results;
  const char* outcomes[] = {"success", "failure", "success", "collision", "unreachable"};
  int k = 0;
  for (SceneResult& r : simulated) {
    r.simulated = !r.plans.empty();
    for (PlanVerdict& v : r.plans) {
      v.outcome = outcomes[k++];
      if (v.outcome != "success") {
        v.failed_mode = "7 sliding (ECE 12): push";
        v.sim_reason = "no contact within 3.25 s at -0.5 m, 1e-3 N";
      }
    }
  }
  const Totals run = Summarize(simulated);
  EXPECT_EQ(run.simulated, 5);
  EXPECT_EQ(run.successes, 2);
  EXPECT_EQ(run.success_by_kind.at(EceKind::kEdgeGrasp), 1);
  EXPECT_EQ(run.success_by_kind.at(EceKind::kSurfaceGrasp), 1);
  EXPECT_EQ(run.simulated_by_kind.at(EceKind::kWallGrasp), 2);
  EXPECT_EQ(run.outcomes.at("collision"), 1);
  EXPECT_EQ(
      run.failure_reasons.at("failure | # sliding (ECE #): push | no contact within # s at # m, "
                             "# N"),
      1);
  EXPECT_EQ(run.failure_reasons.size(), 3u);
  const nlohmann::json js = nlohmann::json::parse(FormatResultsJson(simulated));
  EXPECT_EQ(js["totals"]["simulation"]["successes"], 2);
  EXPECT_EQ(js["totals"]["simulation"]["by_grasp_kind"]["wall_grasp"]["plans"], 2);
  EXPECT_EQ(js["scenes"][0]["plans"][1]["outcome"], "failure");
  EXPECT_NE(FormatReportMarkdown(simulated).find("## Simulated"), std::string::npos);

  // index.html: the paper's numbers beside ours, three charts, an overlay where given, the
  // verdicts; text from the results escaped.
  const std::string html = FormatReportHtml(simulated, {"scenes/000000.png", "", ""});
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find("<td>218 (3.6)</td><td>5 (1.7)</td>"), std::string::npos) << html;
  EXPECT_NE(html.find("<td>64 / 27 / 9 %</td><td>40 % / 20 % / 40 %</td>"), std::string::npos)
      << html;
  EXPECT_NE(html.find("60 % real (judged by ground truth)"), std::string::npos);
  EXPECT_NE(html.find("40 % in simulation"), std::string::npos);
  std::size_t charts = 0;
  for (std::size_t at = html.find("<svg"); at != std::string::npos; at = html.find("<svg", at + 1))
    ++charts;
  EXPECT_EQ(charts, 3u);
  EXPECT_NE(html.find("<img src='scenes/000000.png'"), std::string::npos);
  EXPECT_EQ(html.find("<img", html.find("<img") + 1), std::string::npos);  // one overlay
  EXPECT_NE(html.find("on &quot;nothing&quot;, here"), std::string::npos);
  EXPECT_EQ(html.find("on \"nothing\""), std::string::npos);
  EXPECT_NE(html.find("No plan: no goal"), std::string::npos);
  EXPECT_NE(
      FormatResultsCsv(simulated).find(
          ",failure,7 sliding (ECE 12): push,\"no contact within 3.25 s at -0.5 m, 1e-3 N\","),
      std::string::npos);

  const std::string md = FormatReportMarkdown(results);
  EXPECT_NE(md.find("| all: 3 | 2 | 5 (1.67, 0) |"), std::string::npos) << md;
  EXPECT_NE(md.find("- 1 × edge_grasp: on \"nothing\", here"), std::string::npos) << md;
}

}  // namespace
}  // namespace ecgrasp::eval
