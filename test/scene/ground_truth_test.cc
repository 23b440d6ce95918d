#include "ecgrasp/scene/ground_truth.h"

#include <cmath>
#include <set>

#include <gtest/gtest.h>

namespace ecgrasp::scene {
namespace {

const std::string kScenes = std::string(ECGRASP_DATA_DIR) + "/scenes/";

struct Rendered {
  Scene scene;
  RenderedFrame frame;
  GroundTruth truth;
  std::vector<SceneFace> faces;
};

Rendered RenderScene(const std::string& name) {
  Rendered r;
  r.scene = ReadSceneFile(kScenes + name + "/scene.json");
  r.frame = Render(r.scene);
  r.truth = ComputeGroundTruth(r.scene, r.frame);
  r.faces = SceneFaces(r.scene);
  return r;
}

std::string PrimitiveOf(const Rendered& r, int face) {
  const int shape = r.faces[static_cast<size_t>(face)].shape;
  return shape < static_cast<int>(r.scene.primitives.size()) ? r.scene.primitives[shape].name
                                                             : "object";
}

const Primitive& Named(const Scene& scene, const std::string& name) {
  for (const Primitive& p : scene.primitives) {
    if (p.name == name) return p;
  }
  throw std::runtime_error("no primitive " + name);
}

// Creases between two seen surfaces of the environment (not the object) joining a and b.
std::vector<GroundTruthEdge> CreasesBetween(const Rendered& r, const std::string& a,
                                            const std::string& b, EdgeType type) {
  std::vector<GroundTruthEdge> edges;
  for (const GroundTruthEdge& e : r.truth.edges) {
    if (!e.both_faces_front_facing || e.involves_object || e.type != type) continue;
    const std::set<std::string> names{PrimitiveOf(r, e.face_a), PrimitiveOf(r, e.face_b)};
    if (names == std::set<std::string>{a, b}) edges.push_back(e);
  }
  return edges;
}

double TableTopZ(const Scene& scene) {
  const Primitive& table = Named(scene, "table");
  return table.X_WP.translation().z() + 0.5 * table.extents_m.z();
}

TEST(GroundTruthTest, TableWallHasExactlyOneConcaveEdgeAt90Degrees) {
  const Rendered r = RenderScene("table_wall");
  const std::vector<GroundTruthEdge> concave =
      CreasesBetween(r, "table", "wall", EdgeType::kConcave);
  ASSERT_EQ(concave.size(), 1u);
  EXPECT_NEAR(concave[0].dihedral_rad * 180 / M_PI, 90.0, 0.5);
  // On the table top, at the wall's front face, from the scene's own numbers.
  const Primitive& wall = Named(r.scene, "wall");
  const double wall_front_x = wall.X_WP.translation().x() - 0.5 * wall.extents_m.x();
  for (const Eigen::Vector3d& p : {concave[0].p0_W, concave[0].p1_W}) {
    EXPECT_NEAR(p.z(), TableTopZ(r.scene), 1e-6);
    EXPECT_NEAR(p.x(), wall_front_x, 1e-6);
  }
  EXPECT_GT(concave[0].visible_length_m, 0.3);
  EXPECT_TRUE(CreasesBetween(r, "table", "wall", EdgeType::kConvex).empty());
}

// A plate hanging in front of the wall with its lower edge 2 mm above the camera's line of
// sight to the table/wall crease hides the wall beside the crease over the plate's shadow on
// it, while the crease itself stays in sight: visible, but not seen from both sides there.
TEST(GroundTruthTest, ACreaseWithTheWallHiddenBesideItIsNotSeenFromBothSides) {
  Rendered r = RenderScene("table_wall");
  const std::vector<GroundTruthEdge> open = CreasesBetween(r, "table", "wall", EdgeType::kConcave);
  ASSERT_EQ(open.size(), 1u);
  EXPECT_NEAR(open[0].both_sides_visible_length_m, open[0].visible_length_m, 0.01);

  const Eigen::Vector3d o = r.scene.camera.X_WC.translation();
  ASSERT_FALSE(open[0].visible_segments_W.empty());
  const auto& [v0, v1] = open[0].visible_segments_W.front();
  const Eigen::Vector3d crease = 0.5 * (v0 + v1);
  const double x_plate = crease.x() - 0.15;  // toward the camera (at x = 0.25)
  const double t = (x_plate - o.x()) / (crease.x() - o.x());
  // Along the line of sight to a crease point, at the plate: the same height for all of them.
  const Eigen::Vector3d sight = o + t * (crease - o);
  const double width = 0.2;
  Primitive plate;
  plate.name = "plate";
  plate.label = "clutter";
  plate.type = PrimitiveType::kBox;
  plate.extents_m = Eigen::Vector3d(0.005, width, 0.3);
  plate.X_WP.translation() = Eigen::Vector3d(x_plate, sight.y(), sight.z() + 0.002 + 0.15);
  r.scene.primitives.push_back(plate);
  r.frame = Render(r.scene);
  r.truth = ComputeGroundTruth(r.scene, r.frame);
  r.faces = SceneFaces(r.scene);
  const std::vector<GroundTruthEdge> hidden =
      CreasesBetween(r, "table", "wall", EdgeType::kConcave);
  ASSERT_EQ(hidden.size(), 1u);
  EXPECT_NEAR(hidden[0].visible_length_m, open[0].visible_length_m, 0.02);
  // The plate's shadow on the crease line, seen from the camera: its width over t, centred on
  // the visible part's middle.
  ASSERT_GT((v1 - v0).norm(), width / t);
  EXPECT_NEAR(open[0].visible_length_m - hidden[0].both_sides_visible_length_m, width / t, 0.03);
}

TEST(GroundTruthTest, Wall120HasAConcaveEdgeAt120Degrees) {
  const Rendered r = RenderScene("wall_120");
  const std::vector<GroundTruthEdge> concave =
      CreasesBetween(r, "table", "wall", EdgeType::kConcave);
  ASSERT_EQ(concave.size(), 1u);
  EXPECT_NEAR(concave[0].dihedral_rad * 180 / M_PI, 120.0, 0.5);
  EXPECT_NEAR(concave[0].p0_W.z(), TableTopZ(r.scene), 1e-6);
}

TEST(GroundTruthTest, TableEdgeHasTheConvexFrontEdgeOfTheTable) {
  const Rendered r = RenderScene("table_edge");
  const std::vector<GroundTruthEdge> convex =
      CreasesBetween(r, "table", "table", EdgeType::kConvex);
  ASSERT_FALSE(convex.empty());
  // The table edge nearest to the object: along the top, at the front face facing the camera.
  const Primitive& table = Named(r.scene, "table");
  const Eigen::Vector3d p_WO = r.scene.object.X_WO.translation();
  const GroundTruthEdge* nearest = nullptr;
  double best = 1e9;
  for (const GroundTruthEdge& e : convex) {
    const Eigen::Vector3d d = (e.p1_W - e.p0_W).normalized();
    const Eigen::Vector3d v = p_WO - e.p0_W;
    const double distance = (v - v.dot(d) * d).norm();
    if (distance < best) {
      best = distance;
      nearest = &e;
    }
  }
  ASSERT_NE(nearest, nullptr);
  EXPECT_NEAR(nearest->dihedral_rad * 180 / M_PI, 90.0, 0.5);
  EXPECT_LT(best, 0.10) << "the object is a few cm from the edge";
  EXPECT_NEAR(nearest->p0_W.z(), TableTopZ(r.scene), 1e-6);
  const Eigen::Vector3d p_T = table.X_WP.inverse() * nearest->p0_W;
  EXPECT_NEAR(std::abs(p_T.z()), 0.5 * table.extents_m.z(), 1e-6);
  EXPECT_TRUE(std::abs(std::abs(p_T.x()) - 0.5 * table.extents_m.x()) < 1e-6 ||
              std::abs(std::abs(p_T.y()) - 0.5 * table.extents_m.y()) < 1e-6);
}

TEST(GroundTruthTest, TableOpenHasNoCreaseOnTheTableTopButTheObject) {
  const Rendered r = RenderScene("table_open");
  for (const GroundTruthEdge& e : r.truth.edges) {
    if (!e.both_faces_front_facing || e.type != EdgeType::kConcave) continue;
    const std::set<std::string> names{PrimitiveOf(r, e.face_a), PrimitiveOf(r, e.face_b)};
    if (names.count("table") == 0) continue;
    EXPECT_TRUE(e.involves_object || std::abs(e.p0_W.z() - TableTopZ(r.scene)) > 0.01)
        << "a concave edge on the table top that is not the object's";
  }
}

// Faces: pixel counts equal the label image's, normals are unit, and the table top is the
// plane z = top.
TEST(GroundTruthTest, FacesAgreeWithTheLabelImage) {
  const Rendered r = RenderScene("table_wall");
  int face_pixels = 0;
  for (const GroundTruthFace& f : r.truth.faces) {
    EXPECT_NEAR(f.normal_W.norm(), 1.0, 1e-12);
    face_pixels += f.visible_pixels;
    int counted = 0;
    for (std::int32_t pixel_face : r.frame.faces) counted += pixel_face == f.face;
    EXPECT_EQ(counted, f.visible_pixels);
    if (f.name == "table" && f.normal_W.z() > 0.99) {
      EXPECT_NEAR(-f.offset_m, TableTopZ(r.scene), 1e-9);
    }
  }
  int seen = 0;
  for (std::uint16_t l : r.frame.labels) seen += l > 0;
  EXPECT_LE(face_pixels, seen);
  EXPECT_GT(face_pixels, seen / 2);
  const std::string json = FormatGroundTruth(r.scene, r.truth);
  EXPECT_NE(json.find("\"concave\""), std::string::npos);
  EXPECT_NE(json.find("\"labels\""), std::string::npos);
}

}  // namespace
}  // namespace ecgrasp::scene
