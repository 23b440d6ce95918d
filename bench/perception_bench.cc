// Speed targets of the perception issue, side by side in one run on the same frames:
// - ecgrasp end to end (PNG read → plans.json written), one core: QVGA <= 20 ms, VGA <= 80 ms;
// - ecgrasp's whole pipeline >= 20x faster than (a), the PCL tutorial pipeline (k-d tree
//   NormalEstimation k = 30, RegionGrowing with a k-d tree, BoundaryEstimation per segment
//   k = 20), and >= 2x faster than (b), the best organized PCL pipeline (integral-image
//   covariance normals, RegionGrowing with OrganizedNeighbor k = 8, OrganizedEdgeBase); (a)
//   and (b) do only normals, segmentation and edges.
// Frames: the banana scene rendered at QVGA and VGA, and (when ../shared/real-scenes exists)
// the real VGA stereo frame table_scene_mug_stereo_textured.
#include <filesystem>

#include <benchmark/benchmark.h>
#include <pcl/features/boundary.h>
#include <pcl/features/integral_image_normal.h>
#include <pcl/features/normal_3d.h>
#include <pcl/features/organized_edge_detection.h>
#include <pcl/search/kdtree.h>
#include <pcl/search/organized.h>
#include <pcl/segmentation/region_growing.h>

#include "ecgrasp/io/camera_file.h"
#include "ecgrasp/io/plan_file.h"
#include "ecgrasp/io/png_image.h"
#include "ecgrasp/pipeline/plan_from_depth.h"
#include "ecgrasp/scene/render_outputs.h"

namespace {

namespace fs = std::filesystem;

struct Frame {
  std::string dir;
  ecgrasp::pipeline::PlanInputs inputs;
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud;
};

Frame Load(const std::string& dir) {
  Frame f;
  f.dir = dir;
  f.inputs = ecgrasp::pipeline::LoadPlanInputs(dir + "/depth.png", dir + "/camera.json",
                                               dir + "/object.json", std::nullopt, std::nullopt);
  const auto& k = f.inputs.depth.intrinsics;
  f.cloud.reset(new pcl::PointCloud<pcl::PointXYZ>(static_cast<std::uint32_t>(k.width),
                                                   static_cast<std::uint32_t>(k.height)));
  f.cloud->is_dense = false;
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const float z = f.inputs.depth.at(u, v);
      auto& p = (*f.cloud)(static_cast<std::uint32_t>(u), static_cast<std::uint32_t>(v));
      p.x = static_cast<float>((u - k.cx) / k.fx) * z;
      p.y = static_cast<float>((v - k.cy) / k.fy) * z;
      p.z = z;
    }
  }
  return f;
}

// The banana scene rendered once per resolution into the build tree.
std::string Rendered(int width) {
  const std::string dir =
      std::string(ECGRASP_BUILD_DIR) + "/bench_frames/banana_" + std::to_string(width);
  if (!fs::exists(dir + "/depth.png")) {
    ecgrasp::scene::Scene scene =
        ecgrasp::scene::ReadSceneFile(std::string(ECGRASP_DATA_DIR) + "/scenes/banana/scene.json");
    auto& k = scene.camera.intrinsics;
    const double s = static_cast<double>(width) / k.width;
    k.fx *= s;
    k.fy *= s;
    k.cx = (k.cx + 0.5) * s - 0.5;
    k.cy = (k.cy + 0.5) * s - 0.5;
    k.width = width;
    k.height = width * 3 / 4;
    ecgrasp::scene::RenderToDirectory(scene, dir);
  }
  return dir;
}

void EndToEnd(benchmark::State& state, const std::string& dir) {
  const std::string out = std::string(ECGRASP_BUILD_DIR) + "/bench_frames/plans.json";
  for (auto _ : state) {
    const auto inputs = ecgrasp::pipeline::LoadPlanInputs(
        dir + "/depth.png", dir + "/camera.json", dir + "/object.json", std::nullopt, std::nullopt);
    const auto result = ecgrasp::pipeline::PlanFromDepth(inputs);
    ecgrasp::io::PlanFile file;
    file.eces = result.eces;
    ecgrasp::io::SetGraph(result.planner.graph, result.planner.start_vertex, &file);
    ecgrasp::io::SetPlans(result.planner.search, &file);
    ecgrasp::io::WritePlanFile(file, out);
    state.counters["plans"] = static_cast<double>(result.planner.search.plans.size());
  }
}

void Ecgrasp(benchmark::State& state, const Frame& f) {
  for (auto _ : state) {
    const auto result = ecgrasp::pipeline::PlanFromDepth(f.inputs);
    benchmark::DoNotOptimize(result.eces.data());
  }
}

// pcl::RegionGrowing with the same thresholds in both baselines; only the search, its
// neighbour count and the input indices differ (null: every point).
std::vector<pcl::PointIndices> GrowRegions(const pcl::PointCloud<pcl::PointXYZ>::Ptr& cloud,
                                           const pcl::PointCloud<pcl::Normal>::Ptr& normals,
                                           const pcl::search::Search<pcl::PointXYZ>::Ptr& search,
                                           int neighbours, const pcl::IndicesPtr& indices) {
  pcl::RegionGrowing<pcl::PointXYZ, pcl::Normal> rg;
  rg.setSearchMethod(search);
  rg.setNumberOfNeighbours(static_cast<unsigned int>(neighbours));
  rg.setInputCloud(cloud);
  if (indices) rg.setIndices(indices);
  rg.setInputNormals(normals);
  rg.setMinClusterSize(100);
  rg.setSmoothnessThreshold(static_cast<float>(5.0 * M_PI / 180.0));
  rg.setCurvatureThreshold(0.08f);
  std::vector<pcl::PointIndices> clusters;
  rg.extract(clusters);
  return clusters;
}

// (b) the best organized PCL pipeline.
void BaselineOrganized(benchmark::State& state, const Frame& f) {
  for (auto _ : state) {
    pcl::PointCloud<pcl::Normal>::Ptr normals(new pcl::PointCloud<pcl::Normal>);
    pcl::IntegralImageNormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
    ne.setNormalEstimationMethod(ne.COVARIANCE_MATRIX);
    ne.setBorderPolicy(ne.BORDER_POLICY_MIRROR);
    ne.setMaxDepthChangeFactor(0.02f);
    ne.setNormalSmoothingSize(10.0f * f.cloud->width / 640.0f);
    ne.setInputCloud(f.cloud);
    ne.compute(*normals);
    pcl::IndicesPtr finite(new pcl::Indices);
    for (std::size_t i = 0; i < normals->size(); ++i) {
      if (std::isfinite((*normals)[i].curvature)) finite->push_back(static_cast<int>(i));
    }
    const pcl::search::Search<pcl::PointXYZ>::Ptr organized(
        new pcl::search::OrganizedNeighbor<pcl::PointXYZ>());
    const std::vector<pcl::PointIndices> clusters =
        GrowRegions(f.cloud, normals, organized, 8, finite);
    pcl::OrganizedEdgeBase<pcl::PointXYZ, pcl::Label> oed;
    oed.setInputCloud(f.cloud);
    oed.setDepthDisconThreshold(0.02f);
    oed.setEdgeType(oed.EDGELABEL_NAN_BOUNDARY | oed.EDGELABEL_OCCLUDING | oed.EDGELABEL_OCCLUDED);
    pcl::PointCloud<pcl::Label> labels;
    std::vector<pcl::PointIndices> label_indices;
    oed.compute(labels, label_indices);
    benchmark::DoNotOptimize(clusters.data());
  }
}

// (a) the PCL tutorial pipeline on the finite points.
void BaselineTutorial(benchmark::State& state, const Frame& f) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr dense(new pcl::PointCloud<pcl::PointXYZ>);
  for (const auto& p : *f.cloud) {
    if (std::isfinite(p.z)) dense->push_back(p);
  }
  for (auto _ : state) {
    pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
    pcl::PointCloud<pcl::Normal>::Ptr normals(new pcl::PointCloud<pcl::Normal>);
    pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
    ne.setSearchMethod(tree);
    ne.setInputCloud(dense);
    ne.setKSearch(30);
    ne.compute(*normals);
    const std::vector<pcl::PointIndices> clusters = GrowRegions(dense, normals, tree, 30, nullptr);
    for (const pcl::PointIndices& c : clusters) {
      pcl::PointIndices::Ptr indices(new pcl::PointIndices(c));
      pcl::PointCloud<pcl::Boundary> boundaries;
      pcl::BoundaryEstimation<pcl::PointXYZ, pcl::Normal, pcl::Boundary> be;
      be.setInputCloud(dense);
      be.setIndices(indices);
      be.setInputNormals(normals);
      be.setSearchMethod(tree);
      be.setKSearch(20);
      be.compute(boundaries);
      benchmark::DoNotOptimize(boundaries.size());
    }
  }
}

void Register(const std::string& name, const std::string& dir) {
  static std::vector<std::unique_ptr<Frame>> frames;
  frames.push_back(std::make_unique<Frame>(Load(dir)));
  const Frame* f = frames.back().get();
  benchmark::RegisterBenchmark(("EndToEnd/" + name).c_str(), [dir](benchmark::State& s) {
    EndToEnd(s, dir);
  })->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark(("Ecgrasp/" + name).c_str(), [f](benchmark::State& s) {
    Ecgrasp(s, *f);
  })->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark(("PclOrganized_b/" + name).c_str(), [f](benchmark::State& s) {
    BaselineOrganized(s, *f);
  })->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark(("PclTutorial_a/" + name).c_str(),
                               [f](benchmark::State& s) { BaselineTutorial(s, *f); })
      ->Unit(benchmark::kMillisecond)
      ->Iterations(2);
}

}  // namespace

int main(int argc, char** argv) {
  Register("banana_qvga", Rendered(320));
  Register("banana_vga", Rendered(640));
  const std::string real = std::string(ECGRASP_DATA_DIR) +
                           "/../../shared/real-scenes/pcl/table_scene_mug_stereo_textured";
  if (fs::exists(real + "/depth.png")) Register("mug_stereo_vga", real);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
