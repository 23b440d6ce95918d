#include "ecgrasp/planning/ece_graph.h"

#include <gtest/gtest.h>

#include "ece_fixtures.h"

namespace ecgrasp::planning {
namespace {

using core::ContactMode;
using core::OrientationSet;
using core::Wrench;
using ece::EceKind;

// The graph with its cheap rejections equals the plain rule on every ordered pair.
TEST(EceGraphTest, EdgesEqualTheRuleOnEveryPair) {
  std::mt19937_64 rng(8);
  for (int trial = 0; trial < 5; ++trial) {
    std::vector<ece::Ece> eces;
    for (int i = 0; i < 80; ++i) eces.push_back(test::RandomEce(rng, 100 + i));
    const EceGraph graph(eces);
    const TransitionRule rule;
    int expected_edges = 0;
    for (int i = 0; i < 80; ++i) {
      for (int j = 0; j < 80; ++j) {
        if (i == j) continue;
        const bool holds = rule.Holds(eces[i], eces[j]);
        EXPECT_EQ(graph.HasEdge(i, j), holds) << i << " -> " << j;
        EXPECT_EQ(holds, rule.Explain(eces[i], eces[j]).holds());
        expected_edges += holds;
      }
    }
    EXPECT_EQ(graph.num_edges(), expected_edges);
    EXPECT_GT(expected_edges, 0);
    const EceGraphStats& s = graph.stats();
    EXPECT_EQ(s.pairs, 80 * 79);
    EXPECT_EQ(s.rejected_by_broad_phase + s.rejected_by_modes + s.rejected_by_wrench +
                  s.rejected_by_bounding_spheres + s.rejected_by_orientations + s.rejected_by_obb +
                  s.edges,
              s.pairs);
    EXPECT_EQ(s.edges, expected_edges);
    EXPECT_GT(s.rejected_by_broad_phase, 0);  // boxes apart are never examined
    for (int v = 0; v < graph.num_vertices(); ++v) {
      EXPECT_EQ(graph.ece(v).id, 100 + v);
      EXPECT_TRUE(std::is_sorted(graph.successors(v).begin(), graph.successors(v).end()));
      EXPECT_EQ(graph.successors(v).size(),
                boost::out_degree(static_cast<size_t>(v), graph.graph()));
    }
  }
}

TEST(EceGraphTest, RejectsDuplicateIdsAndMixedLevels) {
  std::mt19937_64 rng(9);
  std::vector<ece::Ece> eces{test::RandomEce(rng, 1), test::RandomEce(rng, 1)};
  EXPECT_THROW(EceGraph{eces}, std::invalid_argument);
  eces[1] = test::RandomEce(rng, 2, 1);
  EXPECT_THROW(EceGraph{eces}, std::invalid_argument);
  EXPECT_NO_THROW(EceGraph(std::vector<ece::Ece>{}));
}

TEST(EceGraphTest, GoalsAndStart) {
  const OrientationSet all = OrientationSet::All();
  const Eigen::Vector3d half(0.2, 0.2, 0.2);
  std::vector<ece::Ece> eces = {
      test::MakeEce(7, EceKind::kSliding, {0, 0, 0.5}, half, all, Wrench::Force({0, 0, 5}),
                    {ContactMode::kAway}),
      test::MakeEce(8, EceKind::kPositioning, {0, 0, 0.5}, half, all, Wrench::Zero(),
                    {ContactMode::kAway}),
      test::MakeEce(9, EceKind::kSurfaceGrasp, {0, 0, 0}, half, all, Wrench::Force({0, 0, 5}),
                    {ContactMode::kCaged, ContactMode::kGrasped}),
  };
  const EceGraph graph(eces);
  EXPECT_EQ(graph.Goals(), std::vector<int>{2});
  EXPECT_EQ(graph.VertexOfId(9), 2);
  EXPECT_FALSE(graph.VertexOfId(3).has_value());
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
  X_WH.translation() = Eigen::Vector3d(0, 0, 0.6);
  EXPECT_EQ(graph.FindStart(X_WH), 1) << "positioning wins over sliding";
  X_WH.translation() = Eigen::Vector3d(0, 0, 0.1);
  EXPECT_EQ(graph.FindStart(X_WH), 2) << "the only ECE containing the pose";
  X_WH.translation() = Eigen::Vector3d(3, 0, 0);
  EXPECT_FALSE(graph.FindStart(X_WH).has_value());
  EXPECT_THROW(graph.ece(3), std::invalid_argument);
}

}  // namespace
}  // namespace ecgrasp::planning
