#pragma once

#include <array>

#include "ecgrasp/sim/world.h"

namespace ecgrasp::sim {

/// Parameters of the BarrettHand controller.
struct HandParams {
  double close_velocity_rad_per_s = 1.0;  ///< proximal closing speed, and distal after breakaway
  double open_velocity_rad_per_s = 2.0;
  /// Servo gain of a joint held at a position (target velocity = gain * error) [1/s].
  double position_gain_per_s = 20.0;
  /// Torque of the servos that hold positions (spread, open fingers, coupled distal) [N m].
  double hold_torque_Nm = 2.0;
  /// A closing proximal link that moves slower than this for `stall_time_s` has met an
  /// obstacle: its clutch breaks away (BarrettHand TorqueSwitch) [rad/s], [s].
  double stall_velocity_rad_per_s = 0.05;
  double stall_time_s = 0.03;
  /// The fingers' worm drives do not backdrive: a closing proximal link pushed back more than
  /// backdrive_slack_rad from the furthest it closed is driven back there with up to this
  /// torque [N m] (a real BH-262 finger holds until its gears break).
  double worm_hold_torque_Nm = 10.0;
  double backdrive_slack_rad = 0.005;

  bool IsValid(std::string* error = nullptr) const;
};

/// The BarrettHand's finger logic on a World's hand motors (Section: BH-262 TorqueSwitch):
/// - spread: both spread joints servo to the same angle (bh_spread_2 mirrors bh_spread_1);
/// - open: every finger joint servos to 0;
/// - close with a torque limit: each proximal joint closes at close_velocity with at most the
///   torque limit while its distal joint follows at 1/3 of the proximal angle (the coupled
///   phase); when the proximal stalls (contact), it holds where it is and the distal closes
///   alone until it stalls too (breakaway); both then keep squeezing with the torque limit.
///   While closing, a proximal link never gives way more than backdrive_slack_rad (the worm
///   drive): an object pushed against one finger by the other two stays put.
/// Call Update() once before every World::Step().
class HandController {
 public:
  enum class FingerPhase { kOpen, kCoupled, kBrokenAway };

  HandController() : HandController(HandParams{}) {}
  /// @throws std::invalid_argument naming the field if params are not valid.
  explicit HandController(const HandParams& params);

  /// Opens all fingers (keeps the spread) to a proximal angle [rad] (0: fully open, flat;
  /// more: a pre-shape, the distal joints at 1/3 of it), clamped to the range on use.
  /// @throws std::invalid_argument if not finite.
  void Open(double proximal_rad = 0.0);
  /// Closes all fingers, each proximal/distal motor limited to torque_limit_Nm.
  /// @throws std::invalid_argument unless torque_limit_Nm is finite and > 0.
  void Close(double torque_limit_Nm);
  /// Spread angle of F1 and F2 [rad], clamped to the joint range on use.
  /// @throws std::invalid_argument if not finite.
  void SetSpread(double spread_rad);

  FingerPhase phase(int finger) const { return phase_.at(finger); }
  double spread_rad() const { return spread_rad_; }

  void Update(World& world);

 private:
  HandParams params_;
  double spread_rad_ = 0.0;
  double open_proximal_rad_ = 0.0;
  bool closing_ = false;
  double torque_limit_Nm_ = 1.0;
  std::array<FingerPhase, 3> phase_{FingerPhase::kOpen, FingerPhase::kOpen, FingerPhase::kOpen};
  std::array<double, 3> stall_time_s_{};
  std::array<double, 3> furthest_proximal_rad_{};  // while closing: the worm drive's ratchet
};

}  // namespace ecgrasp::sim
