// Object-constrained caging (Sec. IV): the box pre-grasp of the known object box: the palm just
// above the object's top, fingers open around it; w = 0, C = {away, caged}. Where the hand
// cannot come from above, the box pre-grasps from the side (Eppner & Brock, IROS 2013, have
// pre-grasps along each axis of the box that fits the hand).
#include <algorithm>
#include <cmath>

#include "ecgrasp/ece/extractors.h"
#include "extract_common.h"

namespace ecgrasp::ece {

namespace {

// The tilt from vertical of the approach (hand z) of a rotation [rad].
double ApproachTilt(const Eigen::Matrix3d& R_WH, const Eigen::Vector3d& up) {
  return std::acos(std::clamp(-R_WH.col(2).dot(up.normalized()), -1.0, 1.0));
}

}  // namespace

std::vector<SideFace> SideGraspFaces(const Environment& env, const EceParams& params) {
  // Without features nothing is known of the free space around the object.
  if (!env.object_support || env.features == nullptr) return {};
  const core::Obb& box = env.object_W;
  const Eigen::Vector3d up = env.object_up_W();
  const double half_height = box.HalfExtentAlong(up);
  if (2.0 * half_height < params.side_grasp_min_height_m) return {};
  // Room above: nothing measured in front of the palm-down hand's column (neither a surface in
  // it nor one hiding it), every 4 cm from 6 cm over the top, on its axis and 3 cm to each
  // side; outside the image and where nothing was measured, nothing says there is no room.
  const Eigen::Vector3d top = box.center() + half_height * up;
  const Eigen::Vector3d a = up.unitOrthogonal();
  const Eigen::Vector3d b = up.cross(a);
  bool room_above = true;
  for (double h = 0.06; h <= params.top_grasp_headroom_m + 1e-9 && room_above; h += 0.04) {
    for (const Eigen::Vector3d& d : {Eigen::Vector3d::Zero().eval(), (0.03 * a).eval(),
                                     (-0.03 * a).eval(), (0.03 * b).eval(), (-0.03 * b).eval()}) {
      room_above = room_above && !MeasuredInFront(env, top + h * up + d, params);
    }
  }
  if (room_above) return {};
  // Steeper than every other ECE's orientation set reaches from vertical (1° of margin).
  const double min_tilt = std::max({params.sliding_tolerance_rad, params.grasp_tolerance_rad,
                                    params.wall_approach_tilt_rad + params.grasp_tolerance_rad,
                                    params.edge_approach_tilt_rad + params.grasp_tolerance_rad}) +
                          M_PI / 180.0;
  const core::UprightAxes axes = core::UprightAxesOf(box.rotation(), box.half_extents(), up);
  const core::So3Grid& grid = core::So3Grid::ForLevel(params.so3_level);
  std::vector<SideFace> faces;
  for (const int axis : {axes.shorter, axes.longer}) {
    const int other = axis == axes.shorter ? axes.longer : axes.shorter;
    if (2.0 * box.half_extents()[other] > params.max_caging_width_m) continue;
    for (const double sign : {1.0, -1.0}) {
      const Eigen::Vector3d n =
          (sign * internal::Frame(box.rotation().col(axis), up).col(0)).normalized();
      bool free = true;
      for (double d = 0.06; d <= 0.24 + 1e-9 && free; d += 0.06) {
        free = PositioningStartsAt(env, box.center() + (box.HalfExtentAlong(n) + d) * n, params);
      }
      if (!free) continue;
      SideFace face;
      face.normal_W = n;
      bool steep = true;
      for (const double y_sign : {1.0, -1.0}) {
        const Eigen::Vector3d z = -n;
        const Eigen::Vector3d y = y_sign * up.cross(n).normalized();
        Eigen::Matrix3d R;
        R << y.cross(z), y, z;
        const Eigen::Quaterniond q(R);
        const double tilt = ApproachTilt(grid.CellRotation(grid.NearestCell(q)), up);
        steep = steep && tilt >= min_tilt && tilt <= M_PI - min_tilt;
        face.rotations.push_back(q);
      }
      if (steep) faces.push_back(std::move(face));
    }
  }
  return faces;
}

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
  std::vector<Ece> eces = {internal::MakeEce(
      EceKind::kCaging, obb,
      core::OrientationSet::FromRotations(rotations, params.grasp_tolerance_rad, params.so3_level),
      core::Wrench::Zero(), {core::ContactMode::kAway, core::ContactMode::kCaged})};
  // From the side: palm positions in front of the face, from 1 cm into the box (it overlaps
  // the side grasp's obb, the box) to finger_reach_m out (the open fingers clear the object
  // there on the way in), across the face and its height; R = exactly the face's two
  // rotations' grid cells (SideGraspFaces keeps them off every other set).
  for (const SideFace& face : SideGraspFaces(env, params)) {
    const Eigen::Vector3d& n = face.normal_W;
    const double depth = 0.5 * (params.finger_reach_m + 0.01);
    const Eigen::Matrix3d R_box = internal::Frame(n, up);  // (n, along the face, up)
    const core::Obb side(
        box.center() + (box.HalfExtentAlong(n) - 0.01 + depth) * n, R_box,
        Eigen::Vector3d(depth, box.HalfExtentAlong(R_box.col(1)), box.HalfExtentAlong(up)));
    eces.push_back(internal::MakeEce(
        EceKind::kCaging, side,
        core::OrientationSet::FromRotations(face.rotations, 0.0, params.so3_level),
        core::Wrench::Zero(), {core::ContactMode::kAway, core::ContactMode::kCaged}));
  }
  return eces;
}

}  // namespace ecgrasp::ece
