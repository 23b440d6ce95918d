// Wall-constrained grasp (Sec. IV): two surfaces forming a concavity at ~90°–~140°; the hand
// pushes the object along the support against the wall; obb along the edge, R facing the wall,
// w the wall's push into the palm, C = {caged, grasped}.
#include <algorithm>

#include "ecgrasp/ece/extractors.h"
#include "extract_common.h"

namespace ecgrasp::ece {

std::vector<Ece> ExtractWallGrasps(const Environment& env, const EceParams& params) {
  std::vector<Ece> eces;
  const core::Obb& object = env.object_W;
  for (const EnvironmentEdge& e : env.edges) {
    if (e.kind != perception::EdgeKind::kConcave || e.wall < 0) continue;
    // Between a wall and a surface the object can be pushed along.
    if (!ObjectCanReach(env, e.support, params)) continue;
    if (e.dihedral_rad < params.wall_min_dihedral_rad ||
        e.dihedral_rad > params.wall_max_dihedral_rad) {
      continue;
    }
    const Eigen::Vector3d& n_support = env.surfaces[static_cast<size_t>(e.support)].normal_W;
    const Eigen::Vector3d& n_wall = env.surfaces[static_cast<size_t>(e.wall)].normal_W;
    const Eigen::Vector3d along = e.p1_W - e.p0_W;
    Eigen::Vector3d away = n_support.cross(along).normalized();  // on the support, off the wall
    if (away.dot(n_wall) < 0.0) away = -away;
    const double object_height = 2.0 * object.HalfExtentAlong(n_support);
    const double reach = object.half_extents().maxCoeff() + params.palm_half_size_m;
    const double lift = 0.5 * object_height + params.palm_half_size_m;
    const core::Obb obb(0.5 * (e.p0_W + e.p1_W) + reach * away + lift * n_support,
                        internal::Frame(along, n_support),
                        Eigen::Vector3d(0.5 * along.norm(), reach, lift));
    const Eigen::Vector3d approach =
        internal::Tilt(-n_support, -n_wall, params.wall_approach_tilt_rad);
    eces.push_back(internal::MakeEce(EceKind::kWallGrasp, obb,
                                     core::OrientationSet::ApproachWithin(
                                         approach, params.grasp_tolerance_rad, params.so3_level),
                                     core::Wrench::Force(params.contact_force_N * n_wall),
                                     {core::ContactMode::kCaged, core::ContactMode::kGrasped}));
  }
  return eces;
}

}  // namespace ecgrasp::ece
