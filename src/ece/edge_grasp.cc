// Edge-constrained grasp (Sec. IV): the object near a convex edge, partly protruding; the open
// hand wraps its fingers around the exposed part; w is the torque of the fingers still on the
// surface while half the hand has passed the edge; C = {caged, grasped}. Perception never
// reports shadow edges, so none reach this extractor.
#include "ecgrasp/ece/extractors.h"
#include "extract_common.h"

namespace ecgrasp::ece {

std::vector<Ece> ExtractEdgeGrasps(const Environment& env, const EceParams& params) {
  std::vector<Ece> eces;
  const core::Obb& object = env.object_W;
  for (const EnvironmentEdge& e : env.edges) {
    if (e.kind != perception::EdgeKind::kConvex) continue;
    // A rim of a surface the object can be pushed along (not a box top or keyboard beside it).
    if (!ObjectCanReach(env, e.support, params)) continue;
    if (e.dihedral_rad < params.edge_min_dihedral_rad ||
        e.dihedral_rad > params.edge_max_dihedral_rad) {
      continue;
    }
    const Surface& support = env.surfaces[static_cast<size_t>(e.support)];
    const Eigen::Vector3d& n = support.normal_W;
    const Eigen::Vector3d along = e.p1_W - e.p0_W;
    const Eigen::Vector3d mid = 0.5 * (e.p0_W + e.p1_W);
    Eigen::Vector3d out = n.cross(along).normalized();  // off the support, past the edge
    if (out.dot(mid - support.centroid_W) < 0.0) out = -out;
    const double object_height = 2.0 * object.HalfExtentAlong(n);
    const double reach = object.half_extents().maxCoeff() + params.palm_half_size_m;
    const double lift = 0.5 * object_height + params.palm_half_size_m;
    const core::Obb obb(mid + lift * n, internal::Frame(along, n),
                        Eigen::Vector3d(0.5 * along.norm(), reach, lift));
    const Eigen::Vector3d approach = internal::Tilt(-n, out, params.edge_approach_tilt_rad);
    core::Wrench w = core::Wrench::Force(params.contact_force_N * n);
    w.torque_Nm = params.edge_torque_Nm * n.cross(out);
    eces.push_back(internal::MakeEce(EceKind::kEdgeGrasp, obb,
                                     core::OrientationSet::ApproachWithin(
                                         approach, params.grasp_tolerance_rad, params.so3_level),
                                     w, {core::ContactMode::kCaged, core::ContactMode::kGrasped}));
  }
  return eces;
}

}  // namespace ecgrasp::ece
