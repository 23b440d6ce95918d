#include "ecgrasp/control/hybrid_automaton.h"

#include <gtest/gtest.h>

namespace ecgrasp::control {
namespace {

TEST(HybridAutomatonTest, ModeKindNamesRoundTrip) {
  for (const ModeKind kind : {ModeKind::kApproach, ModeKind::kPositioning, ModeKind::kSliding,
                              ModeKind::kCaging, ModeKind::kSurfaceGrasp, ModeKind::kWallGrasp,
                              ModeKind::kEdgeGrasp, ModeKind::kLift, ModeKind::kHold}) {
    EXPECT_EQ(ModeKindFromString(ToString(kind)), kind);
  }
  EXPECT_THROW(ModeKindFromString("grasp"), std::invalid_argument);
  EXPECT_EQ(ModeKindOf(ece::EceKind::kEdgeGrasp), ModeKind::kEdgeGrasp);
  EXPECT_EQ(ModeKindOf(ece::EceKind::kSliding), ModeKind::kSliding);
}

// approach -> lift -> success, each with a timeout to failure.
HybridAutomaton Minimal() {
  HybridAutomaton a;
  ControlMode approach;
  approach.name = "approach";
  ControlMode lift;
  lift.name = "lift";
  lift.kind = ModeKind::kLift;
  lift.hand.action = HandCommand::Action::kClose;
  lift.hand.torque_limit_Nm = 2.0;
  a.modes = {approach, lift};
  a.switches = {ControlSwitch{"go", 0, 1, {FingersAt{0.0, 0.05}}, 0.0, ""},
                ControlSwitch{"up", 1, kSucceeded, {Clock{1.0}}, 0.0, ""},
                ControlSwitch{"stuck", 1, kFailed, {Clock{5.0}}, 0.0, "no lift"}};
  return a;
}

TEST(HybridAutomatonTest, IndexAndSwitchesFrom) {
  const HybridAutomaton a = Minimal();
  std::string error;
  EXPECT_TRUE(a.IsValid(&error)) << error;
  EXPECT_EQ(a.ModeIndex("lift"), 1);
  EXPECT_EQ(a.ModeIndex("hold"), -1);
  EXPECT_EQ(a.SwitchesFrom(1), (std::vector<int>{1, 2}));
  EXPECT_TRUE(a.SwitchesFrom(2).empty());
}

TEST(HybridAutomatonTest, IsValidNamesWhatIsWrong) {
  auto problem = [](const HybridAutomaton& a) {
    std::string error;
    EXPECT_FALSE(a.IsValid(&error));
    return error;
  };
  HybridAutomaton a = Minimal();
  a.modes[1].name = "approach";
  EXPECT_EQ(problem(a), "modes[1]: name empty or not unique");
  a = Minimal();
  a.switches[1].target = 7;
  EXPECT_EQ(problem(a), "switches[1]: target is not a mode, success or failure");
  a = Minimal();
  a.switches.pop_back();
  a.switches.pop_back();
  EXPECT_EQ(problem(a), "modes[1] ('lift'): no switch leaves it");
  a = Minimal();
  a.switches[0].conditions = {WrenchChange{}};  // predicts nothing
  EXPECT_EQ(problem(a),
            "switches[0].conditions[0] (wrench): predicted_change is zero (predicts no change)");
  a = Minimal();
  a.modes[1].hand.torque_limit_Nm = 0.0;
  EXPECT_EQ(problem(a), "modes[1]: a closing hand needs a torque limit > 0");
  a = Minimal();
  a.modes[0].palm.R_WT = 2.0 * Eigen::Matrix3d::Identity();
  EXPECT_EQ(problem(a), "modes[0]: R_WT is not a rotation");
  a = Minimal();
  a.modes[1].name = "success";
  EXPECT_EQ(problem(a), "modes[1]: 'success' names a switch target, not a mode");
  a = Minimal();
  a.initial_mode = 2;
  EXPECT_EQ(problem(a), "initial_mode is not a mode");
  a = Minimal();
  a.switches[2].conditions.clear();
  EXPECT_EQ(problem(a), "switches[2]: no condition");
}

}  // namespace
}  // namespace ecgrasp::control
