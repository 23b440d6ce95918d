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

  // Flat copies of what the cheap rejections read, so the pair loop stays in cache.
  std::vector<core::ContactModes> modes(static_cast<size_t>(n));
  std::vector<Eigen::Vector3d> centers(static_cast<size_t>(n));
  std::vector<double> radii(static_cast<size_t>(n));
  // Broad phase: each box's axis-aligned bounds; pairs whose bounds are apart along any axis
  // cannot overlap. Sort and sweep along x: only pairs whose x intervals meet are looked at.
  std::vector<Eigen::Vector3d> lo(static_cast<size_t>(n)), hi(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    modes[i] = eces[i].modes;
    centers[i] = eces[i].obb.center();
    radii[i] = eces[i].obb.bounding_radius();
    // Grown beyond what Obb::Overlaps can still call touching (its tolerance and its epsilon
    // on |R| per half extent) and beyond a rotation's allowed 1e-6 non-orthonormality.
    const Eigen::Vector3d& half = eces[i].obb.half_extents();
    const Eigen::Vector3d reach = eces[i].obb.rotation().cwiseAbs() * half +
                                  Eigen::Vector3d::Constant(1e-6 + 1e-5 * half.sum());
    lo[i] = centers[i] - reach;
    hi[i] = centers[i] + reach;
  }
  std::vector<int> by_x(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) by_x[static_cast<size_t>(i)] = i;
  std::sort(by_x.begin(), by_x.end(), [&](int a, int b) {
    return lo[a].x() < lo[b].x() || (lo[a].x() == lo[b].x() && a < b);
  });

  graph_ = EceGraphType(static_cast<EceGraphType::vertices_size_type>(n));
  for (int i = 0; i < n; ++i) graph_[static_cast<size_t>(i)] = std::move(eces[i]);
  successors_.assign(static_cast<size_t>(n), {});

  stats_.pairs = static_cast<std::int64_t>(n) * (n > 0 ? n - 1 : 0);
  const double wrench_tolerance = rule_.options().wrench_tolerance;
  // The rule's narrow phase on the ordered pair (i, j), in the documented order.
  auto examine = [&](int i, int j) {
    if (!TransitionRule::ModesAllow(modes[i], modes[j])) {
      ++stats_.rejected_by_modes;
      return;
    }
    const ece::Ece& from = graph_[static_cast<size_t>(i)];
    const ece::Ece& to = graph_[static_cast<size_t>(j)];
    if (!core::Differs(from.wrench, to.wrench, wrench_tolerance)) {
      ++stats_.rejected_by_wrench;
      return;
    }
    const double reach = radii[i] + radii[j] + 1e-6 + 1e-5 * (radii[i] + radii[j]);
    if ((centers[i] - centers[j]).squaredNorm() > reach * reach) {
      ++stats_.rejected_by_bounding_spheres;
      return;
    }
    if (!from.orientations.Intersects(to.orientations)) {
      ++stats_.rejected_by_orientations;
      return;
    }
    if (!from.obb.Overlaps(to.obb)) {
      ++stats_.rejected_by_obb;
      return;
    }
    successors_[static_cast<size_t>(i)].push_back(j);
    ++stats_.edges;
  };
  std::int64_t examined = 0;
  for (std::size_t a = 0; a < by_x.size(); ++a) {
    const int i = by_x[a];
    for (std::size_t b = a + 1; b < by_x.size() && lo[by_x[b]].x() <= hi[i].x(); ++b) {
      const int j = by_x[b];
      if (lo[j].y() > hi[i].y() || lo[i].y() > hi[j].y() || lo[j].z() > hi[i].z() ||
          lo[i].z() > hi[j].z()) {
        continue;
      }
      examined += 2;
      examine(i, j);
      examine(j, i);
    }
  }
  stats_.rejected_by_broad_phase = stats_.pairs - examined;
  // Successors in vertex order, and Boost's edges in that order (deterministic output).
  for (int i = 0; i < n; ++i) {
    std::vector<int>& next = successors_[static_cast<size_t>(i)];
    std::sort(next.begin(), next.end());
    for (const int j : next)
      boost::add_edge(static_cast<size_t>(i), static_cast<size_t>(j), graph_);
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
