#include "ecgrasp/control/jump_condition.h"

#include <utility>
#include <vector>

#include <gtest/gtest.h>

namespace ecgrasp::control {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

Isometry3d At(const Vector3d& p, double yaw_rad = 0.0) {
  Isometry3d X = Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(yaw_rad, Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = p;
  return X;
}

PoseReached GoalAt(const Vector3d& p, bool relative = false) {
  PoseReached c;
  c.goal.X_WH = At(p);
  c.goal.relative_to_entry = relative;
  c.position_tolerance_m = 0.01;
  c.angle_tolerance_rad = 0.1;
  return c;
}

TEST(JumpConditionTest, PoseEntersTheRegionOnlyWithinBothTolerances) {
  const PoseReached c = GoalAt(Vector3d(0.5, 0.0, 0.8));
  const ModeEntry entry;
  SensorReading now;
  now.X_WH = At(Vector3d(0.5, 0.0, 0.82));
  EXPECT_FALSE(IsMet(c, now, entry));
  EXPECT_NEAR(Measure(c, now, entry), 0.02, 1e-12);
  now.X_WH = At(Vector3d(0.5, 0.006, 0.8079));  // just under 1 cm away
  EXPECT_TRUE(IsMet(c, now, entry));
  now.X_WH = At(Vector3d(0.5, 0.0, 0.8), 0.15);  // in place, turned too far
  EXPECT_FALSE(IsMet(c, now, entry));
  now.X_WH = At(Vector3d(0.5, 0.0, 0.8), 0.05);
  EXPECT_TRUE(IsMet(c, now, entry));
}

TEST(JumpConditionTest, RelativeGoalIsAnOffsetFromTheEntryPosition) {
  const PoseReached c = GoalAt(Vector3d(0.0, 0.0, 0.1), /*relative=*/true);
  ModeEntry entry;
  entry.X_WH = At(Vector3d(0.3, 0.2, 0.75));
  SensorReading now;
  now.X_WH = At(Vector3d(0.0, 0.0, 0.1));  // the offset itself, not entry + offset
  EXPECT_FALSE(IsMet(c, now, entry));
  now.X_WH = At(Vector3d(0.3, 0.2, 0.85));
  EXPECT_TRUE(IsMet(c, now, entry));
  EXPECT_TRUE(ResolveWaypoint(c.goal, entry.X_WH).translation().isApprox(Vector3d(0.3, 0.2, 0.85)));
}

TEST(JumpConditionTest, UnmeasuredAxisIsNotCounted) {
  PoseReached c = GoalAt(Vector3d(0.5, 0.0, 0.75));
  c.unmeasured_axis_W = Vector3d(0.0, 0.0, -2.0);  // force-controlled along z; any length
  SensorReading now;
  now.X_WH = At(Vector3d(0.5, 0.005, 0.70));  // 5 cm off along z: pressed into the surface
  EXPECT_TRUE(IsMet(c, now, ModeEntry{}));
  EXPECT_NEAR(Measure(c, now, ModeEntry{}), 0.005, 1e-12);
  now.X_WH = At(Vector3d(0.52, 0.0, 0.75));
  EXPECT_FALSE(IsMet(c, now, ModeEntry{}));
}

// The support pushes back up on the hand: predicted +z; a change against the prediction (the
// hand pulled down, or sideways friction) must not fire however large.
TEST(JumpConditionTest, WrenchChangeCountsOnlyThePredictedDirection) {
  WrenchChange c;
  c.predicted_change_W.force_N = Vector3d(0.0, 0.0, 5.0);
  c.force_threshold_N = 2.0;
  ModeEntry entry;
  entry.wrench_W.force_N = Vector3d(0.3, -0.2, 1.0);  // a bias at entry is subtracted
  SensorReading now;
  now.wrench_W.force_N = Vector3d(0.3, -0.2, 2.9);
  EXPECT_FALSE(IsMet(c, now, entry));
  EXPECT_NEAR(Measure(c, now, entry), 1.9, 1e-12);
  now.wrench_W.force_N = Vector3d(0.3, -0.2, 3.1);
  EXPECT_TRUE(IsMet(c, now, entry));
  now.wrench_W.force_N = Vector3d(0.3, -0.2, -20.0);  // against the prediction
  EXPECT_FALSE(IsMet(c, now, entry));
  now.wrench_W.force_N = Vector3d(15.0, 12.0, 1.0);  // sideways
  EXPECT_FALSE(IsMet(c, now, entry));
  // Tilted prediction: the projection on its unit direction counts.
  c.predicted_change_W.force_N = Vector3d(1.0, 0.0, 1.0);
  now.wrench_W.force_N = entry.wrench_W.force_N + Vector3d(2.0, 0.0, 2.0);
  EXPECT_NEAR(Measure(c, now, entry), 2.0 * std::sqrt(2.0), 1e-12);
  EXPECT_TRUE(IsMet(c, now, entry));
}

TEST(JumpConditionTest, WrenchChangeWithForceAndTorqueNeedsBoth) {
  WrenchChange c;
  c.predicted_change_W.force_N = Vector3d(-1.0, 0.0, 0.0);
  c.predicted_change_W.torque_Nm = Vector3d(0.0, 1.0, 0.0);
  c.force_threshold_N = 2.0;
  c.torque_threshold_Nm = 0.1;
  SensorReading now;
  now.wrench_W.force_N = Vector3d(-3.0, 0.0, 0.0);
  EXPECT_FALSE(IsMet(c, now, ModeEntry{}));  // no torque yet
  now.wrench_W.torque_Nm = Vector3d(0.0, 0.2, 0.0);
  EXPECT_TRUE(IsMet(c, now, ModeEntry{}));
  now.wrench_W.torque_Nm = Vector3d(0.0, -0.2, 0.0);
  EXPECT_FALSE(IsMet(c, now, ModeEntry{}));
}

// The torque about a point of H, from a reading about the sensor origin: a force F at lever
// arm r from the point has torque r x F there, computed by hand.
TEST(JumpConditionTest, TorqueIsMovedToTheGivenPointOfTheHand) {
  WrenchChange c;
  c.predicted_change_W.torque_Nm = Vector3d(0.0, 1.0, 0.0);
  c.torque_threshold_Nm = 0.1;
  c.torque_point_H = Vector3d(0.0, 0.0, 0.1);  // 10 cm in front of the palm
  SensorReading now;
  now.X_WH = At(Vector3d(0.0, 0.0, 1.0));  // H's z along W's z: the point is at z = 1.1
  now.p_W_sensor = Vector3d(0.0, 0.0, 0.9);
  // A pure force at the sensor origin, +x: about the point (0, 0, 1.1) its moment is
  // (p_sensor - p) x F = (0, 0, -0.2) x (2, 0, 0) = (0, -0.4, 0).
  now.wrench_W.force_N = Vector3d(2.0, 0.0, 0.0);
  EXPECT_NEAR(Measure(c, now, ModeEntry{}), -0.4, 1e-12);
  EXPECT_FALSE(IsMet(c, now, ModeEntry{}));
  // The same force with the sensor's own torque (0, 0.55, 0): +0.15 about the point.
  now.wrench_W.torque_Nm = Vector3d(0.0, 0.55, 0.0);
  EXPECT_NEAR(Measure(c, now, ModeEntry{}), 0.15, 1e-12);
  EXPECT_TRUE(IsMet(c, now, ModeEntry{}));
  // Without the point it is the sensor's reading.
  c.torque_point_H.reset();
  EXPECT_NEAR(Measure(c, now, ModeEntry{}), 0.55, 1e-12);
}

TEST(JumpConditionTest, WrenchMagnitudeFiresInAnyDirection) {
  const WrenchMagnitude c{10.0};
  ModeEntry entry;
  entry.wrench_W.force_N = Vector3d(0.0, 0.0, 3.0);
  SensorReading now;
  now.wrench_W.force_N = Vector3d(0.0, 0.0, 12.0);
  EXPECT_FALSE(IsMet(c, now, entry));
  now.wrench_W.force_N = Vector3d(-6.0, 0.0, 11.0);
  EXPECT_TRUE(IsMet(c, now, entry));
  now.wrench_W.force_N = Vector3d(0.0, 0.0, -7.5);
  EXPECT_TRUE(IsMet(c, now, entry));
}

// Three fingers closing: moving (not stalled), then stopped on the object (stalled), or one
// closed all the way (on nothing: counts as stopped but not on something).
TEST(JumpConditionTest, FingersStallOnlyAfterMovingAndStoppingShortOfTheLimit) {
  FingersStalled c;
  c.min_fingers = 2;
  const ModeEntry entry;  // fingers at 0
  SensorReading now;
  now.proximal_rad = {0.9, 0.9, 0.9};
  now.distal_rad = {0.3, 0.3, 0.3};
  now.proximal_velocity = {1.0, 1.0, 1.0};
  EXPECT_FALSE(IsMet(c, now, entry));
  EXPECT_EQ(Measure(c, now, entry), -1.0);
  now.proximal_velocity = {0.02, 0.01, 0.5};  // F3 still moves
  EXPECT_FALSE(IsMet(c, now, entry));
  now.proximal_velocity = {0.02, 0.01, 0.0};
  EXPECT_TRUE(IsMet(c, now, entry));
  EXPECT_EQ(Measure(c, now, entry), 3.0);
  // F1 and F2 at their closed limit: only F3 stopped on something.
  now.proximal_rad = {2.44, 2.44, 0.9};
  EXPECT_EQ(Measure(c, now, entry), 1.0);
  EXPECT_FALSE(IsMet(c, now, entry));
  // Fingers that never moved (blocked at the start) are not a closed grasp.
  now.proximal_rad = {0.05, 0.05, 0.05};
  now.distal_rad = {0.0, 0.0, 0.0};
  EXPECT_FALSE(IsMet(c, now, entry));
}

TEST(JumpConditionTest, FingersAtAndClock) {
  const FingersAt at{0.6, 0.05};
  SensorReading now;
  now.proximal_rad = {0.58, 0.62, 0.5};
  EXPECT_FALSE(IsMet(at, now, ModeEntry{}));
  EXPECT_NEAR(Measure(at, now, ModeEntry{}), 0.1, 1e-12);
  now.proximal_rad[2] = 0.64;
  EXPECT_TRUE(IsMet(at, now, ModeEntry{}));
  const Clock clock{2.0};
  now.mode_time_s = 1.99;
  EXPECT_FALSE(IsMet(clock, now, ModeEntry{}));
  now.mode_time_s = 2.0;
  EXPECT_TRUE(IsMet(clock, now, ModeEntry{}));
}

// Two modes: "press" leaves on contact held 0.01 s (to "close"), or on a 3 s timeout (to
// failure), the contact switch first.
HybridAutomaton PressAutomaton() {
  HybridAutomaton a;
  a.name = "test";
  ControlMode press;
  press.name = "press";
  press.kind = ModeKind::kSliding;
  ControlMode close = press;
  close.name = "close";
  close.kind = ModeKind::kSurfaceGrasp;
  a.modes = {press, close};
  ControlSwitch contact;
  contact.name = "contact";
  contact.source = 0;
  contact.target = 1;
  WrenchChange w;
  w.predicted_change_W.force_N = Vector3d::UnitZ();
  contact.conditions = {w};
  contact.hold_s = 0.01;
  ControlSwitch timeout;
  timeout.name = "timeout";
  timeout.source = 0;
  timeout.target = kFailed;
  timeout.conditions = {Clock{3.0}};
  timeout.failure_reason = "no contact";
  ControlSwitch done;
  done.name = "done";
  done.source = 1;
  done.target = kSucceeded;
  done.conditions = {Clock{1.0}};
  a.switches = {contact, timeout, done};
  return a;
}

TEST(SwitchMonitorTest, FiresWhenTheConditionHeldForItsHoldTime) {
  const HybridAutomaton a = PressAutomaton();
  ASSERT_TRUE(a.IsValid());
  SwitchMonitor monitor(a, 0, ModeEntry{});
  SensorReading now;
  const double dt = 0.0025;
  now.wrench_W.force_N = Vector3d(0.0, 0.0, 5.0);
  EXPECT_EQ(monitor.Update(now, dt), -1);   // held 0 s
  now.wrench_W.force_N = Vector3d::Zero();  // a one-step spike is not a contact
  EXPECT_EQ(monitor.Update(now, dt), -1);
  now.wrench_W.force_N = Vector3d(0.0, 0.0, 5.0);
  int fired = -1;
  int steps = 0;
  while (fired < 0 && steps < 100) {
    fired = monitor.Update(now, dt);
    ++steps;
  }
  EXPECT_EQ(fired, 0);  // the index of "contact" in a.switches
  EXPECT_EQ(steps, 5);  // 0, 0.0025, ..., 0.01 s held
}

TEST(SwitchMonitorTest, TimeoutFiresWithoutContactAndOnlySwitchesOfTheModeCount) {
  const HybridAutomaton a = PressAutomaton();
  SwitchMonitor monitor(a, 0, ModeEntry{});
  SensorReading now;
  now.mode_time_s = 1.5;  // "done" (of mode 1) would fire at 1 s; it is not watched here
  EXPECT_EQ(monitor.Update(now, 0.01), -1);
  now.mode_time_s = 3.0;
  EXPECT_EQ(monitor.Update(now, 0.01), 1);
  // Both met at once: the first in the automaton's order wins.
  SwitchMonitor both(a, 0, ModeEntry{});
  now.wrench_W.force_N = Vector3d(0.0, 0.0, 5.0);
  both.Update(now, 0.01);
  EXPECT_EQ(both.Update(now, 0.01), 0);
}

// A timeout's reason says how near the mode's other switches came: the largest force change in
// the predicted direction and the smallest pose error seen, not the last; the failure switches'
// own conditions (the clock) are not listed.
TEST(SwitchMonitorTest, ClosestReportsTheBestReadingOfTheSwitchesThatGoOn) {
  HybridAutomaton a = PressAutomaton();
  PoseReached there = GoalAt(Vector3d(1.0, 0.0, 0.0));
  a.switches[0].conditions.push_back(there);
  SwitchMonitor monitor(a, 0, ModeEntry{});
  EXPECT_EQ(monitor.Closest(), "");  // nothing read yet
  SensorReading now;
  for (const auto& [force_z, x] :
       std::vector<std::pair<double, double>>{{0.4, 0.5}, {1.25, 0.9}, {-3.0, 0.8}, {0.2, 0.2}}) {
    now.wrench_W.force_N = Vector3d(7.0, 0.0, force_z);  // x: not the predicted direction
    now.X_WH = At(Vector3d(x, 0.0, 0.0));
    now.mode_time_s += 0.5;
    EXPECT_EQ(monitor.Update(now, 0.5), -1);
  }
  EXPECT_EQ(monitor.Closest(),
            "force change peaked at 1.25 N of 2 N, pose error came to 0.1 m of 0.01 m");

  // Closing: fingers still moving, then all three at their closed limit (on nothing), then one
  // stopped short of it (on something).
  HybridAutomaton closing = PressAutomaton();
  closing.switches[0].conditions = {FingersStalled{}};
  SwitchMonitor fingers(closing, 0, ModeEntry{});
  SensorReading hand;
  hand.proximal_upper_rad = 2.4;
  for (int f = 0; f < 3; ++f) {
    hand.proximal_rad[f] = 1.0;
    hand.proximal_velocity[f] = 1.0;
  }
  fingers.Update(hand, 0.01);
  EXPECT_EQ(fingers.Closest(), "the fingers never all stopped");
  for (int f = 0; f < 3; ++f) {
    hand.proximal_rad[f] = 2.4;
    hand.proximal_velocity[f] = 0.0;
  }
  fingers.Update(hand, 0.01);
  EXPECT_EQ(fingers.Closest(), "the fingers closed on nothing");
  hand.proximal_rad[1] = 1.2;
  EXPECT_EQ(fingers.Update(hand, 0.01), -1);  // met, held 0 of the switch's 0.01 s
  EXPECT_EQ(fingers.Update(hand, 0.01), 0);
  EXPECT_EQ(fingers.Closest(), "1 finger(s) stopped on something");
}

}  // namespace
}  // namespace ecgrasp::control
