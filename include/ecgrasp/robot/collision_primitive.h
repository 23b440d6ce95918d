#pragma once

#include <Eigen/Core>

namespace ecgrasp::robot {

/// The geometry of one URDF <collision>: a box, a cylinder along its frame's z, or a sphere,
/// centred on its frame. Sizes in metres.
struct CollisionPrimitive {
  enum class Type { kBox, kCylinder, kSphere };
  Type type = Type::kBox;
  Eigen::Vector3d half_extents_m = Eigen::Vector3d::Zero();  ///< box
  double radius_m = 0.0;                                     ///< cylinder, sphere
  double length_m = 0.0;                                     ///< cylinder, full length
};

}  // namespace ecgrasp::robot
