#pragma once

#include <string>

#include <urdf_model/model.h>
#include <urdf_world/types.h>
#include <Eigen/Geometry>

#include "ecgrasp/robot/collision_primitive.h"

namespace ecgrasp::robot::internal {

/// The whole text of `path`. @throws std::runtime_error naming `who` and the file if it cannot
/// be opened or read.
std::string ReadUrdfText(const std::string& path, const char* who);

/// Parses URDF text with urdfdom; urdfdom's own log messages are collected for the exception
/// (the library does not print). Not thread-safe against other console_bridge users.
/// @throws std::runtime_error "<who>: '<source_name>' is not a valid URDF: <urdfdom's reason>".
urdf::ModelInterfaceSharedPtr ParseUrdf(const std::string& urdf_xml, const std::string& source_name,
                                        const char* who);

/// Checks every link's <inertial>: mass in (0, 1e4] kg, a finite, positive-definite inertia
/// tensor whose principal moments satisfy the triangle inequality. ParseUrdf calls it.
/// @throws std::runtime_error "<who>: '<source>': link '<name>': inertial: <problem>".
void CheckInertias(const urdf::ModelInterface& model, const std::string& source_name,
                   const char* who);

/// The URDF pose as X_PC (rotation from the normalised quaternion).
Eigen::Isometry3d ToIsometry(const urdf::Pose& pose);

/// The primitive of a <collision> geometry of `link` (in file `source`).
/// @throws std::invalid_argument "<who>: link '<link>' in '<source>' has a mesh collision; only
///   <supported>" for anything but a box, a cylinder or a sphere.
CollisionPrimitive ToCollisionPrimitive(const urdf::Geometry& geometry, const std::string& link,
                                        const std::string& source, const std::string& who,
                                        const std::string& supported);

}  // namespace ecgrasp::robot::internal
