// An organized pcl::PointCloud<PointXYZ> (what a ROS user holds) as ecgrasp's depth image: the
// banana frame back-projected gives back its depths and, estimated from the points alone, its
// camera's intrinsics, and the same plans as the depth image.
#include "ecgrasp/perception/pcl_cloud.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "ecgrasp/pipeline/plan_from_depth.h"
#include "perception/organized_cloud.h"
#include "pipeline/rendered_inputs.h"

namespace ecgrasp::perception {
namespace {

using test::CloudOf;

TEST(PclCloudTest, TheBananaFramesCloudGivesItsDepthsIntrinsicsAndPlans) {
  const scene::Scene s =
      scene::ReadSceneFile(std::string(ECGRASP_DATA_DIR) + "/scenes/banana/scene.json");
  const pipeline::PlanInputs from_png = test::InputsOf(s);
  const pcl::PointCloud<pcl::PointXYZ> cloud = CloudOf(from_png.depth);
  IntrinsicsSource source = IntrinsicsSource::kGiven;
  const DepthImage estimated = DepthFromOrganizedCloud(cloud, std::nullopt, &source);
  EXPECT_EQ(source, IntrinsicsSource::kEstimatedFromCloud);
  const core::CameraIntrinsics& k = from_png.depth.intrinsics;
  EXPECT_EQ(estimated.intrinsics.width, k.width);
  EXPECT_EQ(estimated.intrinsics.height, k.height);
  EXPECT_NEAR(estimated.intrinsics.fx, k.fx, 1e-3 * k.fx);
  EXPECT_NEAR(estimated.intrinsics.fy, k.fy, 1e-3 * k.fy);
  EXPECT_NEAR(estimated.intrinsics.cx, k.cx, 0.05);
  EXPECT_NEAR(estimated.intrinsics.cy, k.cy, 0.05);
  ASSERT_EQ(estimated.depth_m.size(), from_png.depth.depth_m.size());
  for (std::size_t i = 0; i < estimated.depth_m.size(); ++i) {
    const float a = estimated.depth_m[i], b = from_png.depth.depth_m[i];
    ASSERT_TRUE((std::isnan(a) && std::isnan(b)) || a == b) << i;
  }
  // With the camera's intrinsics given, the same plans as the depth image.
  pipeline::PlanInputs from_cloud = from_png;
  from_cloud.depth = DepthFromOrganizedCloud(cloud, k, &source);
  EXPECT_EQ(source, IntrinsicsSource::kGiven);
  const pipeline::PlanResult a = pipeline::PlanFromDepth(from_png);
  const pipeline::PlanResult b = pipeline::PlanFromDepth(from_cloud);
  ASSERT_FALSE(a.planner.search.plans.empty());
  ASSERT_EQ(a.planner.search.plans.size(), b.planner.search.plans.size());
  for (std::size_t p = 0; p < a.planner.search.plans.size(); ++p) {
    EXPECT_EQ(a.planner.search.plans[p].ece_ids, b.planner.search.plans[p].ece_ids);
  }
}

TEST(PclCloudTest, BadCloudsAreRefusedNamingTheProblem) {
  auto message = [](const pcl::PointCloud<pcl::PointXYZ>& cloud,
                    const std::optional<core::CameraIntrinsics>& k) {
    try {
      DepthFromOrganizedCloud(cloud, k);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  pcl::PointCloud<pcl::PointXYZ> unorganized;
  unorganized.push_back(pcl::PointXYZ(0, 0, 1));
  unorganized.push_back(pcl::PointXYZ(0, 0, 1));
  EXPECT_NE(message(unorganized, std::nullopt).find("not organized"), std::string::npos);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  pcl::PointCloud<pcl::PointXYZ> empty(4, 3, pcl::PointXYZ(nan, nan, nan));
  EXPECT_NE(message(empty, std::nullopt).find("no valid point"), std::string::npos);
  // One valid column: nothing to fit.
  pcl::PointCloud<pcl::PointXYZ> column = empty;
  column.at(1, 0) = pcl::PointXYZ(0.1f, 0.1f, 1.0f);
  column.at(1, 2) = pcl::PointXYZ(0.1f, 0.2f, 1.0f);
  EXPECT_NE(message(column, std::nullopt).find("fewer than two columns"), std::string::npos);
  // Points that no pinhole camera projects to their pixels (a cloud in another frame).
  pcl::PointCloud<pcl::PointXYZ> scrambled(4, 3);
  for (std::size_t i = 0; i < scrambled.size(); ++i) {
    scrambled[i] = pcl::PointXYZ(static_cast<float>((i * 7) % 5) - 2.0f,
                                 static_cast<float>((i * 3) % 4) - 1.5f, 2.0f);
  }
  EXPECT_NE(message(scrambled, std::nullopt).find("fit no pinhole camera"), std::string::npos);
  core::CameraIntrinsics k{5, 3, 100, 100, 2, 1, 0.001};
  EXPECT_NE(message(scrambled, k).find("the cloud is 4x3 but the intrinsics say 5x3"),
            std::string::npos);
}

}  // namespace
}  // namespace ecgrasp::perception
