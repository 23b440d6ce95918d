// Organized PCD files as ecgrasp-plan's input (pipeline::LoadPlanInputsFromCloud): the banana
// frame back-projected and written by PCL's own writer in its three encodings gives the depth
// image's depths and plans, with the camera file's intrinsics or with intrinsics fitted to the
// points, and in the world frame its VIEWPOINT names; bad PCDs are refused with one line.
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>

#include "ecgrasp/io/camera_file.h"
#include "ecgrasp/io/text_file.h"
#include "ecgrasp/pipeline/plan_from_depth.h"
#include "ecgrasp/scene/render_outputs.h"
#include "perception/organized_cloud.h"
#include "scratch_dir.h"

namespace ecgrasp::pipeline {
namespace {

using perception::IntrinsicsSource;

struct Banana {
  std::string dir;
  PlanInputs from_png;
  PlanResult planned;
};

const Banana& BananaFrame() {
  static const Banana banana = [] {
    Banana b;
    b.dir = test::ScratchDir() + "/banana";
    scene::RenderToDirectory(
        scene::ReadSceneFile(std::string(ECGRASP_DATA_DIR) + "/scenes/banana/scene.json"), b.dir);
    b.from_png = LoadPlanInputs(b.dir + "/depth.png", b.dir + "/camera.json",
                                b.dir + "/object.json", std::nullopt, std::nullopt);
    b.planned = PlanFromDepth(b.from_png);
    return b;
  }();
  return banana;
}

void ExpectSamePlans(const PlanResult& a, const PlanResult& b) {
  ASSERT_FALSE(a.planner.search.plans.empty());
  ASSERT_EQ(a.planner.search.plans.size(), b.planner.search.plans.size());
  for (std::size_t p = 0; p < a.planner.search.plans.size(); ++p) {
    EXPECT_EQ(a.planner.search.plans[p].ece_ids, b.planner.search.plans[p].ece_ids) << p;
  }
}

void ExpectSameDepths(const perception::DepthImage& a, const perception::DepthImage& b) {
  ASSERT_EQ(a.depth_m.size(), b.depth_m.size());
  for (std::size_t i = 0; i < a.depth_m.size(); ++i) {
    const float x = a.depth_m[i], y = b.depth_m[i];
    ASSERT_TRUE((std::isnan(x) && std::isnan(y)) || x == y) << i << ": " << x << " " << y;
  }
}

TEST(PcdInputTest, EveryEncodingGivesTheDepthImagesDepthsAndPlans) {
  const Banana& b = BananaFrame();
  const pcl::PointCloud<pcl::PointXYZ> cloud = test::CloudOf(b.from_png.depth);
  pcl::PCDWriter writer;
  const std::string ascii = b.dir + "/ascii.pcd", binary = b.dir + "/binary.pcd",
                    compressed = b.dir + "/compressed.pcd";
  ASSERT_EQ(writer.writeASCII(ascii, cloud, 9), 0);  // 9 digits: floats exactly
  ASSERT_EQ(writer.writeBinary(binary, cloud), 0);
  ASSERT_EQ(writer.writeBinaryCompressed(compressed, cloud), 0);
  for (const std::string& path : {ascii, binary, compressed}) {
    SCOPED_TRACE(path);
    IntrinsicsSource source = IntrinsicsSource::kEstimatedFromCloud;
    const PlanInputs inputs = LoadPlanInputsFromCloud(
        path, b.dir + "/camera.json", b.dir + "/object.json", std::nullopt, &source);
    EXPECT_EQ(source, IntrinsicsSource::kGiven);
    ExpectSameDepths(inputs.depth, b.from_png.depth);
    ASSERT_TRUE(inputs.X_WC.has_value());
    EXPECT_TRUE(inputs.X_WC->isApprox(*b.from_png.X_WC));
    ExpectSamePlans(b.planned, PlanFromDepth(inputs));
  }
}

// Without a camera file: the intrinsics are fitted to the points; the world frame comes from
// the VIEWPOINT of a cloud saved in it (points in W, the sensor's pose X_WC).
TEST(PcdInputTest, ACloudInTheWorldFrameOfItsViewpointNeedsNoCameraFile) {
  const Banana& b = BananaFrame();
  pcl::PointCloud<pcl::PointXYZ> cloud = test::CloudOf(b.from_png.depth);
  const Eigen::Isometry3f X_WC = b.from_png.X_WC->cast<float>();
  for (auto& p : cloud.points) p.getVector3fMap() = X_WC * p.getVector3fMap();
  cloud.sensor_origin_.head<3>() = X_WC.translation();
  cloud.sensor_origin_[3] = 0.0f;
  cloud.sensor_orientation_ = Eigen::Quaternionf(X_WC.linear());
  const std::string path = b.dir + "/world.pcd";
  ASSERT_EQ(pcl::PCDWriter().writeBinary(path, cloud), 0);
  IntrinsicsSource source = IntrinsicsSource::kGiven;
  const PlanInputs inputs =
      LoadPlanInputsFromCloud(path, std::nullopt, b.dir + "/object.json", std::nullopt, &source);
  EXPECT_EQ(source, IntrinsicsSource::kEstimatedFromCloud);
  const core::CameraIntrinsics& k = b.from_png.depth.intrinsics;
  EXPECT_NEAR(inputs.depth.intrinsics.fx, k.fx, 1e-3 * k.fx);
  EXPECT_NEAR(inputs.depth.intrinsics.cx, k.cx, 0.05);
  ASSERT_TRUE(inputs.X_WC.has_value());
  EXPECT_TRUE(inputs.X_WC->isApprox(*b.from_png.X_WC, 1e-6));
  // Depths through a float transform and back: within a micrometre.
  ASSERT_EQ(inputs.depth.depth_m.size(), b.from_png.depth.depth_m.size());
  for (std::size_t i = 0; i < inputs.depth.depth_m.size(); ++i) {
    const float x = inputs.depth.depth_m[i], y = b.from_png.depth.depth_m[i];
    if (std::isnan(y)) {
      ASSERT_TRUE(std::isnan(x)) << i;
    } else {
      ASSERT_NEAR(x, y, 1e-6) << i;
    }
  }
  ExpectSamePlans(b.planned, PlanFromDepth(inputs));

  // The same cloud in the camera frame without a camera file: no world frame for object.json.
  const std::string camera_frame = b.dir + "/camera_frame.pcd";
  ASSERT_EQ(pcl::PCDWriter().writeBinary(camera_frame, test::CloudOf(b.from_png.depth)), 0);
  try {
    LoadPlanInputsFromCloud(camera_frame, std::nullopt, b.dir + "/object.json", std::nullopt);
    ADD_FAILURE() << "no world frame, yet accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("object.json: frame: \"world\" needs pose_world_camera"),
              std::string::npos)
        << e.what();
  }
}

std::string Message(const std::string& pcd_text, const std::optional<std::string>& camera) {
  const std::string path = BananaFrame().dir + "/bad.pcd";
  std::ofstream(path, std::ios::binary) << pcd_text;
  try {
    LoadPlanInputsFromCloud(path, camera, BananaFrame().dir + "/object.json", std::nullopt);
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(path + ": ", 0), 0u) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    return what;
  }
  return "accepted";
}

std::string Header(const std::string& fields, const std::string& types, int width, int height,
                   const std::string& data, const std::string& viewpoint = "0 0 0 1 0 0 0") {
  std::string sizes, counts;
  for (std::size_t i = 0; i < types.size(); ++i) {
    sizes += " 4";
    counts += " 1";
  }
  std::string type_line;
  for (char t : types) type_line += std::string(" ") + t;
  return "# .PCD v0.7\nVERSION 0.7\nFIELDS " + fields + "\nSIZE" + sizes + "\nTYPE" + type_line +
         "\nCOUNT" + counts + "\nWIDTH " + std::to_string(width) + "\nHEIGHT " +
         std::to_string(height) + "\nVIEWPOINT " + viewpoint + "\nPOINTS " +
         std::to_string(width * height) + "\nDATA " + data + "\n";
}

TEST(PcdInputTest, BadCloudsAreRefusedWithOneLineNamingTheFile) {
  const std::string camera = BananaFrame().dir + "/camera.json";
  auto points = [](int n) {
    std::string body;
    for (int i = 0; i < n; ++i) body += "0.1 0.2 1.0\n";
    return body;
  };
  EXPECT_NE(Message("hello", std::nullopt)
                .find("not a PCD file, or its header is malformed (no DATA, FIELDS, SIZE, WIDTH or "
                      "POINTS)"),
            std::string::npos);
  EXPECT_NE(Message(Header("x y z", "FFF", 6, 1, "ascii") + points(6), std::nullopt)
                .find("not organized (WIDTH 6, HEIGHT 1)"),
            std::string::npos);
  EXPECT_NE(
      Message(Header("x y", "FF", 3, 2, "ascii") + "1 2\n1 2\n1 2\n1 2\n1 2\n1 2\n", std::nullopt)
          .find("no field z"),
      std::string::npos);
  EXPECT_NE(Message(Header("x y z", "FFU", 3, 2, "ascii") + points(6), std::nullopt)
                .find("field z must be one 32-bit float"),
            std::string::npos);
  // 4096 x 4096 promised, 12 bytes given: refused before anything is allocated for it.
  EXPECT_NE(
      Message(Header("x y z", "FFF", 4096, 4096, "binary") + std::string(12, '\0'), std::nullopt)
          .find("truncated: the header promises 16777216 points"),
      std::string::npos);
  // A compressed body claiming 4 GiB uncompressed (PCL would allocate it), or more bytes than
  // the file has.
  auto sizes = [](std::uint32_t compressed, std::uint32_t uncompressed) {
    std::string bytes(8, '\0');
    std::memcpy(&bytes[0], &compressed, 4);
    std::memcpy(&bytes[4], &uncompressed, 4);
    return bytes;
  };
  EXPECT_NE(
      Message(Header("x y z", "FFF", 3, 2, "binary_compressed") + sizes(4, 0xFFFFFFF0u) + "abcd",
              std::nullopt)
          .find("the compressed body's sizes (4 compressed, 4294967280 uncompressed bytes) "
                "do not fit the header's 72 bytes"),
      std::string::npos);
  EXPECT_NE(Message(Header("x y z", "FFF", 3, 2, "binary_compressed") + sizes(1000, 72) + "abcd",
                    std::nullopt)
                .find("the compressed body's sizes (1000 compressed, 72 uncompressed"),
            std::string::npos);
  // Sizes that fit, a body that is not LZF.
  EXPECT_NE(Message(Header("x y z", "FFF", 3, 2, "binary_compressed") + sizes(8, 72) +
                        std::string(8, '\xff'),
                    std::nullopt),
            "accepted");
  EXPECT_NE(Message(Header("x y z", "FFF", 8192, 4096, "binary"), std::nullopt)
                .find("more than 16777216 points"),
            std::string::npos);
  // Header lines as PCL reads them: it allocates POINTS x the point size when it meets POINTS,
  // also after DATA (its loop runs on to the first line of no known type), and it matches a
  // line's type by prefix. A fuzzer's input with "POINTS 172729795564323839" after DATA asked
  // PCL for 2 EB.
  const std::string header = Header("x y z", "FFF", 3, 2, "ascii");
  // The header with its line `from` (FIELDS, POINTS 6, ...) replaced by `to`.
  auto header_with = [&header](const std::string& from, const std::string& to) {
    std::string h = header;
    h.replace(h.find(from), from.size(), to);
    return h;
  };
  EXPECT_NE(Message(header + "POINTS 172729795564323839\n" + points(6), std::nullopt)
                .find("POINTS is given twice"),
            std::string::npos);
  EXPECT_NE(Message(header_with("POINTS 6", "POINTS 172729795564323839") + points(6), std::nullopt)
                .find("POINTS 172729795564323839 is more than 16777216 points"),
            std::string::npos);
  EXPECT_NE(Message(header_with("POINTS 6", "POINTS 16000000") + points(6), std::nullopt)
                .find("truncated: the header promises 16000000 points of 12 bytes"),
            std::string::npos);
  EXPECT_NE(Message(header + "WIDTHS 3\n" + points(6), std::nullopt).find("WIDTH is given twice"),
            std::string::npos);
  EXPECT_NE(Message(header_with("POINTS 6", "POINTS -6") + points(6), std::nullopt)
                .find("POINTS must be a whole number of at least 1"),
            std::string::npos);
  EXPECT_NE(Message(header_with("POINTS 6", "POINTS 4") + points(6), std::nullopt)
                .find("POINTS 4 is not WIDTH x HEIGHT 3x2"),
            std::string::npos);
  EXPECT_NE(Message(header_with("COUNT 1 1 1", "COUNT 1 1") + points(6), std::nullopt)
                .find("COUNT has 2 values for FIELDS' 3"),
            std::string::npos);
  // Comments, a COLUMNS line (an old FIELDS) and CRLF line ends are read as PCL reads them.
  std::string crlf = header_with("FIELDS", "COLUMNS");
  for (std::size_t at = crlf.find('\n'); at != std::string::npos; at = crlf.find('\n', at + 2)) {
    crlf.replace(at, 1, "\r\n");
  }
  const std::string read = Message("# a comment\n" + crlf + points(6), std::nullopt);
  EXPECT_NE(read.find("the points fit no pinhole camera"), std::string::npos) << read;
  // A 3 x 2 cloud against the banana's 320 x 240 camera.
  EXPECT_NE(Message(Header("x y z", "FFF", 3, 2, "ascii") + points(6), camera)
                .find("the cloud is 3x2 but the intrinsics say 320x240 (camera " + camera + ")"),
            std::string::npos);
  // A VIEWPOINT that is not the camera file's pose.
  EXPECT_NE(Message(Header("x y z", "FFF", 320, 240, "ascii", "1 0 0 1 0 0 0") + points(320 * 240),
                    camera)
                .find("VIEWPOINT disagrees with pose_world_camera in " + camera),
            std::string::npos);
  // Not a regular file.
  try {
    LoadPlanInputsFromCloud("/dev/zero", std::nullopt, "object.json", std::nullopt);
    ADD_FAILURE() << "/dev/zero accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/zero: is not a regular file"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace ecgrasp::pipeline
