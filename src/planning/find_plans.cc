#include "ecgrasp/planning/find_plans.h"

#include "ecgrasp/core/check.h"

namespace ecgrasp::planning {
namespace {

struct Frame {
  int vertex;
  size_t next_successor;
};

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
  ECGRASP_THROW_UNLESS(options.max_plan_length >= 1, "FindPlans: max_plan_length must be >= 1");
  ECGRASP_THROW_UNLESS(options.max_plans >= 1, "FindPlans: max_plans must be >= 1");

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

  const bool start_is_goal = is_goal[static_cast<size_t>(start)] != 0;
  if (start_is_goal) record();
  if (start_is_goal && options.stop_at_first_goal) return result;

  std::vector<char> on_path(static_cast<size_t>(n), 0);
  on_path[static_cast<size_t>(start)] = 1;
  std::vector<Frame> stack{{start, 0}};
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
    if (on_path[static_cast<size_t>(w)]) continue;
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
        if (!on_path[static_cast<size_t>(u)] && u != w) result.length_limit_hit = true;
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
  for (const std::vector<int>& path : paths.paths) {
    Plan plan;
    for (int v : path) plan.ece_ids.push_back(graph.ece(v).id);
    plan.grasp_kind = graph.ece(path.back()).kind;
    result.plans.push_back(std::move(plan));
  }
  if (result.plans.empty()) {
    result.reason = graph.Goals().empty() ? "the graph has no goal (no ECE with grasped in C)"
                                          : "no goal is reachable from the start ECE";
    if (result.length_limit_hit) result.reason += " within the plan length limit";
  }
  return result;
}

}  // namespace ecgrasp::planning
