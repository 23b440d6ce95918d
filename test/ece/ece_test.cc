#include "ecgrasp/ece/ece.h"

#include <gtest/gtest.h>

namespace ecgrasp::ece {
namespace {

TEST(EceTest, KindNamesRoundTrip) {
  EXPECT_EQ(ToString(EceKind::kSurfaceGrasp), "surface_grasp");
  EXPECT_EQ(ToString(EceKind::kEdgeGrasp), "edge_grasp");
  for (EceKind kind : kAllEceKinds) EXPECT_EQ(EceKindFromString(ToString(kind)), kind);
  EXPECT_THROW(EceKindFromString("pinch_grasp"), std::invalid_argument);
}

TEST(EceTest, ContainsPoseNeedsPositionAndOrientation) {
  Ece e;
  e.obb = core::Obb::AxisAligned({0, 0, 1}, {0.1, 0.1, 0.1});
  e.orientations = core::OrientationSet::ApproachWithin({0, 0, -1}, 0.3);
  e.modes = {core::ContactMode::kAway};
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
  X_WH.translation() = Eigen::Vector3d(0.05, 0, 1);
  X_WH.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();  // z down
  EXPECT_TRUE(e.ContainsPose(X_WH));
  Eigen::Isometry3d outside = X_WH;
  outside.translation().x() = 0.2;
  EXPECT_FALSE(e.ContainsPose(outside));
  Eigen::Isometry3d palm_up = X_WH;
  palm_up.linear().setIdentity();
  EXPECT_FALSE(e.ContainsPose(palm_up));
  EXPECT_FALSE(e.is_goal());
  e.modes = {core::ContactMode::kCaged, core::ContactMode::kGrasped};
  EXPECT_TRUE(e.is_goal());
}

}  // namespace
}  // namespace ecgrasp::ece
