// Runs the ecgrasp-graph binary as a user would and checks its output files and exit codes.
#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <memory>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "app_runner.h"
#include "ecgrasp/io/plan_file.h"

namespace {

ecgrasp::test::AppRun RunApp(const std::string& arguments) {
  return ecgrasp::test::RunApp("ecgrasp-graph", arguments);
}

const std::string kBanana = std::string(ECGRASP_DATA_DIR) + "/eces/banana.json";

TEST(EcgraspGraphAppTest, PlansTheBananaSetAndWritesItsFiles) {
  const std::string out = ::testing::TempDir() + "/banana_plans.json";
  const std::string dot = ::testing::TempDir() + "/banana_graph.dot";
  const ecgrasp::test::AppRun run =
      RunApp(kBanana + " --out " + out + " --graph " + dot + " --why 0,4");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("ECEs: 10"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("start: ECE 0 (positioning)"), std::string::npos) << run.output;
  // positioning ↦ caging fails only on the wrench term (both are 0).
  EXPECT_NE(run.output.find("0 positioning -> 4 caging: not connected: w_j − w_i = 0"),
            std::string::npos)
      << run.output;

  const ecgrasp::io::PlanFile file = ecgrasp::io::ReadPlanFile(out);
  ASSERT_TRUE(file.has_plans);
  ASSERT_TRUE(file.start_id.has_value());
  EXPECT_EQ(*file.start_id, 0);
  std::set<ecgrasp::ece::EceKind> kinds;
  for (const auto& plan : file.plans) {
    kinds.insert(plan.grasp_kind);
    EXPECT_EQ(plan.ece_ids.front(), 0);
    // Every consecutive pair is an edge of the written graph.
    for (size_t k = 0; k + 1 < plan.ece_ids.size(); ++k) {
      const std::pair<int, int> edge(plan.ece_ids[k], plan.ece_ids[k + 1]);
      EXPECT_NE(std::find(file.edges.begin(), file.edges.end(), edge), file.edges.end());
    }
  }
  EXPECT_EQ(kinds.size(), 3u) << "surface, wall and edge grasps";
  std::ifstream dot_file(dot);
  std::string first_line;
  std::getline(dot_file, first_line);
  EXPECT_EQ(first_line.rfind("digraph", 0), 0u);
}

TEST(EcgraspGraphAppTest, HelpAndBadInput) {
  ecgrasp::test::AppRun run = RunApp("--help");
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_NE(run.output.find("Usage: ecgrasp-graph ECE_FILE"), std::string::npos);
  EXPECT_NE(run.output.find("--explain"), std::string::npos);

  run = RunApp("");
  EXPECT_EQ(run.exit_code, 2);
  run = RunApp(kBanana + " --bogus");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("unknown option --bogus"), std::string::npos);
  run = RunApp("/nonexistent/eces.json");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("/nonexistent/eces.json: cannot open"), std::string::npos);
  run = RunApp(kBanana + " --max-length zero");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("--max-length"), std::string::npos);
  run = RunApp(kBanana + " --why 0,99");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("no ECE with id 99"), std::string::npos);

  const std::string bad = ::testing::TempDir() + "/bad_eces.json";
  std::ofstream(bad) << R"({"eces": [{"id": 0}]})";
  run = RunApp(bad);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find(bad + ": eces[0].kind: missing"), std::string::npos) << run.output;
}

TEST(EcgraspGraphAppTest, HandPoseOutsideEveryEceGivesNoPlanAndSaysWhy) {
  const std::string pose = ::testing::TempDir() + "/far_pose.json";
  std::ofstream(pose) << R"({"translation": [5, 5, 5], "rotation_quat_wxyz": [1, 0, 0, 0]})";
  const ecgrasp::test::AppRun run = RunApp(kBanana + " --hand-pose " + pose);
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("start: none (no ECE contains the hand pose)"), std::string::npos)
      << run.output;
  EXPECT_NE(run.output.find("plans: 0"), std::string::npos) << run.output;
}

}  // namespace
