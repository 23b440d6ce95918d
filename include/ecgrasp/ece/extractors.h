#pragma once

#include <vector>

#include <Eigen/Geometry>

#include "ecgrasp/ece/ece.h"
#include "ecgrasp/ece/ece_params.h"
#include "ecgrasp/ece/environment.h"

namespace ecgrasp::ece {

/// The six extractors of the paper's Section IV, one file each, each a pure function of the
/// environment (features in W, object box). Ids are left 0; ExtractEces numbers them.

/// Visually-constrained positioning: a box grown in visible free space from the hand position
/// until it touches a depth measurement; R = all, w = 0, C = {away}.
std::vector<Ece> ExtractPositioning(const Environment& env, const Eigen::Vector3d& p_WH,
                                    const EceParams& params);
/// Whether ExtractPositioning finds visible free space at p_WH (its first box, one growth step
/// around p_WH, is free), without growing the box.
bool PositioningStartsAt(const Environment& env, const Eigen::Vector3d& p_WH,
                         const EceParams& params);
/// Object-constrained caging: the box pre-grasp above the object's top; R = approaches from
/// above closing across the object's shorter side; w = 0, C = {away, caged}.
std::vector<Ece> ExtractCaging(const Environment& env, const EceParams& params);
/// Surface-constrained sliding: per planar segment, the maximum inscribed rectangle offset by
/// the palm ({away}) or by the object ({caged}); R = palm facing the surface, any yaw; w = the
/// surface's push into the palm. Plus the object's top face from its box, {away} only: the palm
/// comes down on it from free space before caging an object too tall to cage from the support.
std::vector<Ece> ExtractSliding(const Environment& env, const EceParams& params);
/// Surface-constrained grasp: the object box on its flat support; R = normal to the support;
/// w = push into the palm; C = {caged, grasped}.
std::vector<Ece> ExtractSurfaceGrasps(const Environment& env, const EceParams& params);
/// Wall-constrained grasp: concave edges between a support and a wall at ~90°–140°; obb along
/// the edge; R = palm pushing toward the wall; w = the wall's push; C = {caged, grasped}.
std::vector<Ece> ExtractWallGrasps(const Environment& env, const EceParams& params);
/// Edge-constrained grasp: convex edges of a support (never a shadow edge: perception rejects
/// those); obb straddling the edge; R = from the edge geometry; w = torque of the fingers still
/// on the surface; C = {caged, grasped}.
std::vector<Ece> ExtractEdgeGrasps(const Environment& env, const EceParams& params);

/// Where the object can be: on its support, or on a surface it can be pushed to from there.
/// True iff surface s is not the object's, is tilted from the object's "up" by at most
/// support_max_tilt_rad (it can rest there), and its plane, where the vertical through the
/// object's centre meets it, is within support_max_step_m of the support's plane (of the box's
/// lowest point without a support). {caged} sliding ECEs exist only on such surfaces, and wall
/// and edge grasps only on their edges. Coplanar surfaces that a gap separates from the support
/// count too: the rule does not follow the surfaces' outlines.
bool ObjectCanReach(const Environment& env, int s, const EceParams& params);

/// The five whose ECEs do not depend on the hand pose (all but positioning), in the order
/// caging, sliding, surface, wall, edge; ids left 0.
/// @throws std::invalid_argument on invalid params.
std::vector<Ece> ExtractHandIndependentEces(const Environment& env, const EceParams& params);

/// The positioning ECE grown from p_WH (none if p_WH is not in visible free space) followed by
/// `rest`, numbered 0, 1, …: ExtractEces for a second hand pose without rerunning the other
/// five extractors.
std::vector<Ece> WithPositioning(const Environment& env, const Eigen::Vector3d& p_WH,
                                 const EceParams& params, const std::vector<Ece>& rest);

/// All six, numbered 0, 1, … in the order positioning, caging, sliding, surface, wall, edge.
/// @throws std::invalid_argument on invalid params.
std::vector<Ece> ExtractEces(const Environment& env, const Eigen::Vector3d& p_WH,
                             const EceParams& params);

}  // namespace ecgrasp::ece
