#include "ecgrasp/scene/scene_generator.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ecgrasp/core/obb.h"
#include "ecgrasp/scene/renderer.h"
#include "ecgrasp/scene/scene.h"

namespace ecgrasp::scene {
namespace {

constexpr std::uint64_t kSeed = 20150526;
constexpr int kCount = 30;

const std::vector<Scene>& Scenes() {
  static const std::vector<Scene> scenes = GenerateClutterScenes(kCount, kSeed);
  return scenes;
}

std::string Kind(const Scene& scene) { return scene.name.substr(0, scene.name.find('_')); }

// Index of the axis of `R` that is vertical (|R(2, k)| = 1 within `tolerance`), or -1.
int VerticalAxis(const Eigen::Matrix3d& R, double tolerance) {
  for (int k = 0; k < 3; ++k) {
    if (std::abs(std::abs(R(2, k)) - 1.0) <= tolerance) return k;
  }
  return -1;
}

// The box primitive whose top face holds the object's bottom face (within 1 mm) and whose top
// rectangle contains the object's center xy; its index, or nullopt. Computed here from the
// primitives' poses alone, independently of CheckStaticStability.
std::optional<size_t> SupportOf(const Scene& scene) {
  const Eigen::Matrix3d& R_WO = scene.object.X_WO.linear();
  const int k_object = VerticalAxis(R_WO, 1e-9);
  if (k_object < 0) return std::nullopt;
  const Eigen::Vector3d p_WO = scene.object.X_WO.translation();
  const double bottom_z = p_WO.z() - 0.5 * scene.object.extents_m[k_object];
  for (size_t i = 0; i < scene.primitives.size(); ++i) {
    const Primitive& p = scene.primitives[i];
    if (p.type != PrimitiveType::kBox) continue;
    const int k = VerticalAxis(p.X_WP.linear(), 1e-9);
    if (k < 0) continue;
    const double top_z = p.X_WP.translation().z() + 0.5 * p.extents_m[k];
    if (std::abs(top_z - bottom_z) > 1e-3) continue;
    const Eigen::Vector3d p_PO = p.X_WP.inverse() * p_WO;
    bool inside = true;
    for (int j = 0; j < 3; ++j) {
      if (j != k && std::abs(p_PO[j]) > 0.5 * p.extents_m[j]) inside = false;
    }
    if (inside) return i;
  }
  return std::nullopt;
}

// The object box shrunk by 1 mm against every primitive's bounding box, by exact polytope
// intersection (core::Intersect enumerates vertices; it does not use the separating axes of
// Obb::Overlaps, which the generator and CheckStaticStability use). Names the first primitive
// penetrated, or "".
std::string PenetratedPrimitive(const Scene& scene) {
  const Eigen::Vector3d half = 0.5 * scene.object.extents_m - Eigen::Vector3d::Constant(0.001);
  const core::Obb inner(scene.object.X_WO.translation(), scene.object.X_WO.linear(), half);
  for (const Primitive& p : scene.primitives) {
    if (p.type == PrimitiveType::kPlane) {
      const Eigen::Isometry3d X_PW = p.X_WP.inverse();
      for (const Eigen::Vector3d& corner : inner.Corners()) {
        if ((X_PW * corner).z() < 0.0) return p.name;
      }
      continue;
    }
    const Eigen::Vector3d bounds_half =
        p.type == PrimitiveType::kBox ? Eigen::Vector3d(0.5 * p.extents_m)
                                      : Eigen::Vector3d(p.radius_m, p.radius_m, 0.5 * p.length_m);
    const core::Obb bounds(p.X_WP.translation(), p.X_WP.linear(), bounds_half);
    if (core::Intersect(inner, bounds)) return p.name;
  }
  return "";
}

std::array<Eigen::Vector3d, 8> ObjectCorners(const Scene& scene) {
  std::array<Eigen::Vector3d, 8> corners;
  const Eigen::Vector3d half = 0.5 * scene.object.extents_m;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d s((i & 1) ? 1.0 : -1.0, (i & 2) ? 1.0 : -1.0, (i & 4) ? 1.0 : -1.0);
    corners[static_cast<size_t>(i)] = scene.object.X_WO * s.cwiseProduct(half).eval();
  }
  return corners;
}

TEST(SceneGeneratorTest, EveryObjectRestsFlatOnASupportAndPenetratesNothing) {
  ASSERT_EQ(Scenes().size(), static_cast<size_t>(kCount));
  for (const Scene& scene : Scenes()) {
    SCOPED_TRACE(scene.name);
    const std::optional<size_t> support = SupportOf(scene);
    ASSERT_TRUE(support.has_value()) << "no box top face under the object";
    EXPECT_NE(scene.primitives[*support].label, "floor");
    EXPECT_EQ(PenetratedPrimitive(scene), "");
    EXPECT_EQ(CheckStaticStability(scene), "");
    const Eigen::Vector3d& e = scene.object.extents_m;
    EXPECT_GE(e.minCoeff(), 0.04 - 1e-12);
    EXPECT_LE(e.maxCoeff(), 0.25 + 1e-12);
    EXPECT_GT(scene.object.mass_kg, 0.0);
  }
}

TEST(SceneGeneratorTest, CameraSeesTheObjectFromAbove) {
  for (const Scene& scene : Scenes()) {
    SCOPED_TRACE(scene.name);
    const core::CameraIntrinsics& k = scene.camera.intrinsics;
    EXPECT_EQ(k.width, 320);
    EXPECT_EQ(k.height, 240);
    const Eigen::Isometry3d X_CW = scene.camera.X_WC.inverse();
    for (const Eigen::Vector3d& p_W : ObjectCorners(scene)) {
      const Eigen::Vector3d p_C = X_CW * p_W;
      ASSERT_GT(p_C.z(), 0.1) << "object corner behind the camera";
      const double u = k.fx * p_C.x() / p_C.z() + k.cx;
      const double v = k.fy * p_C.y() / p_C.z() + k.cy;
      EXPECT_GE(u, 0.0);
      EXPECT_LE(u, k.width - 1.0);
      EXPECT_GE(v, 0.0);
      EXPECT_LE(v, k.height - 1.0);
    }
    const Eigen::Vector3d sight = scene.object.X_WO.translation() - scene.camera.X_WC.translation();
    EXPECT_GE(sight.norm(), 0.8 - 1e-9);
    EXPECT_LE(sight.norm(), 1.8 + 1e-9);
    const double depression_deg = std::atan2(-sight.z(), sight.head<2>().norm()) * 180.0 / M_PI;
    EXPECT_GE(depression_deg, 30.0 - 1e-6);
    EXPECT_LE(depression_deg, 70.0 + 1e-6);
    // A proper optical frame: rotation, image x horizontal (no roll).
    const Eigen::Matrix3d& R_WC = scene.camera.X_WC.linear();
    EXPECT_TRUE((R_WC.transpose() * R_WC).isIdentity(1e-9));
    EXPECT_NEAR(R_WC.determinant(), 1.0, 1e-9);
    EXPECT_NEAR(R_WC.col(0).z(), 0.0, 1e-9);
    EXPECT_LT(R_WC.col(1).z(), 0.0) << "image y must point down";
  }
}

// Rendered through the sensor model, every generated object is seen: at least 50 pixels of
// the label image are the object's, and most of them have a valid depth.
TEST(SceneGeneratorTest, EveryObjectIsVisibleInTheRenderedImage) {
  for (const Scene& scene : Scenes()) {
    const RenderedFrame frame = Render(scene);
    const auto object_label = static_cast<std::uint16_t>(scene.primitives.size() + 1);
    int seen = 0;
    int measured = 0;
    for (size_t i = 0; i < frame.labels.size(); ++i) {
      if (frame.labels[i] != object_label) continue;
      ++seen;
      measured += frame.depth[i] > 0;
    }
    EXPECT_GE(seen, 50) << scene.name;
    EXPECT_GE(measured, seen / 2) << scene.name;
  }
}

TEST(SceneGeneratorTest, RobotBaseStandsAtTheOriginOnTheFloorWithinReach) {
  for (const Scene& scene : Scenes()) {
    SCOPED_TRACE(scene.name);
    const Eigen::Vector3d p_WB = scene.X_WRobotBase.translation();
    EXPECT_NEAR(p_WB.head<2>().norm(), 0.0, 1e-9);
    EXPECT_NEAR(scene.X_WRobotBase.linear().col(2).z(), 1.0, 1e-12);
    int bases = 0;
    for (const Primitive& p : scene.primitives) {
      if (p.label != "robot_base") continue;
      ++bases;
      ASSERT_EQ(p.type, PrimitiveType::kBox);
      const Eigen::Vector3d top_center = p.X_WP * Eigen::Vector3d(0, 0, 0.5 * p.extents_m.z());
      EXPECT_TRUE(top_center.isApprox(p_WB, 1e-9));
      EXPECT_NEAR(p.X_WP.translation().z() - 0.5 * p.extents_m.z(), 0.0, 1e-9);
    }
    EXPECT_EQ(bases, 1);
    // The object is within a WAM's reach: 0.45-0.70 m in front of the base (along its x), its
    // support 0-20 cm above the pedestal's top (or the pedestal at its 0.3 m minimum).
    const Eigen::Vector3d p_BO = scene.X_WRobotBase.inverse() * scene.object.X_WO.translation();
    EXPECT_GE(p_BO.head<2>().norm(), 0.45 - 1e-9);
    EXPECT_LE(p_BO.head<2>().norm(), 0.70 + 1e-9);
    EXPECT_GT(p_BO.x(), 0.0);
    const double support_above_top = p_BO.z() - 0.5 * scene.object.extents_m.z();
    EXPECT_LE(support_above_top, 0.2 + 1e-9);
    if (p_WB.z() > 0.3 + 1e-9) {
      EXPECT_GE(support_above_top, -1e-9);
    }
    // Nothing stands over the pedestal's footprint up to 2.5 m.
    for (const Primitive& p : scene.primitives) {
      if (p.label == "robot_base" || p.type == PrimitiveType::kPlane) continue;
      for (double z = p_WB.z() + 0.05; z < 2.5; z += 0.05) {
        const Eigen::Vector3d local = p.X_WP.inverse() * Eigen::Vector3d(p_WB.x(), p_WB.y(), z);
        const bool inside =
            p.type == PrimitiveType::kBox
                ? ((local.cwiseAbs() - 0.5 * p.extents_m).array() < 0).all()
                : local.head<2>().norm() < p.radius_m && std::abs(local.z()) < 0.5 * p.length_m;
        EXPECT_FALSE(inside) << p.name << " above the base at z " << z;
      }
    }
  }
}

TEST(SceneGeneratorTest, KindsNamesAndVariety) {
  std::map<std::string, int> kinds;
  std::set<std::string> names;
  int near_border = 0;
  int far_from_border = 0;
  int cylinders = 0;
  int walls = 0;
  for (size_t i = 0; i < Scenes().size(); ++i) {
    const Scene& scene = Scenes()[i];
    ++kinds[Kind(scene)];
    names.insert(scene.name);
    char expected[32];
    std::snprintf(expected, sizeof(expected), "_%03zu", i);
    EXPECT_EQ(scene.name.substr(scene.name.find('_')), expected);
    std::set<std::string> primitive_names;
    for (const Primitive& p : scene.primitives) {
      EXPECT_TRUE(primitive_names.insert(p.name).second) << scene.name << ": " << p.name;
      if (p.type == PrimitiveType::kCylinder) ++cylinders;
      if (p.label == "wall") ++walls;
    }
    EXPECT_GE(scene.primitives.size(), 8u) << scene.name << " is hardly cluttered";
    // Distance from the object's footprint to the nearest border of its support's top face.
    const std::optional<size_t> support = SupportOf(scene);
    ASSERT_TRUE(support.has_value());
    const Primitive& s = scene.primitives[*support];
    const Eigen::Isometry3d X_SO = s.X_WP.inverse() * scene.object.X_WO;
    const Eigen::Vector3d half_S = X_SO.linear().cwiseAbs() * (0.5 * scene.object.extents_m);
    const double gap =
        std::min({0.5 * s.extents_m.x() - std::abs(X_SO.translation().x()) - half_S.x(),
                  0.5 * s.extents_m.y() - std::abs(X_SO.translation().y()) - half_S.y()});
    EXPECT_GE(gap, -1e-9) << scene.name << ": footprint leaves the support";
    if (gap < 0.06) ++near_border;
    if (gap > 0.10) ++far_from_border;
  }
  EXPECT_EQ(kinds["desk"], 10);
  EXPECT_EQ(kinds["shelf"], 10);
  EXPECT_EQ(kinds["kitchen"], 10);
  EXPECT_EQ(names.size(), static_cast<size_t>(kCount));
  EXPECT_GE(near_border, 5) << "objects near edges and walls";
  EXPECT_GE(far_from_border, 2) << "objects in the open";
  EXPECT_GE(cylinders, 30);
  EXPECT_GE(walls, 15);
}

TEST(SceneGeneratorTest, SameSeedSameTextOtherSeedOtherScenes) {
  const std::vector<Scene> again = GenerateClutterScenes(kCount, kSeed);
  const std::vector<Scene> other = GenerateClutterScenes(kCount, kSeed + 1);
  std::set<std::string> texts;
  for (int i = 0; i < kCount; ++i) {
    const std::string text = FormatScene(Scenes()[static_cast<size_t>(i)]);
    EXPECT_EQ(text, FormatScene(again[static_cast<size_t>(i)])) << i;
    EXPECT_NE(text, FormatScene(other[static_cast<size_t>(i)])) << i;
    texts.insert(text);
  }
  EXPECT_EQ(texts.size(), static_cast<size_t>(kCount));

  const Scene a = GenerateClutterScene(ClutterSceneKind::kBookshelf, 5);
  const Scene b = GenerateClutterScene(ClutterSceneKind::kBookshelf, 5);
  const Scene c = GenerateClutterScene(ClutterSceneKind::kBookshelf, 6);
  EXPECT_EQ(a.name, "shelf_5");
  EXPECT_EQ(a.seed, 5u);
  EXPECT_EQ(FormatScene(a), FormatScene(b));
  EXPECT_NE(FormatScene(a), FormatScene(c));
}

TEST(SceneGeneratorTest, WrittenScenesParseBack) {
  for (const Scene& scene : Scenes()) {
    const std::string text = FormatScene(scene);
    Scene parsed;
    ASSERT_NO_THROW(parsed = ParseScene(text, scene.name)) << text;
    EXPECT_EQ(parsed.primitives.size(), scene.primitives.size());
    EXPECT_TRUE(parsed.object.X_WO.isApprox(scene.object.X_WO, 1e-9));
  }
}

TEST(SceneGeneratorTest, OptionsAreValidated) {
  SceneGeneratorOptions options;
  std::string error;
  EXPECT_TRUE(options.IsValid(&error)) << error;

  options.min_items_per_support = 5;
  options.max_items_per_support = 2;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("max_items_per_support"), std::string::npos) << error;
  EXPECT_THROW(GenerateClutterScene(ClutterSceneKind::kOfficeDesk, 1, options),
               std::invalid_argument);
  EXPECT_THROW(GenerateClutterScenes(3, 1, options), std::invalid_argument);

  options = {};
  options.near_edge_probability = 0.7;
  options.near_wall_probability = 0.7;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("near_wall_probability"), std::string::npos) << error;

  options = {};
  options.max_camera_depression_rad = 2.0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("depression"), std::string::npos) << error;

  options = {};
  options.intrinsics.fx = -1.0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("intrinsics"), std::string::npos) << error;

  options = {};
  options.min_object_extent_m = 0.0;
  EXPECT_FALSE(options.IsValid(nullptr));
}

TEST(SceneGeneratorTest, BadArgumentsThrow) {
  EXPECT_THROW(GenerateClutterScene(static_cast<ClutterSceneKind>(7), 1), std::invalid_argument);
  EXPECT_THROW(ToString(static_cast<ClutterSceneKind>(-1)), std::invalid_argument);
  EXPECT_THROW(GenerateClutterScenes(-1, 1), std::invalid_argument);
  EXPECT_TRUE(GenerateClutterScenes(0, 1).empty());
  EXPECT_EQ(ToString(ClutterSceneKind::kOfficeDesk), "desk");
  EXPECT_EQ(ToString(ClutterSceneKind::kBookshelf), "shelf");
  EXPECT_EQ(ToString(ClutterSceneKind::kKitchenCounter), "kitchen");
}

TEST(SceneGeneratorTest, ImpossiblePlacementThrowsRuntimeError) {
  // A 1 m × 1 m footprint fits on no desk (at most 0.85 m deep).
  SceneGeneratorOptions options;
  options.min_object_extent_m = 1.0;
  options.max_object_length_m = 1.0;
  options.max_object_width_m = 1.0;
  options.max_object_height_m = 1.0;
  options.max_object_attempts = 3;
  ASSERT_TRUE(options.IsValid());
  EXPECT_THROW(GenerateClutterScene(ClutterSceneKind::kOfficeDesk, 1, options), std::runtime_error);
}

}  // namespace
}  // namespace ecgrasp::scene
