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
  // One line per scene, in the order they finish (two processes by default here).
  for (const char* line : {"] desk_000: ", "] shelf_001: ", "] kitchen_002: ", "[3/3] "}) {
    EXPECT_NE(run.output.find(line), std::string::npos) << line << "\n" << run.output;
  }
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

// The smoke evaluation with simulation: three shipped scenes whose plans cost three simulations
// (table_open's surface grasp lifts the box; two of the shelf's plans run, the other three — two
// wall grasps and the grasp from the side, planned from the palm-down start the robot reaches
// the others from — and table_wall's are rejected by the collision check). The report's totals
// equal the sums over the per-scene files, and index.html shows every scene with its overlay.
TEST(EcgraspEvalAppTest, SmokeRunWithSimulation) {
  const std::string out = ecgrasp::test::ScratchDir() + "/eval_sim";
  const auto run = Eval("--scenes " + kScenes + "table_open " + kScenes + "shelf " + kScenes +
                        "table_wall --sim --perturb 1 --jobs 1 --out " + out);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("table_open: 1 plans, 1 real, 1 succeeded in simulation"),
            std::string::npos)
      << run.output;
  EXPECT_NE(run.output.find("simulated: surface 1/4"), std::string::npos) << run.output;
  const nlohmann::json j = nlohmann::json::parse(ecgrasp::io::ReadTextFile(out + "/results.json"));
  int plans = 0, real = 0, simulated = 0, successes = 0, collisions = 0;
  int perturbed_runs = 0, perturbed_successes = 0;
  for (int i = 0; i < 3; ++i) {
    const nlohmann::json scene = nlohmann::json::parse(
        ecgrasp::io::ReadTextFile(out + "/scenes/00000" + std::to_string(i) + ".json"));
    EXPECT_EQ(scene["index"], i);
    EXPECT_EQ(scene["plans"], j["scenes"][static_cast<size_t>(i)]["plans"]);
    for (const auto& p : scene["plans"]) {
      ++plans;
      real += p["real"].get<bool>() ? 1 : 0;
      ++simulated;
      successes += p["outcome"] == "success" ? 1 : 0;
      collisions += p["outcome"] == "collision" ? 1 : 0;
      perturbed_runs += p["perturbed_runs"].get<int>();
      perturbed_successes += p["perturbed_successes"].get<int>();
    }
    EXPECT_GT(std::filesystem::file_size(out + "/scenes/00000" + std::to_string(i) + ".png"),
              1000u);
  }
  EXPECT_EQ(j["totals"]["plans"], plans);
  EXPECT_EQ(j["totals"]["real"], real);
  EXPECT_EQ(j["totals"]["simulation"]["plans"], simulated);
  EXPECT_EQ(j["totals"]["simulation"]["successes"], successes);
  EXPECT_EQ(j["totals"]["simulation"]["outcomes"]["collision"], collisions);
  EXPECT_EQ(successes, 1);
  EXPECT_EQ(collisions, plans - 3);
  // One perturbed run per plan; the rejected plans are rejected again (the measured points
  // did not move).
  EXPECT_EQ(perturbed_runs, plans);
  EXPECT_EQ(j["totals"]["simulation"]["perturbed"]["runs"], perturbed_runs);
  EXPECT_EQ(j["totals"]["simulation"]["perturbed"]["successes"], perturbed_successes);
  EXPECT_LE(perturbed_successes, 1);
  EXPECT_NE(run.output.find("perturbed: surface " + std::to_string(perturbed_successes) + "/4"),
            std::string::npos)
      << run.output;
  const std::string html = ecgrasp::io::ReadTextFile(out + "/index.html");
  for (const char* name : {"table_open", "shelf", "table_wall"}) {
    EXPECT_NE(html.find(std::string("<h3 id='") + name + "'>"), std::string::npos) << name;
  }
  EXPECT_NE(html.find("<img src='scenes/000002.png'"), std::string::npos);
  EXPECT_NE(html.find("<td>30</td><td>3</td>"), std::string::npos);  // scenes: paper, ours
}

// Two shards and their merge give the single run's results; a re-run resumes.
TEST(EcgraspEvalAppTest, ShardsMergeIntoTheSingleRun) {
  const std::string base = ecgrasp::test::ScratchDir() + "/eval_shards";
  const auto single = Eval("--generate 3 --seed 2 --jobs 1 --out " + base + "/single");
  ASSERT_EQ(single.exit_code, 0) << single.output;
  for (const char* shard : {"1/2", "2/2"}) {
    const std::string dir = base + "/shard" + std::string(1, shard[0]);
    const auto run = Eval("--generate 3 --seed 2 --shard " + std::string(shard) + " --out " + dir);
    ASSERT_EQ(run.exit_code, 0) << run.output;
  }
  const auto merged =
      Eval("merge --out " + base + "/merged " + base + "/shard2 " + base + "/shard1");
  ASSERT_EQ(merged.exit_code, 0) << merged.output;
  EXPECT_EQ(ecgrasp::io::ReadTextFile(base + "/merged/results.csv"),
            ecgrasp::io::ReadTextFile(base + "/single/results.csv"));
  const auto missing = Eval("merge --out " + base + "/merged " + base + "/shard2");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.output.find("shard 1 of 2 is missing"), std::string::npos) << missing.output;
  // Resumed: the same report, every scene read back.
  const auto again = Eval("--generate 3 --seed 2 --out " + base + "/single");
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(ecgrasp::io::ReadTextFile(base + "/single/results.csv"),
            ecgrasp::io::ReadTextFile(base + "/merged/results.csv"));
  const auto other = Eval("--generate 3 --seed 3 --out " + base + "/single");
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_NE(other.output.find("holds another run's results"), std::string::npos) << other.output;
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
      {"--generate 1 --urdf x.urdf --out " + out, "--urdf, --no-collision-check and --perturb"},
      {"--generate 1 --perturb 2 --out " + out, "--perturb* go with --sim"},
      {"--generate 1 --sim --perturb 101 --out " + out, "--perturb"},
      {"--generate 1 --sim --perturb 1 --perturb-m -0.1 --out " + out, "--perturb-m"},
      {"--generate 1 --sim --perturb 1 --perturb-rad x --out " + out, "--perturb-rad"},
      {"--generate 2 --shard 3/2 --out " + out, "option --shard: expected I/N"},
      {"--generate 2 --shard 0/2 --out " + out, "option --shard: expected I/N"},
      {"--generate 2 --shard a/b --out " + out, "option --shard: expected I/N"},
      {"--generate 2 --jobs 0 --out " + out, "--jobs"},
      {"merge " + out, "give --out REPORT_DIR and the shard folders"},
      {"merge --out " + out + " " + out + "/none", out + "/none/run.json"},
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
