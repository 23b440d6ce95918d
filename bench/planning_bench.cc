// Speed targets of the planning core (issue: foundation): graph build + all plans for 300 ECEs
// at the 4608-cell level <= 5 ms on one core; orientation-set AND at 4608 cells <= 100 ns.
#include <random>

#include <benchmark/benchmark.h>

#include "ecgrasp/planning/planner.h"

namespace {

using ecgrasp::core::ContactMode;
using ecgrasp::core::ContactModes;
using ecgrasp::core::Obb;
using ecgrasp::core::OrientationSet;
using ecgrasp::core::Wrench;
using ecgrasp::ece::Ece;
using ecgrasp::ece::EceKind;

Eigen::Vector3d Uniform(std::mt19937_64& rng, const Eigen::Vector3d& lo,
                        const Eigen::Vector3d& hi) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  return lo + Eigen::Vector3d(u(rng), u(rng), u(rng)).cwiseProduct(hi - lo);
}

Ece Make(int id, EceKind kind, const Obb& obb, const OrientationSet& r, const Wrench& w,
         ContactModes c) {
  Ece e;
  e.id = id;
  e.kind = kind;
  e.obb = obb;
  e.orientations = r;
  e.wrench = w;
  e.modes = c;
  return e;
}

// A cluttered-scene-like set of 300 ECEs in a 2 m × 2 m × 1.5 m workspace, in the proportions
// a cluttered desk gives (Sec. V-A: edge grasps dominate): 1 positioning, 1 caging, 1 surface
// grasp, 70 planar segments (the table among them) × {away, caged} sliding, 100 edge grasps, 57
// wall grasps. Surface normals are axis directions; orientation sets are approach cones of 0.5–0.8
// rad.
std::vector<Ece> ClutterScene(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> pick_normal(0, 4);
  const Eigen::Vector3d normals[] = {{0, 0, 1}, {1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}};
  const Eigen::Vector3d lo(0.0, -1.0, 0.0), hi(2.0, 1.0, 1.5);
  const Eigen::Vector3d object(1.0, 0.0, 0.75);
  std::vector<Ece> eces;
  int id = 0;
  eces.push_back(Make(id++, EceKind::kPositioning,
                      Obb::AxisAligned({1.0, 0.0, 1.15}, {0.5, 0.6, 0.35}), OrientationSet::All(),
                      Wrench::Zero(), {ContactMode::kAway}));
  const OrientationSet down = OrientationSet::ApproachWithin({0, 0, -1}, 0.5);
  eces.push_back(Make(id++, EceKind::kCaging,
                      Obb::AxisAligned(object + Eigen::Vector3d(0, 0, 0.06), {0.1, 0.05, 0.05}),
                      down, Wrench::Zero(), {ContactMode::kAway, ContactMode::kCaged}));
  eces.push_back(Make(id++, EceKind::kSurfaceGrasp, Obb::AxisAligned(object, {0.1, 0.02, 0.02}),
                      down, Wrench::Force({0, 0, 5}),
                      {ContactMode::kCaged, ContactMode::kGrasped}));
  // The table the object stands on, then 69 other planar segments.
  const Obb table = Obb::AxisAligned({1.0, 0.0, 0.80}, {0.5, 0.6, 0.06});
  eces.push_back(Make(id++, EceKind::kSliding, table,
                      OrientationSet::ApproachWithin({0, 0, -1}, 0.8), Wrench::Force({0, 0, 5}),
                      {ContactMode::kAway}));
  eces.push_back(Make(id++, EceKind::kSliding, table,
                      OrientationSet::ApproachWithin({0, 0, -1}, 0.8), Wrench::Force({0, 0, 5}),
                      {ContactMode::kCaged}));
  for (int plane = 1; plane < 70; ++plane) {
    const Eigen::Vector3d n = normals[pick_normal(rng)];
    Eigen::Vector3d half = Uniform(rng, {0.05, 0.05, 0.05}, {0.3, 0.3, 0.3});
    half[n.cwiseAbs().maxCoeff() == std::abs(n.z()) ? 2 : (std::abs(n.x()) > 0 ? 0 : 1)] = 0.03;
    const Obb slab = Obb::AxisAligned(Uniform(rng, lo, hi), half);
    const OrientationSet r = OrientationSet::ApproachWithin(-n, 0.8);
    eces.push_back(
        Make(id++, EceKind::kSliding, slab, r, Wrench::Force(5 * n), {ContactMode::kAway}));
    eces.push_back(
        Make(id++, EceKind::kSliding, slab, r, Wrench::Force(5 * n), {ContactMode::kCaged}));
  }
  for (int k = 0; k < 157; ++k) {
    const bool edge = k < 100;
    const Eigen::Vector3d n = normals[pick_normal(rng)];
    const Obb box =
        Obb::AxisAligned(Uniform(rng, lo, hi), Uniform(rng, {0.03, 0.03, 0.03}, {0.2, 0.2, 0.06}));
    const OrientationSet r = OrientationSet::ApproachWithin(-n + Eigen::Vector3d(0, 0, -1), 0.6);
    Wrench w = Wrench::Force(5 * n);
    if (edge) w.torque_Nm = Eigen::Vector3d(0, 1.5, 0);
    eces.push_back(Make(id++, edge ? EceKind::kEdgeGrasp : EceKind::kWallGrasp, box, r, w,
                        {ContactMode::kCaged, ContactMode::kGrasped}));
  }
  return eces;
}

Eigen::Isometry3d StartPose() {
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
  X_WH.translation() = Eigen::Vector3d(1.0, 0.0, 1.2);
  X_WH.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return X_WH;
}

void BM_GraphBuildAndAllPlans300(benchmark::State& state) {
  const std::vector<Ece> eces = ClutterScene(static_cast<std::uint64_t>(state.range(0)));
  const Eigen::Isometry3d X_WH = StartPose();
  size_t plans = 0;
  int edges = 0;
  for (auto _ : state) {
    const auto result = ecgrasp::planning::PlanGrasps(eces, X_WH);
    plans = result.search.plans.size();
    edges = result.graph.num_edges();
    benchmark::DoNotOptimize(plans);
  }
  state.counters["eces"] = static_cast<double>(eces.size());
  state.counters["edges"] = edges;
  state.counters["plans"] = static_cast<double>(plans);
}
BENCHMARK(BM_GraphBuildAndAllPlans300)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond);

void BM_GraphBuildOnly300(benchmark::State& state) {
  const std::vector<Ece> eces = ClutterScene(1);
  for (auto _ : state) {
    ecgrasp::planning::EceGraph graph(eces);
    benchmark::DoNotOptimize(graph.num_edges());
  }
}
BENCHMARK(BM_GraphBuildOnly300)->Unit(benchmark::kMillisecond);

// Many scenes' ECEs at once (the robustness issue's 3000 and 100 000): the 300 of a clutter
// scene tiled `range(0)` times 5 m apart along x, ids renumbered. Without a broad phase every
// one of the n(n-1) pairs was examined.
void BM_GraphBuildTiled(benchmark::State& state) {
  const std::vector<Ece> scene = ClutterScene(1);
  std::vector<Ece> eces;
  for (int k = 0; k < state.range(0); ++k) {
    for (Ece e : scene) {
      e.id = static_cast<int>(eces.size());
      e.obb = Obb(e.obb.center() + Eigen::Vector3d(5.0 * k, 0, 0), e.obb.rotation(),
                  e.obb.half_extents());
      eces.push_back(std::move(e));
    }
  }
  int edges = 0;
  for (auto _ : state) {
    ecgrasp::planning::EceGraph graph(eces);
    edges = graph.num_edges();
  }
  state.counters["eces"] = static_cast<double>(eces.size());
  state.counters["edges"] = edges;
}
BENCHMARK(BM_GraphBuildTiled)->Arg(10)->Arg(334)->Unit(benchmark::kMillisecond);

// Worst case for the build: 300 random ECEs packed in a 0.6 m cube, so that most pairs get
// past the bounding-sphere test to the orientation AND and the separating-axis test.
void BM_GraphBuildDense300(benchmark::State& state) {
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<int> pick_modes(1, 7);
  std::vector<Ece> eces;
  for (int id = 0; id < 300; ++id) {
    const Obb box(
        Uniform(rng, {-0.3, -0.3, -0.3}, {0.3, 0.3, 0.3}),
        Eigen::AngleAxisd(0.1 * id, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix(),
        Uniform(rng, {0.02, 0.02, 0.02}, {0.15, 0.15, 0.15}));
    const OrientationSet r =
        OrientationSet::ApproachWithin(Uniform(rng, {-1, -1, -1}, {1, 1, 1}), 0.8);
    eces.push_back(Make(id, EceKind::kSliding, box, r, Wrench::Force({0, 0, 0.1 * (id % 7)}),
                        ContactModes::FromBits(static_cast<std::uint8_t>(pick_modes(rng)))));
  }
  int edges = 0;
  for (auto _ : state) {
    ecgrasp::planning::EceGraph graph(eces);
    edges = graph.num_edges();
  }
  state.counters["edges"] = edges;
}
BENCHMARK(BM_GraphBuildDense300)->Unit(benchmark::kMillisecond);

void BM_OrientationSetAnd4608(benchmark::State& state) {
  const OrientationSet a = OrientationSet::ApproachWithin({0, 0, -1}, 0.8);
  const OrientationSet b = OrientationSet::ApproachWithin({1, 0, -1}, 0.8);
  for (auto _ : state) {
    OrientationSet both = a.And(b);
    benchmark::DoNotOptimize(both);
  }
}
BENCHMARK(BM_OrientationSetAnd4608);

void BM_OrientationSetIntersectsDisjoint4608(benchmark::State& state) {
  // Disjoint sets: the early exit never fires, every word is read.
  const OrientationSet a = OrientationSet::ApproachWithin({0, 0, -1}, 0.5);
  const OrientationSet b = OrientationSet::ApproachWithin({0, 0, 1}, 0.5);
  for (auto _ : state) benchmark::DoNotOptimize(a.Intersects(b));
}
BENCHMARK(BM_OrientationSetIntersectsDisjoint4608);

void BM_ObbOverlaps(benchmark::State& state) {
  const Obb a = Obb::AxisAligned({0, 0, 0}, {0.3, 0.2, 0.1});
  const Obb b({0.35, 0.1, 0.05},
              Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix(),
              {0.1, 0.2, 0.3});
  for (auto _ : state) benchmark::DoNotOptimize(a.Overlaps(b));
}
BENCHMARK(BM_ObbOverlaps);

void BM_NearestCell4608(benchmark::State& state) {
  const auto& grid = ecgrasp::core::So3Grid::ForLevel(2);
  const Eigen::Quaterniond q(Eigen::AngleAxisd(1.0, Eigen::Vector3d(1, 2, 3).normalized()));
  for (auto _ : state) benchmark::DoNotOptimize(grid.NearestCell(q));
}
BENCHMARK(BM_NearestCell4608);

}  // namespace

BENCHMARK_MAIN();
