#pragma once

#include <string>
#include <vector>

#include "ecgrasp/ece/ece.h"
#include "ecgrasp/planning/ece_graph.h"

namespace ecgrasp::planning {

/// One grasp plan: a sequence of ECE exploitations X_1 ↦ X_2 ↦ … ↦ X_n ending in a grasp.
struct Plan {
  std::vector<int> ece_ids;   ///< ECE ids (not vertex indices), start first
  ece::EceKind grasp_kind{};  ///< kind of the last ECE
  /// Its rank's score: the predicted success of its final grasp's kind
  /// (PlanSearchOptions::predicted_success_*); plans are listed by it, best first.
  double score = 0.0;
};

struct PlanSearchOptions {
  /// Longest plan, in ECEs (start and goal included). Longer paths are not explored.
  int max_plan_length = 12;
  /// Most plans returned; the search stops when one more is found.
  int max_plans = 10000;
  /// A grasp ends the plan: paths are not continued through a goal vertex.
  bool stop_at_first_goal = true;
  /// Most steps of the depth-first search (a vertex put on the path); the search stops there
  /// (expansion_limit_hit). Simple paths through a densely linked graph are exponentially many:
  /// this bounds time (10 million steps: 0.32 s on one core, measured) whatever the graph.
  long long max_expansions = 10'000'000;
  /// false (the default): one plan per goal ECE (per distinct final grasp), its best path: the
  /// fewest ECEs (the fewest control switches, each a chance to fail), ties broken by the
  /// lexicographically smallest sequence of vertices, found by a breadth-first search in
  /// O(V + E). true: every simple path to a goal, the paper's enumeration (exponentially many
  /// in a densely linked graph).
  bool all_paths = false;
  /// Plans are ranked (true): by the predicted success of their final grasp's kind, then by
  /// fewer ECEs, then in the search's order; false: the search's (lexicographic) order. The
  /// predicted successes are the share of plans that succeeded in simulation, per final grasp
  /// kind, on 30 generated scenes (ecgrasp-eval --generate 30 --seed 1 --sim: surface 15/28,
  /// wall 3/18, edge 11/44), each in [0, 1].
  bool rank = true;
  double predicted_success_surface = 0.54;
  double predicted_success_wall = 0.17;
  double predicted_success_edge = 0.25;

  /// The limits' ranges: max_plan_length 1..64, max_plans 1..1 000 000, max_expansions
  /// 1..1e10 (the plans' memory is bounded by max_plans × max_plan_length).
  static constexpr int kMaxPlanLength = 64;
  static constexpr int kMaxPlans = 1'000'000;
  static constexpr long long kMaxExpansions = 10'000'000'000LL;
};

struct PlanSearchResult {
  std::vector<Plan> plans;
  /// A path was cut at max_plan_length while it could still have been extended.
  bool length_limit_hit = false;
  /// More than max_plans plans exist.
  bool count_limit_hit = false;
  /// The search stopped after max_expansions steps: more plans may exist.
  bool expansion_limit_hit = false;
  /// Every path (true) or one per goal (false): PlanSearchOptions::all_paths.
  bool all_paths = false;
  /// Why plans is empty ("" otherwise).
  std::string reason;
};

/// Paths of a plain directed graph, vertex indices start first.
struct PathSearchResult {
  std::vector<std::vector<int>> paths;
  bool length_limit_hit = false;
  bool count_limit_hit = false;
  bool expansion_limit_hit = false;
  bool all_paths = false;
};

/// The search behind FindPlans on a plain graph. It never enters a vertex from which no goal
/// can be reached (so a graph without a reachable goal is answered at once, and dead ends cost
/// nothing) and stops after options.max_expansions steps. `successors[v]` lists v's
/// successors; they are visited in that order. A start that is itself a goal yields the
/// one-vertex path.
/// - options.all_paths: every simple path from `start` to a vertex v with is_goal[v], by an
///   iterative depth-first search with an on-path bitset, in lexicographic order of the paths
///   (in successor order).
/// - otherwise: for each goal reachable within max_plan_length vertices, the path with the
///   fewest vertices, and among those the lexicographically smallest (in successor order), by
///   a breadth-first search; paths in lexicographic order (a subsequence of all_paths' list).
///   @throws std::invalid_argument on sizes that disagree, a successor out
/// of range, a bad start or non-positive limits.
PathSearchResult FindGoalPaths(const std::vector<std::vector<int>>& successors,
                               const std::vector<char>& is_goal, int start,
                               const PlanSearchOptions& options = PlanSearchOptions());

/// Every simple path from `start_vertex` to a goal vertex (step 4 of the paper's scheme), or one
/// per goal, by FindGoalPaths; successors are visited in increasing vertex order, so the order
/// of plans is deterministic; then ranked (options.rank). A start that is itself a goal yields the
/// one-ECE plan. @throws std::invalid_argument on a bad start vertex or non-positive limits.
PlanSearchResult FindPlans(const EceGraph& graph, int start_vertex,
                           const PlanSearchOptions& options = PlanSearchOptions());

}  // namespace ecgrasp::planning
