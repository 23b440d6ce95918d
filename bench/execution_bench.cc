// Speed of executing plans (issue 15), on the shipped scenes rendered and planned once:
// - BM_ExecutePlan/<scene>/<plan>: one plan's hybrid automaton run on the simulated WAM +
//   BH-262, from a fresh world; counters: simulated seconds, simulated seconds per wall second
//   ("real_time_factor"; target: a ~10 s plan in <= 1 s, i.e. >= 10), success.
// - BM_CollisionCheck/<scene>/<plan>: control::CheckFreeSpaceMotions of one automaton against
//   the frame's measured points, brute force (target <= 5 ms).
// - BM_FclCollisionCheck/<scene>/<plan>: the same motions with FCL against the octree, hand and
//   arm (robot::MotionCollisionChecker, what ecgrasp-sim runs; target <= 5 ms).
// - BM_OccupancyMap/<scene>: the octree of the measured points (once per scene).
// - BM_BuildAutomaton: control::BuildAutomaton of one plan.
#include <map>
#include <memory>

#include <benchmark/benchmark.h>

#include "ecgrasp/control/motion_check.h"
#include "ecgrasp/pipeline/plan_from_depth.h"
#include "ecgrasp/sim/run_plans.h"
#include "pipeline/rendered_inputs.h"

namespace {

using namespace ecgrasp;  // NOLINT: a bench

const std::string kUrdf = std::string(ECGRASP_DATA_DIR) + "/urdf/wam7_bh262.urdf";

struct Planned {
  scene::Scene scene;
  io::PlanFile plans;
  std::vector<Eigen::Vector3d> points;
  std::shared_ptr<robot::MotionCollisionChecker> checker;  // FCL + OctoMap, hand and arm
};

const Planned& Plan(const std::string& name) {
  static std::map<std::string, Planned> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return it->second;
  Planned p;
  p.scene = scene::ReadSceneFile(std::string(ECGRASP_DATA_DIR) + "/scenes/" + name + "/scene.json");
  p.plans = test::PlanFileOf(pipeline::PlanFromDepth(test::InputsOf(p.scene)));
  p.points = sim::MeasuredPoints(p.scene);
  p.checker = std::make_shared<robot::MotionCollisionChecker>(
      sim::SceneCollisionChecker(p.scene, robot::RobotModel::FromUrdfFile(kUrdf), kUrdf));
  return cache.emplace(name, std::move(p)).first->second;
}

const char* SceneName(int64_t index) { return index == 0 ? "table_edge" : "banana"; }

void BM_ExecutePlan(benchmark::State& state) {
  const Planned& p = Plan(SceneName(state.range(0)));
  const int k = static_cast<int>(state.range(1));
  if (k >= static_cast<int>(p.plans.plans.size())) {
    state.SkipWithError("no such plan");
    return;
  }
  const sim::PhysicsParams physics;
  const auto automaton = sim::AutomatonForPlan(p.scene, p.plans, k, physics, {}, p.checker.get());
  const robot::RobotModel model = robot::RobotModel::FromUrdfFile(kUrdf);
  double simulated = 0.0;
  double wall = 0.0;
  bool success = false;
  for (auto _ : state) {
    const sim::PlanExecution run =
        sim::SimulatePlan(p.scene, kUrdf, physics, model, p.plans, k, automaton.automaton);
    simulated = run.result.simulated_s;
    wall = run.result.wall_s;
    success = run.result.success;
  }
  state.counters["simulated_s"] = simulated;
  state.counters["real_time_factor"] = simulated / std::max(wall, 1e-9);
  state.counters["success"] = success ? 1.0 : 0.0;
  state.SetLabel(std::string(SceneName(state.range(0))) + " plan " + std::to_string(k) + " " +
                 std::string(ece::ToString(p.plans.plans[static_cast<std::size_t>(k)].grasp_kind)));
}
BENCHMARK(BM_ExecutePlan)
    ->Args({0, 6})  // table_edge surface grasp
    ->Args({0, 3})  // table_edge edge grasp
    ->Args({1, 0})  // banana wall grasp
    ->Args({1, 5})  // banana surface grasp
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

void BM_CollisionCheck(benchmark::State& state) {
  const Planned& p = Plan(SceneName(state.range(0)));
  const int k = static_cast<int>(state.range(1));
  const auto checked = sim::AutomatonForPlan(p.scene, p.plans, k, sim::PhysicsParams(), {});
  const core::Obb object(p.scene.object.X_WO.translation(), p.scene.object.X_WO.linear(),
                         0.5 * p.scene.object.extents_m);
  for (auto _ : state) {
    benchmark::DoNotOptimize(control::CheckFreeSpaceMotions(
        checked.automaton, control::HandGeometry{}, p.points, object));
  }
  state.counters["points"] = static_cast<double>(p.points.size());
}
BENCHMARK(BM_CollisionCheck)->Args({0, 6})->Args({1, 5})->Unit(benchmark::kMillisecond);

// The same motions with FCL against the octree: the hand, and the arm at the inverse
// kinematics of every step (what ecgrasp-sim runs).
void BM_FclCollisionCheck(benchmark::State& state) {
  const Planned& p = Plan(SceneName(state.range(0)));
  const int k = static_cast<int>(state.range(1));
  const auto checked = sim::AutomatonForPlan(p.scene, p.plans, k, sim::PhysicsParams(), {});
  bool hit = false;
  for (auto _ : state) {
    const control::MotionHit h = p.checker->Check(checked.automaton);
    hit = h.hit;
    benchmark::DoNotOptimize(hit);
  }
  state.counters["hit"] = hit ? 1.0 : 0.0;
  state.counters["occupied_leaves"] = static_cast<double>(p.checker->map().num_occupied_leaves());
}
BENCHMARK(BM_FclCollisionCheck)->Args({0, 6})->Args({1, 5})->Unit(benchmark::kMillisecond);

// The octree of a scene's measured points (once per scene, before any plan is checked).
void BM_OccupancyMap(benchmark::State& state) {
  const Planned& p = Plan(SceneName(state.range(0)));
  const core::Obb object(p.scene.object.X_WO.translation(), p.scene.object.X_WO.linear(),
                         0.5 * p.scene.object.extents_m);
  for (auto _ : state) {
    benchmark::DoNotOptimize(robot::OccupancyMap::FromPoints(p.points, 0.005, object));
  }
  state.counters["points"] = static_cast<double>(p.points.size());
}
BENCHMARK(BM_OccupancyMap)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_BuildAutomaton(benchmark::State& state) {
  const Planned& p = Plan("banana");
  for (auto _ : state) {
    benchmark::DoNotOptimize(sim::AutomatonForPlan(p.scene, p.plans, 1, sim::PhysicsParams()));
  }
}
BENCHMARK(BM_BuildAutomaton)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
