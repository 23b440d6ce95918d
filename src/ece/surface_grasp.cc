// Surface-constrained grasp (Sec. IV): the object on a flat support, partly caged; obb = the
// object box, R normal to the surrounding surface, w pushing into the palm, C = {caged, grasped}.
#include "ecgrasp/ece/extractors.h"
#include "extract_common.h"

namespace ecgrasp::ece {

std::vector<Ece> ExtractSurfaceGrasps(const Environment& env, const EceParams& params) {
  if (!env.object_support) return {};
  const Eigen::Vector3d& n = env.surfaces[static_cast<size_t>(*env.object_support)].normal_W;
  std::vector<Ece> eces = {internal::MakeEce(
      EceKind::kSurfaceGrasp, env.object_W,
      core::OrientationSet::ApproachWithin(-n, params.grasp_tolerance_rad, params.so3_level),
      core::Wrench::Force(params.contact_force_N * n),
      {core::ContactMode::kCaged, core::ContactMode::kGrasped})};
  // From the side, where the hand cannot come from above: the palm pressed on the face while
  // the fingers close along the support, which holds the object up against them.
  for (const SideFace& face : SideGraspFaces(env, params)) {
    eces.push_back(internal::MakeEce(
        EceKind::kSurfaceGrasp, env.object_W,
        core::OrientationSet::FromRotations(face.rotations, 0.0, params.so3_level),
        core::Wrench::Force(params.contact_force_N * face.normal_W),
        {core::ContactMode::kCaged, core::ContactMode::kGrasped}));
  }
  return eces;
}

}  // namespace ecgrasp::ece
