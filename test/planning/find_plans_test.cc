#include "ecgrasp/planning/find_plans.h"

#include <algorithm>
#include <functional>
#include <map>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "ece_fixtures.h"

namespace ecgrasp::planning {
namespace {

using Paths = std::vector<std::vector<int>>;

// Independent reference: recursive enumeration of simple paths to goals, stopping at goals.
Paths BruteForcePaths(const Paths& successors, const std::vector<char>& goal, int start) {
  Paths paths;
  std::vector<int> path{start};
  std::function<void(int)> visit = [&](int v) {
    if (goal[v]) {
      paths.push_back(path);
      return;
    }
    for (int w : successors[v]) {
      if (std::find(path.begin(), path.end(), w) != path.end()) continue;
      path.push_back(w);
      visit(w);
      path.pop_back();
    }
  };
  visit(start);
  return paths;
}

// The paper's full enumeration of simple paths.
PlanSearchOptions AllPaths() {
  PlanSearchOptions options;
  options.all_paths = true;
  return options;
}

// Independent reference for the default search: for each goal, the shortest of the brute-force
// paths, the lexicographically smallest among equals; sorted.
Paths BestOfEach(const Paths& all) {
  std::map<int, std::vector<int>> best;
  for (const std::vector<int>& path : all) {
    auto [it, inserted] = best.emplace(path.back(), path);
    const std::vector<int>& b = it->second;
    if (!inserted && (path.size() < b.size() || (path.size() == b.size() && path < b))) {
      it->second = path;
    }
  }
  Paths paths;
  for (const auto& [goal, path] : best) paths.push_back(path);
  std::sort(paths.begin(), paths.end());
  return paths;
}

TEST(FindGoalPathsTest, Diamond) {
  // 0 → {1, 2} → 3 (goal).
  const Paths successors = {{1, 2}, {3}, {3}, {}};
  const std::vector<char> goal = {0, 0, 0, 1};
  const PathSearchResult result = FindGoalPaths(successors, goal, 0, AllPaths());
  EXPECT_EQ(result.paths, (Paths{{0, 1, 3}, {0, 2, 3}}));
  EXPECT_TRUE(result.all_paths);
  EXPECT_FALSE(result.length_limit_hit);
  EXPECT_FALSE(result.count_limit_hit);
  // By default one path per goal: equally short, the lexicographically smaller.
  const PathSearchResult best = FindGoalPaths(successors, goal, 0);
  EXPECT_EQ(best.paths, (Paths{{0, 1, 3}}));
  EXPECT_FALSE(best.all_paths);
}

TEST(FindGoalPathsTest, OnePathPerGoalIsTheShortest) {
  // 0 → 1 → 2 → 4 (goal), 0 → 3 → 4, 2 → 5 (goal), 3 → 6 → 5: goal 4 by 0-3-4 (3 vertices, not
  // the lexicographically smaller 0-1-2-4), goal 5 by 0-1-2-5 (equal length to 0-3-6-5,
  // smaller). Sorted by vertex sequence.
  const Paths successors = {{1, 3}, {2}, {4, 5}, {4, 6}, {}, {}, {5}};
  const std::vector<char> goal = {0, 0, 0, 0, 1, 1, 0};
  EXPECT_EQ(FindGoalPaths(successors, goal, 0).paths, (Paths{{0, 1, 2, 5}, {0, 3, 4}}));
  EXPECT_EQ(FindGoalPaths(successors, goal, 0, AllPaths()).paths.size(), 4u);
  // Through goals when asked: with 4 → 5, 0-3-4-5 is as short as 0-1-2-5 but larger.
  Paths through_goals = successors;
  through_goals[4] = {5};
  PlanSearchOptions through;
  through.stop_at_first_goal = false;
  EXPECT_EQ(FindGoalPaths(through_goals, goal, 0, through).paths, (Paths{{0, 1, 2, 5}, {0, 3, 4}}));
  through_goals[2] = {4};  // now 0-1-2-5 is gone: 5 only through the goal 4
  EXPECT_EQ(FindGoalPaths(through_goals, goal, 0, through).paths, (Paths{{0, 3, 4}, {0, 3, 4, 5}}));
  EXPECT_EQ(FindGoalPaths(through_goals, goal, 0).paths, (Paths{{0, 3, 4}, {0, 3, 6, 5}}));
}

TEST(FindGoalPathsTest, CyclesAreNotRevisited) {
  // 0 ⇄ 1 ⇄ 2, 1 → 3 (goal), 2 → 0.
  const Paths successors = {{1}, {0, 2, 3}, {1, 0, 3}, {}};
  const std::vector<char> goal = {0, 0, 0, 1};
  const PathSearchResult result = FindGoalPaths(successors, goal, 0, AllPaths());
  EXPECT_EQ(result.paths, (Paths{{0, 1, 2, 3}, {0, 1, 3}}));
  EXPECT_EQ(FindGoalPaths(successors, goal, 0).paths, (Paths{{0, 1, 3}}));
}

TEST(FindGoalPathsTest, UnreachableGoalGivesNoPath) {
  const Paths successors = {{1}, {0}, {3}, {}};
  const std::vector<char> goal = {0, 0, 0, 1};
  EXPECT_TRUE(FindGoalPaths(successors, goal, 0).paths.empty());
  EXPECT_TRUE(FindGoalPaths(successors, goal, 0, AllPaths()).paths.empty());
}

TEST(FindGoalPathsTest, StopsAtTheFirstGoalUnlessAsked) {
  // 0 → 1 (goal) → 2 (goal).
  const Paths successors = {{1}, {2}, {}};
  const std::vector<char> goal = {0, 1, 1};
  for (const bool all : {false, true}) {
    PlanSearchOptions options;
    options.all_paths = all;
    EXPECT_EQ(FindGoalPaths(successors, goal, 0, options).paths, (Paths{{0, 1}}));
    PlanSearchOptions through = options;
    through.stop_at_first_goal = false;
    EXPECT_EQ(FindGoalPaths(successors, goal, 0, through).paths, (Paths{{0, 1}, {0, 1, 2}}));
    // A start that is a goal is a one-vertex plan.
    EXPECT_EQ(FindGoalPaths(successors, goal, 1, options).paths, (Paths{{1}}));
    EXPECT_EQ(FindGoalPaths(successors, goal, 1, through).paths, (Paths{{1}, {1, 2}}));
  }
}

TEST(FindGoalPathsTest, LimitsAreReportedWhenHit) {
  // A chain 0 → 1 → … → 9 (goal) and a shortcut 0 → 9.
  Paths successors(10);
  for (int v = 0; v < 9; ++v) successors[v] = {v + 1};
  successors[0].push_back(9);
  std::vector<char> goal(10, 0);
  goal[9] = 1;
  PlanSearchOptions options = AllPaths();
  options.max_plan_length = 5;
  PathSearchResult result = FindGoalPaths(successors, goal, 0, options);
  EXPECT_EQ(result.paths, (Paths{{0, 9}}));
  EXPECT_TRUE(result.length_limit_hit);
  options.max_plan_length = 10;
  result = FindGoalPaths(successors, goal, 0, options);
  EXPECT_EQ(result.paths.size(), 2u);
  EXPECT_FALSE(result.length_limit_hit);
  // One per goal: the shortcut, and no limit matters (the goal is reached within it).
  options.all_paths = false;
  options.max_plan_length = 5;
  result = FindGoalPaths(successors, goal, 0, options);
  EXPECT_EQ(result.paths, (Paths{{0, 9}}));
  EXPECT_FALSE(result.length_limit_hit);
  successors[0] = {1};  // the chain alone: 10 vertices
  result = FindGoalPaths(successors, goal, 0, options);
  EXPECT_TRUE(result.paths.empty());
  EXPECT_TRUE(result.length_limit_hit);
  options.max_plan_length = 10;
  result = FindGoalPaths(successors, goal, 0, options);
  EXPECT_EQ(result.paths.size(), 1u);
  EXPECT_FALSE(result.length_limit_hit);

  // Complete DAG on 8 vertices into goal 7: 2^6 = 64 paths; keep 10.
  Paths dag(8);
  for (int v = 0; v < 8; ++v) {
    for (int w = v + 1; w < 8; ++w) dag[v].push_back(w);
  }
  std::vector<char> last(8, 0);
  last[7] = 1;
  options = AllPaths();
  EXPECT_EQ(FindGoalPaths(dag, last, 0, options).paths.size(), 64u);
  options.max_plans = 10;
  result = FindGoalPaths(dag, last, 0, options);
  EXPECT_EQ(result.paths.size(), 10u);
  EXPECT_TRUE(result.count_limit_hit);
  options.max_plans = 64;
  EXPECT_FALSE(FindGoalPaths(dag, last, 0, options).count_limit_hit);
  // One per goal: the count limit cuts goals. A star 0 → 1..20, every leaf a goal.
  Paths star(21);
  for (int v = 1; v <= 20; ++v) star[0].push_back(v);
  std::vector<char> leaves(21, 1);
  leaves[0] = 0;
  options = PlanSearchOptions();
  options.max_plans = 5;
  result = FindGoalPaths(star, leaves, 0, options);
  EXPECT_EQ(result.paths, (Paths{{0, 1}, {0, 2}, {0, 3}, {0, 4}, {0, 5}}));
  EXPECT_TRUE(result.count_limit_hit);
  options.max_plans = 20;
  EXPECT_FALSE(FindGoalPaths(star, leaves, 0, options).count_limit_hit);
}

// 20 mutually linked vertices and no goal: 20! simple paths, which the search once walked
// forever. Vertices that reach no goal are never entered, so it returns at once.
TEST(FindGoalPathsTest, AGraphWithoutAReachableGoalIsAnsweredAtOnce) {
  Paths clique(21);
  for (int v = 0; v < 20; ++v) {
    for (int w = 0; w < 20; ++w) {
      if (w != v) clique[v].push_back(w);
    }
  }
  std::vector<char> goal(21, 0);
  PathSearchResult result = FindGoalPaths(clique, goal, 0, AllPaths());
  EXPECT_TRUE(result.paths.empty());
  EXPECT_FALSE(result.length_limit_hit || result.count_limit_hit || result.expansion_limit_hit);
  goal[20] = 1;  // a goal nothing links to
  result = FindGoalPaths(clique, goal, 0, AllPaths());
  EXPECT_TRUE(result.paths.empty());
  EXPECT_FALSE(result.expansion_limit_hit);
  // Linked from vertex 19 only: every path ends ... 19 → 20. One per goal takes 20 steps.
  clique[19].push_back(20);
  PlanSearchOptions options;
  options.max_expansions = 20;
  result = FindGoalPaths(clique, goal, 0, options);
  EXPECT_EQ(result.paths, (Paths{{0, 19, 20}}));
  EXPECT_FALSE(result.expansion_limit_hit);
  // Every path: the step limit bounds the search.
  options = AllPaths();
  options.max_expansions = 100000;
  result = FindGoalPaths(clique, goal, 0, options);
  EXPECT_TRUE(result.expansion_limit_hit);
  EXPECT_FALSE(result.paths.empty());
  for (const std::vector<int>& path : result.paths) {
    ASSERT_GE(path.size(), 2u);
    EXPECT_EQ(path[path.size() - 2], 19);
    EXPECT_EQ(path.back(), 20);
  }
  // Limits out of range are refused.
  options.max_expansions = 0;
  EXPECT_THROW(FindGoalPaths(clique, goal, 0, options), std::invalid_argument);
  options = PlanSearchOptions();
  options.max_plans = PlanSearchOptions::kMaxPlans + 1;
  EXPECT_THROW(FindGoalPaths(clique, goal, 0, options), std::invalid_argument);
  options = PlanSearchOptions();
  options.max_plan_length = PlanSearchOptions::kMaxPlanLength + 1;
  EXPECT_THROW(FindGoalPaths(clique, goal, 0, options), std::invalid_argument);
}

TEST(FindGoalPathsTest, MatchesBruteForceOnRandomGraphs) {
  std::mt19937_64 rng(4);
  std::bernoulli_distribution edge(0.25);
  std::bernoulli_distribution is_goal(0.2);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 3 + trial % 8;
    Paths successors(n);
    std::vector<char> goal(n);
    for (int v = 0; v < n; ++v) {
      goal[v] = is_goal(rng);
      for (int w = 0; w < n; ++w) {
        if (w != v && edge(rng)) successors[v].push_back(w);
      }
    }
    Paths expected = BruteForcePaths(successors, goal, 0);
    Paths got = FindGoalPaths(successors, goal, 0, AllPaths()).paths;
    EXPECT_EQ(got, expected) << "trial " << trial;  // same DFS order, too
    EXPECT_EQ(std::set<std::vector<int>>(got.begin(), got.end()).size(), got.size());
    EXPECT_EQ(FindGoalPaths(successors, goal, 0).paths, BestOfEach(expected)) << "trial " << trial;
  }
}

TEST(FindGoalPathsTest, RejectsBadArguments) {
  const Paths successors = {{1}, {}};
  EXPECT_THROW(FindGoalPaths(successors, {0}, 0), std::invalid_argument);
  EXPECT_THROW(FindGoalPaths(successors, {0, 1}, 2), std::invalid_argument);
  EXPECT_THROW(FindGoalPaths({{5}, {}}, {0, 1}, 0), std::invalid_argument);
  PlanSearchOptions options;
  options.max_plan_length = 0;
  EXPECT_THROW(FindGoalPaths(successors, {0, 1}, 0, options), std::invalid_argument);
}

TEST(FindPlansTest, PlansCarryIdsAndTheGraspKind) {
  using core::ContactMode;
  const core::OrientationSet all = core::OrientationSet::All();
  const Eigen::Vector3d half(0.2, 0.2, 0.2);
  const std::vector<ece::Ece> eces = {
      test::MakeEce(10, ece::EceKind::kSliding, {0, 0, 0.2}, half, all,
                    core::Wrench::Force({0, 0, 5}), {ContactMode::kAway}),
      test::MakeEce(20, ece::EceKind::kCaging, {0, 0, 0.1}, half, all, core::Wrench::Zero(),
                    {ContactMode::kAway, ContactMode::kCaged}),
      test::MakeEce(30, ece::EceKind::kWallGrasp, {0, 0.1, 0.1}, half, all,
                    core::Wrench::Force({0, -5, 0}), {ContactMode::kCaged, ContactMode::kGrasped}),
  };
  const EceGraph graph(eces);
  const PlanSearchResult result = FindPlans(graph, 0);
  // sliding {away} ↦ wall grasp {caged, grasped} shares no mode: the plan goes through caging.
  ASSERT_EQ(result.plans.size(), 1u);
  EXPECT_EQ(result.plans[0].ece_ids, (std::vector<int>{10, 20, 30}));
  EXPECT_EQ(result.plans[0].grasp_kind, ece::EceKind::kWallGrasp);
  EXPECT_TRUE(result.reason.empty());
  const PlanSearchResult none = FindPlans(EceGraph({eces[0], eces[1]}), 0);
  EXPECT_TRUE(none.plans.empty());
  EXPECT_NE(none.reason.find("no goal"), std::string::npos);
}

// Ranked: the predicted success of the final grasp's kind first, then fewer ECEs, then the
// search's order; unranked, the search's (lexicographic) order.
TEST(FindPlansTest, PlansAreRankedByPredictedSuccessThenLength) {
  using core::ContactMode;
  const core::OrientationSet all = core::OrientationSet::All();
  const Eigen::Vector3d half(0.2, 0.2, 0.2);
  const core::Wrench up = core::Wrench::Force({0, 0, 5});
  auto grasp = [&](int id, ece::EceKind kind, double y) {
    return test::MakeEce(id, kind, {0, y, 0.1}, half, all, core::Wrench::Force({0, -5, 0}),
                         {ContactMode::kCaged, ContactMode::kGrasped});
  };
  // start (sliding, away) -> caging -> edge 2, wall 3, surface 4; caging -> sliding caged 5 ->
  // edge 6 (one ECE longer than edge 2).
  const std::vector<ece::Ece> eces = {
      test::MakeEce(0, ece::EceKind::kSliding, {0, 0, 0.2}, half, all, up, {ContactMode::kAway}),
      test::MakeEce(1, ece::EceKind::kCaging, {0, 0, 0.1}, half, all, core::Wrench::Zero(),
                    {ContactMode::kAway, ContactMode::kCaged}),
      grasp(2, ece::EceKind::kEdgeGrasp, 0.1),
      grasp(3, ece::EceKind::kWallGrasp, 0.1),
      grasp(4, ece::EceKind::kSurfaceGrasp, 0.1),
      test::MakeEce(5, ece::EceKind::kSliding, {0, 0.3, 0.1}, half, all, up, {ContactMode::kCaged}),
      grasp(6, ece::EceKind::kEdgeGrasp, 0.6),
  };
  const EceGraph graph(eces);
  auto ids = [](const PlanSearchResult& r) {
    std::vector<std::vector<int>> out;
    for (const Plan& p : r.plans) out.push_back(p.ece_ids);
    return out;
  };
  PlanSearchOptions surface_wall_edge;
  surface_wall_edge.predicted_success_surface = 0.5;
  surface_wall_edge.predicted_success_wall = 0.3;
  surface_wall_edge.predicted_success_edge = 0.1;
  const PlanSearchResult ranked = FindPlans(graph, 0, surface_wall_edge);
  ASSERT_EQ(ranked.plans.size(), 4u);
  EXPECT_EQ(ids(ranked),
            (std::vector<std::vector<int>>{{0, 1, 4}, {0, 1, 3}, {0, 1, 2}, {0, 1, 5, 6}}));
  EXPECT_DOUBLE_EQ(ranked.plans[0].score, 0.5);
  EXPECT_DOUBLE_EQ(ranked.plans[3].score, 0.1);
  PlanSearchOptions options = surface_wall_edge;
  options.rank = false;
  EXPECT_EQ(ids(FindPlans(graph, 0, options)),
            (std::vector<std::vector<int>>{{0, 1, 2}, {0, 1, 3}, {0, 1, 4}, {0, 1, 5, 6}}));
  options.rank = true;
  options.predicted_success_edge = 0.9;  // edges first now, the shorter one before
  EXPECT_EQ(ids(FindPlans(graph, 0, options)),
            (std::vector<std::vector<int>>{{0, 1, 2}, {0, 1, 5, 6}, {0, 1, 4}, {0, 1, 3}}));
}

}  // namespace
}  // namespace ecgrasp::planning
