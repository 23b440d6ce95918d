#include "ecgrasp/planning/planner.h"

#include <chrono>

namespace ecgrasp::planning {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

PlannerResult PlanGrasps(std::vector<ece::Ece> eces, const std::optional<Eigen::Isometry3d>& X_WH,
                         const PlannerOptions& options) {
  auto t0 = std::chrono::steady_clock::now();
  PlannerResult result{EceGraph(std::move(eces), TransitionRule(options.rule)),
                       std::nullopt,
                       "",
                       PlanSearchResult(),
                       0.0,
                       0.0};
  result.graph_time_s = SecondsSince(t0);

  t0 = std::chrono::steady_clock::now();
  if (!X_WH) {
    result.start_reason = "no hand pose given";
  } else {
    result.start_vertex = result.graph.FindStart(*X_WH);
    if (!result.start_vertex) result.start_reason = "no ECE contains the hand pose";
  }
  if (result.start_vertex) {
    result.search = FindPlans(result.graph, *result.start_vertex, options.search);
  } else {
    result.search.reason = result.start_reason;
  }
  result.search_time_s = SecondsSince(t0);
  return result;
}

}  // namespace ecgrasp::planning
