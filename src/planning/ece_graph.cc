#include "ecgrasp/planning/ece_graph.h"

#include <algorithm>
#include <unordered_set>

#include "ecgrasp/core/check.h"

namespace ecgrasp::planning {

EceGraph::EceGraph(std::vector<ece::Ece> eces, const TransitionRule& rule) : rule_(rule) {
  const int n = static_cast<int>(eces.size());
  std::unordered_set<int> ids;
  for (const ece::Ece& e : eces) {
    ECGRASP_THROW_UNLESS(ids.insert(e.id).second, "EceGraph: duplicate ECE id " << e.id);
    ECGRASP_THROW_UNLESS(e.orientations.level() == eces.front().orientations.level(),
                         "EceGraph: ECE " << e.id << " uses SO(3) level " << e.orientations.level()
                                          << ", ECE " << eces.front().id << " level "
                                          << eces.front().orientations.level());
  }

  // Flat copies of what the cheap rejections read, so the O(n²) loop stays in cache.
  std::vector<core::ContactModes> modes(static_cast<size_t>(n));
  std::vector<Eigen::Vector3d> centers(static_cast<size_t>(n));
  std::vector<double> radii(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    modes[i] = eces[i].modes;
    centers[i] = eces[i].obb.center();
    radii[i] = eces[i].obb.bounding_radius();
  }

  graph_ = EceGraphType(static_cast<EceGraphType::vertices_size_type>(n));
  for (int i = 0; i < n; ++i) graph_[static_cast<size_t>(i)] = std::move(eces[i]);
  successors_.assign(static_cast<size_t>(n), {});

  const double wrench_tolerance = rule_.options().wrench_tolerance;
  for (int i = 0; i < n; ++i) {
    const ece::Ece& from = graph_[static_cast<size_t>(i)];
    for (int j = 0; j < n; ++j) {
      if (i == j) continue;
      ++stats_.pairs;
      if (!TransitionRule::ModesAllow(modes[i], modes[j])) {
        ++stats_.rejected_by_modes;
        continue;
      }
      const ece::Ece& to = graph_[static_cast<size_t>(j)];
      if (!core::Differs(from.wrench, to.wrench, wrench_tolerance)) {
        ++stats_.rejected_by_wrench;
        continue;
      }
      const double reach = radii[i] + radii[j] + core::kObbTolerance_m;
      if ((centers[i] - centers[j]).squaredNorm() > reach * reach) {
        ++stats_.rejected_by_bounding_spheres;
        continue;
      }
      if (!from.orientations.Intersects(to.orientations)) {
        ++stats_.rejected_by_orientations;
        continue;
      }
      if (!from.obb.Overlaps(to.obb)) {
        ++stats_.rejected_by_obb;
        continue;
      }
      boost::add_edge(static_cast<size_t>(i), static_cast<size_t>(j), graph_);
      successors_[static_cast<size_t>(i)].push_back(j);
      ++stats_.edges;
    }
  }
}

const ece::Ece& EceGraph::ece(int vertex) const {
  ECGRASP_THROW_UNLESS(vertex >= 0 && vertex < num_vertices(),
                       "EceGraph: vertex " << vertex << " out of range");
  return graph_[static_cast<size_t>(vertex)];
}

const std::vector<int>& EceGraph::successors(int vertex) const {
  ECGRASP_THROW_UNLESS(vertex >= 0 && vertex < num_vertices(),
                       "EceGraph: vertex " << vertex << " out of range");
  return successors_[static_cast<size_t>(vertex)];
}

bool EceGraph::HasEdge(int from_vertex, int to_vertex) const {
  const std::vector<int>& next = successors(from_vertex);
  return std::binary_search(next.begin(), next.end(), to_vertex);
}

std::optional<int> EceGraph::VertexOfId(int id) const {
  for (int v = 0; v < num_vertices(); ++v) {
    if (graph_[static_cast<size_t>(v)].id == id) return v;
  }
  return std::nullopt;
}

std::vector<int> EceGraph::Goals() const {
  std::vector<int> goals;
  for (int v = 0; v < num_vertices(); ++v) {
    if (graph_[static_cast<size_t>(v)].is_goal()) goals.push_back(v);
  }
  return goals;
}

std::optional<int> EceGraph::FindStart(const Eigen::Isometry3d& X_WH) const {
  std::optional<int> first;
  for (int v = 0; v < num_vertices(); ++v) {
    const ece::Ece& e = graph_[static_cast<size_t>(v)];
    if (!e.ContainsPose(X_WH)) continue;
    if (e.kind == ece::EceKind::kPositioning) return v;
    if (!first) first = v;
  }
  return first;
}

}  // namespace ecgrasp::planning
