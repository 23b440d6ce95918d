#pragma once

#include <Eigen/Geometry>

#include "ecgrasp/sim/arm_controller.h"
#include "ecgrasp/sim/hand_controller.h"
#include "ecgrasp/sim/world.h"

namespace ecgrasp::sim {

/// Steps a World with its arm and hand controllers: before every World::Step() the arm
/// controller sets the arm torques and the hand controller the finger motors. Holds
/// references; the world and controllers must outlive it.
class ControlLoop {
 public:
  ControlLoop(World& world, ArmController& arm, HandController& hand)
      : world_(world), arm_(arm), hand_(hand) {}

  /// Simulates `seconds` (rounded to whole steps; <= 0 does nothing).
  void Run(double seconds);

  /// Moves the hybrid controller's desired palm pose from `from` to `to` in `seconds`
  /// (position linearly, orientation by slerp, one target per step), keeping its wrench.
  /// @throws std::logic_error if the arm controller is not in hybrid mode.
  void MovePalm(const Eigen::Isometry3d& from, const Eigen::Isometry3d& to, double seconds);

  World& world() { return world_; }
  ArmController& arm() { return arm_; }
  HandController& hand() { return hand_; }

 private:
  World& world_;
  ArmController& arm_;
  HandController& hand_;
};

}  // namespace ecgrasp::sim
