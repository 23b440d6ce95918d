#pragma once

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
  std::string mode;                                ///< the mode whose motion it is
  std::string part;                                ///< "palm", "F1", "F2" or "F3"
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();   ///< the point
  Eigen::Vector3d p_WH = Eigen::Vector3d::Zero();  ///< where the hand was then
};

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
  bool collision_free = false;
  MotionHit first_hit;  ///< of options.grasp_orientation's automaton, when none is free
};

/// Tries the orientations from options.grasp_orientation on. @throws as BuildAutomaton.
CheckedAutomaton BuildCollisionFreeAutomaton(
    const planning::Plan& plan, const std::vector<ece::Ece>& eces, const core::Obb& object_W,
    const Eigen::Vector3d& gravity_W, const Eigen::Isometry3d& X_WH_start,
    const std::vector<Eigen::Vector3d>& points_W, const AutomatonOptions& options = {});

}  // namespace ecgrasp::control
