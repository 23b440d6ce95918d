#include "ecgrasp/ece/ece.h"

#include <gtest/gtest.h>

#include "ecgrasp/ece/extractors.h"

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

// Sliding on a table (normal +z at z = 0) with a 20 cm tall box standing on it, yawed 30°, and a
// segment on the box's side: the table gives its {away} and {caged} slabs, the box's own segment
// none, and the box's top one {away} slab whose palm positions run from the top (z = 0.2) to two
// slab half thicknesses above it over the top face, palm facing down.
TEST(EceTest, SlidingAddsTheObjectsTopAndSkipsItsOwnSegments) {
  Environment env;
  const Eigen::Matrix3d yaw =
      Eigen::AngleAxisd(M_PI / 6, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  env.object_W = core::Obb({0.3, 0.1, 0.1}, yaw, {0.05, 0.03, 0.1});
  Surface table;
  table.normal_W = Eigen::Vector3d::UnitZ();
  table.area_m2 = 1.0;
  table.inscribed_rectangle_W = core::Obb({0, 0, 0}, Eigen::Matrix3d::Identity(), {0.5, 0.5, 0});
  Surface side = table;
  side.on_object = true;
  side.normal_W = yaw.col(0);
  side.inscribed_rectangle_W = core::Obb({0.35, 0.1, 0.1}, yaw, {0.03, 0.1, 0});
  env.surfaces = {table, side};
  env.object_support = 0;
  const EceParams params;
  const std::vector<Ece> eces = ExtractSliding(env, params);
  ASSERT_EQ(eces.size(), 3u);
  const Ece& top = eces.back();
  EXPECT_EQ(top.modes, core::ContactModes({core::ContactMode::kAway}));
  const double h = params.slab_half_thickness_m;
  const Eigen::Vector3d top_center(0.3, 0.1, 0.2);
  EXPECT_TRUE(top.obb.Contains(top_center + Eigen::Vector3d(0, 0, 0.001)));
  EXPECT_TRUE(top.obb.Contains(top_center + Eigen::Vector3d(0, 0, 2 * h - 0.001)));
  EXPECT_FALSE(top.obb.Contains(top_center - Eigen::Vector3d(0, 0, 0.01)));
  EXPECT_FALSE(top.obb.Contains(top_center + Eigen::Vector3d(0, 0, 2 * h + 0.01)));
  // Over the top face: 4.9 cm along the box's x, 2.9 cm along its y, not 5.1 / 3.1 cm.
  const Eigen::Vector3d above = top_center + Eigen::Vector3d(0, 0, h);
  EXPECT_TRUE(top.obb.Contains(above + 0.049 * yaw.col(0) + 0.029 * yaw.col(1)));
  EXPECT_FALSE(top.obb.Contains(above + 0.051 * yaw.col(0)));
  EXPECT_FALSE(top.obb.Contains(above + 0.031 * yaw.col(1)));
  const Eigen::Quaterniond palm_down(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));
  EXPECT_TRUE(top.orientations.ContainsRotation(palm_down));
  EXPECT_TRUE(top.orientations.ContainsRotation(palm_down * Eigen::Quaterniond(yaw)));
  EXPECT_NEAR((top.wrench.force_N - params.contact_force_N * Eigen::Vector3d::UnitZ()).norm(), 0.0,
              1e-12);
  // The table's slabs: palm on the table ({away}) and on the 20 cm box ({caged}).
  EXPECT_TRUE(eces[0].obb.Contains({0.2, -0.2, 0.001}));
  EXPECT_TRUE(eces[1].obb.Contains({0.2, -0.2, 0.2 + 0.001}));
  EXPECT_EQ(eces[1].modes, core::ContactModes({core::ContactMode::kCaged}));
}

// Features of a 64 × 48 camera at the W origin (fx = fy = 50 px) looking along +z: every pixel
// measured, at the depth depth_of_column(u) [m].
template <typename DepthOfColumn>
perception::SceneFeatures WallFeatures(DepthOfColumn depth_of_column) {
  perception::SceneFeatures features;
  features.intrinsics.width = 64;
  features.intrinsics.height = 48;
  features.intrinsics.fx = features.intrinsics.fy = 50.0;
  features.intrinsics.cx = 31.5;
  features.intrinsics.cy = 23.5;
  for (int v = 0; v < 48; ++v) {
    for (int u = 0; u < 64; ++u) {
      const float z = depth_of_column(u);
      features.points_C.push_back(Eigen::Vector3f(static_cast<float>((u - 31.5) / 50.0 * z),
                                                  static_cast<float>((v - 23.5) / 50.0 * z), z));
    }
  }
  return features;
}

// Visible free space for PositioningStartsAt: a 64 × 48 camera at the W origin looking along
// +z at a wall 2 m away (every pixel measured at z = 2). A hand 1 m in front of the wall is in
// free space; 1.995 m (closer to the wall than the 1 cm margin plus one growth step) and 2.5 m
// (behind it) are not, nor is a point the camera does not see.
TEST(EceTest, PositioningStartsWhereTheCameraSeesFreeSpace) {
  const perception::SceneFeatures features = WallFeatures([](int) { return 2.0f; });
  Environment env;
  env.features = &features;
  const EceParams params;
  EXPECT_TRUE(PositioningStartsAt(env, {0.1, -0.1, 1.0}, params));
  EXPECT_TRUE(PositioningStartsAt(env, {0.0, 0.0, 2.0 - params.free_space_step_m - 0.02}, params));
  EXPECT_FALSE(PositioningStartsAt(env, {0.0, 0.0, 1.995}, params));
  EXPECT_FALSE(PositioningStartsAt(env, {0.0, 0.0, 2.5}, params));
  EXPECT_FALSE(PositioningStartsAt(env, {3.0, 0.0, 1.0}, params));   // outside the image
  EXPECT_FALSE(PositioningStartsAt(env, {0.0, 0.0, -1.0}, params));  // behind the camera
  // ExtractPositioning grows its box from such a start, and none from the others.
  EXPECT_EQ(ExtractPositioning(env, {0.1, -0.1, 1.0}, params).size(), 1u);
  EXPECT_TRUE(ExtractPositioning(env, {0.0, 0.0, 2.5}, params).empty());
}

// The free-space box grows from the hand until each face meets a depth measurement: against a
// brute-force check of every grid point (the start plus multiples of the step) with the
// definition itself (in front of the depth the camera measures there by the margin), all grid
// points in the box are free, and each face that stopped short of the size limit has a point in
// the next slice that is not; from 144 starts. The scene: a wall 2 m away, and a pillar 1.2 m
// away seen in image columns 44-53 (the box first grows toward the camera, down to 0.2 m where
// the view is 25 cm wide, so the image border bounds it sideways before the pillar can).
TEST(EceTest, PositioningGrowsUntilEachFaceMeetsADepthMeasurement) {
  const perception::SceneFeatures features =
      WallFeatures([](int u) { return u >= 44 && u < 54 ? 1.2f : 2.0f; });
  Environment env;
  env.features = &features;
  EceParams params;
  params.free_space_max_half_extent_m = 1.0;
  const double step = params.free_space_step_m;
  auto free = [&](const Eigen::Vector3d& p) {
    const std::optional<Eigen::Vector2i> pixel = features.intrinsics.PixelOf(p);
    return pixel && p.z() < features.points_C[features.intrinsics.IndexOf(*pixel)].z() -
                                params.free_space_margin_m;
  };
  const int limit = static_cast<int>(std::lround(params.free_space_max_half_extent_m / step));
  int boxes = 0;
  // 144 starts off the 2 cm grid and each other's grids.
  for (int a = 0; a < 12; ++a) {
    for (int b = 0; b < 12; ++b) {
      const Eigen::Vector3d start(-0.13 + 0.0213 * a, -0.11 + 0.0187 * b, 1.1);
      const std::vector<Ece> eces = ExtractPositioning(env, start, params);
      if (eces.empty()) continue;
      ++boxes;
      const Eigen::Vector3d lo = eces[0].obb.center() - eces[0].obb.half_extents();
      const Eigen::Vector3d hi = eces[0].obb.center() + eces[0].obb.half_extents();
      Eigen::Vector3i first = Eigen::Vector3i::Zero();  // grid indices of lo and hi
      Eigen::Vector3i last = Eigen::Vector3i::Zero();
      for (int k = 0; k < 3; ++k) {
        first[k] = static_cast<int>(std::lround((lo[k] - start[k]) / step));
        last[k] = static_cast<int>(std::lround((hi[k] - start[k]) / step));
        ASSERT_NEAR(lo[k], start[k] + first[k] * step, 1e-9);
        ASSERT_NEAR(hi[k], start[k] + last[k] * step, 1e-9);
      }
      auto grid = [&](int i, int j, int k) {
        return Eigen::Vector3d(start.x() + step * i, start.y() + step * j, start.z() + step * k);
      };
      bool all_free = true;
      for (int i = first[0]; i <= last[0]; ++i)
        for (int j = first[1]; j <= last[1]; ++j)
          for (int k = first[2]; k <= last[2]; ++k) all_free = all_free && free(grid(i, j, k));
      EXPECT_TRUE(all_free) << "start " << start.transpose();
      // Each face: the next slice out holds a point that is not free, unless the face is at
      // the size limit.
      for (int axis = 0; axis < 3; ++axis) {
        for (int side : {-1, 1}) {
          const int at = side > 0 ? last[axis] : first[axis];
          if (std::abs(at) >= limit) continue;
          bool blocked = false;
          Eigen::Vector3i from = first, to = last;
          from[axis] = to[axis] = at + side;
          for (int i = from[0]; i <= to[0]; ++i)
            for (int j = from[1]; j <= to[1]; ++j)
              for (int k = from[2]; k <= to[2]; ++k) blocked = blocked || !free(grid(i, j, k));
          EXPECT_TRUE(blocked) << "start " << start.transpose() << " axis " << axis << " side "
                               << side;
        }
      }
      // The wall stops +z, 1 cm (the margin) in front of it.
      EXPECT_LT(hi.z(), 2.0 - params.free_space_margin_m);
      EXPECT_GT(hi.z(), 2.0 - params.free_space_margin_m - 2 * step);
    }
  }
  EXPECT_GT(boxes, 100);
}

}  // namespace
}  // namespace ecgrasp::ece
