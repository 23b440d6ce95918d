// Runs ecgrasp-sim as a user would: a statically stable scene stays put, a top grasp of a
// reachable object holds and the F/T reads its weight, a blocked one says what blocks it,
// and bad input gets exit code 2 with a message naming the problem.
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "app_runner.h"
#include "ecgrasp/io/automaton_file.h"
#include "ecgrasp/io/plan_file.h"
#include "ecgrasp/io/png_image.h"
#include "ecgrasp/io/text_file.h"
#include "ecgrasp/scene/scene.h"
#include "ecgrasp/sim/physics_params.h"

namespace {

const std::string kScenes = std::string(ECGRASP_DATA_DIR) + "/scenes/";

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(EcgraspSimAppTest, SceneRestsUnderGravity) {
  const auto run =
      ecgrasp::test::RunApp("ecgrasp-sim", "--scene " + kScenes + "table_open/scene.json");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("table_open: 7 static primitives"), std::string::npos) << run.output;
  // "object moved X mm": the box rests on the table (statically stable by construction).
  const auto at = run.output.find("object moved ");
  ASSERT_NE(at, std::string::npos) << run.output;
  EXPECT_LT(std::stod(run.output.substr(at + 13)), 1.0) << run.output;
}

TEST(EcgraspSimAppTest, TopGraspHoldsAndReadsTheWeight) {
  const auto run = ecgrasp::test::RunApp(
      "ecgrasp-sim", "--scene " + kScenes + "table_edge/scene.json --grasp --torque 2");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("held;"), std::string::npos) << run.output;
  // The F/T z force while holding is minus the printed weight (within 5 %).
  const auto f = run.output.find("F/T force while holding (world) ");
  const auto w = run.output.find("object weight ");
  ASSERT_NE(f, std::string::npos);
  ASSERT_NE(w, std::string::npos);
  std::istringstream forces(run.output.substr(f + 32));
  double fx = 0, fy = 0, fz = 0;
  forces >> fx >> fy >> fz;
  const double weight = std::stod(run.output.substr(w + 14));
  EXPECT_NEAR(weight, 0.12 * 9.81, 1e-3);
  EXPECT_NEAR(-fz, weight, 0.05 * weight) << run.output;
}

TEST(EcgraspSimAppTest, BlockedOrUnreachableGraspsSayWhy) {
  const auto blocked =
      ecgrasp::test::RunApp("ecgrasp-sim", "--scene " + kScenes + "banana/scene.json --grasp");
  EXPECT_EQ(blocked.exit_code, 1) << blocked.output;
  EXPECT_NE(blocked.output.find("touches 'amplifier'"), std::string::npos) << blocked.output;
  const auto wall =
      ecgrasp::test::RunApp("ecgrasp-sim", "--scene " + kScenes + "table_wall/scene.json --grasp");
  EXPECT_EQ(wall.exit_code, 1) << wall.output;
  EXPECT_NE(wall.output.find("touches 'wall'"), std::string::npos) << wall.output;
  // table_open with the robot 1 m further back: the object is out of reach.
  ecgrasp::scene::Scene back = ecgrasp::scene::ReadSceneFile(kScenes + "table_open/scene.json");
  back.X_WRobotBase.translation().x() -= 1.0;
  for (ecgrasp::scene::Primitive& p : back.primitives) {
    if (p.label == "robot_base") p.X_WP.translation().x() -= 1.0;
  }
  const std::string back_path = ::testing::TempDir() + "/table_open_robot_back.json";
  ecgrasp::scene::WriteSceneFile(back, back_path);
  const auto far = ecgrasp::test::RunApp("ecgrasp-sim", "--scene " + back_path + " --grasp");
  EXPECT_EQ(far.exit_code, 1) << far.output;
  EXPECT_NE(far.output.find("out of the arm's reach"), std::string::npos) << far.output;
}

// The bundled robot with one link's ixx made NaN (which was accepted and changed the grasp).
std::string NanInertiaUrdf() {
  std::string text =
      ecgrasp::io::ReadTextFile(std::string(ECGRASP_DATA_DIR) + "/urdf/wam7_bh262.urdf");
  const std::size_t at = text.find("ixx=\"");
  text.replace(at, text.find('"', at + 5) - at + 1, "ixx=\"nan\"");
  return text;
}

TEST(EcgraspSimAppTest, ParamsRoundTripAndBadInput) {
  const auto printed = ecgrasp::test::RunApp("ecgrasp-sim", "--print-params");
  ASSERT_EQ(printed.exit_code, 0) << printed.output;
  const ecgrasp::sim::PhysicsParams parsed =
      ecgrasp::sim::ParsePhysicsParams(printed.output, "printed");
  EXPECT_EQ(ecgrasp::sim::FormatPhysicsParams(parsed), printed.output);
  const std::string params = Write("physics.json", "{\"time_step_s\": 0.002}");
  const auto custom =
      ecgrasp::test::RunApp("ecgrasp-sim", "--params " + params + " --print-params");
  EXPECT_NE(custom.output.find("\"time_step_s\": 0.002"), std::string::npos) << custom.output;

  const std::string scene = kScenes + "table_open/scene.json";
  struct Case {
    std::string arguments;
    std::string message;
  };
  const Case cases[] = {
      {"", "expected --scene FILE"},
      {"--scene /nonexistent/scene.json", "/nonexistent/scene.json"},
      {"--scene " + scene + " --duration -1", "--duration"},
      {"--scene " + scene + " --duration abc", "--duration"},
      {"--scene " + scene + " --arm-q 1,2,3", "expected 7"},
      {"--scene " + scene + " --arm-q 0,0,0,0,0,0,x", "'x' is not a number"},
      {"--scene " + scene + " --torque 0", "--torque"},
      {"--scene " + scene + " --urdf /nonexistent.urdf", "/nonexistent.urdf"},
      {"--scene " + scene + " --params " + Write("bad1.json", "{\"time_step_s\": -1}"),
       "time_step_s"},
      {"--scene " + scene + " --params " + Write("bad2.json", "{\"timestep\": 0.001}"),
       "timestep: unknown parameter"},
      {"--scene " + scene + " --params " + Write("bad3.json", "{\"gravity_W\": [0, 0]}"),
       "gravity_W"},
      {"--scene " + scene + " --params " + Write("bad4.json", "not json"), "not valid JSON"},
      // The step count overflowed (1e-10 s simulated 0 s) or the run took hours (1e-7 s).
      {"--scene " + scene + " --params " + Write("bad5.json", "{\"time_step_s\": 1e-10}"),
       "time_step_s: must be in [0.0001, 0.05] s"},
      {"--scene " + scene + " --params " + Write("bad6.json", "{\"time_step_s\": 1e-7}"),
       "time_step_s: must be in [0.0001, 0.05] s"},
      {"--scene " + scene + " --params " + Write("bad7.json", "{\"gravity_W\": [0, 0, -1e300]}"),
       "gravity_W: must be finite and at most 100 m/s^2"},
      {"--scene " + scene + " --params /dev/zero", "/dev/zero: is not a regular file"},
      {"--scene " + scene + " --urdf /dev/zero", "/dev/zero: is not a regular file"},
      {"--scene " + scene + " --urdf " + Write("nan.urdf", NanInertiaUrdf()),
       "link 'wam_link1': inertial: the inertia tensor must be"},
      {"--scene " + scene + " --bogus", "--bogus"},
  };
  for (const Case& c : cases) {
    const auto run = ecgrasp::test::RunApp("ecgrasp-sim", c.arguments);
    EXPECT_EQ(run.exit_code, 2) << c.arguments << "\n" << run.output;
    EXPECT_NE(run.output.find(c.message), std::string::npos) << c.arguments << "\n" << run.output;
  }
}

// The user's path: render a scene, plan on its depth image, execute a plan in the scene.
TEST(EcgraspSimAppTest, PlansFromEcgraspPlanExecuteWithAReportAndTheirAutomaton) {
  const std::string dir = ::testing::TempDir() + "/sim_plans_table_edge";
  const std::string scene = kScenes + "table_edge/scene.json";
  ASSERT_EQ(ecgrasp::test::RunApp("ecgrasp-render", "--scene " + scene + " --out " + dir).exit_code,
            0);
  const std::string plans_path = dir + "/plans.json";
  ASSERT_EQ(ecgrasp::test::RunApp("ecgrasp-plan", dir + " --out " + plans_path).exit_code, 0);
  const ecgrasp::io::PlanFile plans = ecgrasp::io::ReadPlanFile(plans_path);
  int surface = -1;
  for (std::size_t k = 0; k < plans.plans.size() && surface < 0; ++k) {
    if (plans.plans[k].grasp_kind == ecgrasp::ece::EceKind::kSurfaceGrasp) {
      surface = static_cast<int>(k);
    }
  }
  ASSERT_GE(surface, 0);
  const std::string k = std::to_string(surface + 1);  // numbered from 1
  const auto run = ecgrasp::test::RunApp(
      "ecgrasp-sim", "--scene " + scene + " --plans " + plans_path + " --plan " + k + " --report " +
                         dir + "/report.json --automaton " + dir + "/a.json --frames " + dir +
                         "/frames");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("plan " + k + " [surface_grasp] success: object rose 0.1"),
            std::string::npos)
      << run.output;
  EXPECT_NE(run.output.find("1 of 1 plans succeeded"), std::string::npos) << run.output;
  const auto report = nlohmann::json::parse(ecgrasp::io::ReadTextFile(dir + "/report.json"));
  ASSERT_EQ(report["plans"].size(), 1u);
  EXPECT_EQ(report["plans"][0]["plan"], surface + 1);
  EXPECT_EQ(report["plans"][0]["outcome"], "success");
  EXPECT_GE(report["plans"][0]["object_rise_m"].get<double>(), 0.10);
  const ecgrasp::control::HybridAutomaton automaton =
      ecgrasp::io::ReadAutomatonFile(dir + "/a.json");
  EXPECT_EQ(automaton.plan_ece_ids, plans.plans[static_cast<std::size_t>(surface)].ece_ids);
  ASSERT_EQ(report["plans"][0]["modes"].size(), automaton.modes.size());
  for (std::size_t m = 0; m < automaton.modes.size(); ++m) {
    EXPECT_EQ(report["plans"][0]["modes"][m]["mode"], automaton.modes[m].name);
  }

  // --frames: one picture every 0.1 s simulated, and the last one.
  const double simulated = report["plans"][0]["simulated_s"].get<double>();
  int frames = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir + "/frames")) {
    frames += entry.path().filename().string().rfind("plan_" + k + "_", 0) == 0 ? 1 : 0;
  }
  EXPECT_NEAR(frames, simulated / 0.1 + 2, 2) << simulated;
  EXPECT_NE(run.output.find("wrote " + std::to_string(frames) + " frames"), std::string::npos)
      << run.output;
  EXPECT_EQ(ecgrasp::io::ReadPng(dir + "/frames/plan_" + k + "_0000.png").channels, 3);

  // Bad input: exit 2, the file or option named.
  ecgrasp::io::PlanFile other_frame = plans;
  other_frame.gravity_source = "support plane under the object";
  ecgrasp::io::WritePlanFile(other_frame, dir + "/other_frame.json");
  ecgrasp::io::PlanFile none = plans;
  none.plans.clear();
  none.no_plan_reason = "no goal";
  ecgrasp::io::WritePlanFile(none, dir + "/none.json");
  struct Case {
    std::string arguments;
    std::string message;
  };
  const Case cases[] = {
      {"--scene " + scene + " --plans /nonexistent/plans.json", "/nonexistent/plans.json"},
      {"--scene " + scene + " --plans " + plans_path + " --plan 999", "--plan"},
      {"--scene " + scene + " --plans " + plans_path + " --plan 0", "--plan"},
      {"--scene " + scene + " --plans " + plans_path + " --grasp", "exclude each other"},
      {"--scene " + scene + " --plan 1", "--plan needs --plans"},
      {"--scene " + scene + " --report r.json", "--report needs --plans"},
      {"--scene " + scene + " --frames f", "--frames needs --plans"},
      {"--scene " + scene + " --plans " + plans_path + " --plan 1 --all", "exclude each other"},
      {"--scene " + scene + " --plans " + plans_path + " --plan " + k + " --frames " + plans_path,
       plans_path + ": cannot create the frames directory"},
      {"--scene " + scene + " --plans " + dir + "/other_frame.json --plan 1",
       "not in the scene's world frame"},
      {"--scene " + scene + " --plans " + dir + "/none.json", "none.json: has no plans (no goal)"},
      {"--scene " + scene + " --plans " + Write("bad_plans.json", "{}"), "bad_plans.json"},
  };
  for (const Case& c : cases) {
    const auto bad = ecgrasp::test::RunApp("ecgrasp-sim", c.arguments);
    EXPECT_EQ(bad.exit_code, 2) << c.arguments << "\n" << bad.output;
    EXPECT_NE(bad.output.find(c.message), std::string::npos) << c.arguments << "\n" << bad.output;
  }
}

}  // namespace
