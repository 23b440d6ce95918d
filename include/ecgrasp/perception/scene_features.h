#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "ecgrasp/core/camera.h"

namespace ecgrasp::perception {

/// A planar segment of the depth image, in the camera frame C.
struct PlanarSegment {
  int id = 0;
  /// Unit normal pointing toward the camera side, and the plane n·p + offset = 0.
  Eigen::Vector3d normal_C = Eigen::Vector3d::Zero();
  double offset_m = 0.0;
  Eigen::Vector3d centroid_C = Eigen::Vector3d::Zero();
  int pixel_count = 0;
  double rms_m = 0.0;  ///< RMS distance of its points from the plane
  /// Covariance of its points about centroid_C [m²]: the RMS distance of its points from any
  /// plane n·p + d = 0 is sqrt((n·centroid + d)² + nᵀ·covariance·n).
  Eigen::Matrix3d covariance_C = Eigen::Matrix3d::Zero();
  /// Found by the finer second pass (a face narrower than the main normal window).
  bool fine = false;
};

enum class EdgeKind { kConvex, kConcave };

/// A convex or concave edge of the environment, in the camera frame C: a crease between two
/// planar segments, or (segment_b = −1) a straight boundary of one segment where its surface
/// visibly ends: it bends away behind its plane, or it is the near side of a depth jump.
struct SceneEdge {
  int segment_a = 0;
  int segment_b = -1;
  EdgeKind kind = EdgeKind::kConvex;
  /// π − angle between the two normals: the angle through free space for a concave edge, and
  /// through the material for a convex one (90° for a wall on a table and for a table edge).
  /// For a one-segment boundary edge π/2: the other face is not segmented (the surface bends
  /// away or ends at a depth jump), and its angle is not measured.
  double dihedral_rad = 0.0;
  Eigen::Vector3d p0_C = Eigen::Vector3d::Zero();  ///< on the planes' intersection line
  Eigen::Vector3d p1_C = Eigen::Vector3d::Zero();
  int support_pixels = 0;  ///< pixel pairs (or boundary pixels) that voted for it
  /// Whether this edge was found on one segment's boundary (segment_b == −1).
  bool boundary_edge() const { return segment_b < 0; }
};

/// Why a candidate edge was not kept.
enum class RejectedEdgeReason {
  kShadow,             ///< the boundary runs along missing data or the far side of a depth jump
  kDepthDiscontinuity  ///< the two segments only meet in the image, across a depth jump
};

/// A boundary that looks like an edge in the image but is not an environment edge.
struct RejectedEdge {
  int segment = 0;
  RejectedEdgeReason reason = RejectedEdgeReason::kShadow;
  int pixel_count = 0;
  Eigen::Vector3d p0_C = Eigen::Vector3d::Zero();  ///< extreme boundary points of the run
  Eigen::Vector3d p1_C = Eigen::Vector3d::Zero();
};

/// Per-pixel edge classes from PCL's organized edge estimation.
enum class PixelEdge : std::uint8_t {
  kNone = 0,
  kNanBoundary = 1,
  kOccluding = 2,
  kOccluded = 3,
};

/// What perception found in one depth image.
struct SceneFeatures {
  core::CameraIntrinsics intrinsics;
  /// Segment index (into segments) per pixel, −1 for none.
  std::vector<std::int32_t> segment_of_pixel;
  /// PixelEdge per pixel.
  std::vector<std::uint8_t> pixel_edges;
  std::vector<PlanarSegment> segments;
  std::vector<SceneEdge> edges;
  std::vector<RejectedEdge> rejected_edges;
  /// The organized point cloud, metres in C (NaN where invalid after hole filling).
  std::vector<Eigen::Vector3f> points_C;

  /// Wall-clock seconds of each stage.
  double hole_fill_s = 0.0;
  double normals_s = 0.0;
  double segmentation_s = 0.0;
  double edges_s = 0.0;
};

}  // namespace ecgrasp::perception
