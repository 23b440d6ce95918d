// Runs ecgrasp-render as a user would: files written, byte-identical reruns, clear errors.
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "app_runner.h"
#include "ecgrasp/io/camera_file.h"
#include "ecgrasp/io/plan_file.h"
#include "ecgrasp/io/png_image.h"
#include "ecgrasp/scene/renderer.h"

namespace {

const std::string kScene = std::string(ECGRASP_DATA_DIR) + "/scenes/table_wall/scene.json";

std::string Bytes(const std::string& path) { return ecgrasp::io::ReadTextFile(path); }

TEST(EcgraspRenderAppTest, WritesEveryOutputAndRerunsAreByteIdentical) {
  const std::string out = ::testing::TempDir() + "/render_a";
  const std::string again = ::testing::TempDir() + "/render_b";
  const auto run = ecgrasp::test::RunApp("ecgrasp-render", "--scene " + kScene + " --out " + out);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("table_wall: 320x240"), std::string::npos) << run.output;
  ASSERT_EQ(
      ecgrasp::test::RunApp("ecgrasp-render", "--scene " + kScene + " --out " + again).exit_code,
      0);
  for (const char* file : {"depth.png", "labels.png", "boundaries.png", "camera.json",
                           "object.json", "ground_truth.json"}) {
    ASSERT_TRUE(std::filesystem::exists(out + "/" + file)) << file;
    EXPECT_EQ(Bytes(out + "/" + file), Bytes(again + "/" + file)) << file;
  }
  // The PNG holds exactly what the library renders.
  const ecgrasp::scene::Scene scene = ecgrasp::scene::ReadSceneFile(kScene);
  const ecgrasp::scene::RenderedFrame frame = ecgrasp::scene::Render(scene);
  const auto depth = ecgrasp::io::ReadPng16(out + "/depth.png");
  EXPECT_EQ(depth.width, 320);
  EXPECT_EQ(depth.data, frame.depth);
  EXPECT_EQ(ecgrasp::io::ReadPng16(out + "/labels.png").data, frame.labels);
  EXPECT_EQ(ecgrasp::io::ReadPng8(out + "/boundaries.png").data, frame.boundaries);
  const auto camera = ecgrasp::io::ParseCameraFile(Bytes(out + "/camera.json"), "camera.json");
  ASSERT_TRUE(camera.X_WC.has_value());
  EXPECT_LT((camera.X_WC->matrix() - scene.camera.X_WC.matrix()).cwiseAbs().maxCoeff(), 1e-12);
  const auto object = ecgrasp::io::ParseObjectFile(Bytes(out + "/object.json"), "object.json");
  EXPECT_EQ(object.frame, "world");
  EXPECT_EQ(object.extents_m, scene.object.extents_m);

  // --ideal: noise-free, so different bytes from the sensor model's.
  const std::string ideal = ::testing::TempDir() + "/render_ideal";
  ASSERT_EQ(
      ecgrasp::test::RunApp("ecgrasp-render", "--scene " + kScene + " --out " + ideal + " --ideal")
          .exit_code,
      0);
  EXPECT_NE(Bytes(ideal + "/depth.png"), Bytes(out + "/depth.png"));
}

TEST(EcgraspRenderAppTest, HelpAndBadInput) {
  auto run = ecgrasp::test::RunApp("ecgrasp-render", "--help");
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_NE(run.output.find("Usage: ecgrasp-render"), std::string::npos);
  run = ecgrasp::test::RunApp("ecgrasp-render", "--scene " + kScene);
  EXPECT_EQ(run.exit_code, 2);
  run = ecgrasp::test::RunApp("ecgrasp-render", "--scene /nonexistent.json --out /tmp/x");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("/nonexistent.json: cannot open"), std::string::npos);
  const std::string bad = ::testing::TempDir() + "/bad_scene.json";
  std::ofstream(bad) << R"({"primitives": [{"name": "a", "type": "box"}]})";
  run = ecgrasp::test::RunApp("ecgrasp-render", "--scene " + bad + " --out /tmp/x");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find(bad + ": primitives[0].pose: missing"), std::string::npos)
      << run.output;
  run = ecgrasp::test::RunApp("ecgrasp-render", "--scene " + kScene + " --out /proc/forbidden");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("/proc/forbidden"), std::string::npos) << run.output;
}

// The PNG reader names the file and the problem.
TEST(PngImageTest, RejectsWrongImages) {
  const std::string colour = ::testing::TempDir() + "/eight_bit.png";
  ecgrasp::io::WritePng8(colour, {2, 2, {1, 2, 3, 4}});
  try {
    ecgrasp::io::ReadPng16(colour);
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(colour + ": expected a 16-bit image"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(ecgrasp::io::ReadPng16("/nonexistent.png"), std::runtime_error);
  EXPECT_THROW(ecgrasp::io::WritePng16(colour, {3, 2, {1, 2}}), std::invalid_argument);
}

}  // namespace
