#pragma once

#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ecgrasp/robot/robot_model.h"
#include "ecgrasp/sim/world.h"

namespace ecgrasp::sim {

/// Options of RunTopGrasp. Times in [s], lengths in [m].
struct TopGraspOptions {
  double torque_limit_Nm = 2.0;     ///< finger motor torque limit while closing and holding
  double clearance_m = 0.01;        ///< palm plate above the object's top face when closing
  double approach_height_m = 0.05;  ///< start this much higher and descend
  double approach_time_s = 0.5;
  double settle_time_s = 0.3;
  double close_time_s = 1.5;
  double lift_m = 0.10;
  double lift_time_s = 1.0;
  double lifted_settle_time_s = 0.5;
  double hold_time_s = 2.0;
  /// Success: the object rose with the palm (at least the palm's rise - max_slip_m, and at
  /// least lift_m / 2), and moved in the palm frame by at most max_slip_m while lifting and
  /// while holding. (The palm rises ~9 of the 10 cm: its impedance yields under the load and
  /// it starts a few mm high, pushed up by the fingers pressing the object on the table.)
  double max_slip_m = 0.01;

  bool IsValid(std::string* error = nullptr) const;
};

/// What RunTopGrasp measured.
struct TopGraspResult {
  bool reachable = false;  ///< IK found the grasp and approach poses, the approach is free
  std::string reason;      ///< why not held (empty when held)
  Eigen::Isometry3d X_WPalm_grasp = Eigen::Isometry3d::Identity();
  Eigen::VectorXd q_grasp;         ///< arm configuration of the grasp pose
  int contacts_after_closing = 0;  ///< hand-object contact points
  double lifted_m = 0.0;           ///< rise of the object's centre
  double palm_lifted_m = 0.0;      ///< rise of the palm over the same time
  double slip_lift_m = 0.0;        ///< object motion in the palm frame while lifting
  double slip_hold_m = 0.0;        ///< ... while holding
  Eigen::Vector3d mean_force_W_N = Eigen::Vector3d::Zero();  ///< F/T, last quarter of the hold
  double weight_N = 0.0;                                     ///< the object's weight, m |g|
  double simulated_s = 0.0;
  bool held = false;
};

/// A top grasp of the world's target box with the palm pointing along gravity: the palm's x
/// axis along the box's longer horizontal side (F1, F2 on one side, F3 on the other close
/// across the shorter one), descend to the box top + clearance, close with the torque limit,
/// lift, hold; the arm under the hybrid controller (pure impedance), the hand under
/// HandController. IK from `model` (its base link at world.LinkPose("wam_base")); the seed
/// branch with the largest joint-limit margin that keeps the wrist away from q6 = 0 is used.
/// Not holding or not reaching is a result, not an error.
/// @throws std::invalid_argument if options are not valid (names the field).
TopGraspResult RunTopGrasp(World& world, const robot::RobotModel& model,
                           const TopGraspOptions& options = {});

}  // namespace ecgrasp::sim
