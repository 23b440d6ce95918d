// Speed and stability of the simulator (issue: robot and physics).
// - BM_GraspStep: one controlled step (arm hybrid controller + hand controller + Bullet) of the
//   WAM + BH-262 + target box + 20 static primitives while the hand squeezes the box; the
//   "real_time_factor" counter is simulated seconds per wall second (target >= 20 on one core).
// - BM_GraspSweep/<dt_us>/<iterations>: the whole grasp-lift-hold experiment at one time step
//   and solver iteration count; counters say whether the grasp held (the box rose with the
//   palm, slip <= 1 cm), how far palm and box rose and how far the box slipped in the hand,
//   and the F/T weight error. Run with
//   --benchmark_filter=Sweep for the table the defaults of PhysicsParams are chosen from.
#include <benchmark/benchmark.h>

#include "sim/grasp_scenario.h"

namespace {

using namespace ecgrasp::sim;  // NOLINT: a bench of one module

const std::string kUrdf = std::string(ECGRASP_DATA_DIR) + "/urdf/wam7_bh262.urdf";
constexpr int kClutter = 19;  // + the table = 20 static primitives

void BM_GraspStep(benchmark::State& state) {
  PhysicsParams params;
  params.time_step_s = static_cast<double>(state.range(0)) * 1e-6;
  const Eigen::Vector3d extents(0.10, 0.06, 0.10);
  const auto world =
      World::Create(testing::TableScene(0.55, 0.0, extents, 0.3, kClutter), kUrdf, params);
  const Eigen::Isometry3d above =
      testing::PalmDown({0.55, 0.0, testing::kTableTopZ + extents.z() + 0.0785 + 0.01});
  const ecgrasp::robot::RobotModel model = ecgrasp::robot::RobotModel::FromUrdfFile(kUrdf);
  const Eigen::VectorXd q =
      model.SolveIk(above, (Eigen::VectorXd(7) << 0, 0.7, 0, 1.9, 0, 0.5, 1.57).finished()).q;
  world->ResetArm(q);
  testing::Loop loop(*world);
  HybridCommand command;
  command.X_WPalm_desired = above;
  command.q_posture = q;
  loop.arm.SetHybrid(command);
  loop.hand.Close(2.0);
  loop.Run(2.0);  // the fingers are on the box: contacts are part of every measured step
  if (world->HandObjectContacts() < 3) state.SkipWithError("the hand did not close on the box");
  for (auto _ : state) {
    loop.arm.Update(*world);
    loop.hand.Update(*world);
    world->Step();
  }
  state.counters["static_primitives"] = world->num_static_objects();
  state.counters["hand_object_contacts"] = world->HandObjectContacts();
  state.counters["real_time_factor"] = benchmark::Counter(
      params.time_step_s * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_GraspStep)->Arg(1000)->Arg(2000)->Arg(2500)->Arg(4000)->Unit(benchmark::kMicrosecond);

void BM_GraspSweep(benchmark::State& state) {
  PhysicsParams params;
  params.time_step_s = static_cast<double>(state.range(0)) * 1e-6;
  params.solver_iterations = static_cast<int>(state.range(1));
  TopGraspResult result;
  for (auto _ : state) {
    result = testing::RunGraspLiftHold(kUrdf, params, kClutter);
  }
  state.counters["held"] = result.held ? 1 : 0;
  state.counters["lifted_mm"] = 1e3 * result.lifted_m;
  state.counters["palm_lifted_mm"] = 1e3 * result.palm_lifted_m;
  state.counters["slip_lift_mm"] = 1e3 * result.slip_lift_m;
  state.counters["slip_hold_mm"] = 1e3 * result.slip_hold_m;
  state.counters["real_time_factor"] =
      benchmark::Counter(result.simulated_s, benchmark::Counter::kIsRate);
  state.counters["weight_error_pct"] =
      100.0 * std::abs(-result.mean_force_W_N.z() - result.weight_N) / result.weight_N;
}
BENCHMARK(BM_GraspSweep)
    ->ArgsProduct({{500, 1000, 2000, 2500, 3000, 4000}, {10, 20, 30, 50, 100}})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
