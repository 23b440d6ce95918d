#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ecgrasp/robot/collision_primitive.h"

namespace ecgrasp::sim::internal {

/// One collision primitive of a URDF link, in the frame of the rigid body it ends up on.
struct BodyShape : robot::CollisionPrimitive {
  Eigen::Isometry3d X_BS = Eigen::Isometry3d::Identity();  ///< in the body frame B
  std::string urdf_link;                                   ///< the link it comes from
};

/// A rigid body of the multibody: one URDF link with every link fixed to it merged in.
/// Its frame B is the URDF frame of the first link (the joint frame). Bullet's link frame is
/// the principal inertial frame I, X_BI.
struct Body {
  std::string name;        ///< URDF name of the first link
  int parent = -1;         ///< index of the parent body; -1 for the root
  std::string joint_name;  ///< the non-fixed joint from the parent; empty for the root
  bool prismatic = false;
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();  ///< parent body frame -> joint frame
  Eigen::Vector3d axis_B = Eigen::Vector3d::UnitZ();       ///< unit joint axis (B = J at q = 0)
  double lower = 0.0, upper = 0.0, velocity = 0.0, effort = 0.0;
  bool has_limits = false;
  double mass_kg = 0.0;
  Eigen::Isometry3d X_BI = Eigen::Isometry3d::Identity();       ///< principal inertial frame
  Eigen::Vector3d principal_inertia = Eigen::Vector3d::Zero();  ///< about I's axes [kg m^2]
  std::vector<BodyShape> shapes;
  /// Every URDF link merged into this body (the first is `name`), with X_BL.
  std::vector<std::string> merged_links;
  std::vector<Eigen::Isometry3d> X_BL;
  /// Index in merged_links of each merged link's parent link; -1 for the first.
  std::vector<int> merged_parent;
};

/// The URDF as a tree of rigid bodies, parents before children. Fixed joints are merged
/// (masses, centres of mass and inertias combined about the merged centre of mass by the
/// parallel-axis theorem, then diagonalised); mimic tags are ignored (the controllers couple
/// the joints). @throws std::runtime_error / std::invalid_argument naming the file and the
/// link or joint for unreadable or unsupported URDFs (floating/planar joints, a movable body
/// without mass, a mesh collision).
std::vector<Body> BuildBodies(const std::string& urdf_path, const std::string& root_link);

}  // namespace ecgrasp::sim::internal
