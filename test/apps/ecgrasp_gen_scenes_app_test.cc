// Runs ecgrasp-gen-scenes as a user would.
#include <filesystem>

#include <gtest/gtest.h>

#include "app_runner.h"
#include "ecgrasp/io/plan_file.h"
#include "ecgrasp/scene/scene.h"
#include "ecgrasp/scene/scene_generator.h"

namespace {

TEST(EcgraspGenScenesAppTest, WritesLoadableScenesDeterministically) {
  const std::string a = ::testing::TempDir() + "/gen_a";
  const std::string b = ::testing::TempDir() + "/gen_b";
  std::filesystem::remove_all(a);
  const auto run = ecgrasp::test::RunApp("ecgrasp-gen-scenes", "--count 4 --seed 9 --out " + a);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  ASSERT_EQ(ecgrasp::test::RunApp("ecgrasp-gen-scenes", "--count 4 --seed 9 --out " + b).exit_code,
            0);
  int scenes = 0;
  for (const auto& entry : std::filesystem::directory_iterator(a)) {
    const std::string file = entry.path().string() + "/scene.json";
    const ecgrasp::scene::Scene scene = ecgrasp::scene::ReadSceneFile(file);  // validated
    EXPECT_EQ(scene.name, entry.path().filename().string());
    EXPECT_EQ(
        ecgrasp::io::ReadTextFile(file),
        ecgrasp::io::ReadTextFile(b + "/" + entry.path().filename().string() + "/scene.json"));
    ++scenes;
  }
  EXPECT_EQ(scenes, 4);
}

TEST(EcgraspGenScenesAppTest, HelpAndBadArguments) {
  EXPECT_EQ(ecgrasp::test::RunApp("ecgrasp-gen-scenes", "--help").exit_code, 0);
  EXPECT_EQ(ecgrasp::test::RunApp("ecgrasp-gen-scenes", "--count 3").exit_code, 2);
  const auto run = ecgrasp::test::RunApp("ecgrasp-gen-scenes", "--count -2 --out /tmp/x");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("--count"), std::string::npos) << run.output;
  EXPECT_EQ(ecgrasp::test::RunApp("ecgrasp-gen-scenes", "--seed abc --out /tmp/x").exit_code, 2);
  // An empty --out wrote into the current directory.
  const auto empty = ecgrasp::test::RunApp("ecgrasp-gen-scenes", "--count 1 --out ''");
  EXPECT_EQ(empty.exit_code, 2);
  EXPECT_NE(empty.output.find("--out: expected a directory"), std::string::npos) << empty.output;
}

// Scenes are made and written one at a time; scene i alone equals scene i of the whole set.
TEST(EcgraspGenScenesAppTest, SceneIAloneIsSceneIOfTheSet) {
  const std::vector<ecgrasp::scene::Scene> set = ecgrasp::scene::GenerateClutterScenes(4, 9);
  for (int i = 0; i < 4; ++i) {
    const ecgrasp::scene::Scene alone = ecgrasp::scene::GenerateClutterSceneAt(i, 9);
    EXPECT_EQ(alone.name, set[static_cast<std::size_t>(i)].name);
    EXPECT_EQ(ecgrasp::scene::FormatScene(alone),
              ecgrasp::scene::FormatScene(set[static_cast<std::size_t>(i)]));
  }
  EXPECT_THROW(ecgrasp::scene::GenerateClutterSceneAt(-1, 9), std::invalid_argument);
}

}  // namespace
