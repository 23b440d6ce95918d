#include "ecgrasp/sim/hand_controller.h"

#include <algorithm>
#include <cmath>

#include "ecgrasp/core/check.h"

namespace ecgrasp::sim {
namespace {

constexpr std::array<HandJoint, 3> kProximal = {HandJoint::kF1Proximal, HandJoint::kF2Proximal,
                                                HandJoint::kF3Proximal};
constexpr std::array<HandJoint, 3> kDistal = {HandJoint::kF1Distal, HandJoint::kF2Distal,
                                              HandJoint::kF3Distal};
// Distal : proximal angle while the TorqueSwitch is engaged ([LB] gear ratios 125 / 375).
constexpr double kDistalRatio = 1.0 / 3.0;

}  // namespace

bool HandParams::IsValid(std::string* error) const {
  std::string message;
  auto positive = [&message](double value, const char* name) {
    if (message.empty() && !(std::isfinite(value) && value > 0.0)) {
      message = std::string(name) + " must be a finite number > 0";
    }
  };
  positive(close_velocity_rad_per_s, "close_velocity_rad_per_s");
  positive(open_velocity_rad_per_s, "open_velocity_rad_per_s");
  positive(position_gain_per_s, "position_gain_per_s");
  positive(hold_torque_Nm, "hold_torque_Nm");
  positive(stall_velocity_rad_per_s, "stall_velocity_rad_per_s");
  positive(stall_time_s, "stall_time_s");
  positive(worm_hold_torque_Nm, "worm_hold_torque_Nm");
  positive(backdrive_slack_rad, "backdrive_slack_rad");
  if (error != nullptr) *error = message;
  return message.empty();
}

HandController::HandController(const HandParams& params) : params_(params) {
  std::string error;
  ECGRASP_THROW_UNLESS(params.IsValid(&error), "HandController: HandParams." << error);
}

void HandController::Open(double proximal_rad) {
  ECGRASP_THROW_UNLESS(std::isfinite(proximal_rad),
                       "HandController::Open: proximal angle must be finite");
  open_proximal_rad_ = proximal_rad;
  closing_ = false;
  phase_.fill(FingerPhase::kOpen);
}

void HandController::Close(double torque_limit_Nm) {
  ECGRASP_THROW_UNLESS(
      std::isfinite(torque_limit_Nm) && torque_limit_Nm > 0.0,
      "HandController::Close: torque limit must be finite and > 0, got " << torque_limit_Nm);
  torque_limit_Nm_ = torque_limit_Nm;
  if (!closing_) {
    phase_.fill(FingerPhase::kCoupled);
    stall_time_s_.fill(0.0);
    furthest_proximal_rad_.fill(-1e9);
  }
  closing_ = true;
}

void HandController::SetSpread(double spread_rad) {
  ECGRASP_THROW_UNLESS(std::isfinite(spread_rad),
                       "HandController::SetSpread: spread must be finite");
  spread_rad_ = spread_rad;
}

void HandController::Update(World& world) {
  const Eigen::VectorXd q = world.HandPositions();
  const Eigen::VectorXd v = world.HandVelocities();
  const Eigen::VectorXd lower = world.HandLowerLimits();
  const Eigen::VectorXd upper = world.HandUpperLimits();
  const double dt = world.params().time_step_s;
  const double gain = params_.position_gain_per_s;
  // A servo to `target` at most `speed` fast, with at most `torque`.
  auto servo = [&](HandJoint joint, double target, double speed, double torque) {
    const int j = static_cast<int>(joint);
    const double clamped = std::clamp(target, lower[j], upper[j]);
    const double velocity = std::clamp(gain * (clamped - q[j]), -speed, speed);
    world.SetHandMotor(joint, velocity, torque);
  };

  servo(HandJoint::kSpread1, spread_rad_, params_.open_velocity_rad_per_s, params_.hold_torque_Nm);
  servo(HandJoint::kSpread2, spread_rad_, params_.open_velocity_rad_per_s, params_.hold_torque_Nm);
  for (int f = 0; f < 3; ++f) {
    const int p = static_cast<int>(kProximal[f]);
    if (phase_[f] != FingerPhase::kOpen) {
      furthest_proximal_rad_[f] = std::max(furthest_proximal_rad_[f], q[p]);
    }
    // The worm drive: a closing finger pushed open is driven back, hard.
    const bool pushed_back = phase_[f] != FingerPhase::kOpen &&
                             q[p] < furthest_proximal_rad_[f] - params_.backdrive_slack_rad;
    switch (phase_[f]) {
      case FingerPhase::kOpen:
        servo(kProximal[f], open_proximal_rad_, params_.open_velocity_rad_per_s,
              params_.hold_torque_Nm);
        servo(kDistal[f], kDistalRatio * std::clamp(open_proximal_rad_, lower[p], upper[p]),
              params_.open_velocity_rad_per_s, params_.hold_torque_Nm);
        break;
      case FingerPhase::kCoupled: {
        if (pushed_back) {
          servo(kProximal[f], furthest_proximal_rad_[f], params_.close_velocity_rad_per_s,
                params_.worm_hold_torque_Nm);
        } else {
          world.SetHandMotor(kProximal[f], params_.close_velocity_rad_per_s, torque_limit_Nm_);
        }
        servo(kDistal[f], kDistalRatio * q[p], params_.close_velocity_rad_per_s,
              std::max(torque_limit_Nm_, params_.hold_torque_Nm));
        const bool at_limit = q[p] >= upper[p] - 1e-3;
        stall_time_s_[f] =
            std::abs(v[p]) < params_.stall_velocity_rad_per_s ? stall_time_s_[f] + dt : 0.0;
        if (!at_limit && stall_time_s_[f] >= params_.stall_time_s) {
          phase_[f] = FingerPhase::kBrokenAway;
        }
        break;
      }
      case FingerPhase::kBrokenAway:
        // The proximal link keeps pressing where it stopped (the real hand's worm drive holds
        // it); the distal link takes the motor's motion.
        if (pushed_back) {
          servo(kProximal[f], furthest_proximal_rad_[f], params_.close_velocity_rad_per_s,
                params_.worm_hold_torque_Nm);
        } else {
          world.SetHandMotor(kProximal[f], params_.close_velocity_rad_per_s, torque_limit_Nm_);
        }
        world.SetHandMotor(kDistal[f], params_.close_velocity_rad_per_s, torque_limit_Nm_);
        break;
    }
  }
}

}  // namespace ecgrasp::sim
