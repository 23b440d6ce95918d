#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ecgrasp/control/hand_geometry.h"
#include "ecgrasp/control/hybrid_automaton.h"
#include "ecgrasp/core/obb.h"
#include "ecgrasp/ece/ece.h"
#include "ecgrasp/planning/find_plans.h"

namespace ecgrasp::control {

/// How BuildAutomaton turns ECEs into controllers. Lengths [m], speeds [m/s], forces [N].
struct AutomatonOptions {
  HandGeometry hand;
  /// Trajectory speeds: in free space, in contact (guarded moves, slides, pushes), rotations.
  double free_speed_m_per_s = 0.15;
  double contact_speed_m_per_s = 0.03;
  double angular_speed_rad_per_s = 0.6;
  /// A guarded move starts this far from the expected contact and gives up this far past it.
  double clearance_m = 0.03;
  double guarded_overshoot_m = 0.04;
  /// Caging: the fingertips' inner sides this far outside the object. Sliding {away} toward the
  /// object: the fingers pass it with this gap, the palm face clears its top by this much, and
  /// the hand touches the support run_up_m before the object's near side.
  double finger_gap_m = 0.015;
  double run_up_m = 0.05;
  /// Pushes of the caged object aim this far past the contact they wait for.
  double push_overshoot_m = 0.03;
  /// Edge grasps: the object is pushed until this fraction of its extent across the edge
  /// protrudes (< 0.5: its centre of mass stays on the support).
  double edge_protrusion_fraction = 0.35;
  /// The fingers wrap the protruding part, closing along the edge, when the object can be
  /// pushed this far over it [m] with at most max_protrusion_fraction of its extent
  /// protruding (the push then goes that far): the BH-262's finger pair beside the edge needs
  /// 2 × (0.025 + 0.012) = 7.4 cm plus a gap. Otherwise the fingers that pushed it pinch it.
  double min_wrap_protrusion_m = 0.09;
  double max_protrusion_fraction = 0.45;
  /// Wrench-change switches: the projected change that counts as the predicted contact.
  double contact_force_threshold_N = 2.0;
  /// The push toward a wall waits for the wall to push back: a change along the wall's normal
  /// of at least this [N]. Higher than a contact with the support, so that the box's friction
  /// or a gentle slope (a 170° crease the box climbs) does not count as a wall.
  double wall_contact_force_N = 4.0;
  double contact_torque_threshold_Nm = 0.1;
  double wrench_hold_s = 0.01;
  /// A mode in free space (positioning, caging) fails when the F/T force changes by this much
  /// in any direction: the hand hit something the plan did not expect.
  double collision_force_N = 10.0;
  /// Pose switches.
  double position_tolerance_m = 0.01;
  double angle_tolerance_rad = 0.1;
  /// Every mode fails after timeout_factor times its expected duration plus timeout_margin_s.
  double timeout_factor = 2.0;
  double timeout_margin_s = 2.0;
  /// Grasp: finger torque limit [N m]; the normal force of a compliant wrist while closing
  /// (0: the grasp ECE's wrench) [N]; the stall switch's hold time [s].
  double grasp_torque_limit_Nm = 2.0;
  double grasp_press_force_N = 0.0;
  double stall_hold_s = 0.1;
  /// Contact force of a slide or push whose ECE has none to say (0: the ECE's) [N].
  double contact_force_N = 0.0;
  /// Lift the grasped object this high against gravity (the hand sags ~1 cm under the load; a
  /// successful run lifts the object >= 10 cm), the lift switch's tolerance, then hold [s].
  double lift_m = 0.15;
  double lift_tolerance_m = 0.03;
  double hold_s = 2.0;
  /// Which pre-grasp orientation to use, an index into GraspOrientations (0: the preferred).
  int grasp_orientation = 0;

  /// Every field in range; otherwise *error names the field.
  bool IsValid(std::string* error = nullptr) const;
};

/// The hand orientations R_WH a plan's pre-grasp may use, best first: palm facing the object's
/// support (H's z = gravity direction), fingers closing (H's y) along one of the object box's
/// two horizontal axes, either way round; only those the plan's caging ECE holds (all four when
/// the plan has none). Preferred: closing along the direction the plan pushes the caged object
/// (toward its wall or edge; the fingers then cage it in that direction), else across the
/// shorter side; the pair F1, F2 behind the object when it is pushed (two contacts push it
/// straight, F3 alone lets it turn); then the smallest rotation from the start pose.
/// A side pre-grasp (the plan's caging ECE beside the object, holding none of those; see
/// ece::SideGraspFaces): the palm facing that face, closing along it, either way round, pitched
/// 0.2 rad down about the closing axis (the lower fingertip, not the arm's wrist, comes down
/// on the support first; the side ECEs hold the unpitched rotations' cells, so a mode's
/// target_in_intersection is false where the pitched one falls outside them), the smallest
/// rotation from the start first.
/// @throws std::invalid_argument as BuildAutomaton.
std::vector<Eigen::Matrix3d> GraspOrientations(const planning::Plan& plan,
                                               const std::vector<ece::Ece>& eces,
                                               const core::Obb& object_W,
                                               const Eigen::Vector3d& gravity_W,
                                               const Eigen::Isometry3d& X_WH_start);

/// The plan as a hybrid automaton (the paper's Sec. III: "we construct a hybrid automaton by
/// using hybrid position/force controllers", switched by contact). Modes, in order:
/// - approach: the hand opens to its first pre-shape at X_WH_start (FingersAt);
/// - per ECE X_i, heading for X_{i+1}:
///   - positioning: free-space motion to the pre-contact pose of the next ECE (PoseReached);
///   - a contact ECE reached from free space first gets a guarded move along its wrench's
///     direction until the wrench changes as w_i - w_{i-1} predicts (WrenchChange);
///   - sliding {away}: the normal force held, the hand slides in the surface's plane until it
///     is over the object, the object passing between the open fingers (PoseReached);
///   - caging: lift off, pre-shape the fingers around the object, the palm over it at the box
///     pre-grasp (PoseReached, FingersAt);
///   - sliding {caged}: the normal force held, the caged object pushed along the support
///     toward the next ECE until its contact fires (WrenchChange: the wall pushing back, the
///     torque of fingers that passed the edge);
///   - surface grasp: close with the wrist compliant along the support normal
///     (FingersStalled); wall grasp: push against the wall while closing; edge grasp: push the
///     object over the edge until it protrudes (PoseReached), then close;
/// - lift (PoseReached) and hold (Clock) to success.
/// Every mode also has a timeout switch to failure naming what did not happen. Targets are
/// chosen in the intersection of consecutive ECEs (obb_i ∩ obb_j, R_i ∩ R_j) where the hand's
/// geometry allows (ControlMode::target_in_intersection says where it does not: a pre-grasp
/// height the fingers need, say).
/// @param object_W the object box in W; gravity_W [m/s^2]; X_WH_start the hand at the start.
/// @throws std::invalid_argument if a plan id is not in `eces`, the plan is empty, inputs are
///   not finite, options are not valid (names the field), or the ECEs give no valid automaton
///   (a predicted wrench change of zero, say).
HybridAutomaton BuildAutomaton(const planning::Plan& plan, const std::vector<ece::Ece>& eces,
                               const core::Obb& object_W, const Eigen::Vector3d& gravity_W,
                               const Eigen::Isometry3d& X_WH_start,
                               const AutomatonOptions& options = {});

}  // namespace ecgrasp::control
