// Object-constrained caging (Sec. IV): the box pre-grasp of the known object box: the palm just
// above the object's top, fingers open around it; w = 0, C = {away, caged}.
#include <cmath>

#include "ecgrasp/ece/extractors.h"
#include "extract_common.h"

namespace ecgrasp::ece {

std::vector<Ece> ExtractCaging(const Environment& env, const EceParams& params) {
  const core::Obb& box = env.object_W;
  const Eigen::Vector3d up = env.object_up_W();
  // The object's axis closest to up, and its two horizontal axes (longer first).
  const core::UprightAxes axes = core::UprightAxesOf(box.rotation(), box.half_extents(), up);
  const int vertical = axes.vertical;
  const int a = axes.longer;
  const int b = axes.shorter;
  // Palm positions from just above the top to half a finger's reach above it: the open fingers
  // then surround the object.
  // It reaches 1 cm into the box so that it overlaps the surface grasp's obb (the box itself).
  const double height = 0.25 * params.finger_reach_m + 0.005;
  const Eigen::Vector3d center = box.center() + (box.half_extents()[vertical] + height - 0.01) * up;
  const Eigen::Matrix3d R = internal::Frame(box.rotation().col(a), up);
  const core::Obb obb(center, R,
                      Eigen::Vector3d(box.half_extents()[a], box.half_extents()[b], height));
  // Palm down (hand z = −up), closing (hand y) across the shorter side, both yaws; and across
  // the longer side too when the open fingers can reach around it (the box pre-grasps of
  // Eppner & Brock, IROS 2013, along each horizontal axis that fits the hand). A push of the
  // caged object needs fingers in front of and behind it: along the longer side when it is
  // pushed lengthwise.
  std::vector<Eigen::Quaterniond> rotations;
  const bool longer_fits = 2.0 * box.half_extents()[a] <= params.max_caging_width_m;
  for (double yaw : {0.0, M_PI, 0.5 * M_PI, -0.5 * M_PI}) {
    if (std::abs(std::sin(yaw)) > 0.5 && !longer_fits) continue;
    Eigen::Matrix3d R_WH;
    const Eigen::Vector3d z = -up.normalized();
    const Eigen::Vector3d y = (Eigen::AngleAxisd(yaw, z) * R.col(1)).normalized();
    R_WH << y.cross(z), y, z;
    rotations.emplace_back(R_WH);
  }
  return {internal::MakeEce(
      EceKind::kCaging, obb,
      core::OrientationSet::FromRotations(rotations, params.grasp_tolerance_rad, params.so3_level),
      core::Wrench::Zero(), {core::ContactMode::kAway, core::ContactMode::kCaged})};
}

}  // namespace ecgrasp::ece
