#include "ecgrasp/planning/transition_rule.h"

#include <gtest/gtest.h>

#include "ece_fixtures.h"

namespace ecgrasp::planning {
namespace {

using core::ContactMode;
using core::ContactModes;
using core::OrientationSet;
using core::Wrench;
using ece::EceKind;
using test::MakeEce;

constexpr ContactModes kAway{ContactMode::kAway};
constexpr ContactModes kCaged{ContactMode::kCaged};
constexpr ContactModes kAwayCaged{ContactMode::kAway, ContactMode::kCaged};
constexpr ContactModes kCagedGrasped{ContactMode::kCaged, ContactMode::kGrasped};
constexpr ContactModes kGrasped{ContactMode::kGrasped};

// Builds a pair (from, to) in which each of the five terms is true or false as asked, by
// changing only what that term reads.
std::pair<ece::Ece, ece::Ece> PairWith(bool obb, bool orientation, bool wrench, bool shared,
                                       bool not_retraction) {
  const OrientationSet down = OrientationSet::ApproachWithin({0, 0, -1}, 0.5);
  const OrientationSet up = OrientationSet::ApproachWithin({0, 0, 1}, 0.5);
  // Mode pairs realizing (shared, not_retraction): see the paper's last two terms.
  ContactModes from_modes = kAwayCaged;
  ContactModes to_modes = kCagedGrasped;  // (true, true)
  if (!shared && not_retraction) to_modes = kGrasped;
  if (shared && !not_retraction) {
    from_modes = kCaged;
    to_modes = kAwayCaged;
  }
  if (!shared && !not_retraction) {
    from_modes = kCaged;
    to_modes = kAway;
  }
  ece::Ece from =
      MakeEce(0, EceKind::kCaging, {0, 0, 0.1}, {0.1, 0.1, 0.1}, down, Wrench::Zero(), from_modes);
  ece::Ece to =
      MakeEce(1, EceKind::kSurfaceGrasp, {0.15, 0, 0.1}, {0.1, 0.1, 0.1}, orientation ? down : up,
              wrench ? Wrench::Force({0, 0, 5}) : Wrench::Zero(), to_modes);
  if (!obb) to.obb = core::Obb::AxisAligned({0.25, 0, 0.1}, {0.049, 0.1, 0.1});
  return {from, to};
}

// The full truth table: all 32 combinations of the five terms.
TEST(TransitionRuleTest, TruthTableOfTheFiveTerms) {
  const TransitionRule rule;
  for (int bits = 0; bits < 32; ++bits) {
    const bool obb = bits & 1, orientation = bits & 2, wrench = bits & 4, shared = bits & 8,
               not_retraction = bits & 16;
    const auto [from, to] = PairWith(obb, orientation, wrench, shared, not_retraction);
    const TransitionTerms terms = rule.Explain(from, to);
    EXPECT_EQ(terms.obb_overlap, obb) << bits;
    EXPECT_EQ(terms.orientation_overlap, orientation) << bits;
    EXPECT_EQ(terms.wrench_changes, wrench) << bits;
    EXPECT_EQ(terms.modes_shared, shared) << bits;
    EXPECT_EQ(terms.not_retraction, not_retraction) << bits;
    EXPECT_EQ(rule.Holds(from, to), bits == 31) << bits;
    EXPECT_EQ(terms.holds(), bits == 31) << bits;
    EXPECT_EQ(terms.DescribeFailures().empty(), bits == 31) << bits;
  }
}

TEST(TransitionRuleTest, FlippingEachTermAloneBreaksTheTransition) {
  const TransitionRule rule;
  const char* const failures[] = {"obb_i ∩ obb_j = ∅", "R_i ∩ R_j = ∅", "w_j − w_i = 0",
                                  "C_i ∩ C_j = ∅", "C_j \\ C_i = {away}"};
  for (int term = 0; term < 5; ++term) {
    const auto [from, to] = PairWith(term != 0, term != 1, term != 2, term != 3, term != 4);
    EXPECT_FALSE(rule.Holds(from, to)) << term;
    EXPECT_EQ(rule.Explain(from, to).DescribeFailures(), failures[term]);
  }
}

// A retraction (the hand leaves the object: C_j \ C_i = {away}) is never an edge, whatever
// the other terms say; the same pairs the other way round are edges when they share a mode.
TEST(TransitionRuleTest, RetractionIsNeverAnEdge) {
  const TransitionRule rule;
  auto [from, to] = PairWith(true, true, true, true, true);
  int retractions = 0;
  for (std::uint8_t a = 1; a < 8; ++a) {
    for (std::uint8_t b = 1; b < 8; ++b) {
      from.modes = ContactModes::FromBits(a);
      to.modes = ContactModes::FromBits(b);
      const bool retraction = to.modes.Minus(from.modes) == kAway;
      const bool shared = !from.modes.And(to.modes).Empty();
      EXPECT_EQ(rule.Holds(from, to), shared && !retraction) << int(a) << " -> " << int(b);
      retractions += retraction;
    }
  }
  EXPECT_GT(retractions, 0);
  // caged → away in particular, both ways round.
  from.modes = kAwayCaged;
  to.modes = kCaged;
  EXPECT_TRUE(rule.Holds(from, to));
  EXPECT_FALSE(rule.Holds(to, from));
}

// The paper's mode chain away → caged → grasped: positioning {away} ↦ sliding {away} ↦
// caging {away, caged} ↦ surface grasp {caged, grasped}, and none of it backwards.
TEST(TransitionRuleTest, ModeChainAwayCagedGrasped) {
  const TransitionRule rule;
  const OrientationSet all = OrientationSet::All();
  const Eigen::Vector3d half(0.2, 0.2, 0.2);
  const ece::Ece positioning =
      MakeEce(0, EceKind::kPositioning, {0, 0, 0.5}, half, all, Wrench::Zero(), kAway);
  const ece::Ece sliding =
      MakeEce(1, EceKind::kSliding, {0, 0, 0.2}, half, all, Wrench::Force({0, 0, 5}), kAway);
  const ece::Ece caging =
      MakeEce(2, EceKind::kCaging, {0, 0, 0.1}, half, all, Wrench::Zero(), kAwayCaged);
  const ece::Ece grasp = MakeEce(3, EceKind::kSurfaceGrasp, {0, 0, 0.05}, half, all,
                                 Wrench::Force({0, 0, 5}), kCagedGrasped);
  EXPECT_TRUE(rule.Holds(positioning, sliding));
  EXPECT_TRUE(rule.Holds(sliding, caging));
  EXPECT_TRUE(rule.Holds(caging, grasp));
  EXPECT_FALSE(rule.Holds(grasp, caging));  // retraction: C_j \ C_i = {away}
  // caging {away, caged} ↦ palm-only sliding {away}: C_j \ C_i = ∅, which the paper's
  // operator allows (only a *new* away is a retraction).
  EXPECT_TRUE(rule.Holds(caging, sliding));
  // Same wrench: positioning ↦ caging needs a change of contact first.
  EXPECT_FALSE(rule.Holds(positioning, caging));
  EXPECT_EQ(rule.Explain(positioning, caging).DescribeFailures(), "w_j − w_i = 0");
  // No shared mode: free space straight into a grasp.
  EXPECT_NE(rule.Explain(positioning, grasp).DescribeFailures().find("C_i ∩ C_j = ∅"),
            std::string::npos);
  EXPECT_FALSE(rule.Explain(positioning, grasp).modes_shared);
}

TEST(TransitionRuleTest, WrenchToleranceIsAnOption) {
  auto [from, to] = PairWith(true, true, true, true, true);
  to.wrench = Wrench::Force({0, 0, 0.5});
  EXPECT_TRUE(TransitionRule().Holds(from, to));
  TransitionRule::Options options;
  options.wrench_tolerance = 1.0;
  EXPECT_FALSE(TransitionRule(options).Holds(from, to));
}

}  // namespace
}  // namespace ecgrasp::planning
