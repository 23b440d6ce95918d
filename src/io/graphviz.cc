#include "ecgrasp/io/graphviz.h"

#include <set>
#include <utility>

#include <boost/graph/graphviz.hpp>
#include <boost/property_map/function_property_map.hpp>

namespace ecgrasp::io {

std::string KindColor(ece::EceKind kind) {
  switch (kind) {
    case ece::EceKind::kPositioning:
      return "gray80";
    case ece::EceKind::kCaging:
      return "palegreen";
    case ece::EceKind::kSliding:
      return "khaki1";
    case ece::EceKind::kSurfaceGrasp:
      return "orange";
    case ece::EceKind::kWallGrasp:
      return "mediumpurple1";
    case ece::EceKind::kEdgeGrasp:
      return "cyan";
  }
  return "white";
}

void WriteGraphviz(std::ostream& out, const planning::EceGraph& graph,
                   std::optional<int> start_vertex, const std::vector<planning::Plan>& plans) {
  const planning::EceGraphType& g = graph.graph();
  std::set<std::pair<int, int>> plan_edges;  // ECE ids
  for (const planning::Plan& plan : plans) {
    for (size_t k = 0; k + 1 < plan.ece_ids.size(); ++k) {
      plan_edges.emplace(plan.ece_ids[k], plan.ece_ids[k + 1]);
    }
  }

  auto vertex_writer = [&](std::ostream& o, planning::EceGraphType::vertex_descriptor v) {
    const ece::Ece& e = g[v];
    o << "[label=\"" << e.id << "\\n"
      << ece::ToString(e.kind) << "\", style=filled, fillcolor=\"" << KindColor(e.kind) << "\"";
    if (e.is_goal()) o << ", penwidth=3";
    if (start_vertex && static_cast<int>(v) == *start_vertex) o << ", peripheries=2";
    o << "]";
  };
  auto edge_writer = [&](std::ostream& o, planning::EceGraphType::edge_descriptor edge) {
    const int from = g[boost::source(edge, g)].id;
    const int to = g[boost::target(edge, g)].id;
    if (plan_edges.count({from, to}) != 0) o << "[penwidth=2.5]";
  };
  auto graph_writer = [](std::ostream& o) {
    o << "rankdir=LR;\nnode [shape=ellipse, fontname=\"Helvetica\"];\n";
  };
  auto vertex_name = [&](planning::EceGraphType::vertex_descriptor v) {
    return std::to_string(g[v].id);
  };
  boost::write_graphviz(
      out, g, vertex_writer, edge_writer, graph_writer,
      boost::make_function_property_map<planning::EceGraphType::vertex_descriptor>(vertex_name));
}

}  // namespace ecgrasp::io
