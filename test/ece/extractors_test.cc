#include "ecgrasp/ece/extractors.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ecgrasp/perception/extract_features.h"
#include "ecgrasp/scene/renderer.h"
#include "ecgrasp/scene/scene.h"
#include "ecgrasp/scene/scene_generator.h"
#include "scene/table_edge_clutter.h"

namespace ecgrasp::ece {
namespace {

// The banana scene, perceived: features and the environment built on them.
struct Perceived {
  perception::SceneFeatures features;
  Environment env;
  Eigen::Vector3d above_object_W = Eigen::Vector3d::Zero();
};

const Perceived& Banana() {
  static const Perceived* perceived = [] {
    auto* p = new Perceived;
    const scene::Scene s =
        scene::ReadSceneFile(std::string(ECGRASP_DATA_DIR) + "/scenes/banana/scene.json");
    const scene::RenderedFrame frame = scene::Render(s);
    p->features = perception::ExtractFeatures(
        perception::DepthImage::FromUnits(frame.intrinsics, frame.depth));
    const EceParams params;
    p->env = MakeEnvironment(
        p->features, s.camera.X_WC,
        core::Obb(s.object.X_WO.translation(), s.object.X_WO.linear(), 0.5 * s.object.extents_m),
        false, params.support_max_tilt_rad, params.rectangle_cell_m);
    p->above_object_W = s.object.X_WO.translation() + Eigen::Vector3d(0.0, 0.0, 0.25);
    return p;
  }();
  return *perceived;
}

// The same ECE (ids aside): kind, box, orientations, wrench and modes.
void ExpectSame(const Ece& a, const Ece& b) {
  EXPECT_EQ(a.kind, b.kind);
  EXPECT_TRUE(a.obb.center().isApprox(b.obb.center()));
  EXPECT_TRUE(a.obb.half_extents().isApprox(b.obb.half_extents()));
  EXPECT_TRUE(a.obb.rotation().isApprox(b.obb.rotation()));
  EXPECT_TRUE(a.orientations == b.orientations);
  EXPECT_EQ(a.wrench.AsVector(), b.wrench.AsVector());
  EXPECT_TRUE(a.modes == b.modes);
}

// ExtractEces and WithPositioning against the six extractors called one by one and joined:
// positioning, caging, sliding, surface, wall, edge, numbered 0, 1, ….
TEST(ExtractorsTest, ExtractEcesIsTheSixExtractorsInOrderNumberedFromZero) {
  const Perceived& b = Banana();
  const EceParams params;
  std::vector<Ece> expected;
  for (const std::vector<Ece>& part :
       {ExtractPositioning(b.env, b.above_object_W, params), ExtractCaging(b.env, params),
        ExtractSliding(b.env, params), ExtractSurfaceGrasps(b.env, params),
        ExtractWallGrasps(b.env, params), ExtractEdgeGrasps(b.env, params)}) {
    expected.insert(expected.end(), part.begin(), part.end());
  }
  ASSERT_GT(expected.size(), 10u);
  ASSERT_EQ(expected.front().kind, EceKind::kPositioning);  // the pose is in free space
  const std::vector<Ece> all = ExtractEces(b.env, b.above_object_W, params);
  ASSERT_EQ(all.size(), expected.size());
  for (size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(all[i].id, static_cast<int>(i));
    ExpectSame(all[i], expected[i]);
  }
  // Another pose: the hand-independent five reused, the positioning ECE grown from it.
  const std::vector<Ece> rest = ExtractHandIndependentEces(b.env, params);
  ASSERT_EQ(rest.size(), expected.size() - 1);
  const Eigen::Vector3d higher = b.above_object_W + Eigen::Vector3d(0.0, 0.0, 0.1);
  const std::vector<Ece> moved = WithPositioning(b.env, higher, params, rest);
  const std::vector<Ece> positioning = ExtractPositioning(b.env, higher, params);
  ASSERT_EQ(positioning.size(), 1u);
  ASSERT_EQ(moved.size(), expected.size());
  ExpectSame(moved[0], positioning[0]);
  for (size_t i = 0; i < moved.size(); ++i) {
    EXPECT_EQ(moved[i].id, static_cast<int>(i));
    if (i > 0) ExpectSame(moved[i], expected[i]);
  }
  // A pose not in visible free space (inside the table): no positioning ECE, the rest from 0.
  const Eigen::Vector3d in_table = b.above_object_W - Eigen::Vector3d(0.0, 0.0, 0.6);
  const std::vector<Ece> blocked = WithPositioning(b.env, in_table, params, rest);
  ASSERT_EQ(blocked.size(), rest.size());
  EXPECT_EQ(blocked.front().id, 0);
  EXPECT_NE(blocked.front().kind, EceKind::kPositioning);
}

// The object is pushed ({caged}) only along surfaces it can get to and rest on: tilted from the
// world's horizontal (the banana scene's camera pose gives z up) by at most
// support_max_tilt_rad, and level with its support within support_max_step_m. Walls, the
// curtain and the amplifier's sides keep only the hand alone ({away}), and so do the tops of
// the amplifier and the other boxes. Judged here from each slab's own plane against the
// object box's lowest point in W (not the support segment the rule uses): clearly level
// surfaces (within 1 cm) must be caged, clearly stepped ones (over 2 cm) not.
TEST(ExtractorsTest, CagedSlidingOnlyOnSurfacesTheObjectCanReach) {
  const Perceived& b = Banana();
  const EceParams params;
  const double cos_max = std::cos(params.support_max_tilt_rad);
  const core::Obb& object = b.env.object_W;
  const double bottom_z = object.center().z() - object.HalfExtentAlong(Eigen::Vector3d::UnitZ());
  const double object_height = 2.0 * object.HalfExtentAlong(Eigen::Vector3d::UnitZ());
  int away_tilted = 0, away_stepped = 0, away_level = 0;
  std::vector<Eigen::Vector3d> caged_on, level_away_on;  // the surface point under each slab
  for (const Ece& e : ExtractSliding(b.env, params)) {
    const Eigen::Vector3d n = e.obb.rotation().col(2);  // the slab's thin axis
    const bool is_caged = e.modes.Contains(core::ContactMode::kCaged);
    if (n.z() < cos_max) {
      EXPECT_FALSE(is_caged) << "caged sliding on a surface tilted "
                             << std::acos(std::clamp(n.z(), -1.0, 1.0)) << " rad";
      ++away_tilted;
      continue;
    }
    // The slab lies its lift above the surface: the palm on the surface or on the object.
    const double lift = params.slab_half_thickness_m + (is_caged ? object_height : 0.0);
    const Eigen::Vector3d p = e.obb.center() - lift * n;
    const Eigen::Vector3d d = object.center() - p;
    const double step = p.z() + (n.x() * d.x() + n.y() * d.y()) / -n.z() - bottom_z;
    if (is_caged) {
      EXPECT_LE(std::abs(step), 0.02) << "caged sliding on a surface " << step << " m off";
      caged_on.push_back(p);
    } else if (std::abs(step) > 0.02) {
      ++away_stepped;
    } else if (std::abs(step) < 0.01) {
      ++away_level;
      level_away_on.push_back(p);
    }
  }
  EXPECT_GT(away_tilted, 3);   // the scene has walls: the tilt rule is exercised
  EXPECT_GT(away_stepped, 3);  // and box tops beside the object: the step rule is exercised
  // Every clearly level surface (the object's support among them) keeps its {caged} slab.
  EXPECT_GT(away_level, 0);
  for (const Eigen::Vector3d& p : level_away_on) {
    bool found = false;
    for (const Eigen::Vector3d& q : caged_on) found |= (p - q).norm() < 0.005;
    EXPECT_TRUE(found) << "no caged slab on the level surface at " << p.transpose();
  }
}

// table_edge with clutter beside the object on the table: a 12 cm box and a 3 cm "keyboard".
// The object cannot be pushed up onto either, so no ECE may use their tops: no {caged} slab
// and no edge grasp at their height (ground truth: the tops' heights from the scene file),
// while the table's own rims keep their edge grasps. With the step rule switched off
// (support_max_step_m = 1 m) both tops get them, so the test exercises the rule.
TEST(ExtractorsTest, NoGraspOnClutterTopsTheObjectCannotBePushedOnto) {
  const scene::Scene s = test::TableEdgeWithClutter(/*keyboard=*/true);
  const double table_top = test::kTableEdgeTop;
  const double box_top = test::kClutterBoxTop;
  const double keyboard_top = test::kKeyboardTop;
  const scene::RenderedFrame frame = scene::Render(s);
  const perception::SceneFeatures features =
      perception::ExtractFeatures(perception::DepthImage::FromUnits(frame.intrinsics, frame.depth));
  const core::Obb object(s.object.X_WO.translation(), s.object.X_WO.linear(),
                         0.5 * s.object.extents_m);
  const double object_height = s.object.extents_m.z();

  // Counts per height of the surface an ECE uses: the table's, the box's or the keyboard's.
  struct Counts {
    int caged_table = 0, caged_clutter = 0, edge_table = 0, edge_clutter = 0;
  };
  auto count = [&](const EceParams& params) {
    const Environment env = MakeEnvironment(features, s.camera.X_WC, object, false,
                                            params.support_max_tilt_rad, params.rectangle_cell_m);
    Counts c;
    auto on = [&](double z, double top) { return std::abs(z - top) < 0.01; };
    for (const Ece& e : ExtractHandIndependentEces(env, params)) {
      const Eigen::Vector3d n = e.obb.rotation().col(2);
      if (e.kind == EceKind::kSliding && e.modes.Contains(core::ContactMode::kCaged)) {
        const double z = (e.obb.center() - (object_height + params.slab_half_thickness_m) * n).z();
        if (on(z, table_top)) ++c.caged_table;
        if (on(z, box_top) || on(z, keyboard_top)) ++c.caged_clutter;
      }
      if (e.kind == EceKind::kEdgeGrasp) {
        // The box straddles the edge, its half height above it.
        const double z = e.obb.center().z() - e.obb.half_extents().z();
        if (on(z, table_top)) ++c.edge_table;
        if (on(z, box_top) || on(z, keyboard_top)) ++c.edge_clutter;
      }
    }
    return c;
  };
  const Counts with_rule = count(EceParams());
  EXPECT_GT(with_rule.caged_table, 0);
  EXPECT_GT(with_rule.edge_table, 0);
  EXPECT_EQ(with_rule.caged_clutter, 0);
  EXPECT_EQ(with_rule.edge_clutter, 0);
  EceParams no_rule;
  no_rule.support_max_step_m = 1.0;
  const Counts without = count(no_rule);
  EXPECT_GE(without.caged_clutter, 2);  // the box's and the keyboard's tops
  EXPECT_GT(without.edge_clutter, 0);
}

TEST(ExtractorsTest, InvalidParamsOrNoFeaturesThrow) {
  const Perceived& b = Banana();
  EceParams bad;
  bad.palm_half_size_m = -1.0;
  EXPECT_THROW(ExtractEces(b.env, b.above_object_W, bad), std::invalid_argument);
  EXPECT_THROW(ExtractHandIndependentEces(b.env, bad), std::invalid_argument);
  EXPECT_THROW(WithPositioning(b.env, b.above_object_W, bad, {}), std::invalid_argument);
  Environment empty;
  EXPECT_THROW(ExtractHandIndependentEces(empty, EceParams()), std::invalid_argument);
  // A free-space step so small that the box would grow for hours (1e-7 m: 6 million steps each
  // way) is refused; 100 steps each way are accepted.
  bad = EceParams();
  bad.free_space_step_m = 1e-7;
  std::string error;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_EQ(error, "free_space_step_m must be in [0.001, 1]");
  bad.free_space_step_m = 0.002;  // 300 steps to 0.6 m
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_EQ(error, "free_space_max_half_extent_m must be at most 100 free_space_step_m");
  EXPECT_THROW(WithPositioning(b.env, b.above_object_W, bad, {}), std::invalid_argument);
  bad.free_space_step_m = bad.free_space_max_half_extent_m / EceParams::kMaxFreeSpaceSteps;
  EXPECT_TRUE(bad.IsValid());
  // Every field is range-checked on both sides, naming it (these were accepted and gave plans).
  const std::pair<double EceParams::*, double> out_of_range[] = {
      {&EceParams::sliding_min_area_m2, -1.0},     {&EceParams::edge_approach_tilt_rad, -5.0},
      {&EceParams::wall_approach_tilt_rad, 100.0}, {&EceParams::palm_half_size_m, 1e300},
      {&EceParams::finger_reach_m, 1e300},         {&EceParams::max_caging_width_m, 1e300},
      {&EceParams::contact_force_N, 1e300},        {&EceParams::slab_half_thickness_m, 1e300},
      {&EceParams::free_space_margin_m, 1e300},    {&EceParams::rectangle_cell_m, 1e300},
  };
  for (const auto& [field, value] : out_of_range) {
    bad = EceParams();
    bad.*field = value;
    EXPECT_FALSE(bad.IsValid(&error)) << value;
    EXPECT_NE(error.find(" must be in "), std::string::npos) << error;
  }
}

// The banana box (0.2 x 0.04 x 0.04 m) is caged palm down closing across its 4 cm side either
// way round, and across its 20 cm side too while that fits max_caging_width_m (default 0.25).
TEST(ExtractorsTest, CagingClosesAcrossTheLongerSideOnlyWhenItFitsTheHand) {
  const Perceived& b = Banana();
  const Eigen::Matrix3d R_WO = b.env.object_W.rotation();  // banana: x is its long axis
  auto palm_down_closing_along = [](const Eigen::Vector3d& y) {
    Eigen::Matrix3d R;
    R.col(2) = -Eigen::Vector3d::UnitZ();
    R.col(1) = y;
    R.col(0) = R.col(1).cross(R.col(2));
    return Eigen::Quaterniond(R);
  };
  auto caging = [&](double max_width) {
    EceParams params;
    params.max_caging_width_m = max_width;
    const std::vector<Ece> eces = ExtractCaging(b.env, params);
    EXPECT_EQ(eces.size(), 1u);
    return eces.front();
  };
  for (const double sign : {1.0, -1.0}) {
    const Eigen::Quaterniond across_short = palm_down_closing_along(sign * R_WO.col(1));
    const Eigen::Quaterniond across_long = palm_down_closing_along(sign * R_WO.col(0));
    EXPECT_TRUE(caging(0.25).orientations.ContainsRotation(across_short));
    EXPECT_TRUE(caging(0.25).orientations.ContainsRotation(across_long));
    EXPECT_TRUE(caging(0.15).orientations.ContainsRotation(across_short));
    EXPECT_FALSE(caging(0.15).orientations.ContainsRotation(across_long));
  }
  EceParams bad;
  bad.max_caging_width_m = -0.1;
  std::string error;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_EQ(error, "max_caging_width_m must be in [0, 2]");
}

// Side grasps where the hand cannot come from above: in seed 1's shelf_013 the board over
// the object leaves 17 cm (ground truth: the scene file), less than the palm-down hand's 22 cm,
// so the faces the camera sees free space in front of get a side caging, a side contact on the
// board and a side surface grasp, their orientation sets disjoint from every other ECE's but
// positioning's (side pre-grasps lead only to side grasps). Without that board (and what stands
// on it) there is room above, and none.
TEST(ExtractorsTest, SideGraspsOnlyWhereTheHandCannotComeFromAbove) {
  scene::Scene s = scene::GenerateClutterSceneAt(13, 1);
  ASSERT_EQ(s.name, "shelf_013");
  const EceParams params;
  auto environment = [&](const scene::Scene& scene, perception::SceneFeatures* features) {
    const scene::RenderedFrame frame = scene::Render(scene);
    *features = perception::ExtractFeatures(
        perception::DepthImage::FromUnits(frame.intrinsics, frame.depth));
    return MakeEnvironment(*features, scene.camera.X_WC,
                           core::Obb(scene.object.X_WO.translation(), scene.object.X_WO.linear(),
                                     0.5 * scene.object.extents_m),
                           false, params.support_max_tilt_rad, params.rectangle_cell_m);
  };
  const double top = s.object.X_WO.translation().z() + 0.5 * s.object.extents_m.z();
  double board_above = 10.0;
  for (const scene::Primitive& p : s.primitives) {
    const double bottom = p.X_WP.translation().z() - 0.5 * p.extents_m.z();
    if (p.name.rfind("shelf_board", 0) == 0 && bottom > top)
      board_above = std::min(board_above, bottom);
  }
  ASSERT_LT(board_above - top, params.top_grasp_headroom_m);

  perception::SceneFeatures features;
  const Environment env = environment(s, &features);
  const std::vector<SideFace> faces = SideGraspFaces(env, params);
  ASSERT_FALSE(faces.empty());
  const std::vector<Ece> eces = ExtractHandIndependentEces(env, params);
  auto count = [&](EceKind kind) {
    return std::count_if(eces.begin(), eces.end(), [&](const Ece& e) { return e.kind == kind; });
  };
  EXPECT_EQ(count(EceKind::kCaging), 1 + static_cast<long>(faces.size()));
  EXPECT_EQ(count(EceKind::kSurfaceGrasp), 1 + static_cast<long>(faces.size()));
  // The side ECEs hold the face's rotation; no grasp, caging or sliding on a support (palm
  // down) that does not hold it meets them. (Sliding {away} on a wall, palm facing it, may.)
  const Eigen::Vector3d up = env.object_up_W();
  auto on_support = [&](const Ece& e) {
    return e.kind == EceKind::kSliding && e.wrench.force_N.normalized().dot(up) > 0.9;
  };
  for (const SideFace& face : faces) {
    EXPECT_LT(std::abs(face.normal_W.dot(up)), 1e-9);
    int side_caging = 0, side_grasp = 0, side_contact = 0;
    for (const Ece& e : eces) {
      if (!e.orientations.ContainsRotation(face.rotations.front())) continue;
      side_caging += e.kind == EceKind::kCaging ? 1 : 0;
      side_grasp += e.kind == EceKind::kSurfaceGrasp ? 1 : 0;
      side_contact += on_support(e) ? 1 : 0;
      for (const Ece& other : eces) {
        if (other.orientations.ContainsRotation(face.rotations.front())) continue;
        if (other.kind == EceKind::kSliding && !on_support(other)) continue;
        EXPECT_FALSE(e.orientations.Intersects(other.orientations))
            << ToString(e.kind) << " and " << ToString(other.kind);
      }
    }
    EXPECT_EQ(side_caging, 1);
    EXPECT_EQ(side_grasp, 1);
    EXPECT_EQ(side_contact, 1);  // the hand on its side coming down on the board
  }

  std::vector<scene::Primitive> kept;
  for (const scene::Primitive& p : s.primitives) {
    const double z = p.X_WP.translation().z();
    if (!(z > top + 0.1 && z < top + 0.4)) kept.push_back(p);
  }
  s.primitives = kept;
  perception::SceneFeatures open_features;
  EXPECT_TRUE(SideGraspFaces(environment(s, &open_features), params).empty());

  EceParams bad;
  bad.top_grasp_headroom_m = -0.1;
  std::string error;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_EQ(error, "top_grasp_headroom_m must be in [0, 2]");
}

// Without a camera pose, up is the normal of the largest segment under the box (within 30° of
// its z axis, plane within 3 cm of its lowest point), not of the nearest: here a 200-px face
// tilted 20° passes through the middle of the box's bottom (its lowest corner 1.7 cm away), the
// 5000-px table is 2 cm below the bottom, and a 50000-px plane 4 cm below is too far. A camera 45°
// above the table, the 10 cm box 1 m ahead.
TEST(ExtractorsTest, WithoutACameraPoseUpIsTheLargestSegmentUnderTheBox) {
  const Eigen::Vector3d up_C = Eigen::Vector3d(0.0, -1.0, -1.0).normalized();
  const Eigen::Matrix3d R_CO =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), up_C).toRotationMatrix();
  const core::Obb box_C(Eigen::Vector3d(0.0, 0.0, 1.0), R_CO, Eigen::Vector3d::Constant(0.05));
  const Eigen::Vector3d bottom_C = box_C.center() - 0.05 * up_C;
  auto segment = [&](const Eigen::Vector3d& n, double below_m, int pixels) {
    perception::PlanarSegment s;
    s.normal_C = n.normalized();
    s.offset_m = -s.normal_C.dot(bottom_C - below_m * up_C);
    s.centroid_C = bottom_C - below_m * up_C;
    s.pixel_count = pixels;
    return s;
  };
  const Eigen::Vector3d tilted =
      Eigen::AngleAxisd(20.0 * M_PI / 180.0, Eigen::Vector3d::UnitX()) * up_C;
  perception::SceneFeatures features;
  features.intrinsics = {320, 240, 285.2, 285.2, 159.5, 119.5, 0.001};
  features.segments = {segment(tilted, 0.0, 200), segment(up_C, 0.02, 5000),
                       segment(up_C, 0.04, 50000)};
  const EceParams params;
  auto up_of = [&](const perception::SceneFeatures& f) {
    const Environment env = MakeEnvironment(f, std::nullopt, box_C, true,
                                            params.support_max_tilt_rad, params.rectangle_cell_m);
    EXPECT_EQ(env.gravity_source, "support plane under the object");
    return Eigen::Vector3d(env.X_WC.linear().transpose() * Eigen::Vector3d::UnitZ());
  };
  EXPECT_GT(up_of(features).dot(up_C), std::cos(0.1 * M_PI / 180.0));
  features.segments.erase(features.segments.begin() + 1);  // the table unseen: the small face
  EXPECT_GT(up_of(features).dot(tilted), std::cos(0.1 * M_PI / 180.0));
}

}  // namespace
}  // namespace ecgrasp::ece
