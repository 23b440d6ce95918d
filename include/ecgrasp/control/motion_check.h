#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ecgrasp/control/build_automaton.h"
#include "ecgrasp/control/hand_geometry.h"
#include "ecgrasp/control/hybrid_automaton.h"
#include "ecgrasp/core/obb.h"

namespace ecgrasp::control {

/// A measured point inside the hand somewhere along a free-space motion.
struct MotionHit {
  bool hit = false;
  std::string mode;  ///< the mode whose motion it is
  std::string part;  ///< "palm", "F1", "F2", "F3" or an arm link ("wam_link4")
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();   ///< the point
  Eigen::Vector3d p_WH = Eigen::Vector3d::Zero();  ///< where the hand was then
  /// The arm branch the check is of, an index into the checker's branches of the arm through
  /// the automaton's poses (robot::SolveArmBranches; 0, the best, for a hand alone): when no
  /// hit, the one to run (sim::ExecutionOptions::arm_branch); when a hit, the best's.
  int arm_branch = 0;
};

/// "F3 would touch the measured surface at (x, y, z) m, the hand at (x, y, z) m" (mm
/// precision), for messages; "" when there is no hit.
std::string DescribeHit(const MotionHit& hit);

/// The hand as CheckFreeSpaceMotions sweeps it, in H at one pre-shape: the palm housing (a box
/// of half sizes palm_half_x × palm_half_y × kPalmDepth_m / 2 centred kPalmDepth_m / 2 behind
/// the face) and each finger as two capsules of radius finger_half_width_m, knuckle → distal
/// joint → tip (F1, F2 at x = -/+ finger_offset_x opening toward -y, F3 at x = 0 toward +y).
struct HandShape {
  static constexpr double kPalmDepth_m = 0.08;

  HandShape(const HandGeometry& hand, double proximal_rad);

  std::array<std::array<Eigen::Vector3d, 3>, 3> fingers;  ///< knuckle, distal joint, tip
  Eigen::Vector3d palm_half_extents_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d palm_center_H = Eigen::Vector3d::Zero();
  double finger_radius_m = 0.0;
  double radius_m = 0.0;  ///< of a sphere about H's origin that holds the whole hand

  /// "palm", "F1", "F2", "F3" for the part of the hand at X_WH (X_HW its inverse) that holds
  /// p_W, nullptr if none does.
  const char* PartAt(const Eigen::Isometry3d& X_HW, const Eigen::Vector3d& p_W) const;
};

/// Whether mode m of `automaton` moves the hand through free space (checked for collisions):
/// approach, and positioning and caging modes unless the mode before held a force (a lift off
/// the surface the hand slid on starts in contact).
bool MovesInFreeSpace(const HybridAutomaton& automaton, int m);

/// One straight free-space motion as the checks step along it: segment `segment` of mode
/// `mode`, from X_from to X_to (the nominal poses of the mode's waypoints, from its entry), with
/// the pre-shape before the mode and its own.
struct FreeSpaceMotion {
  int mode = 0;
  int segment = 0;  ///< 0: from the mode's entry pose to its first waypoint
  Eigen::Isometry3d X_from = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_to = Eigen::Isometry3d::Identity();
  double proximal_before_rad = 0.0;
  double proximal_rad = 0.0;
  int steps = 1;  ///< poses at t = s / steps, s = 0..steps

  /// The hand pose at step s (linear in position, slerp in orientation).
  Eigen::Isometry3d At(int s) const;
};

/// The free-space motions of `automaton` (MovesInFreeSpace), one per waypoint (a mode that
/// holds its entry pose gives one motion of length 0), in order, stepped at most step_m
/// and 0.05 rad apart. @throws std::invalid_argument if step_m < 1e-4 or is not finite, or a
/// motion is longer than 10 m (not a motion of a robot arm: a hand-edited start pose, say).
std::vector<FreeSpaceMotion> FreeSpaceMotions(const HybridAutomaton& automaton, double step_m);

/// Sweeps the hand — the palm housing (palm_half_x × palm_half_y, 8 cm behind the face) and the
/// three fingers as capsules of radius finger_half_width_m along knuckle → distal joint → tip,
/// at the mode's pre-shape and at the one before — along the nominal straight-line motion of
/// every mode that moves in free space (approach, positioning and caging modes not starting
/// from a contact), in steps of at most step_m and 0.05 rad, and returns the first of
/// `points_W` (what the robot measured, e.g. the depth image's points in W) inside it. Points
/// within margin_m of the object box are not obstacles (the hand is meant to reach it).
/// Brute force over the points inside the motion's bounding box, culled by a sphere about the
/// hand. @throws std::invalid_argument if step_m < 1e-4 or margin_m < 0, or a free-space
/// motion is longer than 10 m (not a robot motion: a hand-edited start pose, say).
MotionHit CheckFreeSpaceMotions(const HybridAutomaton& automaton, const HandGeometry& hand,
                                const std::vector<Eigen::Vector3d>& points_W,
                                const core::Obb& object_W, double step_m = 0.01,
                                double margin_m = 0.01);

/// The automaton of BuildAutomaton with the first pre-grasp orientation of GraspOrientations
/// whose free-space motions CheckFreeSpaceMotions finds free, and which one that was.
struct CheckedAutomaton {
  HybridAutomaton automaton;  ///< options.grasp_orientation's when none is free
  int orientation = 0;
  int arm_branch = 0;  ///< MotionHit::arm_branch of the free check (0 when none is free)
  bool collision_free = false;
  MotionHit first_hit;  ///< of options.grasp_orientation's automaton, when none is free
};

/// Tries the orientations from options.grasp_orientation on. @throws as BuildAutomaton.
CheckedAutomaton BuildCollisionFreeAutomaton(
    const planning::Plan& plan, const std::vector<ece::Ece>& eces, const core::Obb& object_W,
    const Eigen::Vector3d& gravity_W, const Eigen::Isometry3d& X_WH_start,
    const std::vector<Eigen::Vector3d>& points_W, const AutomatonOptions& options = {});

/// A check of an automaton's motions (CheckFreeSpaceMotions, robot::MotionCollisionChecker).
using MotionCheck = std::function<MotionHit(const HybridAutomaton&)>;

/// As above with any check. @throws as BuildAutomaton and `check`.
CheckedAutomaton BuildCollisionFreeAutomaton(
    const planning::Plan& plan, const std::vector<ece::Ece>& eces, const core::Obb& object_W,
    const Eigen::Vector3d& gravity_W, const Eigen::Isometry3d& X_WH_start, const MotionCheck& check,
    const AutomatonOptions& options = {});

}  // namespace ecgrasp::control
