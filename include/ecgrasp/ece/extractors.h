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
/// Whether the camera measured a surface in front of p_W at its pixel, within
/// free_space_margin_m: p_W is occupied or hidden behind something. False where nothing is
/// known (no features, outside the image, no depth at the pixel).
bool MeasuredInFront(const Environment& env, const Eigen::Vector3d& p_W, const EceParams& params);
/// Object-constrained caging: the box pre-grasp above the object's top; R = approaches from
/// above closing across the object's shorter side; w = 0, C = {away, caged}. Plus, per face of
/// SideGraspFaces, the side pre-grasp: palm positions in front of the face, from 1 cm into the
/// box to finger_reach_m out; R = the palm facing the face, closing along it.
std::vector<Ece> ExtractCaging(const Environment& env, const EceParams& params);

/// A vertical face of the object a side grasp comes to: its outward normal n (horizontal)
/// and the two hand rotations (z = −n, closing axis y = ±up × n).
struct SideFace {
  Eigen::Vector3d normal_W = Eigen::Vector3d::UnitX();
  std::vector<Eigen::Quaterniond> rotations;
};

/// The faces to grasp the object from the side: none without features or a support, if it is lower
/// than side_grasp_min_height_m, or nothing is measured in the column above its top up to
/// top_grasp_headroom_m (MeasuredInFront at its axis and 3 cm to each side, every 4 cm from
/// 6 cm over the top; the hand comes from above there); else each vertical face at most
/// max_caging_width_m wide with visible free space in front of it (PositioningStartsAt every
/// 6 cm out to 24 cm, at the object's mid-height) whose two rotations' grid cells approach
/// more steeply from the side than any other ECE's orientation set reaches (palm-down sets to
/// sliding_tolerance_rad or grasp_tolerance_rad from vertical; wall and edge sets to their
/// approach tilt plus grasp_tolerance_rad, 79° by default): side pre-grasps lead only to side
/// grasps (and to sliding {away} on a wall the palm faces, as any caging ECE may).
std::vector<SideFace> SideGraspFaces(const Environment& env, const EceParams& params);
/// Surface-constrained sliding: per planar segment, the maximum inscribed rectangle offset by
/// the palm ({away}) or by the object ({caged}); R = palm facing the surface, any yaw; w = the
/// surface's push into the palm. Plus the object's top face from its box, {away} only: the palm
/// comes down on it from free space before caging an object too tall to cage from the support.
std::vector<Ece> ExtractSliding(const Environment& env, const EceParams& params);
/// Surface-constrained grasp: the object box on its flat support; R = normal to the support;
/// w = push into the palm; C = {caged, grasped}. Plus, per face of SideGraspFaces, the grasp
/// from the side: R = the side caging's; w = the face's push into the palm (along n).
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
