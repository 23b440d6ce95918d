#pragma once

#include <optional>
#include <string>
#include <vector>

#include "ecgrasp/ece/ece.h"
#include "ecgrasp/scene/ground_truth.h"
#include "ecgrasp/scene/renderer.h"
#include "ecgrasp/scene/scene.h"

namespace ecgrasp::eval {

/// The judge's tolerances. Where the object can be uses the planner's own limits (the defaults
/// of ece::EceParams), applied to the scene's true faces instead of the perceived ones.
struct JudgeOptions {
  /// A support face is tilted from the world's z by at most this [rad], and the object's lowest
  /// point lies within support_gap_m of its plane, above its outline [m].
  double support_max_tilt_rad = 0.35;
  double support_gap_m = 0.01;
  /// A face the object can be pushed onto: level with the support within this, where the
  /// vertical through the object meets the two planes [m].
  double support_max_step_m = 0.015;
  /// A grasp's line (the edge its box is built on) lies on a true edge when both its ends are
  /// within line_distance_m of the true edge's line, its direction within line_angle_rad, and
  /// at least min_overlap of its length runs along the true segment.
  double line_distance_m = 0.03;
  double line_angle_rad = 0.2;
  double min_overlap = 0.5;
  /// The bends a grasp can use: a convex rim of 60°–120° material angle for an edge grasp, a
  /// concave edge of 85°–145° between support and wall for a wall grasp (the paper's wall
  /// grasps worked at ~90°–~140°) [rad].
  double edge_min_dihedral_rad = 1.05;
  double edge_max_dihedral_rad = 2.10;
  double wall_min_dihedral_rad = 1.48;
  double wall_max_dihedral_rad = 2.53;
};

/// What the judge reads from a scene and its ground truth.
struct JudgeContext {
  /// Index into GroundTruth::faces of the face the object stands on; nullopt when none is
  /// seen (or the object does not stand on a face).
  std::optional<int> support;
  /// Per GroundTruth::faces: the object can be pushed onto it (the support among them): not
  /// the object's, tilted by at most support_max_tilt_rad, level with the support.
  std::vector<char> reachable;
  /// Per GroundTruth::edges, every centimetre along it (samples at (k + 0.5) · its length / n):
  /// both faces are there beside the edge. The renderer's ground truth pairs face planes: a
  /// table's back rim flush with a wall, a slab's end buried in the table top, or a shelf's
  /// crease where books stand meet a seen face in a line, though beside the line one face lies
  /// inside a solid. A face is there when, on a side of the edge where the face extends, the
  /// point 1 cm into it and 2 mm out along its normal is in free space. A grasp's edge is
  /// physical when at least half the samples along its overlap with the true edge are.
  std::vector<std::vector<char>> free_along;
  /// Per scene face (scene::SceneFaces, GroundTruthEdge::face_a/_b): its shape's name, also
  /// for faces the camera does not see.
  std::vector<std::string> face_names;
  /// The frame's boundary image (scene::PixelBoundary per pixel) and camera, when given: an
  /// edge grasp on no true edge whose line runs along the far side of a depth jump (at least
  /// half its samples, every 5 mm, within 2 px of an occluded or projector-shadow pixel) is on a
  /// shadow edge.
  std::vector<std::uint8_t> boundaries;
  core::CameraIntrinsics intrinsics;
  Eigen::Isometry3d X_CW = Eigen::Isometry3d::Identity();
};

/// `frame` (the one `truth` was computed from) lets the judge tell shadow edges.
JudgeContext PrepareJudge(const scene::Scene& scene, const scene::GroundTruth& truth,
                          const scene::RenderedFrame* frame = nullptr,
                          const JudgeOptions& options = JudgeOptions());

/// p lies inside a primitive of the scene (a plane's solid is behind it) or the object.
bool InsideSolid(const scene::Scene& scene, const Eigen::Vector3d& p_W);

/// A plan's final grasp against the ground truth.
struct GraspJudgement {
  /// The grasp uses a real feature the object can reach:
  /// - surface grasp: the object stands on a true support face;
  /// - edge grasp: its line lies on a true, physical convex edge (not the object's) of a face the
  /// object
  ///   can be pushed onto, bent within the edge range;
  /// - wall grasp: its line lies on a true, physical concave edge (not the object's) between such a
  /// face
  ///   and another face, bent within the wall range.
  bool real = false;
  /// The feature it lies on ("the convex edge of table / table"), or why it is not real
  /// ("on no true convex edge", "on the convex edge of box_2 / box_2, whose faces the object
  /// cannot be pushed onto").
  std::string reason;
  /// Index into GroundTruth::edges of the edge it lies on (-1 for none or a surface grasp).
  int edge = -1;
  /// An edge grasp on a shadow edge (see JudgeContext::boundaries): never real.
  bool shadow_edge = false;
};

/// Judges a grasp ECE (kind surface_grasp, wall_grasp or edge_grasp, built by ecgrasp's
/// extractors: a wall or edge grasp's box runs along its edge) in the world frame of the scene
/// `truth` and `context` were computed for. @throws std::invalid_argument for another kind of
/// ECE or a `context` of another ground truth.
GraspJudgement JudgeGrasp(const scene::GroundTruth& truth, const JudgeContext& context,
                          const ece::Ece& grasp, const JudgeOptions& options = JudgeOptions());

}  // namespace ecgrasp::eval
