#include "ecgrasp/sim/top_grasp.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ecgrasp/core/check.h"
#include "ecgrasp/core/obb.h"
#include "ecgrasp/sim/arm_controller.h"
#include "ecgrasp/sim/control_loop.h"
#include "ecgrasp/sim/hand_controller.h"

namespace ecgrasp::sim {
namespace {

// Distance of bh_palm's origin from the palm plate's face (URDF: bh_palm collision).
constexpr double kPalmSurfaceZ = 0.0785;

// A closing fingertip (F3; F1 and F2 mirror it) in the palm frame at proximal angle `prox`,
// coupled (distal = proximal / 3), from the simulator's own finger kinematics: the hand is
// teleported there. The caller resets the hand afterwards.
Eigen::Vector3d FingertipInPalm(World& world, double prox) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(kNumHandJoints);
  q[static_cast<int>(HandJoint::kF3Proximal)] = prox;
  q[static_cast<int>(HandJoint::kF3Distal)] = prox / 3.0;
  world.ResetHand(q);
  return world.PalmPose().inverse() * world.LinkPose("bh_f3_tip").translation();
}

struct Preshape {
  double proximal_rad = 0.0;  // fingers opened to this
  double depth_m = 0.0;       // fingertip depth along palm z where it crosses the box side
};

// The pre-shape that leaves the fingertips 2 cm outside the box's side (|palm y| = half_width),
// and the depth at which the closing fingertip then crosses that side.
Preshape PreshapeFor(World& world, double half_width) {
  constexpr double kFingertipRadius = 0.0065;  // distal tip cylinder (URDF)
  Preshape preshape;
  bool outside_found = false;
  for (double prox = 0.0; prox <= 2.44; prox += 0.01) {
    const Eigen::Vector3d p_PT = FingertipInPalm(world, prox);
    const double gap = std::abs(p_PT.y()) - half_width - kFingertipRadius;
    if (!outside_found && gap <= 0.02) {
      preshape.proximal_rad = std::max(0.0, prox - 0.01);
      outside_found = true;
    }
    if (gap <= 0.0) {
      preshape.depth_m = p_PT.z();
      break;
    }
  }
  world.ResetHand(Eigen::VectorXd::Zero(kNumHandJoints));
  return preshape;
}

// The palm-down grasp pose over the box: palm z = gravity direction, palm x along the box's
// longer horizontal side. Height: the palm plate `clearance_m` above the box top, or higher
// when the box is so flat that the closing fingertips would otherwise meet the support before
// its sides (they then cross the sides 1 cm above the box bottom).
Eigen::Isometry3d GraspPose(World& world, double clearance_m, double* preshape_rad) {
  const Eigen::Isometry3d X_WO = world.ObjectPose();
  const Eigen::Vector3d extents = world.object_extents_m();
  const Eigen::Vector3d down = world.params().gravity_W.normalized();
  const core::UprightAxes axes = core::UprightAxesOf(X_WO.linear(), extents, down);
  Eigen::Vector3d x = X_WO.linear().col(axes.longer);
  x = (x - x.dot(down) * down).normalized();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear().col(0) = x;
  X.linear().col(2) = down;
  X.linear().col(1) = down.cross(x);
  double half_height = 0.0;  // of the box along the vertical
  for (int a = 0; a < 3; ++a) {
    half_height += 0.5 * extents[a] * std::abs(X_WO.linear().col(a).dot(down));
  }
  const double above_top = half_height + clearance_m + kPalmSurfaceZ;
  const Preshape preshape = PreshapeFor(world, 0.5 * extents[axes.shorter]);
  *preshape_rad = preshape.proximal_rad;
  const double tips_above_bottom = -half_height + 0.01 + preshape.depth_m;
  X.translation() = X_WO.translation() - down * std::max(above_top, tips_above_bottom);
  return X;
}

}  // namespace

bool TopGraspOptions::IsValid(std::string* error) const {
  std::string message;
  auto check = [&message](double value, const char* name, bool allow_zero) {
    if (message.empty() && !(std::isfinite(value) && (allow_zero ? value >= 0.0 : value > 0.0))) {
      message = std::string(name) +
                (allow_zero ? " must be a finite number >= 0" : " must be a finite number > 0");
    }
  };
  check(torque_limit_Nm, "torque_limit_Nm", false);
  check(clearance_m, "clearance_m", true);
  check(approach_height_m, "approach_height_m", true);
  check(approach_time_s, "approach_time_s", false);
  check(settle_time_s, "settle_time_s", true);
  check(close_time_s, "close_time_s", false);
  check(lift_m, "lift_m", true);
  check(lift_time_s, "lift_time_s", false);
  check(lifted_settle_time_s, "lifted_settle_time_s", true);
  check(hold_time_s, "hold_time_s", false);
  check(max_slip_m, "max_slip_m", true);
  if (error != nullptr) *error = message;
  return message.empty();
}

TopGraspResult RunTopGrasp(World& world, const robot::RobotModel& model,
                           const TopGraspOptions& options) {
  std::string error;
  ECGRASP_THROW_UNLESS(options.IsValid(&error), "RunTopGrasp: TopGraspOptions." << error);
  TopGraspResult result;
  const double start_time = world.time_s();
  double preshape_rad = 0.0;
  const Eigen::Isometry3d X_WGrasp = GraspPose(world, options.clearance_m, &preshape_rad);
  const Eigen::Vector3d up = -world.params().gravity_W.normalized();
  const Eigen::Isometry3d X_WApproach =
      Eigen::Translation3d(options.approach_height_m * up) * X_WGrasp;
  result.X_WPalm_grasp = X_WGrasp;
  const Eigen::Isometry3d X_BW = world.LinkPose("wam_base").inverse();

  // IK from several wrist branches; keep the solution farthest from the joint limits whose
  // wrist stays off the q6 = 0 singularity.
  double best_margin = -std::numeric_limits<double>::infinity();
  Eigen::VectorXd q_grasp, q_approach;
  for (const double q7 : {1.57, -1.57, 0.0}) {
    for (const double q1 : {0.0, 0.6, -0.6}) {
      const Eigen::VectorXd seed =
          (Eigen::VectorXd(7) << q1, 0.7, 0.0, 1.9, 0.0, 0.5, q7).finished();
      const robot::IkResult grasp = model.SolveIk(X_BW * X_WGrasp, seed);
      if (!grasp.success) continue;
      const robot::IkResult approach = model.SolveIk(X_BW * X_WApproach, grasp.q);
      if (!approach.success) continue;
      const double margin =
          std::min({(grasp.q - model.lower_limits()).minCoeff(),
                    (model.upper_limits() - grasp.q).minCoeff(), std::abs(grasp.q[5]) - 0.1});
      if (margin > best_margin) {
        best_margin = margin;
        q_grasp = grasp.q;
        q_approach = approach.q;
      }
    }
  }
  if (q_grasp.size() == 0) {
    result.reason = "the grasp pose above the object is out of the arm's reach";
    return result;
  }
  result.reachable = true;
  result.q_grasp = q_grasp;

  ArmController arm;
  HandController hand;
  ControlLoop loop(world, arm, hand);
  world.ResetArm(q_approach);
  Eigen::VectorXd q_hand = Eigen::VectorXd::Zero(kNumHandJoints);
  for (const HandJoint joint :
       {HandJoint::kF1Proximal, HandJoint::kF2Proximal, HandJoint::kF3Proximal}) {
    q_hand[static_cast<int>(joint)] = preshape_rad;
    q_hand[static_cast<int>(joint) + 3] = preshape_rad / 3.0;  // its distal joint
  }
  world.ResetHand(q_hand);
  world.SetArmTorques(world.ArmGravityTorques());
  world.Step();
  if (world.RobotEnvironmentContacts() > 0) {
    result.reachable = false;
    result.reason = "the robot collides with the scene at the approach pose (" +
                    world.RobotEnvironmentContactPair() + ")";
    return result;
  }
  HybridCommand command;
  command.X_WPalm_desired = X_WApproach;
  command.q_posture = q_grasp;
  arm.SetHybrid(command);
  hand.Open(preshape_rad);
  loop.Run(options.settle_time_s);
  loop.MovePalm(X_WApproach, X_WGrasp, options.approach_time_s);
  loop.Run(options.settle_time_s);
  const Eigen::Vector3d p_WO_rest = world.ObjectPose().translation();
  const Eigen::Vector3d p_WPalm_rest = world.PalmPose().translation();
  hand.Close(options.torque_limit_Nm);
  loop.Run(options.close_time_s);
  result.contacts_after_closing = world.HandObjectContacts();
  const Eigen::Isometry3d X_PO_closed = world.PalmPose().inverse() * world.ObjectPose();
  const Eigen::Isometry3d X_WLifted = Eigen::Translation3d(options.lift_m * up) * X_WGrasp;
  loop.MovePalm(X_WGrasp, X_WLifted, options.lift_time_s);
  loop.Run(options.lifted_settle_time_s);
  const Eigen::Isometry3d X_PO_lifted = world.PalmPose().inverse() * world.ObjectPose();
  const double dt = world.params().time_step_s;
  const int hold_steps = static_cast<int>(std::lround(options.hold_time_s / dt));
  int samples = 0;
  for (int i = 0; i < hold_steps; ++i) {
    loop.Run(dt);
    if (4 * i >= 3 * hold_steps) {
      result.mean_force_W_N += world.SensorWrenchInWorld().force_N;
      ++samples;
    }
  }
  result.mean_force_W_N /= std::max(samples, 1);
  const Eigen::Isometry3d X_PO_held = world.PalmPose().inverse() * world.ObjectPose();
  result.lifted_m = (world.ObjectPose().translation() - p_WO_rest).dot(up);
  result.palm_lifted_m = (world.PalmPose().translation() - p_WPalm_rest).dot(up);
  result.slip_lift_m = (X_PO_lifted.translation() - X_PO_closed.translation()).norm();
  result.slip_hold_m = (X_PO_held.translation() - X_PO_lifted.translation()).norm();
  result.weight_N = world.object_mass_kg() * world.params().gravity_W.norm();
  result.simulated_s = world.time_s() - start_time;
  if (result.contacts_after_closing == 0) {
    result.reason = "the fingers did not touch the object";
  } else if (result.lifted_m < result.palm_lifted_m - options.max_slip_m ||
             result.lifted_m < 0.5 * options.lift_m) {
    result.reason = "the object was not lifted (it slipped out or stayed behind)";
  } else if (result.slip_lift_m > options.max_slip_m) {
    result.reason = "the object slipped in the hand while lifting";
  } else if (result.slip_hold_m > options.max_slip_m) {
    result.reason = "the object slipped in the hand while holding";
  }
  result.held = result.reason.empty();
  return result;
}

}  // namespace ecgrasp::sim
