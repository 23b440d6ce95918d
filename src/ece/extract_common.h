#pragma once

// Internal helpers shared by the six extractors.

#include <Eigen/Geometry>

#include "ecgrasp/ece/ece.h"

namespace ecgrasp::ece::internal {

inline Ece MakeEce(EceKind kind, const core::Obb& obb, const core::OrientationSet& r,
                   const core::Wrench& w, core::ContactModes c) {
  Ece e;
  e.kind = kind;
  e.obb = obb;
  e.orientations = r;
  e.wrench = w;
  e.modes = c;
  return e;
}

/// A box whose axes are (along, across, up) (orthonormalized; up kept).
inline Eigen::Matrix3d Frame(const Eigen::Vector3d& along, const Eigen::Vector3d& up) {
  const Eigen::Vector3d z = up.normalized();
  const Eigen::Vector3d x = (along - along.dot(z) * z).normalized();
  Eigen::Matrix3d R;
  R << x, z.cross(x), z;
  return R;
}

/// Rotates direction d toward t by angle (in the plane they span).
inline Eigen::Vector3d Tilt(const Eigen::Vector3d& d, const Eigen::Vector3d& t, double angle) {
  const Eigen::Vector3d axis = d.cross(t);
  if (axis.norm() < 1e-9) return d;
  return Eigen::AngleAxisd(angle, axis.normalized()) * d;
}

}  // namespace ecgrasp::ece::internal
