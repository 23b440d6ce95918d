#pragma once

#include <cstdint>
#include <optional>
#include <vector>

// GCC 12 reports a false -Wmaybe-uninitialized inside Boost 1.74's adj_list_edge_iterator
// (its boost::optional member) wherever the graph's edges are iterated.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <boost/graph/adjacency_list.hpp>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#include <Eigen/Geometry>

#include "ecgrasp/ece/ece.h"
#include "ecgrasp/planning/transition_rule.h"

namespace ecgrasp::planning {

/// Directed graph with one vertex per ECE (vertex v holds the v-th ECE given to the
/// constructor) and an edge i → j iff X_i ↦ X_j.
using EceGraphType = boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS, ece::Ece>;

/// How the O(n²) rule evaluations of one build ended, cheapest rejection first.
struct EceGraphStats {
  std::int64_t pairs = 0;
  /// Never examined: their boxes' axis-aligned bounds are apart (sort and sweep along x).
  std::int64_t rejected_by_broad_phase = 0;
  std::int64_t rejected_by_modes = 0;
  std::int64_t rejected_by_wrench = 0;
  std::int64_t rejected_by_bounding_spheres = 0;
  std::int64_t rejected_by_orientations = 0;
  std::int64_t rejected_by_obb = 0;
  std::int64_t edges = 0;
};

/// The transition graph of the paper's planning scheme, steps 1–3 (Section III).
class EceGraph {
 public:
  /// Evaluates the rule on every ordered pair (i ≠ j) whose boxes' axis-aligned bounds meet
  /// (a broad phase: sort and sweep along x, then y and z; O(n log n + k) for k such pairs),
  /// rejecting on mode bits, wrench, the boxes' bounding spheres, the orientation AND and
  /// finally the separating-axis test, in that order. The result equals evaluating
  /// TransitionRule::Holds on every pair.
  /// @throws std::invalid_argument on duplicate ECE ids or ECEs on different SO(3) levels.
  explicit EceGraph(std::vector<ece::Ece> eces, const TransitionRule& rule = TransitionRule());
  /// An empty graph.
  EceGraph() : EceGraph(std::vector<ece::Ece>{}) {}

  const EceGraphType& graph() const { return graph_; }
  const TransitionRule& rule() const { return rule_; }
  const EceGraphStats& stats() const { return stats_; }

  int num_vertices() const { return static_cast<int>(boost::num_vertices(graph_)); }
  int num_edges() const { return static_cast<int>(boost::num_edges(graph_)); }
  const ece::Ece& ece(int vertex) const;

  /// Successor vertices of v in increasing order.
  const std::vector<int>& successors(int vertex) const;
  /// successors(v) for every v.
  const std::vector<std::vector<int>>& successor_lists() const { return successors_; }
  bool HasEdge(int from_vertex, int to_vertex) const;

  /// The vertex holding the ECE with this id, if any.
  std::optional<int> VertexOfId(int id) const;

  /// Vertices whose ECE has grasped ∈ C, in increasing order.
  std::vector<int> Goals() const;

  /// The start vertex: the ECE that contains the hand pose X_WH (position in obb, nearest
  /// orientation cell in R). When several do, the first positioning ECE wins (the hand is
  /// assumed unconstrained in free space), then the lowest vertex. nullopt when none does.
  std::optional<int> FindStart(const Eigen::Isometry3d& X_WH) const;

 private:
  EceGraphType graph_;
  TransitionRule rule_;
  EceGraphStats stats_;
  std::vector<std::vector<int>> successors_;
};

}  // namespace ecgrasp::planning
