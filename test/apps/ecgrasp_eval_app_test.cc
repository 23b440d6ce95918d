#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "app_runner.h"
#include "ecgrasp/io/text_file.h"
#include "scratch_dir.h"

namespace {

const std::string kScenes = std::string(ECGRASP_DATA_DIR) + "/scenes/";

ecgrasp::test::AppRun Eval(const std::string& arguments) {
  return ecgrasp::test::RunApp("ecgrasp-eval", arguments);
}

// Generated scenes: one line per scene, the totals per kind, and the three files, whose counts
// agree with each other and with the lines.
TEST(EcgraspEvalAppTest, GeneratedScenesGiveTheReportFiles) {
  const std::string out = ecgrasp::test::ScratchDir() + "/eval_generated";
  const auto run = Eval("--generate 3 --seed 1 --out " + out);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("[1/3] desk_000: "), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("[3/3] kitchen_002: "), std::string::npos) << run.output;
  for (const char* kind : {"desk ", "shelf ", "kitchen ", "all "}) {
    EXPECT_NE(run.output.find(std::string("\n") + kind), std::string::npos) << kind;
  }
  const nlohmann::json j = nlohmann::json::parse(ecgrasp::io::ReadTextFile(out + "/results.json"));
  EXPECT_EQ(j["totals"]["scenes"], 3);
  int plans = 0;
  for (const auto& s : j["scenes"]) plans += static_cast<int>(s["plans"].size());
  EXPECT_EQ(j["totals"]["plans"], plans);
  const std::string csv = ecgrasp::io::ReadTextFile(out + "/results.csv");
  int rows = 0;
  for (const char c : csv) rows += c == '\n';
  int empty_scenes = 0;
  for (const auto& s : j["scenes"]) empty_scenes += s["plans"].empty() ? 1 : 0;
  EXPECT_EQ(rows, 1 + plans + empty_scenes);
  EXPECT_NE(ecgrasp::io::ReadTextFile(out + "/report.md").find("| all: 3 |"), std::string::npos);
  // The same seed, the same verdicts.
  const auto again = Eval("--generate 3 --seed 1 --quiet --out " + out + "_again");
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(ecgrasp::io::ReadTextFile(out + "_again/results.csv"), csv);
  EXPECT_EQ(again.output.find("[1/3]"), std::string::npos);
}

// Shipped scenes by folder or file: banana's plans are all judged real (its edge grasps on the
// table's rims, its wall grasp at the amplifier, its surface grasp on the table).
TEST(EcgraspEvalAppTest, ShippedScenesAreJudged) {
  const std::string out = ecgrasp::test::ScratchDir() + "/eval_shipped";
  const auto run = Eval("--scenes " + kScenes + "banana --scenes " + kScenes +
                        "table_wall/scene.json --out " + out);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json j = nlohmann::json::parse(ecgrasp::io::ReadTextFile(out + "/results.json"));
  ASSERT_EQ(j["scenes"].size(), 2u);
  EXPECT_EQ(j["scenes"][0]["name"], "banana");
  ASSERT_FALSE(j["scenes"][0]["plans"].empty());
  for (const auto& p : j["scenes"][0]["plans"]) EXPECT_TRUE(p["real"].get<bool>()) << p.dump();
}

// --sim executes every plan: table_open's surface grasp lifts the box.
TEST(EcgraspEvalAppTest, SimulationRunsEveryPlan) {
  const std::string out = ecgrasp::test::ScratchDir() + "/eval_sim";
  const auto run = Eval("--scenes " + kScenes + "table_open --sim --out " + out);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("table_open: 1 plans, 1 real, 1 succeeded in simulation"),
            std::string::npos)
      << run.output;
  EXPECT_NE(run.output.find("simulated: surface 1/1"), std::string::npos) << run.output;
  const nlohmann::json j = nlohmann::json::parse(ecgrasp::io::ReadTextFile(out + "/results.json"));
  EXPECT_EQ(j["totals"]["simulation"]["successes"], 1);
  EXPECT_EQ(j["scenes"][0]["plans"][0]["outcome"], "success");
}

TEST(EcgraspEvalAppTest, BadArgumentsGiveOneLineAndExit2) {
  const std::string out = ecgrasp::test::ScratchDir() + "/eval_bad";
  const std::string missing = out + "/nowhere/scene.json";
  const struct {
    std::string arguments, message;
  } cases[] = {
      {"--generate 3", "missing --out REPORT_DIR"},
      {"--out " + out, "give --generate N or --scenes PATH"},
      {kScenes + "banana --out " + out, "give --generate N or --scenes PATH"},
      {"--generate 3 --scenes " + kScenes + "banana --out " + out,
       "give --generate N or --scenes PATH"},
      {"--generate 0 --out " + out, "--generate"},
      {"--generate 3 --seed -1 --out " + out, "option --seed: expected an integer"},
      {"--scenes " + kScenes + "banana --seed 2 --out " + out, "--seed goes with --generate"},
      {"--scenes " + missing + " --out " + out, missing},
      {"--generate 1 --params " + out + "/none.json --out " + out, out + "/none.json"},
      {"--generate 1 --urdf x.urdf --out " + out, "--urdf and --no-collision-check go with --sim"},
      {"--generate 1 --sim --urdf " + out + "/none.urdf --out " + out, out + "/none.urdf"},
  };
  for (const auto& c : cases) {
    const auto run = Eval(c.arguments);
    EXPECT_EQ(run.exit_code, 2) << c.arguments << "\n" << run.output;
    EXPECT_NE(run.output.find(c.message), std::string::npos) << c.arguments << "\n" << run.output;
    EXPECT_EQ(run.output.find('\n'), run.output.size() - 1) << run.output;  // one line
  }
}

}  // namespace
