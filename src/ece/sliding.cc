// Surface-constrained sliding (Sec. IV): "each planar segment is turned into the maximum
// inscribing rectangle and off-setted by object size"; R = all rotations about the normal
// (palm facing the surface); w = the surface pushing into the palm; C = {caged} with the object
// between palm and surface, {away} for the palm alone.
#include <algorithm>

#include "ecgrasp/ece/extractors.h"
#include "extract_common.h"

namespace ecgrasp::ece {

std::vector<Ece> ExtractSliding(const Environment& env, const EceParams& params) {
  std::vector<Ece> eces;
  const core::Obb& object = env.object_W;
  for (const Surface& s : env.surfaces) {
    // The object's own faces are not environment: its top is added below, from the box.
    if (s.on_object) continue;
    if (s.area_m2 < params.sliding_min_area_m2 || !s.inscribed_rectangle_W) continue;
    const core::Obb& rect = *s.inscribed_rectangle_W;
    const Eigen::Vector3d& n = s.normal_W;
    const core::OrientationSet palm_on_surface =
        core::OrientationSet::ApproachWithin(-n, params.sliding_tolerance_rad, params.so3_level);
    const core::Wrench push = core::Wrench::Force(params.contact_force_N * n);
    // "Off-setted by object size" (Sec. IV): the palm slab lies on the surface for {away} and
    // on top of the object for {caged}. The rectangle is not shrunk: perception's segments
    // already stop a normal window short of the real boundary.
    const double object_height = 2.0 * object.HalfExtentAlong(n);
    // The object can be pushed only along a surface it can get to and rest on: {caged} only
    // on its support and surfaces level with it (ObjectCanReach; a wall, a 45° slope, a
    // curtain, a box top or a keyboard beside the object get the hand alone, {away}).
    const bool can_rest = ObjectCanReach(env, s.segment, params);
    for (const auto& [mode, lift] :
         {std::pair{core::ContactMode::kAway, params.slab_half_thickness_m},
          std::pair{core::ContactMode::kCaged, object_height + params.slab_half_thickness_m}}) {
      if (mode == core::ContactMode::kCaged && !can_rest) continue;
      const core::Obb slab(rect.center() + lift * n, rect.rotation(),
                           Eigen::Vector3d(rect.half_extents().x(), rect.half_extents().y(),
                                           params.slab_half_thickness_m));
      eces.push_back(internal::MakeEce(EceKind::kSliding, slab, palm_on_surface, push, {mode}));
    }
  }
  // The object's top face, known from its box: the palm comes down on it from free space
  // (the contact is the switching event) before it backs off into the box pre-grasp. Without
  // it an object taller than the support's slab (the open hand's fingertips sliding on the
  // table) could not be caged from free space, since positioning and caging both have w = 0.
  // Only {away}: with the palm on the object's top nothing is between palm and surface.
  if (env.object_support) {
    const Eigen::Vector3d up = env.object_up_W();
    const core::UprightAxes axes =
        core::UprightAxesOf(object.rotation(), object.half_extents(), up);
    const double top = object.HalfExtentAlong(up);
    const core::Obb slab(
        object.center() + (top + params.slab_half_thickness_m) * up,
        internal::Frame(object.rotation().col(axes.longer), up),
        Eigen::Vector3d(object.half_extents()[axes.longer], object.half_extents()[axes.shorter],
                        params.slab_half_thickness_m));
    eces.push_back(internal::MakeEce(
        EceKind::kSliding, slab,
        core::OrientationSet::ApproachWithin(-up, params.sliding_tolerance_rad, params.so3_level),
        core::Wrench::Force(params.contact_force_N * up), {core::ContactMode::kAway}));
  }
  // The side pre-grasps' contact (SideGraspFaces): the hand on its side at the pre-grasp, the
  // open fingers beside the object, comes down until its lower edge touches the support;
  // {away}. The slab holds the palm's centre from the support to 2 slab_half_thickness_m above
  // it, from the face to half finger_reach_m out, across the face and a palm beyond each side;
  // R = the side pre-grasp's.
  if (env.object_support) {
    const Eigen::Vector3d n = env.object_up_W();  // the support's normal
    const double bottom = object.HalfExtentAlong(n);
    for (const SideFace& face : SideGraspFaces(env, params)) {
      const Eigen::Vector3d& out = face.normal_W;
      const double depth = 0.25 * params.finger_reach_m;
      const Eigen::Matrix3d R = internal::Frame(out, n);
      const Eigen::Vector3d center = object.center() + (params.slab_half_thickness_m - bottom) * n +
                                     (object.HalfExtentAlong(out) + depth) * out;
      const core::Obb slab(
          center, R,
          Eigen::Vector3d(depth, object.HalfExtentAlong(R.col(1)) + 2.0 * params.palm_half_size_m,
                          params.slab_half_thickness_m));
      eces.push_back(internal::MakeEce(
          EceKind::kSliding, slab,
          core::OrientationSet::FromRotations(face.rotations, 0.0, params.so3_level),
          core::Wrench::Force(params.contact_force_N * n), {core::ContactMode::kAway}));
    }
  }
  return eces;
}

}  // namespace ecgrasp::ece
