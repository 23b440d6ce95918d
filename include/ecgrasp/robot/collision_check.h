#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ecgrasp/control/hand_geometry.h"
#include "ecgrasp/control/hybrid_automaton.h"
#include "ecgrasp/control/motion_check.h"
#include "ecgrasp/core/obb.h"
#include "ecgrasp/robot/collision_primitive.h"
#include "ecgrasp/robot/robot_model.h"

namespace ecgrasp::robot {

/// What the robot knows of its surroundings: the measured points as an occupancy octree
/// (OctoMap). Every leaf of `resolution_m` that holds a point is occupied; all other space is
/// unknown and not an obstacle (a depth image says nothing behind its surfaces). Shapes are
/// collided with it by FCL (Debian's libfcl is built with OctoMap). Cheap to copy (shared,
/// immutable); thread-safe.
class OccupancyMap {
 public:
  /// An empty map (nothing occupied) of 1 cm leaves.
  OccupancyMap();

  /// Points that are not finite, or inside `free_box` grown by `margin_m` (the object the hand
  /// is meant to touch), are left out.
  /// @throws std::invalid_argument if resolution_m is not in [1 mm, 1 m] or margin_m < 0.
  static OccupancyMap FromPoints(const std::vector<Eigen::Vector3d>& points_W,
                                 double resolution_m = 0.01,
                                 const std::optional<core::Obb>& free_box = std::nullopt,
                                 double margin_m = 0.01);

  double resolution_m() const;
  /// Occupied leaves (a pruned leaf of 8 occupied children counts once).
  std::size_t num_occupied_leaves() const;

  /// The first place (a point of the shape inside an occupied leaf, from FCL's contact) where
  /// the shape touches an occupied leaf, or nothing. A box of half extents `h` at X_WS; a
  /// capsule of radius r around the segment a → b; a cylinder of radius r and length l along
  /// S's z, centred at S's origin; a sphere of radius r at S's origin.
  std::optional<Eigen::Vector3d> CollideBox(const Eigen::Isometry3d& X_WS,
                                            const Eigen::Vector3d& half_extents_m) const;
  std::optional<Eigen::Vector3d> CollideCapsule(const Eigen::Vector3d& a_W,
                                                const Eigen::Vector3d& b_W, double radius_m) const;
  std::optional<Eigen::Vector3d> CollideCylinder(const Eigen::Isometry3d& X_WS, double radius_m,
                                                 double length_m) const;
  std::optional<Eigen::Vector3d> CollideSphere(const Eigen::Vector3d& p_W, double radius_m) const;

  struct Impl;

 private:
  explicit OccupancyMap(std::shared_ptr<const Impl> impl);
  std::shared_ptr<const Impl> impl_;
};

/// One collision primitive of an arm link (a URDF <collision> of a box, cylinder or sphere).
struct LinkShape : CollisionPrimitive {
  int link_index = 0;  ///< into RobotModel::link_names()
  std::string link;
  Eigen::Isometry3d X_LS = Eigen::Isometry3d::Identity();
};

/// The collision primitives of the arm links of `model`'s chain in `urdf_path`: every chain link
/// but the first (the base, mounted on its pedestal) and the last (the palm: the hand is
/// control::HandShape). @throws std::runtime_error if the file is not a URDF;
/// std::invalid_argument if a chain link has a mesh collision (names link and file).
std::vector<LinkShape> ArmLinkShapes(const RobotModel& model, const std::string& urdf_path);

/// The arm configurations SolveArmBranches seeds its inverse kinematics with (the WAM's
/// elbow-up branches: upper-arm twist 0, ±1 rad, wrist roll ±pi/2, 0, shoulder yaw 0,
/// ±0.6 rad; 27).
std::vector<Eigen::VectorXd> ArmIkSeeds();

/// One arm branch through a sequence of end-link poses: a start configuration and one per
/// target, each solved from the one before.
struct ArmBranch {
  Eigen::VectorXd q_start;                 ///< empty when the start pose has no solution
  std::vector<Eigen::VectorXd> q_targets;  ///< of the targets reached, in order
  /// Index of the first target not reached (-1: all reached, or the start has no solution).
  int first_unreached = -1;
  bool reached_all() const { return q_start.size() > 0 && first_unreached < 0; }
};

/// Inverse kinematics of `X_BE_start` and then every target (end-link poses in the model's base
/// frame), each chained from the last (a restart-free attempt first, `ik` if that fails), for
/// every seed of ArmIkSeeds: the distinct branches (start configurations 1e-3 rad apart or
/// more) with a start solution, best first: those that reach the most targets, then those
/// with the largest margin to the joint limits and to the q6 = 0 wrist singularity.
/// Deterministic: ExecutePlan runs the one MotionCollisionChecker found free by its index.
std::vector<ArmBranch> SolveArmBranches(const RobotModel& model,
                                        const Eigen::Isometry3d& X_BE_start,
                                        const std::vector<Eigen::Isometry3d>& X_BE_targets,
                                        const IkOptions& ik = {});

/// SolveArmBranches through an automaton's start pose and every mode's nominal end
/// (control::NominalEnds), for the palm (the automaton's poses are of H, the palm face,
/// palm_face_offset_m in front of the palm), the arm's base at X_WBase: one computation for
/// the branches ExecutePlan runs and those MotionCollisionChecker checks, so that an index
/// means the same branch in both.
std::vector<ArmBranch> ArmBranchesOf(const RobotModel& model, const Eigen::Isometry3d& X_WBase,
                                     const control::HybridAutomaton& automaton,
                                     const IkOptions& ik = {});

/// The first of SolveArmBranches (q_start empty when the start pose has no solution).
ArmBranch SolveArmBranch(const RobotModel& model, const Eigen::Isometry3d& X_BE_start,
                         const std::vector<Eigen::Isometry3d>& X_BE_targets,
                         const IkOptions& ik = {});

/// How MotionCollisionChecker steps along the motions.
struct CollisionCheckOptions {
  double step_m = 0.01;  ///< at most this far (and 0.05 rad) between checked hand poses
  robot::IkOptions ik;   ///< of the arm along the motion (chained from step to step)
};

/// Checks the free-space motions of hybrid automata (control::FreeSpaceMotions) with FCL
/// against an OccupancyMap: at every step, the hand (control::HandShape at the pre-shape before
/// the mode and at the mode's own) and, when an arm is given, every arm link at the inverse
/// kinematics of that hand pose, chained from the step before, starting each motion from the
/// configuration ExecutePlan will have there (SolveArmBranches over the modes' nominal ends).
/// The arm's branches are tried best first until one is free (MotionHit::arm_branch says
/// which; a hand that hits is the same on every branch). A step whose pose has no inverse
/// kinematics is not checked for the arm (ExecutePlan reports it unreachable). Thread-safe
/// after construction.
class MotionCollisionChecker {
 public:
  /// The hand only.
  MotionCollisionChecker(OccupancyMap map, control::HandGeometry hand,
                         CollisionCheckOptions options = {});
  /// The hand and the arm of `model` (chain wam_base → bh_palm) with the link shapes of
  /// `urdf_path`, its base at X_WBase. @throws as ArmLinkShapes; std::invalid_argument if
  /// options.step_m < 1e-4.
  MotionCollisionChecker(OccupancyMap map, control::HandGeometry hand, const RobotModel& model,
                         const std::string& urdf_path, const Eigen::Isometry3d& X_WBase,
                         CollisionCheckOptions options = {});

  /// The first collision along the automaton's free-space motions: part is "palm", "F1".."F3"
  /// or the arm link's name, p_W the place, p_WH the hand's position then.
  /// @throws as control::FreeSpaceMotions.
  control::MotionHit Check(const control::HybridAutomaton& automaton) const;

  /// As a control::MotionCheck (for control::BuildCollisionFreeAutomaton).
  control::MotionCheck AsCheck() const;

  /// The start of the automaton only, far cheaper than Check: the hand along the first mode's
  /// free-space motions (the approach) and, with an arm, the arm at the start pose and at the
  /// first mode's end on the distinct inverse-kinematics solutions through the two
  /// (SolveArmBranches), best first, until one is free. A hit when the hand hits, or the arm on
  /// every solution (part: the first solution's link; "arm" with p_W the hand's place when no
  /// solution reaches both poses); an empty map is free. MotionHit::arm_branch indexes these
  /// solutions, not ArmBranchesOf's. @throws as control::FreeSpaceMotions.
  control::MotionHit CheckStart(const control::HybridAutomaton& automaton) const;

  const OccupancyMap& map() const { return map_; }
  bool checks_arm() const { return model_ != nullptr; }

 private:
  // The check with the arm on `branch` (empty: the hand only where it has no configuration).
  // The first arm link at configuration q that touches the map: its name and the place.
  std::optional<std::pair<std::string, Eigen::Vector3d>> ArmCollision(
      const Eigen::VectorXd& q) const;
  control::MotionHit CheckBranch(const control::HybridAutomaton& automaton,
                                 const std::vector<control::FreeSpaceMotion>& motions,
                                 const ArmBranch& branch) const;

  OccupancyMap map_;
  control::HandGeometry hand_;
  CollisionCheckOptions options_;
  std::shared_ptr<const RobotModel> model_;
  std::vector<LinkShape> arm_shapes_;
  Eigen::Isometry3d X_WBase_ = Eigen::Isometry3d::Identity();
};

}  // namespace ecgrasp::robot
