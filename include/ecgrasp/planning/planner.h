#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "ecgrasp/planning/ece_graph.h"
#include "ecgrasp/planning/find_plans.h"

namespace ecgrasp::planning {

struct PlannerOptions {
  TransitionRule::Options rule;
  PlanSearchOptions search;
};

struct PlannerResult {
  EceGraph graph;
  /// Vertex of the ECE containing the hand pose; nullopt when there is none (see start_reason).
  std::optional<int> start_vertex;
  std::string start_reason;
  PlanSearchResult search;
  double graph_time_s = 0.0;   ///< building the graph (all rule evaluations)
  double search_time_s = 0.0;  ///< finding the start and all plans
};

/// The paper's planning scheme on a set of ECEs: build the graph, find the start ECE that
/// contains the hand pose X_WH, and return every plan from it to a grasp. Without a hand pose
/// or a containing ECE the result has no plans and says why.
/// @throws std::invalid_argument as EceGraph and FindPlans do.
PlannerResult PlanGrasps(std::vector<ece::Ece> eces, const std::optional<Eigen::Isometry3d>& X_WH,
                         const PlannerOptions& options = PlannerOptions());

}  // namespace ecgrasp::planning
