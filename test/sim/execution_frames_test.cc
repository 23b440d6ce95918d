#include "ecgrasp/sim/execution_frames.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "ecgrasp/io/png_image.h"
#include "ecgrasp/sim/world.h"

namespace ecgrasp::sim {
namespace {

const std::string kUrdf = std::string(ECGRASP_DATA_DIR) + "/urdf/wam7_bh262.urdf";

scene::Scene TableOpen() {
  return scene::ReadSceneFile(std::string(ECGRASP_DATA_DIR) + "/scenes/table_open/scene.json");
}

// Where the camera sees p_W, from the intrinsics directly.
Eigen::Vector2i Project(const scene::Scene& s, const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d p = s.camera.X_WC.inverse() * p_W;
  const core::CameraIntrinsics& k = s.camera.intrinsics;
  return Eigen::Vector2i(static_cast<int>(std::lround(k.fx * p.x() / p.z() + k.cx)),
                         static_cast<int>(std::lround(k.fy * p.y() / p.z() + k.cy)));
}

std::array<int, 3> At(const io::RgbImage& image, const Eigen::Vector2i& px) {
  const std::size_t i = 3 * (static_cast<std::size_t>(px.y()) * image.width + px.x());
  return {image.rgb[i], image.rgb[i + 1], image.rgb[i + 2]};
}

// The object where it is simulated is orange, the robot's shapes blue, the object's contacts
// with the table green dots at their projections.
TEST(ExecutionFramesTest, ObjectRobotAndContactsAreWhereTheCameraSeesThem) {
  const scene::Scene s = TableOpen();
  const auto world = World::Create(s, kUrdf);
  for (int i = 0; i < 20; ++i) world->Step();  // the box settles on the table: contacts
  const io::RgbImage image = DrawExecutionFrame(s, *world, "");
  ASSERT_EQ(image.width, s.camera.intrinsics.width);
  ASSERT_EQ(image.height, s.camera.intrinsics.height);
  ASSERT_EQ(image.rgb.size(), 3u * image.width * image.height);
  // The top face's centre (the camera looks down on it): orange, red over green over blue.
  const Eigen::Vector3d top =
      world->ObjectPose() * Eigen::Vector3d(0, 0, 0.5 * s.object.extents_m.z());
  const std::array<int, 3> object = At(image, Project(s, top));
  EXPECT_GT(object[0], object[1]);
  EXPECT_GT(object[1], object[2]);
  EXPECT_GT(object[0], 120);
  // Moved away, the pixel is no longer the object's colour.
  World& w = *world;
  Eigen::Isometry3d away = w.ObjectPose();
  away.translation().z() += 5.0;
  w.ResetObject(away);
  const std::array<int, 3> table = At(DrawExecutionFrame(s, w, ""), Project(s, top));
  EXPECT_FALSE(table[0] > table[1] + 40 && table[1] > table[2] + 40)
      << table[0] << " " << table[1] << " " << table[2];

  // Contacts: the settled world's object–table contacts are drawn green where they project.
  const auto settled = World::Create(s, kUrdf);
  for (int i = 0; i < 20; ++i) settled->Step();
  const std::vector<ContactPoint> contacts = settled->ContactPoints();
  int on_table = 0;
  const io::RgbImage dots = DrawExecutionFrame(s, *settled, "");
  for (const ContactPoint& c : contacts) {
    if (c.pair != ContactPoint::Pair::kObjectEnvironment) continue;
    ++on_table;
    EXPECT_NEAR(c.p_W.z(), settled->ObjectPose().translation().z() - 0.5 * s.object.extents_m.z(),
                0.003);
    const Eigen::Vector2i px = Project(s, c.p_W);
    if (px.x() < 0 || px.y() < 0 || px.x() >= dots.width || px.y() >= dots.height) continue;
    const std::array<int, 3> rgb = At(dots, px);
    EXPECT_GT(rgb[1], rgb[0] + 60) << px.transpose();
    EXPECT_GT(rgb[1], rgb[2] + 60) << px.transpose();
  }
  EXPECT_GE(on_table, 3);

  // Every robot shape is reported where the world has its link: the palm's shapes near the palm.
  int palm_shapes = 0;
  for (const RobotShape& shape : settled->RobotShapes()) {
    if (shape.link != "bh_palm") continue;
    ++palm_shapes;
    EXPECT_TRUE(shape.hand);
    EXPECT_LT((shape.X_WS.translation() - settled->PalmPose().translation()).norm(), 0.1);
  }
  EXPECT_EQ(palm_shapes, 4);  // bh_palm has four collision primitives in the URDF
}

TEST(ExecutionFramesTest, RecorderWritesNumberedPngsAndNamesABadDirectory) {
  const scene::Scene s = TableOpen();
  const auto world = World::Create(s, kUrdf);
  const std::string dir = ::testing::TempDir() + "/ecgrasp_frames_test";
  std::filesystem::remove_all(dir);
  FrameRecorder recorder(s, dir, "plan_1_");
  recorder.Record(*world, 0.0, "approach");
  recorder.Record(*world, 0.1, "approach");
  ASSERT_EQ(recorder.paths().size(), 2u);
  EXPECT_EQ(recorder.paths()[1], dir + "/plan_1_0001.png");
  const io::PngSamples png = io::ReadPng(recorder.paths()[0]);
  EXPECT_EQ(png.channels, 3);
  EXPECT_EQ(png.width, s.camera.intrinsics.width);

  const std::string file = ::testing::TempDir() + "/ecgrasp_frames_not_a_dir";
  std::ofstream(file) << "x";
  try {
    FrameRecorder bad(s, file, "p_");
    FAIL() << "a file is not a frames directory";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
  }
  EXPECT_THROW(io::WritePngRgb(dir + "/x.png", io::RgbImage{2, 2, {1, 2, 3}}),
               std::invalid_argument);
}

}  // namespace
}  // namespace ecgrasp::sim
