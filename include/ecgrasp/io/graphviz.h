#pragma once

#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "ecgrasp/planning/ece_graph.h"
#include "ecgrasp/planning/find_plans.h"

namespace ecgrasp::io {

/// Writes the ECE graph in Graphviz DOT (via boost::write_graphviz), in the style of the
/// paper's Fig. 8: nodes filled by kind (surface grasp orange, edge grasp cyan, wall grasp
/// purple, sliding yellow, caging green, positioning grey), goal nodes framed (bold border),
/// the start node double-framed, and edges used by a plan drawn bold. Node names are ECE ids.
void WriteGraphviz(std::ostream& out, const planning::EceGraph& graph,
                   std::optional<int> start_vertex, const std::vector<planning::Plan>& plans);

/// Fill colour of a kind in the overlay and the graph (an X11/SVG colour name).
std::string KindColor(ece::EceKind kind);

}  // namespace ecgrasp::io
