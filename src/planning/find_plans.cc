#include "ecgrasp/planning/find_plans.h"

#include <algorithm>
#include <string>
#include <vector>

#include "ecgrasp/core/check.h"

namespace ecgrasp::planning {
namespace {

struct Frame {
  int vertex;
  size_t next_successor;
};

// Which vertices reach a goal (a goal reaches itself): breadth-first from the goals over the
// reversed edges.
std::vector<char> ReachesAGoal(const std::vector<std::vector<int>>& successors,
                               const std::vector<char>& is_goal) {
  const std::size_t n = successors.size();
  std::vector<std::vector<int>> predecessors(n);
  for (std::size_t v = 0; v < n; ++v) {
    for (const int w : successors[v])
      predecessors[static_cast<size_t>(w)].push_back(static_cast<int>(v));
  }
  std::vector<char> reaches(n, 0);
  std::vector<int> queue;
  for (std::size_t v = 0; v < n; ++v) {
    if (is_goal[v]) {
      reaches[v] = 1;
      queue.push_back(static_cast<int>(v));
    }
  }
  for (std::size_t k = 0; k < queue.size(); ++k) {
    for (const int u : predecessors[static_cast<size_t>(queue[k])]) {
      if (!reaches[static_cast<size_t>(u)]) {
        reaches[static_cast<size_t>(u)] = 1;
        queue.push_back(u);
      }
    }
  }
  return reaches;
}

// One path per goal: breadth-first from the start over vertices that reach a goal, each
// vertex's parent the first to discover it. The queue holds each level in the lexicographic
// order of the vertices' paths (in successor order), so a goal's parent chain is its
// lexicographically smallest shortest path. The search is not cut at max_plan_length: a goal
// whose shortest path is longer is left out and reported (length_limit_hit).
void BestPathPerGoal(const std::vector<std::vector<int>>& successors,
                     const std::vector<char>& is_goal, const std::vector<char>& useful, int start,
                     const PlanSearchOptions& options, PathSearchResult* result) {
  const std::size_t n = successors.size();
  std::vector<int> parent(n, -1);
  std::vector<int> length(n, 0);  // vertices on the best path, 0 = not reached
  length[static_cast<size_t>(start)] = 1;
  std::vector<int> queue{start};
  std::vector<int> goals;
  long long expansions = 0;
  for (std::size_t k = 0; k < queue.size() && !result->expansion_limit_hit; ++k) {
    const int v = queue[k];
    if (v != start && is_goal[static_cast<size_t>(v)]) {
      if (length[static_cast<size_t>(v)] > options.max_plan_length) {
        result->length_limit_hit = true;
      } else {
        goals.push_back(v);
      }
      if (options.stop_at_first_goal) continue;
    }
    for (const int w : successors[static_cast<size_t>(v)]) {
      if (length[static_cast<size_t>(w)] != 0 || !useful[static_cast<size_t>(w)]) continue;
      if (++expansions > options.max_expansions) {
        result->expansion_limit_hit = true;
        break;
      }
      length[static_cast<size_t>(w)] = length[static_cast<size_t>(v)] + 1;
      parent[static_cast<size_t>(w)] = v;
      queue.push_back(w);
    }
  }
  std::vector<std::vector<int>> paths;
  for (const int goal : goals) {
    std::vector<int> path;
    for (int v = goal; v != -1; v = parent[static_cast<size_t>(v)]) path.push_back(v);
    paths.emplace_back(path.rbegin(), path.rend());
  }
  std::sort(paths.begin(), paths.end());
  for (std::vector<int>& path : paths) {
    if (static_cast<int>(result->paths.size()) == options.max_plans) {
      result->count_limit_hit = true;
      break;
    }
    result->paths.push_back(std::move(path));
  }
}

double PredictedSuccess(ece::EceKind kind, const PlanSearchOptions& o) {
  switch (kind) {
    case ece::EceKind::kSurfaceGrasp:
      return o.predicted_success_surface;
    case ece::EceKind::kWallGrasp:
      return o.predicted_success_wall;
    case ece::EceKind::kEdgeGrasp:
      return o.predicted_success_edge;
    default:
      return 0.0;
  }
}

}  // namespace

PathSearchResult FindGoalPaths(const std::vector<std::vector<int>>& successors,
                               const std::vector<char>& is_goal, int start,
                               const PlanSearchOptions& options) {
  const int n = static_cast<int>(successors.size());
  ECGRASP_THROW_UNLESS(
      static_cast<int>(is_goal.size()) == n,
      "FindGoalPaths: " << is_goal.size() << " goal flags for " << n << " vertices");
  for (const std::vector<int>& next : successors) {
    for (int w : next) {
      ECGRASP_THROW_UNLESS(w >= 0 && w < n, "FindGoalPaths: successor " << w << " out of range");
    }
  }
  ECGRASP_THROW_UNLESS(start >= 0 && start < n,
                       "FindGoalPaths: start vertex " << start << " out of range [0, " << n << ")");
  ECGRASP_THROW_UNLESS(
      options.max_plan_length >= 1 && options.max_plan_length <= PlanSearchOptions::kMaxPlanLength,
      "FindPlans: max_plan_length must be in [1, 64]");
  ECGRASP_THROW_UNLESS(options.max_plans >= 1 && options.max_plans <= PlanSearchOptions::kMaxPlans,
                       "FindPlans: max_plans must be in [1, 1000000]");
  ECGRASP_THROW_UNLESS(
      options.max_expansions >= 1 && options.max_expansions <= PlanSearchOptions::kMaxExpansions,
      "FindPlans: max_expansions must be in [1, 1e10]");
  const std::vector<char> useful = ReachesAGoal(successors, is_goal);

  PathSearchResult result;
  std::vector<int> path{start};
  auto record = [&]() -> bool {  // false once the count limit is hit
    if (static_cast<int>(result.paths.size()) == options.max_plans) {
      result.count_limit_hit = true;
      return false;
    }
    result.paths.push_back(path);
    return true;
  };

  result.all_paths = options.all_paths;
  const bool start_is_goal = is_goal[static_cast<size_t>(start)] != 0;
  if (start_is_goal) record();
  if (start_is_goal && options.stop_at_first_goal) return result;

  if (!useful[static_cast<size_t>(start)]) return result;
  if (!options.all_paths) {
    BestPathPerGoal(successors, is_goal, useful, start, options, &result);
    return result;
  }
  std::vector<char> on_path(static_cast<size_t>(n), 0);
  on_path[static_cast<size_t>(start)] = 1;
  std::vector<Frame> stack{{start, 0}};
  long long expansions = 0;
  while (!stack.empty()) {
    Frame& frame = stack.back();
    const std::vector<int>& next = successors[static_cast<size_t>(frame.vertex)];
    if (frame.next_successor == next.size()) {
      on_path[static_cast<size_t>(frame.vertex)] = 0;
      path.pop_back();
      stack.pop_back();
      continue;
    }
    const int w = next[frame.next_successor++];
    if (on_path[static_cast<size_t>(w)] || !useful[static_cast<size_t>(w)]) continue;
    if (++expansions > options.max_expansions) {
      result.expansion_limit_hit = true;
      break;
    }
    path.push_back(w);
    const bool goal = is_goal[static_cast<size_t>(w)] != 0;
    if (goal && !record()) break;
    if (!(goal && options.stop_at_first_goal)) {
      if (static_cast<int>(path.size()) < options.max_plan_length) {
        on_path[static_cast<size_t>(w)] = 1;
        stack.push_back({w, 0});
        continue;  // w stays on the path
      }
      for (int u : successors[static_cast<size_t>(w)]) {
        if (!on_path[static_cast<size_t>(u)] && u != w && useful[static_cast<size_t>(u)]) {
          result.length_limit_hit = true;
        }
      }
    }
    path.pop_back();
  }
  return result;
}

PlanSearchResult FindPlans(const EceGraph& graph, int start_vertex,
                           const PlanSearchOptions& options) {
  ECGRASP_THROW_UNLESS(start_vertex >= 0 && start_vertex < graph.num_vertices(),
                       "FindPlans: start vertex " << start_vertex << " out of range [0, "
                                                  << graph.num_vertices() << ")");
  std::vector<char> is_goal(static_cast<size_t>(graph.num_vertices()), 0);
  for (int v = 0; v < graph.num_vertices(); ++v) {
    is_goal[static_cast<size_t>(v)] = graph.ece(v).is_goal() ? 1 : 0;
  }
  const PathSearchResult paths =
      FindGoalPaths(graph.successor_lists(), is_goal, start_vertex, options);

  PlanSearchResult result;
  result.length_limit_hit = paths.length_limit_hit;
  result.count_limit_hit = paths.count_limit_hit;
  result.expansion_limit_hit = paths.expansion_limit_hit;
  result.all_paths = paths.all_paths;
  for (const std::vector<int>& path : paths.paths) {
    Plan plan;
    for (int v : path) plan.ece_ids.push_back(graph.ece(v).id);
    plan.grasp_kind = graph.ece(path.back()).kind;
    plan.score = PredictedSuccess(plan.grasp_kind, options);
    result.plans.push_back(std::move(plan));
  }
  if (options.rank) {
    std::stable_sort(result.plans.begin(), result.plans.end(), [](const Plan& a, const Plan& b) {
      if (a.score != b.score) return a.score > b.score;
      return a.ece_ids.size() < b.ece_ids.size();
    });
  }
  if (result.plans.empty()) {
    result.reason = graph.Goals().empty() ? "the graph has no goal (no ECE with grasped in C)"
                                          : "no goal is reachable from the start ECE";
    if (result.length_limit_hit) result.reason += " within the plan length limit";
    if (result.expansion_limit_hit) {
      result.reason = "no goal reached within the search's limit of " +
                      std::to_string(options.max_expansions) + " steps";
    }
  }
  return result;
}

}  // namespace ecgrasp::planning
