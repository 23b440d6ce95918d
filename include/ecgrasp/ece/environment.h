#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "ecgrasp/core/obb.h"
#include "ecgrasp/perception/scene_features.h"

namespace ecgrasp::ece {

/// A planar segment in the world frame W.
struct Surface {
  int segment = 0;
  Eigen::Vector3d normal_W = Eigen::Vector3d::Zero();  ///< toward free space
  Eigen::Vector3d centroid_W = Eigen::Vector3d::Zero();
  double area_m2 = 0.0;
  /// Most of the segment's points lie on the object box: not environment.
  bool on_object = false;
  /// The maximum inscribed rectangle of the segment's pixels on its plane (an Obb with zero
  /// extent along the normal); nullopt when the segment holds no full grid cell. On the
  /// object's support the object's footprint counts as surface (it stands on it).
  std::optional<core::Obb> inscribed_rectangle_W;
};

/// An environment edge in W. For a wall grasp `support` is the upward face and `wall` the
/// other one; for an edge grasp `support` is the face whose edge it is (wall = −1).
struct EnvironmentEdge {
  perception::EdgeKind kind = perception::EdgeKind::kConvex;
  int support = -1;  ///< index into Environment::surfaces
  int wall = -1;
  double dihedral_rad = 0.0;
  Eigen::Vector3d p0_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d p1_W = Eigen::Vector3d::Zero();
};

/// What the extractors read: perception's features in a gravity-aligned world frame, the
/// object box and the organized points (for free space).
struct Environment {
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  /// How X_WC was obtained: "camera pose" (given) or "support plane under the object".
  std::string gravity_source;
  core::Obb object_W;
  std::vector<Surface> surfaces;       ///< one per perception segment, same order
  std::vector<EnvironmentEdge> edges;  ///< edges whose faces include a support
  const perception::SceneFeatures* features = nullptr;
  /// The support segment under the object (index into surfaces), if found.
  std::optional<int> object_support;

  /// "Up" at the object: its support's normal, else W's z (gravity-aligned).
  Eigen::Vector3d object_up_W() const {
    return object_support ? surfaces[static_cast<size_t>(*object_support)].normal_W
                          : Eigen::Vector3d::UnitZ();
  }
};

/// Lifts perception's camera-frame features into W. With X_WC given it is used as is;
/// otherwise gravity is the normal of the segment that supports the object box (the largest
/// with its normal within 30° of the box's z axis — object.json's convention is box z = support
/// normal — and its plane within 3 cm of the box's lowest point), or the box's z axis itself
/// when no such segment is seen; W is then the camera frame rotated so that z is up (gravity_source
/// says which).
Environment MakeEnvironment(const perception::SceneFeatures& features,
                            const std::optional<Eigen::Isometry3d>& X_WC,
                            const core::Obb& object_C_or_W, bool object_in_camera_frame,
                            double support_max_tilt_rad, double rectangle_cell_m);

}  // namespace ecgrasp::ece
