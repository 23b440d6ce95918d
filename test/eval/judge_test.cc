#include "ecgrasp/eval/judge.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "ecgrasp/scene/renderer.h"
#include "scene/table_edge_clutter.h"

namespace ecgrasp::eval {
namespace {

using Eigen::Vector3d;

const std::string kScenes = std::string(ECGRASP_DATA_DIR) + "/scenes/";

struct Judged {
  scene::Scene scene;
  scene::GroundTruth truth;
  JudgeContext place;
};

Judged Prepare(scene::Scene s) {
  Judged j;
  j.scene = std::move(s);
  const scene::RenderedFrame frame = scene::Render(j.scene);
  j.truth = scene::ComputeGroundTruth(j.scene, frame);
  j.place = PrepareJudge(j.scene, j.truth, &frame);
  return j;
}

Judged Load(const std::string& name) {
  return Prepare(scene::ReadSceneFile(kScenes + name + "/scene.json"));
}

Eigen::Matrix3d Frame(const Vector3d& along, const Vector3d& up) {
  const Vector3d z = up.normalized();
  const Vector3d x = (along - along.dot(z) * z).normalized();
  Eigen::Matrix3d R;
  R << x, z.cross(x), z;
  return R;
}

// Grasp ECEs laid out as ecgrasp's extractors lay them out, built here from the scene file's
// numbers: an edge grasp's box straddles its edge p0–p1 (lift above it along the support
// normal n); a wall grasp's box lies on the support beside its edge, `away` from the wall.
ece::Ece EdgeGrasp(const Vector3d& p0, const Vector3d& p1, const Vector3d& n) {
  ece::Ece e;
  e.kind = ece::EceKind::kEdgeGrasp;
  const double lift = 0.065;
  e.obb = core::Obb(0.5 * (p0 + p1) + lift * n, Frame(p1 - p0, n),
                    Vector3d(0.5 * (p1 - p0).norm(), 0.13, lift));
  return e;
}

ece::Ece WallGrasp(const Vector3d& p0, const Vector3d& p1, const Vector3d& n,
                   const Vector3d& away) {
  ece::Ece e;
  e.kind = ece::EceKind::kWallGrasp;
  const double lift = 0.065, reach = 0.13;
  e.obb = core::Obb(0.5 * (p0 + p1) + reach * away + lift * n, Frame(p1 - p0, n),
                    Vector3d(0.5 * (p1 - p0).norm(), reach, lift));
  return e;
}

ece::Ece SurfaceGrasp(const scene::Scene& s) {
  ece::Ece e;
  e.kind = ece::EceKind::kSurfaceGrasp;
  e.obb = core::Obb(s.object.X_WO.translation(), Eigen::Matrix3d::Identity(),
                    Vector3d(0.02, 0.02, 0.02));
  return e;
}

const Vector3d kUp = Vector3d::UnitZ();
constexpr double kTableTop = 0.72;  // every shipped table: a 5 cm top centred at 0.695 m

// table_wall: the object stands on the table; the table–wall crease (x = 1.08 m, the wall's
// face) is a real wall; the table's front rim (x = 0.38 m) a real edge.
TEST(JudgeTest, RealWallAndEdgeOfTheSupport) {
  const Judged j = Load("table_wall");
  ASSERT_TRUE(j.place.support.has_value());
  const scene::GroundTruthFace& support = j.truth.faces[static_cast<size_t>(*j.place.support)];
  EXPECT_EQ(support.name, "table");
  EXPECT_GT(support.normal_W.z(), 0.99);
  EXPECT_TRUE(j.place.reachable[static_cast<size_t>(*j.place.support)]);
  for (std::size_t f = 0; f < j.truth.faces.size(); ++f) {
    if (j.truth.faces[f].name == "wall" || j.truth.faces[f].name == "floor") {
      EXPECT_FALSE(j.place.reachable[f]) << j.truth.faces[f].name;
    }
  }

  const GraspJudgement wall = JudgeGrasp(
      j.truth, j.place,
      WallGrasp({1.08, -0.3, kTableTop}, {1.08, 0.3, kTableTop}, kUp, -Vector3d::UnitX()));
  EXPECT_TRUE(wall.real) << wall.reason;
  EXPECT_NE(wall.reason.find("table / wall"), std::string::npos) << wall.reason;
  ASSERT_GE(wall.edge, 0);
  const scene::GroundTruthEdge& e = j.truth.edges[static_cast<size_t>(wall.edge)];
  EXPECT_NEAR(e.p0_W.x(), 1.08, 1e-6);
  EXPECT_NEAR(e.p0_W.z(), kTableTop, 1e-6);

  // 15 cm short of the wall: no concave edge there.
  const GraspJudgement short_of_it = JudgeGrasp(
      j.truth, j.place,
      WallGrasp({0.93, -0.3, kTableTop}, {0.93, 0.3, kTableTop}, kUp, -Vector3d::UnitX()));
  EXPECT_FALSE(short_of_it.real);
  EXPECT_EQ(short_of_it.reason, "on no true concave edge");
  EXPECT_EQ(short_of_it.edge, -1);

  const GraspJudgement rim =
      JudgeGrasp(j.truth, j.place, EdgeGrasp({0.38, -0.3, kTableTop}, {0.38, 0.3, kTableTop}, kUp));
  EXPECT_TRUE(rim.real) << rim.reason;
  // The same line as an edge grasp: the table's back rim is a convex edge of its planes, but
  // its back face is flush with the wall, so there is no rim to push over.
  const GraspJudgement crease_as_edge =
      JudgeGrasp(j.truth, j.place, EdgeGrasp({1.08, -0.3, kTableTop}, {1.08, 0.3, kTableTop}, kUp));
  EXPECT_FALSE(crease_as_edge.real);
  EXPECT_NE(crease_as_edge.reason.find("whose face lies inside another solid"), std::string::npos)
      << crease_as_edge.reason;
  for (const char free : j.place.free_along[static_cast<size_t>(crease_as_edge.edge)]) {
    EXPECT_FALSE(free);
  }
  const std::vector<char>& wall_samples = j.place.free_along[static_cast<size_t>(wall.edge)];
  EXPECT_GT(std::count(wall_samples.begin(), wall_samples.end(), 1),
            static_cast<long>(wall_samples.size()) * 3 / 4);
  EXPECT_TRUE(InsideSolid(j.scene, Vector3d(1.09, 0.0, 0.70)));   // in the wall
  EXPECT_FALSE(InsideSolid(j.scene, Vector3d(1.07, 0.0, 0.73)));  // above the table
  EXPECT_TRUE(InsideSolid(j.scene, Vector3d(0.5, 0.0, -0.01)));   // under the floor

  const GraspJudgement surface = JudgeGrasp(j.truth, j.place, SurfaceGrasp(j.scene));
  EXPECT_TRUE(surface.real);
  EXPECT_EQ(surface.reason, "the object stands on table");
}

// table_edge with a 12 cm box beside the object: the box's top rim is a true convex edge, but
// not of a face the object can be pushed onto; the object's own top rim is the object's.
TEST(JudgeTest, EdgesTheObjectCannotReachAreNotReal) {
  const scene::Scene s = test::TableEdgeWithClutter(/*keyboard=*/false);
  const Judged j = Prepare(s);
  const double box_top = test::kClutterBoxTop;
  // The box's near top rim (x = 0.56 m, facing the camera at the table's front).
  const GraspJudgement on_box =
      JudgeGrasp(j.truth, j.place, EdgeGrasp({0.56, -0.05, box_top}, {0.56, 0.05, box_top}, kUp));
  EXPECT_FALSE(on_box.real);
  EXPECT_NE(on_box.reason.find("box / box, whose faces the object cannot be pushed onto"),
            std::string::npos)
      << on_box.reason;

  const Vector3d c = s.object.X_WO.translation();
  const Vector3d half = 0.5 * s.object.extents_m;
  const double top = c.z() + half.z();
  const GraspJudgement own = JudgeGrasp(j.truth, j.place,
                                        EdgeGrasp({c.x() - half.x(), c.y() - half.y(), top},
                                                  {c.x() - half.x(), c.y() + half.y(), top}, kUp));
  EXPECT_FALSE(own.real);
  EXPECT_NE(own.reason.find("the object's own"), std::string::npos) << own.reason;

  // The table's front rim is still real.
  EXPECT_TRUE(
      JudgeGrasp(j.truth, j.place, EdgeGrasp({0.38, -0.3, kTableTop}, {0.38, 0.3, kTableTop}, kUp))
          .real);
}

// table_edge with a 12 cm box: the box's far top rim, seen against the table behind it, casts
// a depth jump whose far side runs along the table where the rim's line of sight meets it
// (computed here from the camera position and the box). An edge grasp there is on a shadow
// edge; 30 cm beside it, on no edge at all.
TEST(JudgeTest, AnEdgeGraspOnAShadowEdgeIsNamed) {
  const scene::Scene s = test::TableEdgeWithClutter(/*keyboard=*/false);
  const Judged j = Prepare(s);
  const Vector3d camera = s.camera.X_WC.translation();
  ASSERT_LT(camera.x(), 0.56);  // the camera looks at the box's -x side: its +x rim is far
  auto on_table = [&](const Vector3d& q) {
    return Vector3d(camera + (kTableTop - camera.z()) / (q.z() - camera.z()) * (q - camera));
  };
  const double top = test::kClutterBoxTop;
  const Vector3d p0 = on_table({0.68, -0.04, top});
  const Vector3d p1 = on_table({0.68, 0.04, top});
  const GraspJudgement shadow = JudgeGrasp(j.truth, j.place, EdgeGrasp(p0, p1, kUp));
  EXPECT_FALSE(shadow.real);
  EXPECT_TRUE(shadow.shadow_edge) << shadow.reason;
  EXPECT_EQ(shadow.reason, "on a shadow edge (the far side of a depth jump), no true convex edge");
  const Vector3d further(0.0, 0.3, 0.0);
  const GraspJudgement plain =
      JudgeGrasp(j.truth, j.place, EdgeGrasp(p0 + further, p1 + further, kUp));
  EXPECT_FALSE(plain.shadow_edge);
  EXPECT_EQ(plain.reason, "on no true convex edge");
  // Without the frame the judge cannot tell.
  const JudgeContext blind = PrepareJudge(j.scene, j.truth);
  EXPECT_FALSE(JudgeGrasp(j.truth, blind, EdgeGrasp(p0, p1, kUp)).shadow_edge);
}

// wall_120's wall laid back to a ramp 10 degrees above the table (as in the execution test): the
// crease is a true concave edge of 170 degrees, too flat for a wall grasp; at 120 degrees it is
// one.
TEST(JudgeTest, ACreaseTooFlatIsNoWall) {
  scene::Scene s = scene::ReadSceneFile(kScenes + "wall_120/scene.json");
  scene::Primitive* slab = nullptr;
  for (scene::Primitive& q : s.primitives) {
    if (q.name == "wall") slab = &q;
  }
  ASSERT_NE(slab, nullptr);
  const Vector3d x_wall = slab->X_WP.linear().col(0);
  const Vector3d z_wall = slab->X_WP.linear().col(2);
  const Vector3d face = slab->X_WP.translation() - 0.5 * slab->extents_m.x() * x_wall;
  const Vector3d crease = face + (kTableTop - face.z()) / z_wall.z() * z_wall;
  const ece::Ece grasp = WallGrasp(crease - 0.3 * Vector3d::UnitY(),
                                   crease + 0.3 * Vector3d::UnitY(), kUp, -Vector3d::UnitX());
  const Judged at_120 = Prepare(s);
  const GraspJudgement real = JudgeGrasp(at_120.truth, at_120.place, grasp);
  EXPECT_TRUE(real.real) << real.reason;
  ASSERT_GE(real.edge, 0);
  EXPECT_NEAR(at_120.truth.edges[static_cast<size_t>(real.edge)].dihedral_rad, 2.0 * M_PI / 3.0,
              1e-6);

  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(80.0 * M_PI / 180.0, Vector3d::UnitY()).toRotationMatrix();
  slab->X_WP.linear() = R;
  slab->X_WP.translation() =
      crease + 0.5 * slab->extents_m.x() * R.col(0) + 0.5 * slab->extents_m.z() * R.col(2);
  const Judged ramp = Prepare(s);
  const GraspJudgement flat = JudgeGrasp(ramp.truth, ramp.place, grasp);
  EXPECT_FALSE(flat.real) << flat.reason;
  EXPECT_NE(flat.reason.find("bent 170 degrees"), std::string::npos) << flat.reason;
}

// An object floating 5 cm above the table stands on nothing: no surface grasp, and with no
// support no face is reachable.
TEST(JudgeTest, NoSupportNoSurfaceGrasp) {
  scene::Scene s = scene::ReadSceneFile(kScenes + "table_open/scene.json");
  const Judged on_table = Prepare(s);
  EXPECT_TRUE(JudgeGrasp(on_table.truth, on_table.place, SurfaceGrasp(s)).real);
  s.object.X_WO.translation().z() += 0.05;
  const Judged j = Prepare(s);
  EXPECT_FALSE(j.place.support.has_value());
  for (const char r : j.place.reachable) EXPECT_FALSE(r);
  const GraspJudgement surface = JudgeGrasp(j.truth, j.place, SurfaceGrasp(s));
  EXPECT_FALSE(surface.real);
  EXPECT_EQ(surface.reason, "the object stands on no true face");
}

TEST(JudgeTest, BadInputThrows) {
  const Judged j = Load("table_open");
  ece::Ece sliding;
  sliding.kind = ece::EceKind::kSliding;
  EXPECT_THROW(JudgeGrasp(j.truth, j.place, sliding), std::invalid_argument);
  JudgeContext other;
  EXPECT_THROW(JudgeGrasp(j.truth, other, SurfaceGrasp(j.scene)), std::invalid_argument);
}

}  // namespace
}  // namespace ecgrasp::eval
