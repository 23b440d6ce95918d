#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "ecgrasp/scene/renderer.h"
#include "ecgrasp/scene/scene.h"

namespace ecgrasp::scene {

/// A planar face seen in the frame.
struct GroundTruthFace {
  int face = 0;   ///< global face index (SceneFaces)
  int shape = 0;  ///< primitive index, or primitives.size() for the object
  std::string name;
  std::string label;
  Eigen::Vector3d normal_W = Eigen::Vector3d::Zero();  ///< outward unit normal
  double offset_m = 0.0;                               ///< n·p + offset = 0 on the plane
  int visible_pixels = 0;
  std::vector<Eigen::Vector3d> polygon_W;  ///< corners (a 16-gon for a cap; empty if unbounded)
};

enum class EdgeType { kConvex, kConcave };

/// A crease between two planar faces (rectangles or unbounded planes), with at least part of
/// it seen by the camera.
struct GroundTruthEdge {
  int face_a = 0;
  int face_b = 0;
  EdgeType type = EdgeType::kConvex;
  /// Angle between the two faces measured through free space for a concave edge (90° for a
  /// wall on a table, 120° for a wall leaning back by 30°) and through the material for a
  /// convex one (90° for a box edge) [rad]: acos(u_a·u_b), u the in-face direction away from
  /// the edge.
  double dihedral_rad = 0.0;
  Eigen::Vector3d p0_W = Eigen::Vector3d::Zero();  ///< the whole edge segment
  Eigen::Vector3d p1_W = Eigen::Vector3d::Zero();
  /// Parts of the segment the camera sees (sampled every 2 mm, runs of visible samples).
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> visible_segments_W;
  double visible_length_m = 0.0;
  /// The visible length where each face is also seen 1 cm from the edge on its side: where it
  /// appears between two seen surfaces. Where one face is hidden beside the edge (a table's
  /// crease with a wall behind a monitor standing in front of it), the image shows only an
  /// occlusion boundary of the other face there.
  double both_sides_visible_length_m = 0.0;
  /// Both faces face the camera: the edge appears as a crease between two seen surfaces, not
  /// as an occluding contour.
  bool both_faces_front_facing = false;
  /// One of the faces belongs to the target object.
  bool involves_object = false;
};

struct GroundTruth {
  std::vector<GroundTruthFace> faces;
  std::vector<GroundTruthEdge> edges;
  int occluding_pixels = 0;
  int occluded_pixels = 0;
  int projector_shadow_pixels = 0;
};

/// Every visible planar face, every visible convex and concave edge between two planar faces,
/// and the pixel counts of the boundary image. Faces are "adjacent" when their planes meet in
/// a line that lies (within 2 mm) on both face rectangles for at least 5 mm; where a face
/// crosses that line, the half on the outer side of the other face is the one that counts.
GroundTruth ComputeGroundTruth(const Scene& scene, const RenderedFrame& frame);

/// ground_truth.json: labels (id → primitive), faces, edges, boundary counts.
std::string FormatGroundTruth(const Scene& scene, const GroundTruth& truth);

}  // namespace ecgrasp::scene
