#include "ecgrasp/planning/ece_graph.h"

#include <algorithm>
#include <unordered_set>

#include "ecgrasp/core/check.h"

namespace ecgrasp::planning {
namespace {

// Flat copies of what the cheap rejections read, so the pair loop stays in cache, and each
// box's axis-aligned bounds [lo, hi] for the broad phase.
struct PairFilterData {
  std::vector<core::ContactModes> modes;
  std::vector<Eigen::Vector3d> centers;
  std::vector<double> radii;
  std::vector<Eigen::Vector3d> lo;
  std::vector<Eigen::Vector3d> hi;
};

// Both checks run on each ECE in turn, so the first offending ECE is the one named.
void CheckIdsAndLevels(const std::vector<ece::Ece>& eces) {
  std::unordered_set<int> ids;
  for (const ece::Ece& e : eces) {
    ECGRASP_THROW_UNLESS(ids.insert(e.id).second, "EceGraph: duplicate ECE id " << e.id);
    ECGRASP_THROW_UNLESS(e.orientations.level() == eces.front().orientations.level(),
                         "EceGraph: ECE " << e.id << " uses SO(3) level " << e.orientations.level()
                                          << ", ECE " << eces.front().id << " level "
                                          << eces.front().orientations.level());
  }
}

PairFilterData CopyPairFilterData(const std::vector<ece::Ece>& eces) {
  const int n = static_cast<int>(eces.size());
  PairFilterData d;
  d.modes.resize(static_cast<size_t>(n));
  d.centers.resize(static_cast<size_t>(n));
  d.radii.resize(static_cast<size_t>(n));
  d.lo.resize(static_cast<size_t>(n));
  d.hi.resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    d.modes[i] = eces[i].modes;
    d.centers[i] = eces[i].obb.center();
    d.radii[i] = eces[i].obb.bounding_radius();
    // Grown beyond what Obb::Overlaps can still call touching (its tolerance and its epsilon
    // on |R| per half extent) and beyond a rotation's allowed 1e-6 non-orthonormality.
    const Eigen::Vector3d& half = eces[i].obb.half_extents();
    const Eigen::Vector3d reach = eces[i].obb.rotation().cwiseAbs() * half +
                                  Eigen::Vector3d::Constant(1e-6 + 1e-5 * half.sum());
    d.lo[i] = d.centers[i] - reach;
    d.hi[i] = d.centers[i] + reach;
  }
  return d;
}

// The vertices by the low x bound of their boxes, ties by vertex: the sweep's order.
std::vector<int> OrderByLowX(const std::vector<Eigen::Vector3d>& lo) {
  const int n = static_cast<int>(lo.size());
  std::vector<int> by_x(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) by_x[static_cast<size_t>(i)] = i;
  std::sort(by_x.begin(), by_x.end(), [&](int a, int b) {
    return lo[a].x() < lo[b].x() || (lo[a].x() == lo[b].x() && a < b);
  });
  return by_x;
}

// The rule's narrow phase on the ordered pair (i, j), in the documented order: counts the
// first term that rejects the pair, or adds the edge i → j to successors.
void ExaminePair(const PairFilterData& d, const EceGraphType& graph, double wrench_tolerance, int i,
                 int j, EceGraphStats* stats, std::vector<std::vector<int>>* successors) {
  if (!TransitionRule::ModesAllow(d.modes[i], d.modes[j])) {
    ++stats->rejected_by_modes;
    return;
  }
  const ece::Ece& from = graph[static_cast<size_t>(i)];
  const ece::Ece& to = graph[static_cast<size_t>(j)];
  if (!core::Differs(from.wrench, to.wrench, wrench_tolerance)) {
    ++stats->rejected_by_wrench;
    return;
  }
  const double reach = d.radii[i] + d.radii[j] + 1e-6 + 1e-5 * (d.radii[i] + d.radii[j]);
  if ((d.centers[i] - d.centers[j]).squaredNorm() > reach * reach) {
    ++stats->rejected_by_bounding_spheres;
    return;
  }
  if (!from.orientations.Intersects(to.orientations)) {
    ++stats->rejected_by_orientations;
    return;
  }
  if (!from.obb.Overlaps(to.obb)) {
    ++stats->rejected_by_obb;
    return;
  }
  (*successors)[static_cast<size_t>(i)].push_back(j);
  ++stats->edges;
}

// Broad phase: pairs whose bounds are apart along any axis cannot overlap. Sweeping along x
// (by_x) looks only at pairs whose x intervals meet; those whose y and z intervals meet too
// are examined both ways. Returns the number of ordered pairs examined.
std::int64_t ExamineNearbyPairs(const PairFilterData& d, const std::vector<int>& by_x,
                                const EceGraphType& graph, double wrench_tolerance,
                                EceGraphStats* stats, std::vector<std::vector<int>>* successors) {
  const std::vector<Eigen::Vector3d>& lo = d.lo;
  const std::vector<Eigen::Vector3d>& hi = d.hi;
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
      ExaminePair(d, graph, wrench_tolerance, i, j, stats, successors);
      ExaminePair(d, graph, wrench_tolerance, j, i, stats, successors);
    }
  }
  return examined;
}

// Successors in vertex order, and Boost's edges in that order (deterministic output).
void AddEdgesInVertexOrder(std::vector<std::vector<int>>* successors, EceGraphType* graph) {
  const int n = static_cast<int>(successors->size());
  for (int i = 0; i < n; ++i) {
    std::vector<int>& next = (*successors)[static_cast<size_t>(i)];
    std::sort(next.begin(), next.end());
    for (const int j : next)
      boost::add_edge(static_cast<size_t>(i), static_cast<size_t>(j), *graph);
  }
}

}  // namespace

EceGraph::EceGraph(std::vector<ece::Ece> eces, const TransitionRule& rule) : rule_(rule) {
  CheckIdsAndLevels(eces);
  const int n = static_cast<int>(eces.size());
  const PairFilterData filter = CopyPairFilterData(eces);
  const std::vector<int> by_x = OrderByLowX(filter.lo);

  graph_ = EceGraphType(static_cast<EceGraphType::vertices_size_type>(n));
  for (int i = 0; i < n; ++i) graph_[static_cast<size_t>(i)] = std::move(eces[i]);
  successors_.assign(static_cast<size_t>(n), {});

  stats_.pairs = static_cast<std::int64_t>(n) * (n > 0 ? n - 1 : 0);
  const std::int64_t examined = ExamineNearbyPairs(
      filter, by_x, graph_, rule_.options().wrench_tolerance, &stats_, &successors_);
  stats_.rejected_by_broad_phase = stats_.pairs - examined;
  AddEdgesInVertexOrder(&successors_, &graph_);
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
