#include "ecgrasp/io/graphviz.h"

#include <map>
#include <sstream>

#include <gtest/gtest.h>
#include <boost/graph/graphviz.hpp>

#include "../planning/ece_fixtures.h"

namespace ecgrasp::io {
namespace {

using core::ContactMode;

struct DotVertex {
  std::string name, label, fillcolor, penwidth, peripheries;
};
struct DotEdge {
  std::string penwidth;
};
using DotGraph =
    boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS, DotVertex, DotEdge>;

// Writes a small graph and parses it back with Boost's own DOT reader: same vertices and
// edges, and the paper's Fig. 8 styling (goals framed, start double-framed, kinds coloured).
TEST(GraphvizTest, ParsesBackWithTheGraphStructure) {
  const core::OrientationSet all = core::OrientationSet::All();
  const Eigen::Vector3d half(0.2, 0.2, 0.2);
  const std::vector<ece::Ece> eces = {
      test::MakeEce(4, ece::EceKind::kSliding, {0, 0, 0.2}, half, all,
                    core::Wrench::Force({0, 0, 5}), {ContactMode::kAway}),
      test::MakeEce(5, ece::EceKind::kCaging, {0, 0, 0.1}, half, all, core::Wrench::Zero(),
                    {ContactMode::kAway, ContactMode::kCaged}),
      test::MakeEce(6, ece::EceKind::kEdgeGrasp, {0, 0.1, 0.1}, half, all,
                    core::Wrench::Force({0, -5, 0}), {ContactMode::kCaged, ContactMode::kGrasped}),
  };
  const planning::EceGraph graph(eces);
  const planning::PlanSearchResult plans = planning::FindPlans(graph, 0);
  std::ostringstream dot;
  WriteGraphviz(dot, graph, 0, plans.plans);

  DotGraph parsed;
  boost::dynamic_properties dp(boost::ignore_other_properties);
  dp.property("node_id", boost::get(&DotVertex::name, parsed));
  dp.property("label", boost::get(&DotVertex::label, parsed));
  dp.property("fillcolor", boost::get(&DotVertex::fillcolor, parsed));
  dp.property("penwidth", boost::get(&DotVertex::penwidth, parsed));
  dp.property("peripheries", boost::get(&DotVertex::peripheries, parsed));
  dp.property("penwidth", boost::get(&DotEdge::penwidth, parsed));
  std::istringstream in(dot.str());
  ASSERT_TRUE(boost::read_graphviz(in, parsed, dp, "node_id")) << dot.str();

  ASSERT_EQ(boost::num_vertices(parsed), 3u);
  EXPECT_EQ(static_cast<int>(boost::num_edges(parsed)), graph.num_edges());
  std::map<std::string, DotVertex> by_name;
  for (auto v : boost::make_iterator_range(boost::vertices(parsed)))
    by_name[parsed[v].name] = parsed[v];
  EXPECT_EQ(by_name.at("4").peripheries, "2") << "start double-framed";
  EXPECT_EQ(by_name.at("5").peripheries, "");
  EXPECT_EQ(by_name.at("6").penwidth, "3") << "goal framed";
  EXPECT_EQ(by_name.at("4").penwidth, "");
  EXPECT_EQ(by_name.at("6").fillcolor, KindColor(ece::EceKind::kEdgeGrasp));
  EXPECT_EQ(by_name.at("6").label, "6\\nedge_grasp");
  int bold = 0;
  for (auto e : boost::make_iterator_range(boost::edges(parsed))) {
    const std::string from = parsed[boost::source(e, parsed)].name;
    const std::string to = parsed[boost::target(e, parsed)].name;
    EXPECT_TRUE(
        graph.HasEdge(*graph.VertexOfId(std::stoi(from)), *graph.VertexOfId(std::stoi(to))));
    bold += parsed[e].penwidth == "2.5";
  }
  EXPECT_EQ(bold, 2) << "the plan 4 -> 5 -> 6 is drawn bold";
}

TEST(GraphvizTest, KindsHaveThePapersColours) {
  EXPECT_EQ(KindColor(ece::EceKind::kSurfaceGrasp), "orange");
  EXPECT_EQ(KindColor(ece::EceKind::kEdgeGrasp), "cyan");
  EXPECT_NE(KindColor(ece::EceKind::kWallGrasp).find("purple"), std::string::npos);
}

}  // namespace
}  // namespace ecgrasp::io
