// Speed target of the renderer (issue: scenes): a QVGA frame of a 30-primitive scene in
// <= 20 ms on one core.
#include <random>

#include <benchmark/benchmark.h>

#include "ecgrasp/scene/ground_truth.h"
#include "ecgrasp/scene/renderer.h"

namespace {

using ecgrasp::scene::Primitive;
using ecgrasp::scene::PrimitiveType;
using ecgrasp::scene::Scene;

// The banana scene with clutter boxes and cans added on the table and floor until it has 30
// primitives (seeded).
Scene ThirtyPrimitiveScene(int width, int height) {
  Scene scene =
      ecgrasp::scene::ReadSceneFile(std::string(ECGRASP_DATA_DIR) + "/scenes/banana/scene.json");
  std::mt19937_64 rng(30);
  std::uniform_real_distribution<double> x(0.35, 1.0), y(-0.6, 0.6), size(0.04, 0.2);
  for (int k = 0; scene.primitives.size() < 30; ++k) {
    Primitive p;
    p.name = "clutter_" + std::to_string(k);
    p.label = "clutter";
    p.type = k % 3 == 0 ? PrimitiveType::kCylinder : PrimitiveType::kBox;
    p.extents_m = Eigen::Vector3d(size(rng), size(rng), size(rng));
    p.radius_m = 0.5 * p.extents_m.x();
    p.length_m = p.extents_m.z();
    p.X_WP.linear() = Eigen::AngleAxisd(x(rng) * 5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    p.X_WP.translation() = Eigen::Vector3d(x(rng), y(rng), 0.72 + 0.5 * p.extents_m.z());
    scene.primitives.push_back(p);
  }
  auto& k = scene.camera.intrinsics;
  const double scale = static_cast<double>(width) / k.width;
  k.width = width;
  k.height = height;
  k.fx *= scale;
  k.fy *= scale;
  k.cx = (k.cx + 0.5) * scale - 0.5;
  k.cy = (k.cy + 0.5) * scale - 0.5;
  return scene;
}

void BM_RenderQvga30(benchmark::State& state) {
  Scene scene = ThirtyPrimitiveScene(320, 240);
  scene.sensor.ideal = state.range(0) == 1;
  for (auto _ : state) {
    const auto frame = ecgrasp::scene::Render(scene);
    benchmark::DoNotOptimize(frame.depth.data());
  }
  state.counters["primitives"] = static_cast<double>(scene.primitives.size());
}
BENCHMARK(BM_RenderQvga30)->Arg(0)->Arg(1)->ArgName("ideal")->Unit(benchmark::kMillisecond);

void BM_RenderVga30(benchmark::State& state) {
  const Scene scene = ThirtyPrimitiveScene(640, 480);
  for (auto _ : state) {
    const auto frame = ecgrasp::scene::Render(scene);
    benchmark::DoNotOptimize(frame.depth.data());
  }
}
BENCHMARK(BM_RenderVga30)->Unit(benchmark::kMillisecond);

void BM_GroundTruthQvga30(benchmark::State& state) {
  const Scene scene = ThirtyPrimitiveScene(320, 240);
  const auto frame = ecgrasp::scene::Render(scene);
  for (auto _ : state) {
    const auto truth = ecgrasp::scene::ComputeGroundTruth(scene, frame);
    benchmark::DoNotOptimize(truth.edges.data());
  }
}
BENCHMARK(BM_GroundTruthQvga30)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
